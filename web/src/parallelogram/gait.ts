// The Parallelogram page's static gait (Virgala et al. 2022 §7, Figs 10–16 and 19):
// the inputs of `parallelogram_gait` (step length and height, base height,
// slope with the paper's 0°/+8°/−8° buttons, steps, the six phase
// durations, dt, method, friction, actuators), the run in the worker, a
// summary (margins, CoG deviation, base height measured back, friction,
// peak loads beside the paper's SolidWorks figures, the sizing verdict),
// the robot animated through the gait (play, pause, scrub; the phase and
// its Fig. 10 legend), time plots (uPlot, the Stability page's `SeriesPlot`)
// and the sizing table. Degrees and millimetres in display code only.
import type { CoreClient } from "../core";
import { LatestRequest, type Run } from "../shared/latest";
import { byId, html } from "../shared/dom";
import { type ErrorBox, type ShownProblem, problemOf } from "../shared/errors";
import { INPUT_UNITS, fixed, mm, radToDeg, sig4, small } from "../shared/format";
import { clamp, type FieldSpec, getPointer, numberField, readNumber, setPointer, shownDefault } from "../shared/fields";
import { type Window, drawParallelogram, fitWindow, toGravity } from "./figure";
import { effortDisplay, peakRating, renderSizing, sizingHead } from "./sizing";
import { Playback } from "../shared/playback";
import { GAIT_DEFAULTS, PAPER, PAPER_SOURCE, PHASE_LEGEND } from "./state";
import type { ActuatorSpec, FieldError, ParallelogramGaitRequest, ParallelogramGaitResponse, ParallelogramPreset } from "../shared/schema";
import { type PlotDecor, type PlotSeries, SeriesPlot } from "../shared/series-plot";

const SOURCE = "parallelogram-gait";

const FIELDS: readonly FieldSpec[] = [
  { pointer: "/step_length_m", label: "Step length", unit: "mm", step: 5, placeholder: shownDefault(GAIT_DEFAULTS.step_length_m, "mm"), title: `How far each landing foot ends ahead of the stance foot (> 0); default ${shownDefault(GAIT_DEFAULTS.step_length_m, "mm")} mm.` },
  { pointer: "/step_height_m", label: "Step height", unit: "mm", step: 1, placeholder: shownDefault(GAIT_DEFAULTS.step_height_m, "mm"), title: `The swing foot's lift (> 0); default ${shownDefault(GAIT_DEFAULTS.step_height_m, "mm")} mm.` },
  { pointer: "/base_height_m", label: "Base height", unit: "mm", step: 1, placeholder: shownDefault(GAIT_DEFAULTS.base_height_m, "mm"), title: `The base above the ground plane; default the preset's standing height, ${shownDefault(GAIT_DEFAULTS.base_height_m, "mm")} mm.` },
  { pointer: "/slope_rad", label: "Slope φ", unit: "deg", step: 0.5, placeholder: shownDefault(GAIT_DEFAULTS.slope_rad, "deg"), title: `The slope in the walking direction, > 0 uphill; default ${shownDefault(GAIT_DEFAULTS.slope_rad, "deg")}°.` },
  { pointer: "/steps", label: "Steps", unit: "count", step: 1, placeholder: shownDefault(GAIT_DEFAULTS.steps, "count"), title: `Number of steps, 1–100; default ${shownDefault(GAIT_DEFAULTS.steps, "count")}.` },
  { pointer: "/dt_s", label: "Sample period dt", unit: "ms", step: 5, placeholder: shownDefault(GAIT_DEFAULTS.dt_s, "ms"), title: `Sample period; default ${shownDefault(GAIT_DEFAULTS.dt_s, "ms")} ms (at most 100,000 samples).` },
  { pointer: "/friction_coefficient", label: "Friction μ", unit: "plain", step: 0.05, placeholder: shownDefault(GAIT_DEFAULTS.friction_coefficient, "plain"), title: `μ to check the friction the feet need against; default ${shownDefault(GAIT_DEFAULTS.friction_coefficient, "plain")} (Virgala et al. 2022 §7.2: rubber on dry concrete).` },
  { pointer: "/actuators/safety_factor", label: "Safety factor S", unit: "plain", step: 0.1, placeholder: shownDefault(GAIT_DEFAULTS.safety_factor, "plain"), title: `Multiplies every demand (≥ 1); default ${shownDefault(GAIT_DEFAULTS.safety_factor, "plain")}.` },
  { pointer: "/actuators/supply_v", label: "Supply [V]", unit: "plain", step: 0.1, placeholder: shownDefault(GAIT_DEFAULTS.supply_v, "plain"), title: `The supply voltage the ratings are taken at; default ${shownDefault(GAIT_DEFAULTS.supply_v, "plain")} V (the paper's).` },
];

const PHASES = "/phase_durations_s";

