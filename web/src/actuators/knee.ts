// The Actuators page's knee-drive curves: Zhu & Thomas 2023's ball-screw knee with
// FORREST's geometry, evaluated by the core (`evaluate_drive`) along the
// knee angle — the lever arm h (eq 5) with its peak marked, the joint
// torque the motor's peak torque gives (and the one the series spring's
// largest force allows), the joint speed the motor's top speed gives, and
// the stiffness k_s h² (eq 8). The motor's limits default to the Zhu & Thomas 2023 (FORREST)
// knee motor Table 2 implies (1.204 N·m, 267.9 rad/s); the range to the
// drive's own, between its dead centres. Evaluated when the section is
// first opened, then on every change; the units follow the page's toggles.
import { EffortInput } from "./inputs";
import { LatestRequest, type Run } from "../shared/latest";
import { FORREST_KNEE_MOTOR } from "./state";
import type { CoreClient } from "../core";
import { byId } from "../shared/dom";
import { type ErrorBox, problemOf } from "../shared/errors";
import { type EffortUnits, effortScale, fixed, radToDeg, sig4 } from "../shared/format";
import type { DriveCurve, DriveEvaluateRequest, FieldError } from "../shared/schema";
import { SeriesPlot } from "../shared/series-plot";

const SOURCE = "actuators-knee";
const PEAK_COLOR = "#7c3aed";
const OUTSIDE_FILL = "rgba(100, 116, 139, 0.12)";

export class KneeCurves {
  private readonly details = byId<HTMLDetailsElement>("act-knee");
  private readonly range = byId<HTMLSelectElement>("act-knee-range");
  private readonly effort: EffortInput;
  private readonly speed: EffortInput;
  private readonly plots: Record<"lever" | "torque" | "speed" | "stiffness", SeriesPlot>;
  private curve: DriveCurve | undefined;
  /** The FORREST knee joint's range (rad), from the core's model. */
  private robotRange: [number, number] | undefined;
  private runs = 0;
  private readonly scheduler = new LatestRequest((run) => this.run(run));

  constructor(
    private readonly core: CoreClient,
    private readonly errors: ErrorBox,
    private units: EffortUnits,
  ) {
    const changed = (): void => this.changed();
    this.effort = new EffortInput({ label: "Motor peak torque", title: "The screw motor's peak torque, carried to the knee through the ball screw (the default: the FORREST knee motor of Zhu & Thomas 2023, implied by Table 2)." }, "N·m", "/actuator_limits/effort", units, changed);
    this.speed = new EffortInput({ label: "Motor top speed", title: "The screw motor's top speed (the default: the FORREST knee motor of Zhu & Thomas 2023, implied by Table 2)." }, "rad/s", "/actuator_limits/speed", units, changed);
    this.effort.write(FORREST_KNEE_MOTOR.effort);
    this.speed.write(FORREST_KNEE_MOTOR.speed);
    this.effort.input.id = "act-knee-effort";
    this.speed.input.id = "act-knee-speed";
    byId("act-knee-fields").replaceChildren(this.effort.field, this.speed.field);
    this.range.dataset.pointer = "/range";
    this.range.addEventListener("change", changed);
    byId("act-knee-info").textContent =
      `Actuator limits: by default the FORREST knee motor of Zhu & Thomas 2023, implied by Table 2 — 195 N·m and 1.65 rad/s at the knee are ${FORREST_KNEE_MOTOR.effort} N·m and ${FORREST_KNEE_MOTOR.speed} rad/s at the motor through the screw at its lever-arm peak (2π h / 4 mm). ` +
      "The joint torque includes the screw's efficiency (0.9), so it peaks a little under 195 N·m. Grey: outside FORREST's knee joint range.";
    const host = byId("act-knee-plots");
    const events = {};
    this.plots = {
      lever: new SeriesPlot(host, "knee-lever", "Lever arm h", "the screw's moment arm about the knee (eq 5); its peak marked", events, "gaitlab-knee"),
      torque: new SeriesPlot(host, "knee-torque", "Max joint torque", "the motor's peak through the screw, and what the spring's largest force allows", events, "gaitlab-knee"),
      speed: new SeriesPlot(host, "knee-speed", "Max joint speed", "the motor's top speed through the screw (clipped near the dead centres, where it runs off)", events, "gaitlab-knee"),
      stiffness: new SeriesPlot(host, "knee-stiffness", "Stiffness", "the series spring seen at the knee, k_s h² (eq 8)", events, "gaitlab-knee"),
    };
    this.details.addEventListener("toggle", () => {
      if (this.details.open && this.curve === undefined) this.scheduler.now();
    });
  }

  setUnits(units: EffortUnits): void {
    this.units = units;
    this.effort.setUnits(units);
    this.speed.setUnits(units);
    this.draw();
  }

  private changed(): void {
    this.scheduler.soon();
  }

  private locate(pointer: string): HTMLElement | null {
    if (pointer.startsWith("/actuator_limits/speed")) return this.speed.input;
    if (pointer.startsWith("/actuator_limits")) return this.effort.input;
    if (pointer.startsWith("/range")) return this.range;
    return null;
  }

