// The Gait page's plots against time, drawn with uPlot on canvas (one path
// per curve, however many samples): CoM, reference and implied ZMP and the
// capture point along x and y, the ZMP margin, the CoM height, and — for
// plans requested with `com_ik` — the joint angles or velocities. Support
// phases are shaded as bands; the cursor and the zoom are shared by every
// plot; the animation's time is a vertical marker on each.
//
// The plots are a table (`TIME_PLOTS`): each entry names its curves for one
// plan, given the plot's own controls (`controls`: selectors in its caption,
// such as the joint plot's leg and angle/velocity) and what the page knows
// about the robot (`PlotContext`: which joints make each leg). A plot whose
// curves are empty for every plan is not shown; changing a plot's control
// redraws that plot only, at the shared zoom.
import uPlot from "uplot";
import "uplot/dist/uPlot.min.css";
import { html, lineSwatch } from "../shared/dom";
import { fixed, jointScale } from "../shared/format";
import { PLAN_DASH, type Quantity, QUANTITIES, SUPPORT_FILL, type ShownPlan, scaled } from "./plan";
import type { SideName } from "../shared/schema";

interface Curve {
  label: string;
  color: string;
  width: number;
  /** In display units, one value per sample of the plan. */
  values: Float64Array;
}

/** What the plots know beyond the plans: which joints make each leg (hip to ankle), from the robot model. */
export interface PlotContext {
  legs: Partial<Record<SideName, string[]>>;
}

/** A selector in a plot's caption; its value is passed to the plot's functions under `key`. */
export interface PlotControl {
  key: string;
  label: string;
  title: string;
  /** [value, label]; the first is the initial choice. */
  options: readonly (readonly [string, string])[];
}

/** A plot's control values, by key. */
export type PlotView = Readonly<Record<string, string>>;

export interface TimePlotSpec {
  id: string;
  title: string | ((view: PlotView) => string);
  caption: string;
  /** Axis title with its unit. */
  yLabel: string | ((view: PlotView, plans: readonly ShownPlan[]) => string);
  /** Decimals of the legend's values. */
  digits: number | ((view: PlotView) => number);
  curves: (plan: ShownPlan, view: PlotView, context: PlotContext) => Curve[];
  /** Draw the y = 0 line (margins: below it the ZMP is outside the polygon). */
  zeroLine?: boolean;
  controls?: readonly PlotControl[];
  /** Spans the whole row of the grid. */
  wide?: boolean;
}

const resolve = <T>(value: T | ((view: PlotView, plans: readonly ShownPlan[]) => T), view: PlotView, plans: readonly ShownPlan[]): T =>
  typeof value === "function" ? (value as (view: PlotView, plans: readonly ShownPlan[]) => T)(view, plans) : value;

const M_TO_MM = 1000;

function quantity(q: Quantity, values: Float64Array): Curve {
  const { label, color, width } = QUANTITIES[q];
  return { label, color, width, values };
}

/** CoM, reference and implied ZMP, capture point along one horizontal axis (0: x, 1: y), in mm. */
function motion(axis: 0 | 1): (plan: ShownPlan) => Curve[] {
  return (plan) => {
    const t = plan.gait.trajectory;
    return [
      quantity("zmpRef", scaled(t.zmp_reference_m[axis], M_TO_MM)),
      quantity("zmp", scaled(t.zmp_implied_m[axis], M_TO_MM)),
      quantity("cp", scaled(t.capture_point_m[axis], M_TO_MM)),
      quantity("com", scaled(t.com_m[axis], M_TO_MM)),
    ];
  };
}

/** One colour per joint of a leg, hip to ankle (yaw, roll, pitch, knee, ankle pitch, ankle roll), then more. */
const JOINT_COLORS = ["#7c3aed", "#0e7490", "#1d4ed8", "#15803d", "#b45309", "#be123c", "#4b5563", "#a21caf", "#0f766e", "#9a3412"] as const;

/** The same colour, lighter: the right leg's joints when both legs are shown. */
function lighter(hex: string): string {
  const n = Number.parseInt(hex.slice(1), 16);
  const mix = (c: number): number => Math.round(c + (255 - c) * 0.5);
  return `rgb(${mix(n >> 16)}, ${mix((n >> 8) & 255)}, ${mix(n & 255)})`;
}

