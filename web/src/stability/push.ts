// The Stability page's push test, on the plan checked above: an impulse
// (N·s) in a direction at an instant (typed, or the plan check's cursor),
// simulated by `push_test` in the core with Zhu & Thomas 2023's capture-point control
// and the ZMP clipped to the support polygon; optionally the largest push
// it survives (`find_limit`, bisection in the core). Shown: the outcome and
// its numbers, a top view of the planned and pushed CoM and capture point
// with the realised ZMP (saturated samples marked), and the errors from the
// plan against time.
import type { CoreClient } from "../core";
import { byId, html } from "../shared/dom";
import { type ErrorBox, problemOf } from "../shared/errors";
import { fixed, mm } from "../shared/format";
import { type FieldSpec, numberField, readNumber } from "../shared/fields";
import { fitPlane, footprints, placements, PLANE_TITLES } from "../gait/plane";
import { soleAt } from "../gait/plan";
import { clippedScene, drawGrid, niceStep, polyline } from "../shared/svg-frame";
import { comMarker, el } from "../shared/svg";
import type { FieldError, PushRequest, PushResponse } from "../shared/schema";
import { type CheckedPlan, planSummary } from "./plan";
import { SeriesPlot } from "../shared/series-plot";

const SOURCE = "stability-push";

interface PushField extends FieldSpec {
  id: string;
  /** The field's first value (display units). */
  value: string;
}

const FIELDS: readonly PushField[] = [
  { id: "push-impulse", pointer: "/push/impulse_ns", label: "Impulse", unit: "ns", step: 0.1, value: "1", title: "The push's impulse (≥ 0): the CoM velocity jumps by impulse / mass." },
  { id: "push-direction", pointer: "/push/direction_rad", label: "Direction", unit: "deg", step: 15, value: "90", placeholder: "0", title: "In the ground plane, from world +x: 0° pushes forward, 90° to the left." },
  { id: "push-time", pointer: "/push/t_s", label: "Time", unit: "s", step: 0.05, value: "2.4", title: "When, rounded to a sample of the plan." },
  { id: "push-gain", pointer: "/gain_per_s", label: "Gain k", unit: "per_s", step: 0.5, value: "", placeholder: "3ω", title: "Capture-point feedback gain k of Zhu & Thomas 2023 (FORREST) eq 49; default 3ω." },
  { id: "push-mass", pointer: "/mass_kg", label: "Mass", unit: "kg", step: 0.5, value: "", placeholder: "the robot's", title: "Mass the impulse acts on; default the robot's total mass." },
];

const OUTCOME: Record<string, string> = { recovered: "recovered", not_settled: "not settled", fell: "fell" };
const PLANNED = "#9ca3af";
const COM = "#111827";
const CP = "#0e7490";
const ZMP = "#db2777";
const SATURATED = "#dc2626";

/** Column `axis` of a plan's per-sample vectors at sample k; NaN past the plan's end. */
function planned(columns: readonly Float64Array[], axis: number, k: number): number {
  return columns[axis]?.[k] ?? Number.NaN;
}

export class PushSection {
  private readonly inputs = new Map<string, { spec: PushField; input: HTMLInputElement }>();
  private readonly atCursor = byId<HTMLInputElement>("push-at-cursor");
  private readonly runButton = byId<HTMLButtonElement>("push-run");
  private readonly limitButton = byId<HTMLButtonElement>("push-limit");
  private readonly section = byId<HTMLElement>("stab-push");
  private readonly plot: SeriesPlot;
  private plan: CheckedPlan | undefined;
  private busy = false;
  private runs = 0;

