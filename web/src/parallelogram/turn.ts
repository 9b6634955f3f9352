// The Parallelogram page's turn on the rotating foot pad (Virgala et al. 2022 §7.1,
// Figs 17–18): the inputs of `parallelogram_turn` (angle, duration, a
// quintic or trapezoidal profile, track, pad radius, μ, a yaw inertia from
// CAD if known, the pad servo), the run in the worker, the pad angle and the
// pad servo's torque against time (with the grip's slip torque, the servo's
// rating and the paper's 28.5 N·mm), the peak torque beside the paper's,
// the slip limit, the yaw inertia used and the servo's sizing verdict.
import type { CoreClient } from "../core";
import { LatestRequest, type Run } from "../shared/latest";
import { byId, html } from "../shared/dom";
import { type ErrorBox, type ShownProblem, problemOf } from "../shared/errors";
import { INPUT_UNITS, fixed, sig4 } from "../shared/format";
import { type FieldSpec, getPointer, numberField, readNumber, setPointer, shownDefault } from "../shared/fields";
import { peakRating, renderSizing, sizingHead } from "./sizing";
import { PAPER, PAPER_SOURCE, TURN_DEFAULTS as TURN } from "./state";
import type { ActuatorSpec, FieldError, ParallelogramTurnRequest, ParallelogramTurnResponse } from "../shared/schema";
import { SeriesPlot } from "../shared/series-plot";

const SOURCE = "parallelogram-turn";

const FIELDS: readonly FieldSpec[] = [
  { pointer: "/angle_rad", label: "Angle", unit: "deg", step: 5, placeholder: shownDefault(TURN.angle_rad, "deg"), title: `The turn, > 0 to the left, 0 < |angle| ≤ 180°; default ${shownDefault(TURN.angle_rad, "deg")}° (the paper's).` },
  { pointer: "/duration_s", label: "Duration", unit: "s", step: 0.25, placeholder: shownDefault(TURN.duration_s, "s"), title: `How long the turn takes (≥ 1 ms); default ${shownDefault(TURN.duration_s, "s")} s (the paper's).` },
  { pointer: "/profile/ramp_s", label: "Ramp (trapezoid)", unit: "s", step: 0.05, placeholder: "required", title: "The trapezoidal profile's acceleration and deceleration time (s); only with the trapezoid." },
  { pointer: "/dt_s", label: "Sample period dt", unit: "ms", step: 5, placeholder: shownDefault(TURN.dt_s, "ms"), title: `Sample period; default ${shownDefault(TURN.dt_s, "ms")} ms.` },
  { pointer: "/track_m", label: "Track", unit: "mm", step: 5, placeholder: shownDefault(TURN.track_m, "mm"), title: `The lateral distance between the sole centres; default ${shownDefault(TURN.track_m, "mm")} mm (ours: the paper gives none).` },
  { pointer: "/sole_width_m", label: "Sole width", unit: "mm", step: 5, placeholder: shownDefault(TURN.sole_width_m, "mm"), title: `Each sole's width, for the feet's own yaw inertia; default ${shownDefault(TURN.sole_width_m, "mm")} mm.` },
  { pointer: "/pad_radius_m", label: "Pad radius", unit: "mm", step: 1, placeholder: shownDefault(TURN.pad_radius_m, "mm"), title: `The rotating pad's radius, for its grip; default ${shownDefault(TURN.pad_radius_m, "mm")} mm.` },
  { pointer: "/friction_coefficient", label: "Friction μ", unit: "plain", step: 0.05, placeholder: shownDefault(TURN.friction_coefficient, "plain"), title: `μ between pad and ground; default ${shownDefault(TURN.friction_coefficient, "plain")} (Virgala et al. 2022 §7.2).` },
  { pointer: "/base_height_m", label: "Base height", unit: "mm", step: 1, placeholder: shownDefault(TURN.base_height_m, "mm"), title: `The base above the stance sole's plane; default ${shownDefault(TURN.base_height_m, "mm")} mm.` },
  { pointer: "/lift_m", label: "Other foot's lift", unit: "mm", step: 1, placeholder: shownDefault(TURN.lift_m, "mm"), title: `How far the other foot is lifted while the robot turns; default ${shownDefault(TURN.lift_m, "mm")} mm.` },
  { pointer: "/slope_rad", label: "Slope φ", unit: "deg", step: 0.5, placeholder: shownDefault(TURN.slope_rad, "deg"), title: `The slope, > 0 uphill; default ${shownDefault(TURN.slope_rad, "deg")}°.` },
  { pointer: "/yaw_inertia_kg_m2", label: "Yaw inertia [kg·m²]", unit: "plain", step: 0.0001, placeholder: "computed", title: "A yaw inertia about the pad axis from CAD, instead of the core's lower bound (the parts as point masses, the soles as plates)." },
  { pointer: "/safety_factor", label: "Safety factor S", unit: "plain", step: 0.1, placeholder: shownDefault(TURN.safety_factor, "plain"), title: `Multiplies every demand (≥ 1); default ${shownDefault(TURN.safety_factor, "plain")}.` },
  { pointer: "/supply_v", label: "Supply [V]", unit: "plain", step: 0.1, placeholder: shownDefault(TURN.supply_v, "plain"), title: `The supply voltage the rating is taken at; default ${shownDefault(TURN.supply_v, "plain")} V.` },
];

