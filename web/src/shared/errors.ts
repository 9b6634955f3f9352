// The page's error box: renders an RFC 9457 problem (title, detail, and each
// `{pointer, message}`), never an alert. A page may pass `locate` to turn a
// pointer into the input it names: the pointer then becomes a link to it.
import { ProblemError } from "../core";
import { byId, html } from "./dom";
import type { Problem, Warning } from "./schema";

export type ShownProblem = Pick<Problem, "title" | "detail"> & Partial<Problem>;

export class ErrorBox {
  private readonly box = byId<HTMLDivElement>("error-box");
  private source = "";

  constructor() {
    byId<HTMLButtonElement>("error-dismiss").addEventListener("click", () => this.clear());
  }

  show(problem: ShownProblem, source: string, locate?: (pointer: string) => HTMLElement | null): void {
    this.source = source;
    byId("error-title").textContent = problem.title;
    byId("error-detail").textContent = problem.detail;
    const list = byId<HTMLUListElement>("error-list");
    list.replaceChildren(
      ...(problem.errors ?? []).map((e) => {
        const pointer = html("code", { text: e.pointer || "(body)" });
        const target = locate?.(e.pointer) ?? null;
        if (target === null) return html("li", {}, pointer, `: ${e.message}`);
        const jump = html("button", { className: "link-button pointer-link", title: "Go to this input" }, pointer);
        jump.type = "button";
        jump.addEventListener("click", () => {
          target.scrollIntoView({ block: "center" });
          target.focus();
        });
        return html("li", {}, jump, `: ${e.message}`);
      }),
    );
    this.box.hidden = false;
  }

  /** Hides the box, if it shows a problem from `source` (or any, without one). */
  clear(source?: string): void {
    if (source !== undefined && source !== this.source) return;
    this.box.hidden = true;
  }

  /** The source of the problem shown, or "" when the box is hidden. */
  shownSource(): string {
    return this.box.hidden ? "" : this.source;
  }
}

/** Any failure as a problem: the core's own, or one the page makes up for its own failures. */
export function problemOf(error: unknown): Problem {
  if (error instanceof ProblemError) return error.problem;
  return {
    type: "urn:gaitlab:problem:page_failure",
    title: "The page failed",
    status: 500,
    detail: error instanceof Error ? error.message : String(error),
    code: "page_failure",
  };
}

export function warningItems(warnings: readonly Warning[], empty: string): HTMLLIElement[] {
  if (warnings.length === 0) return [html("li", { className: "muted", text: empty })];
  return warnings.map((w) => html("li", { title: w.code }, w.message));
}