/** The joints a view shows, with their colours: one leg's, or all of them (left, right, then any other). */
function jointChoice(names: readonly string[], view: PlotView, context: PlotContext): { name: string; color: string; width: number }[] {
  const known = new Set(names);
  const leg = (side: SideName): string[] => (context.legs[side] ?? []).filter((name) => known.has(name));
  const color = (i: number): string => JOINT_COLORS[i % JOINT_COLORS.length] ?? "#4b5563";
  const left = leg("left");
  const right = leg("right");
  if (view.leg === "left" && left.length > 0) return left.map((name, i) => ({ name, color: color(i), width: 1.5 }));
  if (view.leg === "right" && right.length > 0) return right.map((name, i) => ({ name, color: color(i), width: 1.5 }));
  const inLegs = new Set([...left, ...right]);
  const others = names.filter((name) => !inLegs.has(name));
  return [
    ...left.map((name, i) => ({ name, color: color(i), width: 1.6 })),
    ...right.map((name, i) => ({ name, color: lighter(color(i)), width: 1.6 })),
    ...others.map((name, i) => ({ name, color: color(left.length + i), width: 1.2 })),
  ];
}

/** The CoM IK joint positions (or velocities) of the chosen leg, in ° (°/s; mm for prismatic joints). */
function jointCurves(plan: ShownPlan, view: PlotView, context: PlotContext): Curve[] {
  const joints = plan.gait.joints;
  if (joints === null) return [];
  const rows = view.show === "qd" ? joints.qd : joints.q;
  const index = new Map(joints.names.map((name, j) => [name, j]));
  return jointChoice(joints.names, view, context).map(({ name, color, width }) => {
    const j = index.get(name) ?? 0;
    return { label: name, color, width, values: scaled(rows[j], jointScale(joints.units[j] ?? "rad").factor) };
  });
}

function jointUnits(view: PlotView, plans: readonly ShownPlan[]): string {
  const units = new Set(plans.flatMap((plan) => (plan.gait.joints?.units ?? []).map((u) => jointScale(u).unit)));
  const base = [...(units.size === 0 ? ["°"] : units)];
  return base.map((u) => (view.show === "qd" ? `${u}/s` : u)).join(" | ");
}

export const TIME_PLOTS: readonly TimePlotSpec[] = [
  {
    id: "x",
    title: "Forward — x(t)",
    caption: "CoM, reference ZMP, implied ZMP p = c − z/(g + z̈)·c̈, capture point ξ = c + ċ/ω",
    yLabel: "x [mm]",
    digits: 1,
    curves: motion(0),
  },
  {
    id: "y",
    title: "Lateral — y(t)",
    caption: "the same quantities across the walk (y left)",
    yLabel: "y [mm]",
    digits: 1,
    curves: motion(1),
  },
  {
    id: "margin",
    title: "ZMP margin",
    caption: "signed distance of the implied ZMP to the support polygon's edge; below zero it is outside",
    yLabel: "margin [mm]",
    digits: 2,
    zeroLine: true,
    curves: (plan) => [{ label: "ZMP margin", color: "#15803d", width: 1.6, values: scaled(plan.gait.trajectory.zmp_margin_m, M_TO_MM) }],
  },
  {
    id: "z",
    title: "CoM height — z(t)",
    caption: "constant for the LIPM family; the extended capture point can lower it at the start",
    yLabel: "z [mm]",
    digits: 1,
    curves: (plan) => [quantity("com", scaled(plan.gait.trajectory.com_m[2], M_TO_MM))],
  },
  {
    id: "joints",
    title: (view) => (view.show === "qd" ? "Joint velocities — q̇(t)" : "Joint angles — q(t)"),
    caption: "CoM IK at every sample (the request's com_ik); velocities are the core's central differences",
    yLabel: (view, plans) => `${view.show === "qd" ? "velocity" : "angle"} [${jointUnits(view, plans)}]`,
    digits: (view) => (view.show === "qd" ? 1 : 2),
    wide: true,
    zeroLine: false,
    controls: [
      {
        key: "leg",
        label: "Joints",
        title: "Which joints to plot: one leg's (hip to ankle), or every joint (the right leg's lighter)",
        options: [
          ["all", "all"],
          ["left", "left leg"],
          ["right", "right leg"],
        ],
      },
      {
        key: "show",
        label: "Show",
        title: "Joint positions, or their velocities",
        options: [
          ["q", "angles [°]"],
          ["qd", "velocities [°/s]"],
        ],
      },
    ],
    curves: jointCurves,
  },
];