/** Names of the gait's four actuators. */
export const ACTUATOR_LABELS: Readonly<Record<string, string>> = {
  alpha: "α left ankle servo",
  beta: "β right ankle servo",
  v_l: "v_L left linear actuator",
  v_p: "v_P right linear actuator",
};

const COLOR = { left: "#1d63c9", right: "#c2410c", cog: "#111827", target: "#7c3aed", support: "#15803d", rating: "#b91c1c", paper: "#7c3aed", base: "#374151" } as const;
const CONTACT_FILL: Record<string, string> = { double: "rgba(107, 114, 128, 0.45)", left: "rgba(29, 99, 201, 0.6)", right: "rgba(194, 65, 12, 0.6)" };

export interface GaitRun {
  request: ParallelogramGaitRequest;
  response: ParallelogramGaitResponse;
}

export class GaitSection {
  private readonly section = byId<HTMLElement>("pg-gait");
  private readonly inputs = new Map<string, { spec: FieldSpec; input: HTMLInputElement }>();
  private readonly phases: HTMLInputElement[] = [];
  private readonly method = byId<HTMLSelectElement>("pg-gait-method");
  private readonly firstSwing = byId<HTMLSelectElement>("pg-gait-first-swing");
  private readonly ankle = byId<HTMLSelectElement>("pg-gait-ankle");
  private readonly linear = byId<HTMLSelectElement>("pg-gait-linear");
  private readonly svg = byId("pg-gait-svg") as unknown as SVGSVGElement;
  private readonly time = byId<HTMLInputElement>("pg-time");
  private readonly playButton = byId<HTMLButtonElement>("pg-play");
  private readonly speed = byId<HTMLSelectElement>("pg-speed");
  private readonly playback = new Playback(this.playButton, {
    frame: () => this.frame,
    last: () => (this.run?.response.t_s.length ?? 0) - 1,
    dt: () => {
      const t = this.run?.response.t_s ?? [];
      return t.length > 1 ? (t[1] ?? 0) - (t[0] ?? 0) : GAIT_DEFAULTS.dt_s;
    },
    speed: () => Number(this.speed.value),
    show: (k) => this.setFrame(k),
  });
  private readonly plots: SeriesPlot[] = [];
  private readonly plotById = new Map<string, SeriesPlot>();
  private preset: ParallelogramPreset | undefined;
  private readonly scheduler = new LatestRequest((run) => this.execute(run));
  private runs = 0;
  private shown = false;
  private window: Window | undefined;
  private frame = 0;
  /** The last gait run. */
  run: GaitRun | undefined;

  constructor(
    private readonly core: CoreClient,
    private readonly errors: ErrorBox,
    private readonly onRun: () => void,
  ) {
    const grid = byId("pg-gait-fields");
    for (const spec of FIELDS) {
      const { field, input } = numberField(spec, spec.pointer);
      input.id = `pg-gait-${spec.pointer.split("/").pop() ?? ""}`;
      input.addEventListener("input", () => this.changed());
      this.inputs.set(spec.pointer, { spec, input });
      grid.append(field);
    }
    const phaseGrid = byId("pg-gait-phases");
    GAIT_DEFAULTS.phase_durations_s.forEach((d, i) => {
      const { field, input } = numberField({ label: `${i + 1}`, unit: "s", step: 0.25, placeholder: String(d), title: `Phase ${i + 1}: ${PHASE_LEGEND[i + 1] ?? ""}; default ${d} s (${i === 0 || i === 5 ? "≥ 0" : "> 0"}).` }, `${PHASES}/${i}`);
      input.id = `pg-gait-phase-${i + 1}`;
      input.addEventListener("input", () => this.changed());
      this.phases.push(input);
      phaseGrid.append(field);
    });
    for (const select of [this.method, this.firstSwing, this.ankle, this.linear]) select.addEventListener("change", () => this.changed());
    this.method.dataset.pointer = "/method";
    this.firstSwing.dataset.pointer = "/first_swing";
    this.ankle.dataset.pointer = "/actuators/ankle";
    this.linear.dataset.pointer = "/actuators/linear";
    for (const button of this.section.querySelectorAll<HTMLButtonElement>("[data-slope-deg]")) {
      button.addEventListener("click", () => {
        const input = this.inputs.get("/slope_rad")?.input;
        if (input === undefined) return;
        input.value = button.dataset.slopeDeg ?? "0";
        this.scheduler.now();
      });
    }
    byId("pg-gait-run").addEventListener("click", () => this.scheduler.now());
    byId("pg-gait-auto").addEventListener("change", () => this.changed());
    this.playButton.addEventListener("click", () => this.playback.toggle());
    this.time.addEventListener("input", () => {
      this.playback.pause();
      this.setFrame(Number(this.time.value));
    });
    byId<HTMLTableElement>("pg-sizing-table").tHead?.replaceChildren(sizingHead());

    const container = byId("pg-gait-plots");
    const plot = (id: string, title: string, caption: string): void => {
      const p = new SeriesPlot(container, id, title, caption, { pick: (k) => this.pickFrame(k) }, "gaitlab-parallelogram", 200);
      this.plots.push(p);
      this.plotById.set(id, p);
    };
    plot("pg-angles", "Ankle angles α, β", "[°] against time (Fig. 11/19)");
    plot("pg-strokes", "Linear actuators v_L, v_P", "[mm] against time, the stroke's ends dashed (Fig. 11/19)");
    plot("pg-cog", "CoG projection and target", "[mm] along the ground; the soles in contact shaded (Fig. 15)");
    plot("pg-margin", "Static-stability margin", "[mm] from the projection to the nearer end of the soles in contact; < 0 outside");
    plot("pg-base-z", "Base height", "[mm] above the ground plane, measured back by forward kinematics (Fig. 16)");
    plot("pg-base-x", "Base position", "[mm] along the ground (Fig. 16)");
    plot("pg-ankle-loads", "Ankle servo torques", "[N·mm]: with inertia solid, static dashed; the servo's rating and rating ÷ S red, the paper's peak purple (Fig. 13)");
    plot("pg-linear-loads", "Linear actuator forces", "[N]: with inertia solid, static dashed; the rating and rating ÷ S red, the paper's peak purple (Fig. 14)");
    plot("pg-friction", "Friction needed", "|tangential| / normal force of the feet, against μ");
  }

