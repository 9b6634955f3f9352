// The plan check's top view (x–y, one scale on both axes, x forward to the
// right like the Gait page's plane): the footprints, every phase's support
// polygon, and the implied-ZMP, capture-point and multibody-ZMP traces
// coloured by their margin (`stability/scale.ts`). Each trace's worst
// instant is marked, its nearest edge drawn thick with the shortest segment
// to it; the current instant (scrubber or hover) shows that sample's
// polygon, each trace's point and its nearest edge. Hovering the view picks
// the sample nearest the pointer. Display code only: margins, edges and
// polygons are the core's.
import { fixed } from "../shared/format";
import { SIDE_COLOR, type ShownPlan, type Soles, soleAt } from "../gait/plan";
import { PLANE_TITLES, fitPlane, footprints, placements } from "../gait/plane";
import { Frame, clippedScene, drawGrid, niceStep, polygonPath, polyline } from "../shared/svg-frame";
import { el } from "../shared/svg";
import { type MarginBin, binOf, marginColor } from "./scale";

export type TraceKey = "zmp" | "cp" | "mb";

/** One checked series: its points, margins and nearest edges per sample (NaN where it has none). */
export interface MarginTrace {
  key: TraceKey;
  label: string;
  xs: Float64Array;
  ys: Float64Array;
  margins: Float64Array;
  edges: Int32Array;
  worst: { sample: number; margin: number; t: number; edge: number[][] };
}

export interface PlaneScene {
  plan: ShownPlan;
  soles: Soles;
  /** The check's support polygons (hulled, counter-clockwise) and the polygon of each sample. */
  polygons: number[][][];
  polygonOfSample: number[];
  traces: MarginTrace[];
  bins: MarginBin[];
}

/** How each trace is told apart, the margin colour aside: its line's dash and its marker. */
export const TRACE_STYLE: Record<TraceKey, { dash: string; short: string }> = {
  zmp: { dash: "", short: "ZMP" },
  cp: { dash: "9 4", short: "CP" },
  mb: { dash: "1.5 4", short: "multibody" },
};

const WIDTH = 1100;
const MARGIN = { left: 58, right: 16, top: 12, bottom: 40 } as const;
/** Hover picks a sample within this distance of the pointer (SVG units). */
const PICK_RADIUS = 36;

/** The marker of a trace at one point, filled with its margin colour. */
export function traceMarker(key: TraceKey, x: number, y: number, color: string, scale = 1): SVGElement {
  switch (key) {
    case "zmp":
      return el("circle", { cx: x, cy: y, r: 4.2 * scale, fill: color, stroke: "#111827", "stroke-width": 1.1 });
    case "cp":
    {
      const g = el("g");
      g.append(el("circle", { cx: x, cy: y, r: 6.2 * scale, fill: "none", stroke: "#111827", "stroke-width": 4.2 }));
      g.append(el("circle", { cx: x, cy: y, r: 6.2 * scale, fill: "none", stroke: color, "stroke-width": 2.4 }));
      return g;
    }
    case "mb": {
      const h = 4.2 * scale;
      return el("rect", { x: x - h, y: y - h, width: 2 * h, height: 2 * h, fill: color, stroke: "#111827", "stroke-width": 1.1 });
    }
  }
}

/** A legend key: a line in the trace's dash and its marker. */
export function traceKey(key: TraceKey): SVGSVGElement {
  const svg = el("svg", { viewBox: "0 0 34 14", "aria-hidden": "true" }) as SVGSVGElement;
  svg.append(el("path", { d: "M1 7H33", stroke: "#4b5563", "stroke-width": 2.4, fill: "none", "stroke-dasharray": TRACE_STYLE[key].dash, "stroke-linecap": key === "mb" ? "round" : "butt" }));
  svg.append(traceMarker(key, 17, 7, "#fff", 0.85));
  return svg;
}

/** The point of segment a–b nearest p. */
function nearestOnSegment(p: readonly [number, number], a: readonly number[], b: readonly number[]): [number, number] {
  const [ax = 0, ay = 0] = a;
  const [bx = 0, by = 0] = b;
  const dx = bx - ax;
  const dy = by - ay;
  const len2 = dx * dx + dy * dy;
  const s = len2 === 0 ? 0 : Math.max(0, Math.min(1, ((p[0] - ax) * dx + (p[1] - ay) * dy) / len2));
  return [ax + s * dx, ay + s * dy];
}