const COLOR = { angle: "#0e7490", torque: "#1d4ed8", slip: "#15803d", rating: "#b91c1c", paper: "#7c3aed" } as const;

export interface TurnRun {
  request: ParallelogramTurnRequest;
  response: ParallelogramTurnResponse;
}

export class TurnSection {
  private readonly section = byId<HTMLElement>("pg-turn");
  private readonly inputs = new Map<string, { spec: FieldSpec; input: HTMLInputElement }>();
  private readonly stance = byId<HTMLSelectElement>("pg-turn-stance");
  private readonly profile = byId<HTMLSelectElement>("pg-turn-profile");
  private readonly method = byId<HTMLSelectElement>("pg-turn-method");
  private readonly actuator = byId<HTMLSelectElement>("pg-turn-actuator");
  private readonly anglePlot: SeriesPlot;
  private readonly torquePlot: SeriesPlot;
  private readonly scheduler = new LatestRequest((run) => this.execute(run));
  private runs = 0;
  private ready = false;
  /** The last turn run. */
  run: TurnRun | undefined;

  constructor(
    private readonly core: CoreClient,
    private readonly errors: ErrorBox,
    private readonly onRun: () => void,
  ) {
    const grid = byId("pg-turn-fields");
    for (const spec of FIELDS) {
      const { field, input } = numberField(spec, spec.pointer);
      input.id = `pg-turn-${spec.pointer.split("/").pop() ?? ""}`;
      this.inputs.set(spec.pointer, { spec, input });
      grid.append(field);
    }
    this.stance.dataset.pointer = "/stance";
    this.profile.dataset.pointer = "/profile";
    this.method.dataset.pointer = "/method";
    this.actuator.dataset.pointer = "/actuator";
    this.profile.addEventListener("change", () => this.syncProfile());
    this.syncProfile();
    byId("pg-turn-run").addEventListener("click", () => this.scheduler.now());
    for (const input of this.section.querySelectorAll<HTMLInputElement>("input")) input.addEventListener("input", () => this.changed());
    for (const select of [this.stance, this.profile, this.method, this.actuator]) select.addEventListener("change", () => this.changed());
    byId<HTMLTableElement>("pg-turn-table").tHead?.replaceChildren(sizingHead());
    const plots = byId("pg-turn-plots");
    this.anglePlot = new SeriesPlot(plots, "pg-turn-angle", "Pad angle ψ", "[°] and its rate [°/s] against time (Fig. 17)", {}, "gaitlab-parallelogram-turn", 200);
    this.torquePlot = new SeriesPlot(plots, "pg-turn-torque", "Pad servo torque", "[N·mm]: the slip torque green, the servo's rating and rating ÷ S red, the paper's peak purple (Fig. 18)", {}, "gaitlab-parallelogram-turn", 200);
  }