  /** The preset and the catalogue are known. */
  start(preset: ParallelogramPreset, catalogue: readonly ActuatorSpec[]): void {
    this.preset = preset;
    const fill = (select: HTMLSelectElement, kind: ActuatorSpec["kind"], fallback: string): void => {
      const current = select.value;
      select.replaceChildren(new Option(`${fallback} (default)`, ""));
      for (const a of catalogue.filter((x) => x.kind === kind)) select.append(new Option(a.name, a.id));
      select.value = [...select.options].some((o) => o.value === current) ? current : "";
    };
    fill(this.ankle, "rotary_servo", "Hitec HS-645MG");
    fill(this.linear, "linear_actuator", "Actuonix L12-100-50");
    const base = this.inputs.get("/base_height_m")?.input;
    if (base !== undefined) base.placeholder = `${fixed(preset.base_height_m * 1000, 0)} (default)`;
  }

  /** The page is shown: runs the gait the first time. */
  show(): void {
    if (this.shown) return;
    this.shown = true;
    this.scheduler.now();
  }

  /** The inputs as a request, or a problem for numbers that are not numbers. */
  read(): { request: ParallelogramGaitRequest } | { problem: ShownProblem } {
    const problems: FieldError[] = [];
    const request: Record<string, unknown> = {};
    for (const { spec, input } of this.inputs.values()) {
      const value = readNumber(input, spec.unit, problems);
      if (value !== undefined) setPointer(request, spec.pointer, value);
    }
    const phases = this.phases.map((input) => readNumber(input, "s", problems));
    if (phases.some((p) => p !== undefined)) request.phase_durations_s = phases.map((p, i) => p ?? GAIT_DEFAULTS.phase_durations_s[i] ?? 0);
    if (this.method.value !== "") request.method = this.method.value;
    if (this.firstSwing.value !== "") request.first_swing = this.firstSwing.value;
    if (this.ankle.value !== "") setPointer(request, "/actuators/ankle", this.ankle.value);
    if (this.linear.value !== "") setPointer(request, "/actuators/linear", this.linear.value);
    if (problems.length > 0) return { problem: { title: "An input is not a number", detail: `${problems.length} field${problems.length === 1 ? "" : "s"} could not be read as a number; the gait was not run.`, errors: problems } };
    return { request: request as ParallelogramGaitRequest };
  }

  /** Shows a request in the inputs (a permalink's). */
  write(request: ParallelogramGaitRequest): void {
    for (const { spec, input } of this.inputs.values()) {
      const wire = getPointer(request, spec.pointer);
      input.value = typeof wire === "number" ? String(INPUT_UNITS[spec.unit].fromWire(wire)) : "";
    }
    const phases = request.phase_durations_s ?? [];
    this.phases.forEach((input, i) => {
      const v = phases[i];
      input.value = typeof v === "number" ? String(v) : "";
    });
    this.method.value = request.method ?? "";
    this.firstSwing.value = request.first_swing ?? "";
    const id = (ref: unknown): string => (typeof ref === "string" ? ref : "");
    this.ankle.value = id(request.actuators?.ankle);
    this.linear.value = id(request.actuators?.linear);
  }

  /** Re-runs (a restored link). */
  refresh(): void {
    this.shown = true;
    this.scheduler.now();
  }