  constructor(
    private readonly core: CoreClient,
    private readonly errors: ErrorBox,
    /** The plan check's cursor time (s). */
    private readonly cursorTime: () => number | undefined,
  ) {
    const grid = byId("push-fields");
    for (const spec of FIELDS) {
      const { field, input } = numberField(spec, spec.pointer);
      input.id = spec.id;
      input.value = spec.value;
      this.inputs.set(spec.id, { spec, input });
      grid.append(field);
      if (spec.id === "push-time") grid.append(byId("push-at-cursor-field"));
    }
    this.atCursor.addEventListener("change", () => this.syncCursor());
    this.runButton.addEventListener("click", () => void this.run(false));
    this.limitButton.addEventListener("click", () => void this.run(true));
    this.plot = new SeriesPlot(byId("push-plots"), "push-errors", "Errors from the plan", "|ξ − ξ_plan| and |c − c_plan| while the plan lasts (grey: the simulation runs on past its end); saturated samples shaded red; the push blue, settled green, fell red", {}, "gaitlab-stab-push", 200);
    this.clearResults();
    this.setPlan(undefined);
  }

  /** The plan check checked a new plan: pushes now act on it. */
  setPlan(plan: CheckedPlan | undefined): void {
    if (plan !== this.plan) this.clearResults();
    this.plan = plan;
    this.runButton.disabled = this.limitButton.disabled = plan === undefined || this.busy;
    byId("push-plan").textContent = plan === undefined ? "No plan checked yet: run the plan check above." : `The plan checked above: ${planSummary(plan.request)}, ${fixed((plan.shown.gait.plan.samples - 1) * plan.shown.gait.plan.dt_s, 2)} s.`;
    this.syncCursor();
  }

  /** Keeps the time field on the plan check's cursor while "at the cursor" is ticked. */
  syncCursor(): void {
    const time = this.inputs.get("push-time")?.input;
    if (time === undefined) return;
    time.disabled = this.atCursor.checked;
    const t = this.cursorTime();
    if (this.atCursor.checked && t !== undefined) time.value = fixed(t, 3);
  }

  private locate(pointer: string): HTMLElement | null {
    for (const { spec, input } of this.inputs.values()) if (spec.pointer === pointer) return input;
    return null;
  }

  private request(findLimit: boolean): PushRequest | { title: string; detail: string; errors?: FieldError[] } {
    const plan = this.plan;
    if (plan === undefined) return { title: "No plan to push", detail: "Run the plan check first: the push acts on the plan it checked." };
    this.syncCursor();
    const problems: FieldError[] = [];
    const value = (id: string): number | undefined => {
      const entry = this.inputs.get(id);
      return entry === undefined ? undefined : readNumber(entry.input, entry.spec.unit, problems);
    };
    const impulse = value("push-impulse");
    const direction = value("push-direction");
    const time = value("push-time");
    const gain = value("push-gain");
    const mass = value("push-mass");
    if (problems.length > 0) return { title: "An input is not a number", detail: "A push field could not be read as a number; nothing was simulated.", errors: problems };
    // Required fields left empty go as they are missing: the core's problem names them.
    const push = { ...(impulse === undefined ? {} : { impulse_ns: impulse }), ...(direction === undefined ? {} : { direction_rad: direction }), ...(time === undefined ? {} : { t_s: time }) } as PushRequest["push"];
    const request: PushRequest = { plan: plan.request, push };
    if (gain !== undefined) request.gain_per_s = gain;
    if (mass !== undefined) request.mass_kg = mass;
    if (findLimit) request.find_limit = true;
    return request;
  }

  private async run(findLimit: boolean): Promise<void> {
    if (this.busy) return;
    for (const { input } of this.inputs.values()) input.closest(".field")?.classList.remove("invalid");
    const request = this.request(findLimit);
    if (!("plan" in request)) {
      for (const e of request.errors ?? []) this.locate(e.pointer)?.closest(".field")?.classList.add("invalid");
      this.errors.show(request, SOURCE, (p) => this.locate(p));
      return;
    }
    const plan = this.plan;
    if (plan === undefined) return;
    this.busy = true;
    this.runButton.disabled = this.limitButton.disabled = true;
    this.status(findLimit ? "Pushing, then bisecting for the largest push…" : "Pushing…", "busy");
    const t0 = performance.now();
    try {
      const result = await this.core.call("push_test", request);
      this.runs += 1;
      this.section.dataset.runs = String(this.runs);
      this.errors.clear(SOURCE);
      this.render(plan, request, result);
      this.status(`Simulated ${result.t_s.length.toLocaleString("en")} samples${result.limit == null ? "" : ` and ${result.limit.evaluations} pushes for the limit`} in ${fixed(performance.now() - t0, 0)} ms.`, "ready");
    } catch (error) {
      const problem = problemOf(error);
      for (const e of problem.errors ?? []) this.locate(e.pointer)?.closest(".field")?.classList.add("invalid");
      this.errors.show(problem, SOURCE, (p) => this.locate(p));
      this.status("The push failed: see the problem above.", "failed");
    } finally {
      this.busy = false;
      this.runButton.disabled = this.limitButton.disabled = this.plan === undefined;
    }
  }

