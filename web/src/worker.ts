// The Web Worker that owns the WASM core.
//
// It instantiates the bundle once and answers `{id, op, arg}` messages with
// `{id, ok: true, body}` or `{id, ok: false, problem}`. Every export takes and
// returns JSON text exactly like the HTTP API; on failure it throws a string
// holding an RFC 9457 problem, which is passed on as is. Bodies are parsed
// here, off the UI thread; a gait plan's per-sample arrays are sent as
// transferred columns (`gait/columns.ts`), the CoM IK joints' too, and the
// CSV export as plain text. The F/T CSV operation takes two strings: the CSV
// text and its query parameters as a JSON object.
import init, * as core from "./pkg/gaitlab_wasm.js";
import wasmUrl from "./pkg/gaitlab_wasm_bg.wasm?url";
import { toPlannedGait } from "./gait/columns";
import type { GaitPlanResponse, Problem } from "./shared/schema";
import type { WorkerRequest, WorkerResponse } from "./protocol";

/** The part of `DedicatedWorkerGlobalScope` used here (the DOM lib is loaded, not the worker lib). */
interface WorkerScope {
  onmessage: ((event: MessageEvent<WorkerRequest>) => void) | null;
  postMessage(message: WorkerResponse, transfer?: Transferable[]): void;
}
const scope = self as unknown as WorkerScope;

/** A problem for failures that are not the core's own (a trap, a failed load). */
function internalProblem(title: string, error: unknown): Problem {
  return {
    type: "urn:gaitlab:problem:wasm_failure",
    title,
    status: 500,
    detail: error instanceof Error ? error.message : String(error),
    code: "wasm_failure",
  };
}

/** What a WASM export threw, as a problem. */
function toProblem(thrown: unknown): Problem {
  if (typeof thrown === "string") {
    try {
      const parsed: unknown = JSON.parse(thrown);
      if (parsed !== null && typeof parsed === "object" && "title" in parsed && "status" in parsed) {
        return parsed as Problem;
      }
    } catch {
      // Not JSON: fall through and report the text.
    }
  }
  return internalProblem("The WebAssembly core failed", thrown);
}

/** A body, and the buffers inside it to transfer rather than copy. */
interface Answer {
  body: unknown;
  transfer: Transferable[];
}

const json = (text: string): Answer => ({ body: JSON.parse(text), transfer: [] });

/** A request's argument as the WASM export's input: the request body (the CSV text for a CSV upload, nothing for a GET), the path parameter and the URL query string. */
function input(request: WorkerRequest): [body: string, param: string, query: string] {
  switch (request.op) {
    case "get_robot":
      return ["", request.arg, ""];
    case "ft_zmp_csv": {
      const query = new URLSearchParams();
      for (const [key, value] of Object.entries(request.arg.query)) {
        if (value !== undefined && value !== null) query.set(key, String(value));
      }
      return [request.arg.csv, "", query.toString()];
    }
    default:
      return [request.arg === null ? "" : JSON.stringify(request.arg), "", ""];
  }
}

/** One call into the core, through its one export (`core::api::OPERATIONS` by name). */
function call(request: WorkerRequest): Answer {
  const text = core.call(request.op, ...input(request));
  switch (request.op) {
    case "gait_plan": {
      // Parsed here, off the UI thread; the per-sample arrays travel as columns.
      const { planned, buffers } = toPlannedGait(JSON.parse(text) as GaitPlanResponse, text);
      return { body: planned, transfer: buffers };
    }
    case "gait_plan_csv":
      return { body: text, transfer: [] };
    default:
      return json(text);
  }
}

const ready: Promise<void> = init({ module_or_path: wasmUrl }).then(() => undefined);

scope.onmessage = (event) => {
  const request = event.data;
  ready.then(
    () => {
      let answer: Answer;
      try {
        answer = call(request);
      } catch (thrown) {
        scope.postMessage({ id: request.id, ok: false, problem: toProblem(thrown) });
        return;
      }
      scope.postMessage({ id: request.id, ok: true, body: answer.body }, answer.transfer);
    },
    (error: unknown) => {
      scope.postMessage({
        id: request.id,
        ok: false,
        problem: internalProblem("The WebAssembly core could not be loaded", error),
      });
    },
  );
};