  private changed(): void {
    if (byId<HTMLInputElement>("pg-gait-auto").checked) this.scheduler.soon();
    else {
      this.scheduler.cancel();
      this.status("Inputs changed: press Run gait.", "stale");
    }
  }

  locate(pointer: string): HTMLElement | null {
    if (pointer.startsWith(PHASES)) {
      const i = Number(pointer.slice(PHASES.length + 1));
      return this.phases[Number.isInteger(i) ? i : 0] ?? this.phases[0] ?? null;
    }
    if (pointer === "/method") return this.method;
    if (pointer === "/first_swing") return this.firstSwing;
    if (pointer.startsWith("/actuators/ankle")) return this.ankle;
    if (pointer.startsWith("/actuators/linear")) return this.linear;
    return this.inputs.get(pointer)?.input ?? null;
  }

  private clearMarks(): void {
    for (const node of this.section.querySelectorAll("[aria-invalid]")) node.removeAttribute("aria-invalid");
    for (const node of this.section.querySelectorAll(".field.invalid")) node.classList.remove("invalid");
  }

  private markProblem(problem: ShownProblem): void {
    for (const e of problem.errors ?? []) {
      const input = this.locate(e.pointer);
      input?.setAttribute("aria-invalid", "true");
      input?.closest(".field")?.classList.add("invalid");
    }
  }

  private async execute(run: Run): Promise<void> {
    if (this.preset === undefined) return;
    this.clearMarks();
    const read = this.read();
    if ("problem" in read) {
      this.errors.show(read.problem, SOURCE, (p) => this.locate(p));
      this.markProblem(read.problem);
      this.status("Nothing run: see the problem above.", "failed");
      return;
    }
    const { request } = read;
    this.section.classList.add("pg-busy");
    this.status("Solving every sample of the gait…", "busy");
    const t0 = performance.now();
    try {
      const response = await this.core.call("parallelogram_gait", request);
      const elapsed = performance.now() - t0;
      if (run.stale()) return;
      this.runs += 1;
      this.run = { request, response };
      this.errors.clear(SOURCE);
      this.render(this.run);
      this.section.dataset.runs = String(this.runs);
      this.section.dataset.verdict = response.sizing.verdict;
      const duration = response.t_s[response.t_s.length - 1] ?? 0;
      this.status(`${response.t_s.length.toLocaleString("en")} samples over ${fixed(duration, 2)} s solved (configuration, loads, sizing) in ${fixed(elapsed, 0)} ms.`, "ready");
      this.onRun();
    } catch (error) {
      if (run.stale()) return;
      const problem = problemOf(error);
      this.errors.show(problem, SOURCE, (p) => this.locate(p));
      this.markProblem(problem);
      this.status(`The gait was not run: ${problem.detail}`, "failed");
    } finally {
      this.section.classList.remove("pg-busy");
    }
  }

  private status(text: string, state: "busy" | "ready" | "failed" | "stale"): void {
    const node = byId("pg-gait-status");
    node.textContent = text;
    node.dataset.state = state;
  }

  private render(run: GaitRun): void {
    const r = run.response;
    this.playback.pause();
    this.renderSummary(run);
    renderSizing(byId<HTMLTableElement>("pg-sizing-table").tBodies[0] as HTMLTableSectionElement, r.sizing, ACTUATOR_LABELS);
    byId("pg-gait-warnings").replaceChildren(...(r.warnings.length === 0 ? [html("li", { className: "muted", text: "no warnings" })] : r.warnings.map((w) => html("li", { title: w.code }, w.message))));
    // The animation's window: every point of every sample, in the gravity frame.
    const slope = r.slope_rad;
    const points: [number, number][] = [];
    for (const frame of r.joints_m ?? []) for (const p of frame) points.push(toGravity(p[0] ?? 0, p[1] ?? 0, slope));
    for (const frame of r.parts_m ?? []) for (const p of frame) points.push(toGravity(p[0] ?? 0, p[1] ?? 0, slope));
    const sole = this.preset?.model.sole_length_m ?? 0.12;
    for (const f of [...r.left_foot_m, ...r.right_foot_m]) for (const dx of [-sole / 2, sole / 2]) points.push(toGravity((f[0] ?? 0) + dx, f[1] ?? 0, slope));
    this.window = fitWindow(points, 0.025, 1.6);
    const n = r.t_s.length;
    this.time.max = String(Math.max(n - 1, 0));
    this.time.disabled = n === 0;
    this.playButton.disabled = n === 0;
    this.frame = Math.min(this.frame, Math.max(n - 1, 0));
    this.drawPlots(run);
    this.setFrame(this.frame);
  }