const FONT = 'system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, "Noto Sans", "Liberation Sans", sans-serif';
const AXIS: uPlot.Axis = {
  stroke: "#5a6270",
  font: `11px ${FONT}`,
  labelFont: `12px ${FONT}`,
  grid: { stroke: "#eceef2", width: 1 },
  ticks: { stroke: "#cfd4dc", width: 1, size: 4 },
};
const PLOT_HEIGHT = 230;
const SYNC_KEY = "gaitlab-gait-time";

interface Chart {
  spec: TimePlotSpec;
  /** The values of the plot's controls. */
  view: Record<string, string>;
  heading: HTMLElement;
  card: HTMLElement;
  host: HTMLElement;
  /** The values at the cursor (or at the figure's instant), one line under the plot. */
  values: HTMLElement;
  /** One text node per curve and plan, in the order of `cells`. */
  cells: { text: Text; column: Float64Array; digits: number }[];
  time?: Text;
  u?: uPlot;
  marker?: HTMLDivElement;
}

export interface TimePlotEvents {
  /** The cursor is over sample `k` of the main plan (null: it left). */
  hover: (k: number | null) => void;
  /** A click on a plot at sample `k`. */
  pick: (k: number) => void;
}

/** Aligns the plans' samples on one time axis (they share it unless their timing differs). */
function aligned(plans: readonly ShownPlan[], curves: Curve[][]): uPlot.AlignedData {
  const [first] = plans;
  if (first === undefined) return [new Float64Array(0)];
  const t0 = first.gait.trajectory.t_s;
  const same = plans.every((p) => p.gait.trajectory.t_s.length === t0.length && p.gait.plan.dt_s === first.gait.plan.dt_s);
  if (same) return [t0, ...curves.flat().map((c) => c.values)];
  const tables: uPlot.AlignedData[] = plans.map((p, i) => [Array.from(p.gait.trajectory.t_s), ...(curves[i] ?? []).map((c) => Array.from(c.values))]);
  return uPlot.join(tables);
}

export class TimePlots {
  private readonly charts: Chart[];
  private syncing = false;
  private time: number | null = null;
  private instant = 0;
  private lastHover: number | null = null;
  private tColumn: Float64Array = new Float64Array(0);
  private dt = 0;
  private plans: readonly ShownPlan[] = [];
  private context: PlotContext = { legs: {} };
  /** The shared zoom (null: the whole plan). */
  private zoom: { min: number; max: number } | null = null;

  constructor(
    container: HTMLElement,
    private readonly events: TimePlotEvents,
  ) {
    this.charts = TIME_PLOTS.map((spec) => {
      const host = html("div", { className: "uplot-host" });
      const values = html("div", { className: "plot-values" });
      const heading = html("strong");
      const view: Record<string, string> = {};
      const controls = (spec.controls ?? []).map((control) => {
        const select = html("select");
        for (const [value, label] of control.options) select.append(new Option(label, value));
        view[control.key] = control.options[0]?.[0] ?? "";
        select.dataset.control = control.key;
        select.addEventListener("change", () => {
          view[control.key] = select.value;
          const chart = this.charts.find((c) => c.spec === spec);
          if (chart !== undefined) this.build(chart);
        });
        return html("label", { className: "plot-control small", title: control.title }, `${control.label} `, select);
      });
      const caption = html("figcaption", {}, heading, ` · ${spec.caption}`);
      if (controls.length > 0) caption.append(html("span", { className: "plot-controls" }, ...controls));
      const card = html("figure", { className: spec.wide === true ? "plot-card plot-wide" : "plot-card" }, caption, host, values);
      card.dataset.plot = spec.id;
      card.hidden = true;
      container.append(card);
      const chart: Chart = { spec, view, heading, card, host, values, cells: [] };
      heading.textContent = resolve(spec.title, view, []);
      return chart;
    });
    new ResizeObserver(() => this.resize()).observe(container);
  }