/** The traces as paths: one per run of samples in the same colour bin. */
function tracePaths(frame: Frame, traces: readonly MarginTrace[], bins: readonly MarginBin[], width = 2.4): SVGElement {
  const lines = el("g", { class: "margin-traces" });
  for (const trace of [...traces].reverse()) {
    const group = el("g", { class: `margin-trace trace-${trace.key}` });
    group.dataset.trace = trace.key;
    const n = trace.xs.length;
    let start = -1;
    let bin = -1;
    const flush = (end: number): void => {
      if (start < 0 || end <= start) return;
      group.append(
        el("path", {
          d: polyline(frame, trace.xs.subarray(start, end + 1), trace.ys.subarray(start, end + 1)),
          fill: "none",
          stroke: bins[bin]?.color ?? "#6b7280",
          "stroke-width": width,
          "stroke-dasharray": TRACE_STYLE[trace.key].dash,
          "stroke-linecap": trace.key === "mb" ? "round" : "butt",
          "stroke-linejoin": "round",
        }),
      );
    };
    for (let i = 0; i < n; i++) {
      const m = trace.margins[i] ?? Number.NaN;
      if (!Number.isFinite(m) || !Number.isFinite(trace.xs[i] ?? Number.NaN)) {
        flush(i - 1);
        start = -1;
        continue;
      }
      const b = binOf(bins, m);
      if (start < 0) {
        start = i;
        bin = b;
      } else if (b !== bin) {
        flush(i); // The run ends at the first sample of the next one, so the line has no gap.
        start = i;
        bin = b;
      }
    }
    flush(n - 1);
    lines.append(group);
  }
  return lines;
}

/** Each trace at sample k: its nearest edge (thick, in its margin colour), the shortest segment to it, its marker; with `labels`, the margin beside the segment. */
function instantMarks(frame: Frame, scene: PlaneScene, k: number, labels: boolean): SVGElement[] {
  const out: SVGElement[] = [];
  const pt = ([x = 0, y = 0]: readonly number[]): readonly [number, number] => [frame.sx(x), frame.sy(y)];
  const polygon = scene.polygons[scene.polygonOfSample[k] ?? -1];
  if (polygon === undefined) return out;
  out.push(el("path", { d: polygonPath(polygon.map(pt)), class: "support-polygon" }));
  const marks: SVGElement[] = [];
  const placed: [number, number][] = [];
  for (const trace of scene.traces) {
    const m = trace.margins[k] ?? Number.NaN;
    const x = trace.xs[k] ?? Number.NaN;
    const y = trace.ys[k] ?? Number.NaN;
    if (!Number.isFinite(m) || !Number.isFinite(x) || !Number.isFinite(y)) continue;
    const e = trace.edges[k] ?? 0;
    const a = polygon[e] ?? [0, 0];
    const b = polygon[(e + 1) % polygon.length] ?? [0, 0];
    const color = marginColor(scene.bins, m);
    const foot = nearestOnSegment([x, y], a, b);
    out.push(el("path", { d: `M${pt(a).join(" ")}L${pt(b).join(" ")}`, class: "instant-edge", stroke: color }));
    out.push(el("path", { d: `M${pt([x, y]).join(" ")}L${pt(foot).join(" ")}`, class: "margin-link" }));
    marks.push(traceMarker(trace.key, frame.sx(x), frame.sy(y), color, labels ? 1.25 : 1));
    if (labels) {
      const [mx, my] = pt([(x + foot[0]) / 2, (y + foot[1]) / 2]);
      // Points of several traces are often close: move a label down until it clears the others.
      let ly = my - 5;
      while (placed.some(([px, py]) => Math.abs(px - mx) < 90 && Math.abs(py - ly) < 13)) ly += 13;
      placed.push([mx, ly]);
      marks.push(el("text", { x: mx + 6, y: ly, class: "margin-label", style: `fill: ${color}` }, `${TRACE_STYLE[trace.key].short} ${fixed(m * 1000, 1)}`));
    }
  }
  return [...out, ...marks];
}

export class MarginPlane {
  private scene: PlaneScene | undefined;
  private frame: Frame | undefined;
  private instantLayer: SVGElement | undefined;
  /** Screen coordinates of every trace's samples, for picking. */
  private screen: { x: Float64Array; y: Float64Array }[] = [];

  constructor(
    private readonly svg: SVGSVGElement,
    /** The pointer is near sample k (null: it left the view). */
    private readonly onHover: (k: number | null) => void,
    /** The close-up that follows the instant, if any. */
    private readonly closeUp?: CloseUp,
  ) {
    svg.addEventListener("mousemove", (event) => this.pick(event));
    svg.addEventListener("mouseleave", () => this.onHover(null));
  }