  /** A new plan: the last push's results were for another one. */
  private clearResults(): void {
    delete this.section.dataset.outcome;
    delete this.section.dataset.limit;
    for (const id of ["push-outcome", "push-saturation", "push-deviation", "push-final", "push-gain-used", "push-limit-value"]) {
      byId(id).textContent = "—";
      byId(`${id}-sub`).textContent = "";
    }
    byId("push-outcome").className = "verdict";
    byId("push-outcome-sub").textContent = "press Push";
    byId("push-limit-value-sub").textContent = "press “Find the largest push”";
    const svg = byId("push-top");
    svg.setAttribute("viewBox", "0 0 1100 120");
    svg.replaceChildren(el("text", { x: 550, y: 64, "text-anchor": "middle", class: "placeholder-text" }, "Press Push to simulate a push on the plan checked above."));
    this.plot.clear();
  }

  private status(text: string, state: "ready" | "busy" | "failed"): void {
    const node = byId("push-status");
    node.textContent = text;
    node.dataset.state = state;
  }

  private render(plan: CheckedPlan, request: PushRequest, r: PushResponse): void {
    this.section.dataset.outcome = r.outcome;
    const outcome = byId("push-outcome");
    outcome.textContent = OUTCOME[r.outcome] ?? r.outcome;
    outcome.className = `verdict verdict-${r.outcome === "recovered" ? "stands" : r.outcome === "fell" ? "tips" : "slips"}`;
    byId("push-outcome-sub").textContent =
      r.outcome === "recovered" && r.settled_t_s != null
        ? `back on the plan from ${fixed(r.settled_t_s, 3)} s`
        : r.outcome === "fell" && r.fell_t_s != null
          ? `the capture point left the reachable support at ${fixed(r.fell_t_s, 3)} s`
          : "still catchable, not back on the plan by the end";
    const set = (id: string, value: string, sub: string): void => {
      byId(id).textContent = value;
      byId(`${id}-sub`).textContent = sub;
    };
    set("push-saturation", `${fixed(r.saturation_time_s, 3)} s`, r.first_saturated_t_s == null ? "the ZMP was never clipped" : `ZMP clipped to the polygon, first at ${fixed(r.first_saturated_t_s, 3)} s`);
    set("push-deviation", `${mm(r.max_com_deviation_m, 1)} mm`, `largest |c − c_plan|, at ${fixed(r.max_com_deviation_t_s, 3)} s`);
    set("push-final", `${mm(r.final_capture_point_error_m, 2)} mm`, `|ξ − ξ_plan| at the end (${fixed(r.t_s[r.t_s.length - 1] ?? 0, 3)} s)`);
    set("push-gain-used", `k = ${fixed(r.gain_per_s, 2)} 1/s`, `mass ${fixed(r.mass_kg, 2)} kg · Δv = ${fixed(((request.push.impulse_ns ?? 0) / r.mass_kg) * 1000, 1)} mm/s`);
    const limit = byId("push-limit-value");
    if (r.limit != null) {
      limit.textContent = `${fixed(r.limit.largest_recovered_ns, 2)} N·s`;
      byId("push-limit-value-sub").textContent = `recovers; ${fixed(r.limit.smallest_failing_ns, 2)} N·s does not (${r.limit.evaluations} simulations, at ${fixed(request.push.t_s ?? 0, 3)} s, ${fixed(((request.push.direction_rad ?? 0) * 180) / Math.PI, 0)}°)`;
      this.section.dataset.limit = String(r.limit.largest_recovered_ns);
    }
    this.drawTop(plan, request, r);
    this.drawPlot(plan, request, r);
  }