  private renderSummary(run: GaitRun): void {
    const r = run.response;
    const readout = (id: string, label: string, value: string, sub: string, data: Record<string, number> = {}, bad = false): HTMLElement => {
      const output = html("output", { text: value });
      output.id = id;
      for (const [key, v] of Object.entries(data)) output.dataset[key] = String(v);
      const node = html("div", { className: `readout${bad ? " readout-bad" : ""}` }, html("span", { className: "readout-label", text: label }), output, html("span", { className: "readout-sub", text: sub }));
      return node;
    };
    const dt = r.t_s.length > 1 ? (r.t_s[1] ?? 0) - (r.t_s[0] ?? 0) : GAIT_DEFAULTS.dt_s;
    const k = Math.round(r.min_margin_t_s / dt);
    const at = clamp(k, 0, r.t_s.length - 1);
    const [lo = 0, hi = 0] = r.base_height_range_m;
    const mu = run.request.friction_coefficient ?? GAIT_DEFAULTS.friction_coefficient;
    const failing = r.sizing.joints.filter((j) => j.verdict === "fail");
    const verdict = readout(
      "pg-gait-verdict",
      "Sizing",
      r.sizing.verdict === "not_sized" ? "not sized" : r.sizing.verdict,
      failing.length === 0 ? `all ${r.sizing.joints.length} actuators pass at S = ${r.sizing.safety_factor}` : `${failing.length} of ${r.sizing.joints.length} fail: ${failing.map((j) => j.joints.join("+")).join(", ")} (S = ${r.sizing.safety_factor}${r.sizing.supply_v == null ? "" : `, ${r.sizing.supply_v} V`})`,
      {},
      r.sizing.verdict === "fail",
    );
    byId("pg-gait-summary").replaceChildren(
      readout("pg-min-margin", "Min margin", `${mm(r.min_margin_m, 2)} mm`, `at t = ${fixed(r.min_margin_t_s, 2)} s (step ${r.step[at] ?? "—"}, phase ${r.phase[at] ?? "—"}); the projection to the nearer sole end`, { m: r.min_margin_m }, r.min_margin_m < 0),
      readout("pg-max-dev", "Max CoG deviation", `${small(r.max_cog_deviation_m * 1e6, 2)} µm`, `|projection − target|, ${run.request.method === "exact" ? "exact" : "two-pass"} method (${small(r.max_cog_deviation_m * 1000, 4)} mm)`, { m: r.max_cog_deviation_m }),
      readout("pg-base-var", "Base height variation", `${small((hi - lo) * 1e6, 2)} µm`, `measured back by forward kinematics: ${fixed(lo * 1000, 3)} … ${fixed(hi * 1000, 3)} mm`, { m: hi - lo }),
      readout("pg-friction-needed", "Max friction needed", fixed(r.max_friction_needed, 3), `against μ = ${fixed(mu, 2)}: ${r.max_friction_needed <= mu ? "the feet hold" : "the feet slip"}`, { value: r.max_friction_needed }, r.max_friction_needed > mu),
      verdict,
    );
    this.renderComparison(run);
  }

