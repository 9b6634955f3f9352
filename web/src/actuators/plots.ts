// The Actuators page's per-joint cards: for every joint group sized, its
// torque–speed plane (`actuators/plane.ts`: the envelope, the envelope over
// the safety factor, the gait's operating points, the worst sample) and its
// actuator effort against time (uPlot, the Stability page's `SeriesPlot`)
// with ± the RMS effort and ± the peak (and continuous) rating divided by
// the safety factor, the tightest check's worst instant marked. The cards
// follow the page's unit toggles; every number comes from the core.
import { shortName } from "./catalogue";
import { drawPlane, type PlaneSeries } from "./plane";
import { badge } from "../shared/verdict";
import { html } from "../shared/dom";
import { type EffortUnits, effortScale, marginText } from "../shared/format";
import type { JointSizingOut, SizingResponse } from "../shared/schema";
import { type PlotSeries, SeriesPlot } from "../shared/series-plot";

const MOTOR_COLOR = ["#1d4ed8", "#c2410c"] as const;
const RMS_COLOR = "#6b7280";
const RATING_COLOR = "#b91c1c";
const CONTINUOUS_COLOR = "#b45309";

const key = (group: JointSizingOut): string => group.joints.join("+");

function svgElement(): SVGSVGElement {
  const svg = document.createElementNS("http://www.w3.org/2000/svg", "svg");
  svg.setAttribute("role", "img");
  svg.setAttribute("class", "act-plane");
  return svg;
}

class JointCard {
  readonly root: HTMLElement;
  private readonly heading = html("div", { className: "act-card-head" });
  private readonly plane = svgElement();
  private readonly time: SeriesPlot;

  constructor(readonly key: string) {
    const timeHost = html("div", { className: "act-card-time" });
    this.root = html("section", { className: "panel act-card" }, this.heading, this.plane, timeHost);
    this.root.dataset.joint = key;
    this.time = new SeriesPlot(timeHost, `act-time-${key}`, "Effort against time", "at the actuator, signed", {}, "gaitlab-actuators", 170);
  }