  private drawTop(plan: CheckedPlan, request: PushRequest, r: PushResponse): void {
    const svg = byId("push-top") as unknown as SVGSVGElement;
    svg.replaceChildren();
    const traj = plan.shown.gait.trajectory;
    let hMin = Infinity;
    let hMax = -Infinity;
    let vMin = Infinity;
    let vMax = -Infinity;
    const grow = (x: number, y: number): void => {
      if (!Number.isFinite(x) || !Number.isFinite(y)) return;
      hMin = Math.min(hMin, x);
      hMax = Math.max(hMax, x);
      vMin = Math.min(vMin, y);
      vMax = Math.max(vMax, y);
    };
    for (const p of placements(plan.shown)) for (const [x, y] of soleAt(plan.soles[p.side], p.x, p.y, p.yaw)) grow(x, y);
    // The pushed paths, but not a fall's runaway beyond 0.3 m of the footprints.
    const [h0, h1, v0, v1] = [hMin - 0.3, hMax + 0.3, vMin - 0.3, vMax + 0.3];
    for (const series of [r.com_m, r.capture_point_m]) for (const [x = 0, y = 0] of series) grow(Math.max(h0, Math.min(h1, x)), Math.max(v0, Math.min(v1, y)));
    const frame = fitPlane({ hMin, hMax, vMin, vMax }, 1100, { left: 58, right: 16, top: 12, bottom: 40 }, 190, 420);
    svg.setAttribute("viewBox", `0 0 1100 ${frame.height.toFixed(0)}`);
    drawGrid(svg, frame, PLANE_TITLES, niceStep(Math.max(frame.spanH, frame.spanV), 14));
    const scene = clippedScene(svg, frame, "push-top-clip");
    scene.append(footprints(frame, plan.shown, plan.soles));
    const column = (rows: readonly (readonly number[])[], axis: number): Float64Array => Float64Array.from(rows, (p) => p[axis] ?? Number.NaN);
    const line = (xs: ArrayLike<number>, ys: ArrayLike<number>, stroke: string, width: number, dash = "", cls = ""): SVGElement =>
      el("path", { d: polyline(frame, xs, ys), fill: "none", stroke, "stroke-width": width, "stroke-dasharray": dash, class: cls });
    const [pcx, pcy] = traj.com_m;
    const [ppx, ppy] = traj.capture_point_m;
    if (pcx !== undefined && pcy !== undefined) scene.append(line(pcx, pcy, PLANNED, 1.6, "6 4", "planned-com"));
    if (ppx !== undefined && ppy !== undefined) scene.append(line(ppx, ppy, "#7dd3e0", 1.6, "6 4", "planned-cp"));
    const zx = column(r.zmp_m, 0);
    const zy = column(r.zmp_m, 1);
    scene.append(line(zx, zy, ZMP, 1, "", "pushed-zmp"));
    scene.append(line(column(r.capture_point_m, 0), column(r.capture_point_m, 1), CP, 2, "", "pushed-cp"));
    scene.append(line(column(r.com_m, 0), column(r.com_m, 1), COM, 2, "", "pushed-com"));
    // Saturated samples: a dot on the realised ZMP (every sample while clipped, thinned to one per 2 units).
    const dots = el("g", { class: "saturated-dots" });
    let lastX = Number.NaN;
    let lastY = Number.NaN;
    let saturated = 0;
    r.saturated.forEach((s, i) => {
      if (!s) return;
      saturated += 1;
      const x = frame.sx(zx[i] ?? 0);
      const y = frame.sy(zy[i] ?? 0);
      if (Math.abs(x - lastX) < 2 && Math.abs(y - lastY) < 2) return;
      lastX = x;
      lastY = y;
      dots.append(el("circle", { cx: x, cy: y, r: 3, fill: SATURATED, stroke: "#fff", "stroke-width": 0.8 }));
    });
    scene.append(dots);
    svg.dataset.saturated = String(saturated);
    // The push: an arrow at the CoM at the push's sample, its length ∝ the velocity jump.
    const dt = plan.shown.gait.plan.dt_s;
    const k = Math.min(Math.round((request.push.t_s ?? 0) / dt), r.com_m.length - 1);
    const [cx = 0, cy = 0] = r.com_m[Math.max(k, 0)] ?? [];
    const dir = request.push.direction_rad ?? 0;
    const dv = (request.push.impulse_ns ?? 0) / r.mass_kg;
    const length = Math.max(18, Math.min(90, 18 + dv * 300));
    const [ax, ay] = [frame.sx(cx), frame.sy(cy)];
    const [bx, by] = [ax + Math.cos(dir) * length, ay - Math.sin(dir) * length];
    const head = 8;
    const back = dir + Math.PI;
    scene.append(
      el("path", {
        d: `M${ax} ${ay}L${bx} ${by}M${bx} ${by}L${bx + Math.cos(back + 0.45) * head} ${by - Math.sin(back + 0.45) * head}M${bx} ${by}L${bx + Math.cos(back - 0.45) * head} ${by - Math.sin(back - 0.45) * head}`,
        class: "push-arrow",
      }),
    );
    scene.append(el("text", { x: bx + 6, y: by - 4, class: "push-label" }, `${fixed(request.push.impulse_ns ?? 0, 2)} N·s at ${fixed(r.t_s[Math.max(k, 0)] ?? 0, 3)} s`));
    scene.append(comMarker(ax, ay, 5.5));
    if (r.outcome === "fell") {
      const [fx = 0, fy = 0] = r.capture_point_m[r.capture_point_m.length - 1] ?? [];
      const [sx, sy] = [frame.sx(fx), frame.sy(fy)];
      scene.append(el("path", { d: `M${sx - 6} ${sy - 6}l12 12m0 -12l-12 12`, class: "fell-mark" }));
      scene.append(el("text", { x: sx + 8, y: sy + 4, class: "push-label fell-label" }, r.fell_t_s == null ? "fell" : `fell at ${fixed(r.fell_t_s, 3)} s`));
    }
  }