  /** The peak loads beside the paper's SolidWorks Motion figures and the ratings. */
  private renderComparison(run: GaitRun): void {
    const r = run.response;
    const peak = (names: readonly string[]): { qs: number; qsT: number; st: number; who: string } => {
      let best = { qs: 0, qsT: 0, st: 0, who: "" };
      for (const p of r.peak_loads) {
        if (!names.includes(p.actuator)) continue;
        if (p.quasi_static >= best.qs) best = { qs: p.quasi_static, qsT: p.quasi_static_t_s, st: Math.max(best.st, p.at_rest), who: p.actuator };
        else best.st = Math.max(best.st, p.at_rest);
      }
      return best;
    };
    const group = (name: string) => r.sizing.joints.find((j) => j.joints[0] === name);
    const ankle = peak(["alpha", "beta"]);
    const linear = peak(["v_l", "v_p"]);
    const row = (id: string, label: string, ours: { qs: number; qsT: number; st: number; who: string }, factor: number, unit: string, digits: number, paper: string, rating: string, paperRating: string): HTMLTableRowElement => {
      const tr = html(
        "tr",
        {},
        html("th", { text: label }),
        html("td", { className: "num" }, html("strong", { text: `${fixed(ours.qs * factor, digits)} ${unit}` }), html("span", { className: "act-when", text: ` ${ACTUATOR_LABELS[ours.who]?.split(" ")[0] ?? ours.who} at ${fixed(ours.qsT, 2)} s` })),
        html("td", { className: "num", text: `${fixed(ours.st * factor, digits)} ${unit}` }),
        html("td", { className: "num pg-paper", text: paper }),
        html("td", { className: "small", text: rating }),
        html("td", { className: "small pg-paper", text: paperRating }),
      );
      tr.id = id;
      tr.dataset.peak = String(ours.qs);
      return tr;
    };
    const ratingText = (name: string): string => {
      const g = group(name);
      const peakEffort = peakRating(g);
      if (g?.actuator == null || peakEffort === undefined) return "—";
      const scale = effortDisplay(g.actuator_units[0] ?? "");
      return `${g.actuator.name}: ${sig4(peakEffort * scale.factor)} ${scale.unit}${g.actuator.rating_supply_v == null ? "" : ` at ${fixed(g.actuator.rating_supply_v, 1)} V`}`;
    };
    const head = ["", "gaitlab, with inertia", "gaitlab, static", `Paper (${PAPER_SOURCE})`, "Rating used (sizing)", "Paper's rating"];
    const table = html(
      "table",
      { className: "pg-compare-table" },
      html("caption", { className: "small muted", text: `Peak loads over the gait against the paper's (${PAPER_SOURCE}: a flat-ground step of the real robot; its dimensions and masses are not all published, so expect the same order, not the same number).` }),
      html("thead", {}, html("tr", {}, ...head.map((t) => html("th", { className: t.startsWith("gaitlab") || t.startsWith("Paper (") ? "num" : "", text: t })))),
      html(
        "tbody",
        {},
        row("pg-peak-ankle", "Ankle servo torque (α, β)", ankle, 1000, "N·mm", 1, `${fixed(PAPER.ankleTorqueNm * 1000, 0)} N·mm at ${fixed(PAPER.ankleTorqueTs, 2)} s`, ratingText("alpha"), `HS-645MG ${fixed(PAPER.ankleRatingNm * 1000, 0)} N·mm (9.6 kg·cm) at 6 V`),
        row("pg-peak-linear", "Linear actuator force (v_L, v_P)", linear, 1, "N", 2, `${fixed(PAPER.linearForceN, 0)} N`, ratingText("v_l"), `Firgelli L12 ${fixed(PAPER.linearRatingN, 1)} N`),
      ),
    );
    byId("pg-compare").replaceChildren(html("div", { className: "pg-compare-wrap" }, table));
  }

