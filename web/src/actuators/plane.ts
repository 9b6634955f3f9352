// The torque–speed plane of one joint's actuator (SVG; speed across,
// effort up, each axis its own scale, both from zero): the actuator's
// envelope as the core used it (its corners: peak torque to no-load speed
// for a servo, a box for a joint drive, the force–speed line for a linear
// actuator), the envelope divided by the safety factor (dashed: the
// operating points must stay under it), the continuous rating where one is
// published, and the gait's operating points at the actuator — |speed|,
// |effort| at every sample — as dots (one per pixel, never one node per
// sample), with the torque–speed check's worst sample ringed. Display code
// only: the points and corners come from the core, in display units here.
import { fixed } from "../shared/format";
import { niceStep } from "../shared/svg-frame";
import { el } from "../shared/svg";

export interface PlaneSeries {
  label: string;
  color: string;
  /** |speed| and |effort| per sample, in display units. */
  speeds: ArrayLike<number>;
  efforts: ArrayLike<number>;
}

export interface PlaneData {
  /** The envelope's corners (speed, effort), display units; empty: no envelope (not rated). */
  envelope: readonly (readonly number[])[];
  /** The safety factor S: the dashed envelope is the envelope's effort / S. */
  safetyFactor: number;
  /** The continuous effort rating (display units), where published. */
  continuous: number | null;
  series: readonly PlaneSeries[];
  /** The torque–speed check's worst sample (display units). */
  worst?: { speed: number; effort: number; fail: boolean; title: string };
  xLabel: string;
  yLabel: string;
  /** What the axes fit: the envelope and the points (default), or the points only (the envelope clipped). */
  fit?: "all" | "points";
}

const WIDTH = 420;
const HEIGHT = 250;
const M = { left: 54, right: 12, top: 10, bottom: 36 };
const PW = WIDTH - M.left - M.right;
const PH = HEIGHT - M.top - M.bottom;

const ENVELOPE = "#15803d";
const CONTINUOUS = "#b45309";

/** Decimals that show a tick step: 2 → 0, 0.5 → 1, 0.02 → 2. */
const decimalsOf = (step: number): number => Math.max(0, Math.min(4, -Math.floor(Math.log10(step) + 1e-9)));

/** The effort of a polyline through `corners` at `speed` (linear between corners; 0 beyond the last). */
function envelopeAt(corners: readonly (readonly number[])[], speed: number): number {
  for (let i = 1; i < corners.length; i++) {
    const [w0 = 0, e0 = 0] = corners[i - 1] ?? [];
    const [w1 = 0, e1 = 0] = corners[i] ?? [];
    if (speed <= w1) return w1 === w0 ? Math.max(e0, e1) : e0 + ((speed - w0) / (w1 - w0)) * (e1 - e0);
  }
  return 0;
}