  private drawPlot(plan: CheckedPlan, request: PushRequest, r: PushResponse): void {
    const traj = plan.shown.gait.trajectory;
    // While the plan lasts; past its end the simulation follows a reference of the core's own.
    const error = (rows: readonly (readonly number[])[], columns: readonly Float64Array[]): (number | null)[] =>
      rows.map(([x = 0, y = 0], k) => {
        const e = Math.hypot(x - planned(columns, 0, k), y - planned(columns, 1, k)) * 1000;
        return Number.isFinite(e) ? e : null;
      });
    const cpError = error(r.capture_point_m, traj.capture_point_m);
    const comError = error(r.com_m, traj.com_m);
    const end = traj.t_s[traj.t_s.length - 1] ?? 0;
    const bands: { t0: number; t1: number; fill: string }[] = [{ t0: end, t1: r.t_s[r.t_s.length - 1] ?? end, fill: "rgba(100, 116, 139, 0.1)" }];
    r.saturated.forEach((s, i) => {
      if (!s) return;
      const t0 = r.t_s[i] ?? 0;
      const t1 = r.t_s[i + 1] ?? t0;
      const last = bands[bands.length - 1];
      if (last !== undefined && Math.abs(last.t1 - t0) < 1e-9) last.t1 = t1;
      else bands.push({ t0, t1, fill: "rgba(220, 38, 38, 0.12)" });
    });
    const vLines = [{ t: r.t_s[Math.min(Math.round((request.push.t_s ?? 0) / plan.shown.gait.plan.dt_s), r.t_s.length - 1)] ?? 0, color: "#1d4ed8" }];
    if (r.fell_t_s != null) vLines.push({ t: r.fell_t_s, color: SATURATED });
    if (r.settled_t_s != null) vLines.push({ t: r.settled_t_s, color: "#15803d" });
    this.plot.set(r.t_s, [
      { label: "|ξ − ξ_plan|", color: CP, width: 1.8, values: cpError },
      { label: "|c − c_plan|", color: COM, width: 1.5, values: comError },
    ], "error [mm]", 2, { bands, vLines, include: [0] });
  }
}