  /** The catalogue is known: the pad servo picker. */
  start(catalogue: readonly ActuatorSpec[]): void {
    const current = this.actuator.value;
    this.actuator.replaceChildren(new Option("HS-82MG (default)", ""));
    for (const a of catalogue.filter((x) => x.kind === "rotary_servo")) this.actuator.append(new Option(a.name, a.id));
    this.actuator.value = [...this.actuator.options].some((o) => o.value === current) ? current : "";
    this.ready = true;
  }

  private syncProfile(): void {
    const ramp = this.inputs.get("/profile/ramp_s")?.input;
    if (ramp === undefined) return;
    const trapezoid = this.profile.value === "trapezoid";
    ramp.disabled = !trapezoid;
    ramp.closest(".field")?.classList.toggle("pg-disabled", !trapezoid);
    if (trapezoid && ramp.value.trim() === "") ramp.value = "0.5";
  }

  read(): { request: ParallelogramTurnRequest } | { problem: ShownProblem } {
    const problems: FieldError[] = [];
    const request: Record<string, unknown> = {};
    for (const { spec, input } of this.inputs.values()) {
      if (spec.pointer.startsWith("/profile")) continue;
      const value = readNumber(input, spec.unit, problems);
      if (value !== undefined) setPointer(request, spec.pointer, value);
    }
    if (this.profile.value === "trapezoid") {
      const rampInput = this.inputs.get("/profile/ramp_s")?.input;
      const ramp = rampInput === undefined ? undefined : readNumber(rampInput, "s", problems);
      // An empty ramp is left out: the core names the missing field.
      request.profile = ramp === undefined ? { type: "trapezoid" } : { type: "trapezoid", ramp_s: ramp };
    } else if (this.profile.value === "quintic") request.profile = { type: "quintic" };
    if (this.stance.value !== "") request.stance = this.stance.value;
    if (this.method.value !== "") request.method = this.method.value;
    if (this.actuator.value !== "") request.actuator = this.actuator.value;
    if (problems.length > 0) return { problem: { title: "An input is not a number", detail: `${problems.length} field${problems.length === 1 ? "" : "s"} could not be read as a number; the turn was not run.`, errors: problems } };
    return { request: request as ParallelogramTurnRequest };
  }

  write(request: ParallelogramTurnRequest): void {
    for (const { spec, input } of this.inputs.values()) {
      const wire = getPointer(request, spec.pointer);
      input.value = typeof wire === "number" ? String(INPUT_UNITS[spec.unit].fromWire(wire)) : "";
    }
    this.profile.value = request.profile?.type ?? "";
    this.stance.value = request.stance ?? "";
    this.method.value = request.method ?? "";
    this.actuator.value = typeof request.actuator === "string" ? request.actuator : "";
    this.syncProfile();
  }

  private changed(): void {
    this.scheduler.soon();
  }

  /** Runs the turn (a restored link, or the first visit). */
  refresh(): void {
    this.scheduler.now();
  }

  locate(pointer: string): HTMLElement | null {
    if (pointer === "/profile" || pointer === "/profile/type") return this.profile;
    if (pointer === "/stance") return this.stance;
    if (pointer === "/method") return this.method;
    if (pointer.startsWith("/actuator")) return this.actuator;
    return this.inputs.get(pointer)?.input ?? null;
  }