  set(scene: PlaneScene): void {
    this.scene = scene;
    const { plan, soles, polygons, traces, bins } = scene;
    this.svg.replaceChildren();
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
    for (const p of placements(plan)) for (const [x, y] of soleAt(soles[p.side], p.x, p.y, p.yaw)) grow(x, y);
    for (const polygon of polygons) for (const [x = 0, y = 0] of polygon) grow(x, y);
    for (const trace of traces) for (let i = 0; i < trace.xs.length; i += 5) grow(trace.xs[i] ?? Number.NaN, trace.ys[i] ?? Number.NaN);
    const frame = fitPlane({ hMin, hMax, vMin, vMax }, WIDTH, MARGIN, 190, 460);
    this.frame = frame;
    this.svg.setAttribute("viewBox", `0 0 ${WIDTH} ${frame.height.toFixed(0)}`);
    drawGrid(this.svg, frame, PLANE_TITLES, niceStep(Math.max(frame.spanH, frame.spanV), 14));
    const root = clippedScene(this.svg, frame, "stab-plane-clip");
    const pt = ([x = 0, y = 0]: readonly number[]): readonly [number, number] => [frame.sx(x), frame.sy(y)];

    const phases = el("g", { class: "phase-polygons" });
    for (const polygon of polygons) phases.append(el("path", { d: polygonPath(polygon.map(pt)), class: "support-faint" }));
    root.append(phases, footprints(frame, plan, soles));

    root.append(tracePaths(frame, traces, bins));
    for (const trace of traces) this.screen.push({ x: trace.xs.map((x) => frame.sx(x)), y: trace.ys.map((y) => frame.sy(y)) });

    // Each trace's worst instant: its nearest edge thick, the shortest segment to it, a ringed marker and a label.
    const worst = el("g", { class: "worst-layer" });
    const spots = traces.map((trace) => pt([trace.xs[trace.worst.sample] ?? 0, trace.ys[trace.worst.sample] ?? 0]));
    const boxes: { x: number; y: number; w: number; h: number }[] = spots.map(([x, y]) => ({ x: x - 12, y: y - 12, w: 24, h: 24 }));
    const overlaps = (b: { x: number; y: number; w: number; h: number }): boolean => boxes.some((o) => b.x < o.x + o.w && o.x < b.x + b.w && b.y < o.y + o.h && o.y < b.y + b.h);
    traces.forEach((trace, i) => {
      const k = trace.worst.sample;
      const p: [number, number] = [trace.xs[k] ?? 0, trace.ys[k] ?? 0];
      const [a = [0, 0], b = [0, 0]] = trace.worst.edge;
      const color = marginColor(bins, trace.worst.margin);
      const g = el("g", { class: `worst-marker worst-${trace.key}` });
      g.dataset.trace = trace.key;
      g.append(el("path", { d: `M${pt(a).join(" ")}L${pt(b).join(" ")}`, class: "worst-edge", stroke: color }));
      const foot = nearestOnSegment(p, a, b);
      g.append(el("path", { d: `M${pt(p).join(" ")}L${pt(foot).join(" ")}`, class: "margin-link" }));
      const [sx, sy] = spots[i] ?? [0, 0];
      g.append(el("circle", { cx: sx, cy: sy, r: 11, class: "worst-ring" }));
      g.append(traceMarker(trace.key, sx, sy, color));
      // The label beside the marker: the first of eight places that stays in the plot and clears the other labels and markers.
      const text = `${TRACE_STYLE[trace.key].short} worst ${fixed(trace.worst.margin * 1000, 1)} mm · ${fixed(trace.worst.t, 3)} s`;
      const w = text.length * 6.1;
      const h = 13;
      const right = frame.margin.left + frame.plotWidth;
      const bottom = frame.margin.top + frame.plotHeight;
      const places = [
        { x: sx + 13, y: sy - 22 },
        { x: sx + 13, y: sy + 10 },
        { x: sx - 13 - w, y: sy - 22 },
        { x: sx - 13 - w, y: sy + 10 },
        { x: sx - w / 2, y: sy - 34 },
        { x: sx - w / 2, y: sy + 22 },
        { x: sx + 13, y: sy - 38 },
        { x: sx + 13, y: sy + 26 },
      ].map((q) => ({ ...q, w, h }));
      const inside = (q: { x: number; y: number }): boolean => q.x >= frame.margin.left + 2 && q.x + w <= right - 2 && q.y >= frame.margin.top + 20 && q.y + h <= bottom - 2;
      const place = places.find((q) => inside(q) && !overlaps(q)) ?? places.find(inside) ?? places[0] ?? { x: sx, y: sy, w, h };
      boxes.push(place);
      g.append(el("text", { x: place.x, y: place.y + 10, class: "worst-label" }, text));
      g.append(el("title", {}, `${trace.label}: worst margin ${fixed(trace.worst.margin * 1000, 2)} mm at ${fixed(trace.worst.t, 3)} s (sample ${k})`));
      worst.append(g);
    });
    root.append(worst);
    this.instantLayer = el("g", { class: "instant" });
    root.append(this.instantLayer);
    this.svg.dataset.traces = String(traces.length);
    this.svg.dataset.worst = String(traces.length);
  }