  /** Draws the plans (main first); replaces what was drawn, and the zoom. */
  setPlans(plans: readonly ShownPlan[], context: PlotContext): void {
    const main = plans[0];
    this.plans = plans;
    this.context = context;
    this.zoom = null;
    this.dt = main?.gait.plan.dt_s ?? 0;
    this.tColumn = main?.gait.trajectory.t_s ?? new Float64Array(0);
    for (const chart of this.charts) this.build(chart);
    this.placeMarkers();
  }

  /** (Re)draws one plot from the plans, its controls and the shared zoom. */
  private build(chart: Chart): void {
    const plans = this.plans;
    const main = plans[0];
    chart.u?.destroy();
    chart.u = undefined;
    const view = chart.view;
    chart.heading.textContent = resolve(chart.spec.title, view, plans);
    const curves = plans.map((plan) => chart.spec.curves(plan, view, this.context));
    chart.card.hidden = main === undefined || curves.every((c) => c.length === 0);
    if (chart.card.hidden || main === undefined) {
      chart.cells = [];
      chart.card.dataset.series = "0";
      return;
    }
    const digits = resolve(chart.spec.digits, view, plans);
    const series: uPlot.Series[] = [{ label: "t", value: (_u, v) => (v == null ? "—" : `${fixed(v, 3)} s`) }];
    plans.forEach((plan, i) => {
      for (const curve of curves[i] ?? []) {
        series.push({
          label: plans.length > 1 ? `${curve.label} · ${plan.name}` : curve.label,
          stroke: curve.color,
          width: curve.width,
          dash: PLAN_DASH[plan.role],
          value: (_u, v) => (v == null ? "—" : fixed(v, digits)),
          points: { show: false },
        });
      }
    });
    const phases = main.gait.plan.phases;
    const dt = this.dt;
    const zeroLine = chart.spec.zeroLine === true;
    const opts: uPlot.Options = {
      width: Math.max(chart.host.clientWidth, 200),
      height: PLOT_HEIGHT,
      scales: { x: { time: false } },
      axes: [
        { ...AXIS, label: "t [s]", size: 28, labelSize: 16, labelGap: 0 },
        { ...AXIS, label: resolve(chart.spec.yLabel, view, plans), size: 52, labelSize: 18, labelGap: 0 },
      ],
      series,
      legend: { show: false },
      cursor: {
        y: false,
        sync: { key: SYNC_KEY, setSeries: false },
        drag: { x: true, y: false },
        points: { show: false },
      },
      hooks: {
        drawClear: [
          (u) => {
            const { left, top, width, height } = u.bbox;
            const ctx = u.ctx;
            ctx.save();
            for (const phase of phases) {
              const x0 = Math.max(u.valToPos(phase.start_s, "x", true), left);
              const x1 = Math.min(u.valToPos(phase.end_s + dt, "x", true), left + width);
              if (x1 <= x0) continue;
              ctx.fillStyle = SUPPORT_FILL[phase.support];
              ctx.fillRect(x0, top, x1 - x0, height);
            }
            ctx.restore();
          },
        ],
        draw: [
          (u) => {
            if (!zeroLine) return;
            const y = u.valToPos(0, "y", true);
            const { left, top, width, height } = u.bbox;
            if (y < top || y > top + height) return;
            const ctx = u.ctx;
            ctx.save();
            ctx.strokeStyle = "#c62828";
            ctx.lineWidth = uPlot.pxRatio;
            ctx.setLineDash([5 * uPlot.pxRatio, 4 * uPlot.pxRatio]);
            ctx.beginPath();
            ctx.moveTo(left, Math.round(y) + 0.5);
            ctx.lineTo(left + width, Math.round(y) + 0.5);
            ctx.stroke();
            ctx.restore();
          },
        ],
        setScale: [(u, key) => this.onScale(u, key)],
        setCursor: [(u) => this.onCursor(u)],
      },
    };
    const u = new uPlot(opts, aligned(plans, curves), chart.host);
    chart.u = u;
    chart.card.dataset.series = String(series.length - 1);
    this.buildValues(chart, plans, curves, digits);
    const marker = html("div", { className: "plot-time-marker" });
    marker.hidden = true;
    u.over.append(marker);
    chart.marker = marker;
    u.over.addEventListener("click", () => {
      const idx = u.cursor.idx;
      if (idx != null) this.events.pick(idx);
    });
    if (this.zoom !== null) {
      this.syncing = true;
      u.setScale("x", this.zoom);
      this.syncing = false;
    }
    this.placeMarkers();
    this.showValues(this.lastHover ?? this.instant);
  }