  private drawPlots(run: GaitRun): void {
    const r = run.response;
    const t = r.t_s;
    const n = t.length;
    const dt = n > 1 ? (t[1] ?? 0) - (t[0] ?? 0) : GAIT_DEFAULTS.dt_s;
    const col = (values: readonly number[], factor: number): Float64Array => Float64Array.from(values, (v) => v * factor);
    const colOf = (rows: readonly (readonly number[])[], i: number, factor: number): Float64Array => Float64Array.from(rows, (p) => (p[i] ?? 0) * factor);
    // The contact ribbon and the phase boundaries, shared by every plot.
    const ribbon: { t0: number; t1: number; fill: string }[] = [];
    const vLines: { t: number; color: string; dash?: number[] }[] = [];
    let start = 0;
    for (let i = 1; i <= n; i++) {
      if (i === n || r.contact[i] !== r.contact[start]) {
        ribbon.push({ t0: (t[start] ?? 0) - dt / 2, t1: (t[i - 1] ?? 0) + dt / 2, fill: CONTACT_FILL[r.contact[start] ?? ""] ?? "#ccc" });
        start = i;
      }
      if (i < n && r.phase[i] !== r.phase[i - 1]) vLines.push({ t: t[i] ?? 0, color: "#c9ced6", dash: [2, 3] });
    }
    const decor = (extra: PlotDecor = {}): PlotDecor => ({ ribbon, vLines, ...extra });
    const flatRange = (values: Float64Array, half: number): PlotDecor => {
      let lo = Infinity;
      let hi = -Infinity;
      for (const v of values) {
        lo = Math.min(lo, v);
        hi = Math.max(hi, v);
      }
      return hi - lo < half ? { yRange: [(lo + hi) / 2 - half, (lo + hi) / 2 + half] } : {};
    };
    const set = (id: string, series: PlotSeries[], yLabel: string, digits: number, extra?: PlotDecor): void => this.plotById.get(id)?.set(t, series, yLabel, digits, decor(extra));
    const deg = 180 / Math.PI;
    const q = r.coordinates;
    set("pg-angles", [
      { label: "α", color: COLOR.left, values: col(q.alpha_rad, deg) },
      { label: "β", color: COLOR.right, values: col(q.beta_rad, deg) },
    ], "angle [°]", 2);
    const [sMin = 0, sMax = 0.1] = this.preset?.model.stroke_range_m ?? [];
    set("pg-strokes", [
      { label: "v_L", color: COLOR.left, values: col(q.v_l_m, 1000) },
      { label: "v_P", color: COLOR.right, values: col(q.v_p_m, 1000) },
    ], "extension [mm]", 2, { hLines: [{ value: sMin * 1000, color: "#9ca3af" }, { value: sMax * 1000, color: "#9ca3af" }] });
    set(
      "pg-cog",
      [
        { label: "support rear", color: COLOR.support, width: 1, values: colOf(r.support_m, 0, 1000) },
        { label: "support front", color: COLOR.support, width: 1, values: colOf(r.support_m, 1, 1000) },
        { label: "target x_T", color: COLOR.target, dash: [6, 4], values: col(r.target_m, 1000) },
        { label: "projection", color: COLOR.cog, width: 2, values: col(r.cog_projection_m, 1000) },
      ],
      "along the ground [mm]",
      2,
      { fills: [{ upper: 1, lower: 0, fill: "rgba(21, 128, 61, 0.14)" }] },
    );
    set("pg-margin", [{ label: "margin", color: COLOR.support, width: 2, values: col(r.margin_m, 1000) }], "margin [mm]", 2, { hLines: [{ value: 0, color: "#6b7280" }], zones: [{ from: -1e6, to: 0, fill: "rgba(220, 38, 38, 0.08)" }], include: [0] });
    const baseZ = colOf(r.base_m, 1, 1000);
    const [lo = 0, hi = 0] = r.base_height_range_m;
    const baseCard = this.plotById.get("pg-base-z");
    set("pg-base-z", [{ label: "base height", color: COLOR.base, width: 2, values: baseZ }], "height [mm]", 3, flatRange(baseZ, 1));
    baseCard?.card.querySelector("figcaption")?.setAttribute("title", `measured: ${fixed(lo * 1000, 6)} … ${fixed(hi * 1000, 6)} mm`);
    set("pg-base-x", [{ label: "base x", color: COLOR.base, width: 2, values: colOf(r.base_m, 0, 1000) }], "x [mm]", 2);

    const loadPlot = (id: string, names: readonly ["alpha_nm", "beta_nm"] | readonly ["v_l_n", "v_p_n"], groups: readonly [string, string], factor: number, unit: string, paper: number, digits: number): void => {
      const series: PlotSeries[] = [];
      names.forEach((name, i) => {
        const color = i === 0 ? COLOR.left : COLOR.right;
        const symbol = ACTUATOR_LABELS[groups[i] ?? ""]?.split(" ")[0] ?? name;
        series.push({ label: `${symbol} with inertia`, color, values: col(r.loads[name], factor) });
        series.push({ label: `${symbol} static`, color, dash: [5, 4], width: 1.2, values: col(r.static_loads[name], factor) });
      });
      const hLines: { value: number; color: string; dash?: number[] }[] = [{ value: 0, color: "#d1d5db", dash: [1, 0] }];
      const include: number[] = [];
      const g = r.sizing.joints.find((j) => j.joints[0] === groups[0]);
      const rating = peakRating(g);
      if (rating !== undefined) {
        const sf = r.sizing.safety_factor;
        for (const s of [1, -1]) {
          hLines.push({ value: s * rating * factor, color: COLOR.rating, dash: [8, 3] }, { value: (s * rating * factor) / sf, color: COLOR.rating, dash: [3, 3] });
        }
        include.push((rating * factor) / sf, (-rating * factor) / sf);
      }
      hLines.push({ value: paper * factor, color: COLOR.paper, dash: [1, 3] }, { value: -paper * factor, color: COLOR.paper, dash: [1, 3] });
      set(id, series, `${unit === "N" ? "force" : "torque"} [${unit}]`, digits, { hLines, include });
    };
    loadPlot("pg-ankle-loads", ["alpha_nm", "beta_nm"], ["alpha", "beta"], 1000, "N·mm", PAPER.ankleTorqueNm, 1);
    loadPlot("pg-linear-loads", ["v_l_n", "v_p_n"], ["v_l", "v_p"], 1, "N", PAPER.linearForceN, 2);
    const mu = run.request.friction_coefficient ?? GAIT_DEFAULTS.friction_coefficient;
    set("pg-friction", [{ label: "needed", color: "#0e7490", width: 2, values: Float64Array.from(r.friction_needed) }], "friction coefficient", 3, { hLines: [{ value: mu, color: COLOR.rating }], include: [0] });
    byId("pg-gait-plots").dataset.plots = String(this.plots.filter((p) => p.drawn).length);
  }

  private pickFrame(k: number): void {
    this.playback.pause();
    this.setFrame(k);
  }

  private setFrame(k: number): void {
    const run = this.run;
    if (run === undefined) return;
    const r = run.response;
    const n = r.t_s.length;
    this.frame = clamp(Math.round(k), 0, n - 1);
    this.time.value = String(this.frame);
    this.drawFrame();
    for (const plot of this.plots) plot.setInstant(this.frame);
  }