  /** Draws the instant k: its polygon, each trace's point and nearest edge; null clears it. */
  setInstant(k: number | null): void {
    const { scene, frame, instantLayer } = this;
    if (scene === undefined || frame === undefined || instantLayer === undefined) return;
    instantLayer.replaceChildren();
    if (k === null) return;
    instantLayer.append(...instantMarks(frame, scene, k, false));
    const t = scene.plan.gait.trajectory.t_s[k] ?? 0;
    instantLayer.append(el("text", { x: MARGIN.left + 8, y: MARGIN.top + 16, class: "instant-label" }, `t = ${fixed(t, 3)} s`));
    this.svg.dataset.sample = String(k);
    this.closeUp?.draw(scene, k);
  }

  private pick(event: MouseEvent): void {
    const matrix = this.svg.getScreenCTM();
    if (matrix === null || this.screen.length === 0) return;
    const p = new DOMPoint(event.clientX, event.clientY).matrixTransform(matrix.inverse());
    let best = PICK_RADIUS * PICK_RADIUS;
    let k: number | null = null;
    for (const { x, y } of this.screen) {
      for (let i = 0; i < x.length; i++) {
        const dx = (x[i] ?? Number.NaN) - p.x;
        const dy = (y[i] ?? Number.NaN) - p.y;
        const d = dx * dx + dy * dy;
        if (d < best) {
          best = d;
          k = i;
        }
      }
    }
    if (k !== null) this.onHover(k);
  }
}

/**
 * The close-up at the instant: a window of fixed size around that sample's
 * support polygon (millimetre grid), with the feet where they are, the
 * traces, each point's nearest edge and its margin written beside it.
 */
export class CloseUp {
  constructor(private readonly svg: SVGSVGElement) {}

  draw(scene: PlaneScene, k: number): void {
    const svg = this.svg;
    svg.replaceChildren();
    const polygon = scene.polygons[scene.polygonOfSample[k] ?? -1] ?? [];
    const xs = polygon.map((p) => p[0] ?? 0);
    const ys = polygon.map((p) => p[1] ?? 0);
    for (const trace of scene.traces) {
      const x = trace.xs[k] ?? Number.NaN;
      const y = trace.ys[k] ?? Number.NaN;
      if (Number.isFinite(x) && Number.isFinite(y)) {
        xs.push(x);
        ys.push(y);
      }
    }
    if (xs.length === 0) return;
    const span = Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys), 0.2) + 0.08;
    const cx = (Math.max(...xs) + Math.min(...xs)) / 2;
    const cy = (Math.max(...ys) + Math.min(...ys)) / 2;
    const size = 360;
    const margin = { left: 50, right: 10, top: 10, bottom: 40 };
    const frame = new Frame(cx - span / 2, cy - span / 2, span, span, size / span, margin);
    svg.setAttribute("viewBox", `0 0 ${frame.width.toFixed(0)} ${frame.height.toFixed(0)}`);
    drawGrid(svg, frame, PLANE_TITLES, niceStep(span, 7));
    const root = clippedScene(svg, frame, "stab-zoom-clip");
    const traj = scene.plan.gait.trajectory;
    for (const side of ["left", "right"] as const) {
      const foot = side === "left" ? traj.left_foot : traj.right_foot;
      const [fx = 0, fy = 0, fz = 0, yaw = 0] = foot.map((c) => c[k] ?? 0);
      const outline = soleAt(scene.soles[side], fx, fy, yaw).map(([x, y]) => [frame.sx(x), frame.sy(y)] as const);
      root.append(el("path", { d: polygonPath(outline), class: fz > 1e-4 ? "foot-now foot-swing" : "foot-now", stroke: SIDE_COLOR[side] }));
    }
    root.append(tracePaths(frame, scene.traces, scene.bins, 2));
    root.append(...instantMarks(frame, scene, k, true));
    svg.dataset.sample = String(k);
  }
}