  private async execute(run: Run): Promise<void> {
    if (!this.ready) return;
    for (const node of this.section.querySelectorAll("[aria-invalid]")) node.removeAttribute("aria-invalid");
    for (const node of this.section.querySelectorAll(".field.invalid")) node.classList.remove("invalid");
    const read = this.read();
    const mark = (problem: ShownProblem): void => {
      for (const e of problem.errors ?? []) {
        const input = this.locate(e.pointer);
        input?.setAttribute("aria-invalid", "true");
        input?.closest(".field")?.classList.add("invalid");
      }
    };
    if ("problem" in read) {
      this.errors.show(read.problem, SOURCE, (p) => this.locate(p));
      mark(read.problem);
      this.status("Nothing run: see the problem above.", "failed");
      return;
    }
    const { request } = read;
    this.status("Turning…", "busy");
    const t0 = performance.now();
    try {
      const response = await this.core.call("parallelogram_turn", request);
      const elapsed = performance.now() - t0;
      if (run.stale()) return;
      this.runs += 1;
      this.run = { request, response };
      this.errors.clear(SOURCE);
      this.render(this.run);
      this.section.dataset.runs = String(this.runs);
      this.section.dataset.verdict = response.sizing.verdict;
      this.status(`${response.t_s.length.toLocaleString("en")} samples in ${fixed(elapsed, 0)} ms.`, "ready");
      this.onRun();
    } catch (error) {
      if (run.stale()) return;
      const problem = problemOf(error);
      this.errors.show(problem, SOURCE, (p) => this.locate(p));
      mark(problem);
      this.status(`The turn was not run: ${problem.detail}`, "failed");
    }
  }

  private status(text: string, state: "busy" | "ready" | "failed" | "stale"): void {
    const node = byId("pg-turn-status");
    node.textContent = text;
    node.dataset.state = state;
  }