  private drawFrame(): void {
    const run = this.run;
    const preset = this.preset;
    if (run === undefined || preset === undefined || this.window === undefined) return;
    const r = run.response;
    const k = this.frame;
    const joints = r.joints_m?.[k];
    const parts = r.parts_m?.[k];
    const contact = r.contact[k] ?? "double";
    const [s0 = 0, s1 = 0] = r.support_m[k] ?? [];
    drawParallelogram(
      this.svg,
      this.window,
      preset.model,
      joints === undefined || parts === undefined ? null : { joints, parts, cog: r.cog_gravity_m[k] ?? [0, 0] },
      { slope: r.slope_rad, z: 0, projection: r.cog_projection_m[k] ?? 0, target: r.target_m[k], support: [s0, s1], lifted: { left: contact === "right", right: contact === "left" } },
      { clipId: "pg-gait-clip", width: 900, symbols: r.part_symbols, trail: r.cog_gravity_m, labels: true },
    );
    this.svg.dataset.frame = String(k);
    const phase = r.phase[k] ?? 0;
    const readout = byId("pg-phase-readout");
    readout.dataset.phase = String(phase);
    readout.replaceChildren(
      html("span", { className: "pg-phase-number", text: `Phase ${phase}` }),
      html("span", { className: "pg-phase-legend", text: ` — ${PHASE_LEGEND[phase] ?? ""}` }),
      html("span", { className: "muted", text: ` · step ${r.step[k] ?? "—"} · ${contact === "double" ? "both feet down" : `on the ${contact} foot`} · t = ${fixed(r.t_s[k] ?? 0, 2)} s` }),
    );
    const q = r.coordinates;
    byId("pg-frame-values").textContent = `α ${fixed(radToDeg(q.alpha_rad[k] ?? 0), 2)}° · β ${fixed(radToDeg(q.beta_rad[k] ?? 0), 2)}° · v_L ${mm(q.v_l_m[k] ?? 0, 2)} mm · v_P ${mm(q.v_p_m[k] ?? 0, 2)} mm · margin ${mm(r.margin_m[k] ?? 0, 2)} mm`;
  }
}

const csvField = (value: unknown): string => {
  if (value === null || value === undefined) return "";
  const text = String(value);
  return /[",\n]/.test(text) ? `"${text.replaceAll('"', '""')}"` : text;
};

/** The gait's per-sample columns as CSV, SI units (one line per sample). */
export function gaitCsv(r: ParallelogramGaitResponse): string {
  const xz = (name: string): string[] => [`${name}_x_m`, `${name}_z_m`];
  const head = [
    "t_s",
    "step",
    "phase",
    "contact",
    "alpha_rad",
    "beta_rad",
    "v_l_m",
    "v_p_m",
    "alpha_rate_radps",
    "beta_rate_radps",
    "v_l_rate_mps",
    "v_p_rate_mps",
    "alpha_acc_radps2",
    "beta_acc_radps2",
    "v_l_acc_mps2",
    "v_p_acc_mps2",
    ...xz("left_foot"),
    ...xz("right_foot"),
    ...xz("base"),
    ...xz("cog"),
    "cog_gravity_x_m",
    "cog_gravity_z_m",
    "target_m",
    "cog_projection_m",
    "support_rear_m",
    "support_front_m",
    "margin_m",
    "friction_needed",
    "alpha_nm",
    "beta_nm",
    "v_l_n",
    "v_p_n",
    "alpha_static_nm",
    "beta_static_nm",
    "v_l_static_n",
    "v_p_static_n",
  ];
  const lines = [head.join(",")];
  const { coordinates: q, rates: v, accelerations: a, loads: f, static_loads: s } = r;
  for (let k = 0; k < r.t_s.length; k++) {
    const pt = (rows: readonly (readonly number[])[]): unknown[] => [rows[k]?.[0], rows[k]?.[1]];
    const row: unknown[] = [
      r.t_s[k],
      r.step[k],
      r.phase[k],
      r.contact[k],
      q.alpha_rad[k],
      q.beta_rad[k],
      q.v_l_m[k],
      q.v_p_m[k],
      v.alpha_radps[k],
      v.beta_radps[k],
      v.v_l_mps[k],
      v.v_p_mps[k],
      a.alpha_radps2[k],
      a.beta_radps2[k],
      a.v_l_mps2[k],
      a.v_p_mps2[k],
      ...pt(r.left_foot_m),
      ...pt(r.right_foot_m),
      ...pt(r.base_m),
      ...pt(r.cog_m),
      ...pt(r.cog_gravity_m),
      r.target_m[k],
      r.cog_projection_m[k],
      ...pt(r.support_m),
      r.margin_m[k],
      r.friction_needed[k],
      f.alpha_nm[k],
      f.beta_nm[k],
      f.v_l_n[k],
      f.v_p_n[k],
      s.alpha_nm[k],
      s.beta_nm[k],
      s.v_l_n[k],
      s.v_p_n[k],
    ];
    lines.push(row.map(csvField).join(","));
  }
  return `${lines.join("\n")}\n`;
}