  set(group: JointSizingOut, response: SizingResponse, units: EffortUnits, fit: "all" | "points"): void {
    const [effortUnit = "N·m", speedUnit = "rad/s"] = group.actuator_units;
    const e = effortScale(effortUnit, units);
    const s = effortScale(speedUnit, units);
    const sf = response.safety_factor;
    const actuator = group.actuator ?? undefined;
    this.root.dataset.verdict = group.verdict;
    const verdict = badge(group.verdict);
    const margins = group.reports.map((r) => (r.margin == null ? "—" : marginText(r.margin))).join(" / ");
    this.heading.replaceChildren(
      html("strong", { text: group.joints.join(" + ") }),
      " ",
      verdict,
      html("span", { className: "act-card-actuator small muted", text: ` ${actuator === undefined ? "no actuator (recommendation only)" : shortName(actuator.name)} · ${group.drive.replaceAll("_", " ")}${group.reports.length > 0 ? ` · margin ${margins}` : ""}` }),
    );

    // The plane: |speed|, |effort| at the actuator.
    const efforts = group.actuator_effort ?? group.joint_effort ?? [];
    const speeds = group.actuator_speed ?? group.joint_speed ?? [];
    const series: PlaneSeries[] = efforts.map((column, r) => ({
      label: group.reports.length > 1 ? `motor ${r + 1}` : "operating points",
      color: MOTOR_COLOR[r % 2] ?? "#1d4ed8",
      speeds: Float64Array.from(speeds[r] ?? [], (v) => Math.abs(v) * s.factor),
      efforts: Float64Array.from(column, (v) => Math.abs(v) * e.factor),
    }));
    let worst: { speed: number; effort: number; fail: boolean; title: string } | undefined;
    group.reports.forEach((report, r) => {
      const check = report.checks.find((c) => c.check === "torque_speed");
      if (check?.worst_t_s == null || check.margin == null) return;
      if (worst !== undefined && !(check.verdict === "fail" && !worst.fail)) return;
      const k = Math.round(check.worst_t_s / response.dt_s);
      const speed = series[r]?.speeds[k];
      const effort = series[r]?.efforts[k];
      if (speed === undefined || effort === undefined) return;
      worst = { speed, effort, fail: check.verdict === "fail", title: check.reason };
    });
    const envelope = (actuator?.envelope ?? []).map(([w = 0, t = 0]) => [w * s.factor, t * e.factor]);
    drawPlane(
      this.plane,
      {
        envelope,
        safetyFactor: sf,
        continuous: actuator?.continuous_torque_nm == null ? null : actuator.continuous_torque_nm * e.factor,
        series,
        worst,
        fit,
        xLabel: `|speed| [${s.unit}]`,
        yLabel: `|effort| [${e.unit}]`,
      },
      `act-plane-clip-${this.key.replace(/[^A-Za-z0-9_-]/g, "_")}`,
    );
    this.plane.setAttribute("aria-label", `Torque–speed plane of ${group.joints.join(" and ")}: the envelope and the gait's operating points`);

    // Effort against time.
    const n = response.samples;
    const t = Float64Array.from({ length: n }, (_, k) => k * response.dt_s);
    const timeSeries: PlotSeries[] = efforts.map((column, r) => ({
      label: group.reports.length > 1 ? `motor ${r + 1} [${e.unit}]` : `effort [${e.unit}]`,
      color: MOTOR_COLOR[r % 2] ?? "#1d4ed8",
      values: Float64Array.from(column, (v) => v * e.factor),
    }));
    const hLines: { value: number; color: string; dash?: number[] }[] = [];
    const include: number[] = [];
    for (const report of group.reports) {
      const rms = report.rms_effort * e.factor;
      hLines.push({ value: rms, color: RMS_COLOR, dash: [6, 4] }, { value: -rms, color: RMS_COLOR, dash: [6, 4] });
    }
    const peakRating = Math.max(0, ...envelope.map(([, t0 = 0]) => t0));
    if (peakRating > 0) {
      const value = peakRating / sf;
      hLines.push({ value, color: RATING_COLOR, dash: [3, 3] }, { value: -value, color: RATING_COLOR, dash: [3, 3] });
      // Keep the rating in view unless it dwarfs the curves (a 315 N·m drive at 15 N·m).
      const peak = Math.max(...group.reports.map((r) => r.peak_effort * e.factor), 0);
      if (value < 4 * peak) include.push(value, -value);
    }
    if (actuator?.continuous_torque_nm != null) {
      const value = (actuator.continuous_torque_nm * e.factor) / sf;
      hLines.push({ value, color: CONTINUOUS_COLOR, dash: [2, 4] }, { value: -value, color: CONTINUOUS_COLOR, dash: [2, 4] });
    }
    const vLines: { t: number; color: string; dash?: number[] }[] = [];
    for (const report of group.reports) {
      const rated = report.checks.filter((c) => c.margin != null && c.worst_t_s != null);
      const tightest = rated.reduce<(typeof rated)[number] | undefined>((a, c) => (a === undefined || (c.margin ?? Infinity) < (a.margin ?? Infinity) ? c : a), undefined);
      if (tightest?.worst_t_s != null) vLines.push({ t: tightest.worst_t_s, color: tightest.verdict === "fail" ? RATING_COLOR : "#111827" });
    }
    this.time.set(t, timeSeries, `effort [${e.unit}]`, e.unit === "kg·cm" ? 1 : 2, { hLines, vLines, include });
  }
}

export class JointPlots {
  private readonly cards = new Map<string, JointCard>();

  constructor(
    private readonly container: HTMLElement,
    private readonly filter: HTMLSelectElement,
    private readonly fit: HTMLSelectElement,
  ) {}

  /** One card per group of `response`, in its order (only failing ones with the filter). */
  set(response: SizingResponse, units: EffortUnits): void {
    const failingOnly = this.filter.value === "fail";
    const shown: [JointCard, JointSizingOut][] = [];
    const keys = new Set<string>();
    for (const group of response.joints) {
      const k = key(group);
      keys.add(k);
      let card = this.cards.get(k);
      if (card === undefined) {
        card = new JointCard(k);
        this.cards.set(k, card);
      }
      if (failingOnly && group.verdict !== "fail") continue;
      shown.push([card, group]);
    }
    for (const k of [...this.cards.keys()]) if (!keys.has(k)) this.cards.delete(k);
    // In the document first, so the plots take the cards' width.
    this.container.replaceChildren(...shown.map(([card]) => card.root));
    const fit = this.fit.value === "points" ? "points" : "all";
    for (const [card, group] of shown) card.set(group, response, units, fit);
    this.container.dataset.cards = String(shown.length);
    if (shown.length === 0) this.container.append(html("p", { className: "muted small", text: failingOnly ? "No joint fails." : "Nothing sized." }));
  }

  /** Scrolls to a group's card. */
  show(joints: readonly string[]): void {
    const card = this.cards.get(joints.join("+"));
    if (card === undefined || !card.root.isConnected) return;
    card.root.scrollIntoView({ block: "start", behavior: "smooth" });
    card.root.classList.remove("act-card-flash");
    void card.root.offsetWidth;
    card.root.classList.add("act-card-flash");
  }
}