  private render(run: TurnRun): void {
    const r = run.response;
    const group = r.sizing.joints[0];
    const rating = peakRating(group);
    const sf = r.sizing.safety_factor;
    const readout = (id: string, label: string, value: string, sub: string, data: Record<string, number> = {}, bad = false): HTMLElement => {
      const output = html("output", { text: value });
      output.id = id;
      for (const [key, v] of Object.entries(data)) output.dataset[key] = String(v);
      return html("div", { className: `readout${bad ? " readout-bad" : ""}` }, html("span", { className: "readout-label", text: label }), output, html("span", { className: "readout-sub", text: sub }));
    };
    const nmm = (nm: number): string => `${sig4(nm * 1000)} N·mm`;
    byId("pg-turn-summary").replaceChildren(
      readout(
        "pg-turn-peak",
        "Peak pad torque",
        nmm(r.peak_torque_nm),
        `at t = ${fixed(r.peak_torque_t_s, 2)} s · RMS ${nmm(r.rms_torque_nm)} · the paper (${PAPER_SOURCE}): ${fixed(PAPER.padTorqueNm * 1000, 1)} N·mm against the HS-82MG's ${fixed(PAPER.padRatingNm * 1000, 1)} N·mm at 6 V`,
        { nm: r.peak_torque_nm },
      ),
      readout("pg-turn-slip", "Slip limit", nmm(r.slip_torque_nm), `μ m g cos φ · (2/3) R: the most the pad's grip transmits; ${r.pad_slips ? "the pad slips" : `margin ${r.slip_margin == null ? "—" : `×${sig4(r.slip_margin)}`}`}`, { nm: r.slip_torque_nm }, r.pad_slips),
      readout(
        "pg-turn-inertia",
        "Yaw inertia used",
        `${sig4(r.yaw_inertia_kg_m2 * 1e4)} kg·cm²`,
        r.yaw_inertia_source === "computed" ? `computed, a lower bound: parts as points ${sig4(r.yaw_inertia_points_kg_m2 * 1e4)} + soles as plates ${sig4(r.yaw_inertia_soles_kg_m2 * 1e4)} kg·cm² (${sig4(r.yaw_inertia_kg_m2)} kg·m²)` : `given (${sig4(r.yaw_inertia_kg_m2)} kg·m²)`,
        { kgm2: r.yaw_inertia_kg_m2 },
      ),
      readout("pg-turn-motion", "Peak rate · acceleration", `${fixed((r.peak_rate_radps * 180) / Math.PI, 1)} °/s`, `${fixed((r.peak_acceleration_radps2 * 180) / Math.PI, 1)} °/s² · CoG ${fixed((r.cog_offset_m[0] ?? 0) * 1000, 1)}, ${fixed((r.cog_offset_m[1] ?? 0) * 1000, 1)} mm from the pad axis`),
      readout(
        "pg-turn-verdict",
        group?.actuator?.name ?? "Pad servo",
        group?.verdict === "not_sized" ? "not sized" : (group?.verdict ?? "—"),
        `${rating === undefined ? "" : `rated ${nmm(rating)}; `}${group?.reason ?? ""}`,
        {},
        group?.verdict === "fail",
      ),
    );
    byId("pg-turn-warnings").replaceChildren(...(r.warnings.length === 0 ? [html("li", { className: "muted", text: "no warnings" })] : r.warnings.map((w) => html("li", { title: w.code }, w.message))));
    renderSizing(byId<HTMLTableElement>("pg-turn-table").tBodies[0] as HTMLTableSectionElement, r.sizing, { pad: "ψ pad servo" });

    const deg = 180 / Math.PI;
    this.anglePlot.set(
      r.t_s,
      [
        { label: "ψ [°]", color: COLOR.angle, width: 2, values: Float64Array.from(r.pad_angle_rad, (v) => v * deg) },
        { label: "dψ/dt [°/s]", color: "#6b7280", dash: [5, 4], values: Float64Array.from(r.pad_rate_radps, (v) => v * deg) },
      ],
      "[°] · [°/s]",
      2,
    );
    const hLines: { value: number; color: string; dash?: number[] }[] = [{ value: 0, color: "#d1d5db", dash: [1, 0] }];
    for (const s of [1, -1]) {
      hLines.push({ value: s * r.slip_torque_nm * 1000, color: COLOR.slip, dash: [6, 3] });
      hLines.push({ value: s * PAPER.padTorqueNm * 1000, color: COLOR.paper, dash: [1, 3] });
      if (rating !== undefined) hLines.push({ value: s * rating * 1000, color: COLOR.rating, dash: [8, 3] }, { value: (s * rating * 1000) / sf, color: COLOR.rating, dash: [3, 3] });
    }
    this.torquePlot.set(r.t_s, [{ label: "torque [N·mm]", color: COLOR.torque, width: 2, values: Float64Array.from(r.torque_nm, (v) => v * 1000) }], "torque [N·mm]", 3, { hLines, include: [0] });
    // The lines beyond the curve's own range are not drawn: say where they are.
    const peak = r.peak_torque_nm * 1.12;
    const lines: [string, number | undefined][] = [
      ["the slip torque", r.slip_torque_nm],
      [`the paper's peak (${PAPER_SOURCE})`, PAPER.padTorqueNm],
      ["the servo's rating ÷ S", rating === undefined ? undefined : rating / sf],
      ["its rating", rating],
    ];
    const off = lines.filter(([, v]) => v !== undefined && v > peak).map(([name, v]) => `${name} ${sig4((v ?? 0) * 1000)} N·mm`);
    byId("pg-turn-note").textContent = off.length === 0 ? "" : `Off the torque plot's scale (the curve's peak is ${sig4(r.peak_torque_nm * 1000)} N·mm): ${off.join(", ")}.`;
  }
}

/** The turn's per-sample columns as CSV, SI units. */
export function turnCsv(r: ParallelogramTurnResponse): string {
  const lines = ["t_s,pad_angle_rad,pad_rate_radps,pad_acceleration_radps2,torque_nm"];
  for (let k = 0; k < r.t_s.length; k++) lines.push([r.t_s[k], r.pad_angle_rad[k], r.pad_rate_radps[k], r.pad_acceleration_radps2[k], r.torque_nm[k]].join(","));
  return `${lines.join("\n")}\n`;
}
