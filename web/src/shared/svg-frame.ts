// The SVG frame every page's drawings share: an equal-scale frame from world
// metres to SVG units, a millimetre grid with axis titles, a clipped scene,
// and decimated polylines (one `<path>` per curve, never one node per sample).
import { fixed } from "./format";
import { el } from "./svg";

export interface Margins {
  left: number;
  right: number;
  top: number;
  bottom: number;
}

/** World (m; horizontal h, vertical v) → SVG units, one scale `k` for both axes. */
export class Frame {
  readonly width: number;
  readonly height: number;

  constructor(
    /** World window: lower-left corner and size (m). */
    readonly h0: number,
    readonly v0: number,
    readonly spanH: number,
    readonly spanV: number,
    /** SVG units per metre. */
    readonly k: number,
    readonly margin: Margins,
  ) {
    this.width = margin.left + spanH * k + margin.right;
    this.height = margin.top + spanV * k + margin.bottom;
  }

  sx(h: number): number {
    return this.margin.left + (h - this.h0) * this.k;
  }

  sy(v: number): number {
    return this.margin.top + (this.v0 + this.spanV - v) * this.k;
  }

  get plotWidth(): number {
    return this.spanH * this.k;
  }

  get plotHeight(): number {
    return this.spanV * this.k;
  }
}

/** A grid spacing (m) that gives about `count` lines over `span` (1, 2 or 5 × 10ⁿ mm). */
export function niceStep(span: number, count: number): number {
  const raw = span / Math.max(count, 1);
  const power = 10 ** Math.floor(Math.log10(raw));
  const m = raw / power;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * power;
}

/** Background, millimetre grid with labels, frame and axis titles. */
export function drawGrid(svg: SVGElement, frame: Frame, titles: { h: string; v: string }, step: number): void {
  const { left, top } = frame.margin;
  const right = left + frame.plotWidth;
  const bottom = top + frame.plotHeight;
  const grid = el("g", { class: "grid" });
  const labels = el("g", { class: "tick-labels" });
  const labelEvery = frame.k * step < 34 ? 2 : 1;
  for (let i = Math.ceil(frame.h0 / step - 1e-9); i * step <= frame.h0 + frame.spanH + 1e-9; i++) {
    const x = frame.sx(i * step);
    grid.append(el("line", { x1: x, y1: top, x2: x, y2: bottom, class: i === 0 ? "grid-zero" : "" }));
    if (i % labelEvery === 0) labels.append(el("text", { x, y: bottom + 13, "text-anchor": "middle" }, fixed(i * step * 1000, 0)));
  }
  for (let i = Math.ceil(frame.v0 / step - 1e-9); i * step <= frame.v0 + frame.spanV + 1e-9; i++) {
    const y = frame.sy(i * step);
    grid.append(el("line", { x1: left, y1: y, x2: right, y2: y, class: i === 0 ? "grid-zero" : "" }));
    if (i % labelEvery === 0) labels.append(el("text", { x: left - 5, y: y + 3.5, "text-anchor": "end" }, fixed(i * step * 1000, 0)));
  }
  svg.append(el("rect", { x: left, y: top, width: frame.plotWidth, height: frame.plotHeight, class: "plot-bg" }), grid);
  svg.append(el("rect", { x: left, y: top, width: frame.plotWidth, height: frame.plotHeight, class: "plot-frame" }), labels);
  const axis = el("g", { class: "axis-title" });
  axis.append(el("text", { x: left + frame.plotWidth / 2, y: bottom + 29, "text-anchor": "middle" }, titles.h));
  const vx = 13;
  const vy = top + frame.plotHeight / 2;
  axis.append(el("text", { x: vx, y: vy, "text-anchor": "middle", transform: `rotate(-90 ${vx} ${vy})` }, titles.v));
  svg.append(axis);
}

/** A clip path for the plot area; returns the group to draw the scene into. */
export function clippedScene(svg: SVGElement, frame: Frame, id: string): SVGElement {
  const defs = el("defs");
  const clip = el("clipPath", { id });
  clip.append(el("rect", { x: frame.margin.left, y: frame.margin.top, width: frame.plotWidth, height: frame.plotHeight }));
  defs.append(clip);
  svg.append(defs);
  const scene = el("g", { "clip-path": `url(#${id})` });
  svg.append(scene);
  return scene;
}

/**
 * The `d` of a polyline through (h[i], v[i]), dropping points closer than
 * `tolerance` SVG units to the last one kept: a 20,000-sample path becomes
 * a few hundred segments with no visible difference.
 */
export function polyline(frame: Frame, h: ArrayLike<number>, v: ArrayLike<number>, tolerance = 0.6): string {
  const parts: string[] = [];
  let lastX = Number.NaN;
  let lastY = Number.NaN;
  const n = Math.min(h.length, v.length);
  for (let i = 0; i < n; i++) {
    const x = frame.sx(h[i] ?? 0);
    const y = frame.sy(v[i] ?? 0);
    if (i > 0 && i < n - 1 && Math.abs(x - lastX) < tolerance && Math.abs(y - lastY) < tolerance) continue;
    parts.push(`${parts.length === 0 ? "M" : "L"}${x.toFixed(1)} ${y.toFixed(1)}`);
    lastX = x;
    lastY = y;
  }
  return parts.join("");
}

export function polygonPath(points: readonly (readonly [number, number])[]): string {
  return points.map(([x, y], i) => `${i === 0 ? "M" : "L"}${x.toFixed(1)} ${y.toFixed(1)}`).join("") + (points.length > 0 ? "Z" : "");
}