/** Draws the plane into `svg` (its previous content is replaced). */
export function drawPlane(svg: SVGSVGElement, data: PlaneData, clipId: string): void {
  svg.setAttribute("viewBox", `0 0 ${WIDTH} ${HEIGHT}`);
  svg.replaceChildren();
  let xMax = 0;
  let yMax = 0;
  if (data.fit !== "points") {
    for (const [w = 0, e = 0] of data.envelope) {
      xMax = Math.max(xMax, w);
      yMax = Math.max(yMax, e);
    }
  }
  for (const s of data.series) {
    for (let k = 0; k < s.speeds.length; k++) xMax = Math.max(xMax, s.speeds[k] ?? 0);
    for (let k = 0; k < s.efforts.length; k++) yMax = Math.max(yMax, s.efforts[k] ?? 0);
  }
  xMax = xMax > 0 ? xMax * 1.06 : 1;
  yMax = yMax > 0 ? yMax * 1.08 : 1;
  const sx = (w: number): number => M.left + (w / xMax) * PW;
  const sy = (e: number): number => M.top + PH - (e / yMax) * PH;

  // Grid, ticks, titles.
  const grid = el("g", { class: "grid" });
  const labels = el("g", { class: "tick-labels" });
  const xStep = niceStep(xMax, 5);
  const yStep = niceStep(yMax, 5);
  for (let i = 0; i * xStep <= xMax + 1e-12; i++) {
    const x = sx(i * xStep);
    grid.append(el("line", { x1: x, y1: M.top, x2: x, y2: M.top + PH, class: i === 0 ? "grid-zero" : "" }));
    labels.append(el("text", { x, y: M.top + PH + 13, "text-anchor": "middle" }, fixed(i * xStep, decimalsOf(xStep))));
  }
  for (let i = 0; i * yStep <= yMax + 1e-12; i++) {
    const y = sy(i * yStep);
    grid.append(el("line", { x1: M.left, y1: y, x2: M.left + PW, y2: y, class: i === 0 ? "grid-zero" : "" }));
    labels.append(el("text", { x: M.left - 5, y: y + 3.5, "text-anchor": "end" }, fixed(i * yStep, decimalsOf(yStep))));
  }
  svg.append(el("rect", { x: M.left, y: M.top, width: PW, height: PH, class: "plot-bg" }), grid, labels);
  const axis = el("g", { class: "axis-title" });
  axis.append(el("text", { x: M.left + PW / 2, y: HEIGHT - 6, "text-anchor": "middle" }, data.xLabel));
  const vx = 12;
  const vy = M.top + PH / 2;
  axis.append(el("text", { x: vx, y: vy, "text-anchor": "middle", transform: `rotate(-90 ${vx} ${vy})` }, data.yLabel));
  svg.append(axis);

  const defs = el("defs");
  const clip = el("clipPath", { id: clipId });
  clip.append(el("rect", { x: M.left, y: M.top, width: PW, height: PH }));
  defs.append(clip);
  svg.append(defs);
  const scene = el("g", { "clip-path": `url(#${clipId})` });
  svg.append(scene);

  // The envelope, shaded under it, and divided by the safety factor.
  const corners = data.envelope;
  if (corners.length > 0) {
    const line = corners.map(([w = 0, e = 0], i) => `${i === 0 ? "M" : "L"}${sx(w).toFixed(1)} ${sy(e).toFixed(1)}`).join("");
    const first = corners[0] ?? [0, 0];
    const last = corners[corners.length - 1] ?? [0, 0];
    scene.append(el("path", { d: `M${sx(0)} ${sy(0)}L${sx(first[0] ?? 0).toFixed(1)} ${sy(first[1] ?? 0).toFixed(1)}${line.replace(/^M/, "L")}L${sx(last[0] ?? 0).toFixed(1)} ${sy(0)}Z`, fill: "rgba(21, 128, 61, 0.07)", stroke: "none" }));
    scene.append(el("path", { d: line, fill: "none", stroke: ENVELOPE, "stroke-width": 2, class: "act-envelope" }));
    if (data.safetyFactor > 1) {
      const derated = corners.map(([w = 0, e = 0], i) => `${i === 0 ? "M" : "L"}${sx(w).toFixed(1)} ${sy(e / data.safetyFactor).toFixed(1)}`).join("");
      scene.append(el("path", { d: derated, fill: "none", stroke: ENVELOPE, "stroke-width": 1.4, "stroke-dasharray": "6 4", class: "act-envelope-derated" }));
    }
    if (data.continuous !== null) {
      let end = last[0] ?? 0;
      for (let i = 0; i <= 200; i++) {
        const w = ((last[0] ?? 0) * i) / 200;
        if (envelopeAt(corners, w) < data.continuous) {
          end = w;
          break;
        }
      }
      scene.append(el("path", { d: `M${sx(0)} ${sy(data.continuous).toFixed(1)}H${sx(end).toFixed(1)}`, stroke: CONTINUOUS, "stroke-width": 1.6, "stroke-dasharray": "3 3", class: "act-continuous" }));
    }
  }

  // Operating points: one dot per occupied half-pixel.
  let drawn = 0;
  for (const s of data.series) {
    const seen = new Set<number>();
    const parts: string[] = [];
    const n = Math.min(s.speeds.length, s.efforts.length);
    for (let k = 0; k < n; k++) {
      const x = sx(s.speeds[k] ?? 0);
      const y = sy(s.efforts[k] ?? 0);
      const cell = Math.round(x * 2) * 4096 + Math.round(y * 2);
      if (seen.has(cell)) continue;
      seen.add(cell);
      parts.push(`M${x.toFixed(1)} ${y.toFixed(1)}h0`);
    }
    drawn += n;
    const path = el("path", { d: parts.join(""), stroke: s.color, "stroke-width": 3, "stroke-linecap": "round", opacity: 0.55, fill: "none", class: "act-points" });
    path.append(el("title", {}, `${s.label}: ${n} samples`));
    scene.append(path);
  }
  if (data.worst !== undefined) {
    const { speed, effort, fail, title } = data.worst;
    const ring = el("circle", { cx: sx(speed), cy: sy(effort), r: 6.5, fill: "none", stroke: fail ? "#b91c1c" : "#111827", "stroke-width": 2, class: "act-worst" });
    ring.append(el("title", {}, title));
    scene.append(ring);
  }
  svg.dataset.points = String(drawn);
  svg.dataset.envelope = String(corners.length);
  svg.append(el("rect", { x: M.left, y: M.top, width: PW, height: PH, class: "plot-frame" }));
}