  /** Moves the animation's time marker to sample `k` of the main plan. */
  setInstant(k: number, t: number): void {
    this.time = t;
    this.instant = k;
    this.placeMarkers();
    if (this.lastHover === null) this.showValues(k);
  }

  private buildValues(chart: Chart, plans: readonly ShownPlan[], curves: Curve[][], digits: number): void {
    chart.cells = [];
    const time = document.createTextNode("");
    chart.time = time;
    const groups: HTMLElement[] = [html("span", { className: "pv-time" }, time)];
    (curves[0] ?? []).forEach((curve, c) => {
      const group = html("span", { className: "pv", title: curve.label }, html("span", { className: "pv-label", text: curve.label }));
      plans.forEach((plan, i) => {
        const column = curves[i]?.[c]?.values;
        if (column === undefined) return;
        const text = document.createTextNode("—");
        chart.cells.push({ text, column, digits });
        group.append(html("span", { className: "pv-value", title: `${curve.label} · ${plan.name}` }, lineSwatch(curve.color, PLAN_DASH[plan.role]), html("span", {}, text)));
      });
      groups.push(group);
    });
    groups.push(html("span", { className: "pv-unit", text: resolve(chart.spec.yLabel, chart.view, plans).replace(/^.*\[(.*)\]$/, "[$1]") }));
    chart.values.replaceChildren(...groups);
  }

  /** Writes the values at sample `k` under every plot. */
  private showValues(k: number): void {
    for (const chart of this.charts) {
      if (chart.u === undefined) continue;
      const t = this.tColumn[Math.min(k, this.tColumn.length - 1)];
      if (chart.time !== undefined) chart.time.data = t === undefined ? "t = —" : `t = ${fixed(t, 3)} s`;
      for (const cell of chart.cells) {
        const v = cell.column[Math.min(k, cell.column.length - 1)];
        cell.text.data = v === undefined ? "—" : fixed(v, cell.digits);
      }
    }
  }

  /** How many curves a plot draws (for the page's self-description and tests). */
  seriesCount(id: string): number {
    const chart = this.charts.find((c) => c.spec.id === id);
    return chart?.u === undefined ? 0 : chart.u.series.length - 1;
  }

  private placeMarkers(): void {
    for (const chart of this.charts) {
      const { u, marker } = chart;
      if (u === undefined || marker === undefined) continue;
      const t = this.time;
      const x = t === null ? Number.NaN : u.valToPos(t, "x");
      const inside = Number.isFinite(x) && x >= 0 && x <= u.over.clientWidth;
      marker.hidden = !inside;
      if (inside) marker.style.transform = `translateX(${x.toFixed(1)}px)`;
    }
  }

  private onScale(source: uPlot, key: string): void {
    if (key !== "x") return;
    if (!this.syncing) {
      const { min, max } = source.scales.x ?? {};
      if (min != null && max != null) {
        const [t0 = 0] = this.tColumn;
        const t1 = this.tColumn[this.tColumn.length - 1] ?? t0;
        this.zoom = min <= t0 && max >= t1 ? null : { min, max };
        this.syncing = true;
        for (const chart of this.charts) {
          const u = chart.u;
          if (u === undefined || u === source) continue;
          if (u.scales.x?.min !== min || u.scales.x?.max !== max) u.setScale("x", { min, max });
        }
        this.syncing = false;
      }
    }
    this.placeMarkers();
  }

  private onCursor(u: uPlot): void {
    const idx = u.cursor.idx ?? null;
    const left = u.cursor.left ?? -1;
    const k = left < 0 ? null : idx;
    if (k === this.lastHover) return;
    this.lastHover = k;
    this.showValues(k ?? this.instant);
    this.events.hover(k);
  }

  private resize(): void {
    for (const chart of this.charts) {
      const width = chart.host.clientWidth;
      if (chart.u !== undefined && width > 0 && Math.abs(chart.u.width - width) > 1) chart.u.setSize({ width, height: PLOT_HEIGHT });
    }
    this.placeMarkers();
  }
}