  private async run(run: Run): Promise<void> {
    if (!this.details.open) return;
    const problems: FieldError[] = [];
    const effort = this.effort.read(problems, true);
    const speed = this.speed.read(problems, true);
    if (problems.length > 0 || effort === undefined || speed === undefined) {
      this.errors.show({ title: "A knee-motor limit is not a number", detail: "Nothing was evaluated.", errors: problems }, SOURCE, (p) => this.locate(p));
      this.status("Nothing evaluated: see the problem above.", "failed");
      return;
    }
    this.status("Evaluating the knee drive…", "busy");
    try {
      if (this.robotRange === undefined) {
        const forrest = await this.core.call("get_robot", "forrest");
        const knee = forrest.joints.find((j) => j.name === "l_knee");
        if (knee?.limits?.lower != null && knee.limits.upper != null) this.robotRange = [knee.limits.lower, knee.limits.upper];
      }
      const request: DriveEvaluateRequest = { drive: { type: "ball_screw_knee" }, actuator_limits: { effort, speed } };
      if (this.range.value === "robot" && this.robotRange !== undefined) request.range = [...this.robotRange];
      const t0 = performance.now();
      const response = await this.core.call("evaluate_drive", request);
      if (run.stale()) return;
      this.curve = response.curve ?? undefined;
      this.runs += 1;
      this.details.dataset.runs = String(this.runs);
      this.errors.clear(SOURCE);
      this.draw();
      this.status(`${this.curve?.positions.length ?? 0} knee angles evaluated in ${fixed(performance.now() - t0, 0)} ms.`, "ready");
    } catch (error) {
      this.errors.show(problemOf(error), SOURCE, (p) => this.locate(p));
      this.status("The knee drive could not be evaluated: see the problem above.", "failed");
    }
  }

  private draw(): void {
    const c = this.curve;
    if (c === undefined) return;
    const q = Float64Array.from(c.positions, radToDeg);
    const torque = effortScale("N·m", this.units);
    const rate = effortScale("rad/s", this.units);
    const x = { label: "knee angle q [°] (flexion is negative)", symbol: "q", unit: "°", digits: 1 };
    const peak = c.lever_arm_peak ?? undefined;
    const peakDeg = peak?.[0] === undefined ? undefined : radToDeg(peak[0]);
    const vLines = peakDeg === undefined ? [] : [{ t: peakDeg, color: PEAK_COLOR }];
    const bands: { t0: number; t1: number; fill: string }[] = [];
    const first = q[0] ?? 0;
    const last = q[q.length - 1] ?? 0;
    if (this.robotRange !== undefined) {
      const [lo, hi] = this.robotRange.map(radToDeg) as [number, number];
      if (first < lo) bands.push({ t0: first, t1: lo, fill: OUTSIDE_FILL });
      if (last > hi) bands.push({ t0: hi, t1: last, fill: OUTSIDE_FILL });
    }
    const decor = { x, vLines, bands };
    this.plots.lever.set(q, [{ label: "h [mm]", color: "#0e7490", values: Float64Array.from(c.lever_arm_m ?? [], (h) => h * 1000) }], "h [mm]", 1, decor);
    const torqueSeries = [];
    if (c.max_joint_effort != null) torqueSeries.push({ label: `motor-limited [${torque.unit}]`, color: "#1d4ed8", values: Float64Array.from(c.max_joint_effort, (v) => v * torque.factor) });
    if (c.spring_limited_torque_nm != null) torqueSeries.push({ label: `spring-limited [${torque.unit}]`, color: "#b45309", dash: [6, 4], values: Float64Array.from(c.spring_limited_torque_nm, (v) => v * torque.factor) });
    this.plots.torque.set(q, torqueSeries, `torque [${torque.unit}]`, torque.unit === "kg·cm" ? 0 : 1, decor);
    const speeds = Float64Array.from(c.max_joint_speed ?? [], (v) => v * rate.factor);
    // Near the dead centres h → 0 and the speed runs off to infinity: clip at six times its value at the lever-arm peak.
    let atPeak = Infinity;
    speeds.forEach((v) => {
      atPeak = Math.min(atPeak, v);
    });
    const cap = Number.isFinite(atPeak) ? atPeak * 6 : 1;
    this.plots.speed.set(q, speeds.length === 0 ? [] : [{ label: `speed [${rate.unit}]`, color: "#15803d", values: speeds }], `speed [${rate.unit}]`, 2, { ...decor, yRange: [0, cap] });
    this.plots.stiffness.set(q, [{ label: `k [${torque.unit}/rad]`, color: "#7c3aed", values: Float64Array.from(c.stiffness_nm_per_rad ?? [], (v) => v * torque.factor) }], `k [${torque.unit}/rad]`, 0, decor);

    const readout = byId("act-knee-peak");
    if (peak === undefined || peakDeg === undefined) {
      readout.textContent = "";
      readout.dataset.peakDeg = "";
      return;
    }
    readout.dataset.peakDeg = peakDeg.toFixed(2);
    const strongest = (c.max_joint_effort ?? []).reduce((best, v, i) => (v > (c.max_joint_effort?.[best] ?? -Infinity) ? i : best), 0);
    const strongTorque = c.max_joint_effort?.[strongest];
    readout.replaceChildren(
      `The lever arm peaks at q = ${fixed(peakDeg, 2)}° (h = ${fixed((peak[1] ?? 0) * 1000, 1)} mm; the purple line).`,
      ...(strongTorque === undefined ? [] : [` Along the range the motor gives at most ${sig4(strongTorque * torque.factor)} ${torque.unit} at the knee (at ${fixed(radToDeg(c.positions[strongest] ?? 0), 1)}°) and at least ${sig4(atPeak)} ${rate.unit} of knee speed.`]),
      ...(c.working_range?.length === 2 ? [` The drive works between its dead centres, ${fixed(radToDeg(c.working_range[0] ?? 0), 1)}° to ${fixed(radToDeg(c.working_range[1] ?? 0), 1)}°.`] : []),
    );
  }

  private status(text: string, state: "busy" | "ready" | "failed"): void {
    const node = byId("act-knee-status");
    node.textContent = text;
    node.dataset.state = state;
  }
}
