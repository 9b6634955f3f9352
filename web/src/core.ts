// A typed, promise-based client for the worker that runs the WASM core.
//
// `core.call("forward_kinematics", request)` resolves with the response body,
// typed from the OpenAPI schema, or rejects with a `ProblemError` carrying the
// RFC 9457 problem. Every operation of `protocol.ts` (`gait_plan`, `com_ik`,
// …) goes through the one `call`: a new export needs an entry there and a
// case in `worker.ts`, nothing here.
import type { Problem } from "./shared/schema";
import type { Op, Operations, WorkerRequest, WorkerResponse } from "./protocol";

/** A rejected call: the problem the core (or the worker) reported. */
export class ProblemError extends Error {
  readonly problem: Problem;

  constructor(problem: Problem) {
    super(`${problem.title}: ${problem.detail}`);
    this.name = "ProblemError";
    this.problem = problem;
  }
}

interface Pending {
  resolve: (body: unknown) => void;
  reject: (error: ProblemError) => void;
}

export class CoreClient {
  private readonly worker: Worker;
  private readonly pending = new Map<number, Pending>();
  private nextId = 1;

  constructor() {
    this.worker = new Worker(new URL("./worker.ts", import.meta.url), { type: "module", name: "gaitlab-core" });
    this.worker.onmessage = (event: MessageEvent<WorkerResponse>) => {
      const response = event.data;
      const waiting = this.pending.get(response.id);
      if (waiting === undefined) return;
      this.pending.delete(response.id);
      if (response.ok) waiting.resolve(response.body);
      else waiting.reject(new ProblemError(response.problem));
    };
    this.worker.onerror = (event: ErrorEvent) => {
      event.preventDefault();
      this.failAll({
        type: "urn:gaitlab:problem:worker_failure",
        title: "The calculation worker stopped",
        status: 500,
        detail: event.message || "the worker script failed to load or run",
        code: "worker_failure",
      });
    };
  }

  /** Calls one operation; resolves with its response body. */
  call<K extends Op>(op: K, arg: Operations[K]["arg"]): Promise<Operations[K]["body"]> {
    const id = this.nextId++;
    return new Promise<Operations[K]["body"]>((resolve, reject) => {
      this.pending.set(id, { resolve: resolve as (body: unknown) => void, reject });
      this.worker.postMessage({ id, op, arg } as WorkerRequest);
    });
  }

  private failAll(problem: Problem): void {
    for (const waiting of this.pending.values()) waiting.reject(new ProblemError(problem));
    this.pending.clear();
  }
}
