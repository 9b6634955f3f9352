// The parallelogram biped drawn in its sagittal plane (SVG): the gravity
// frame (x horizontal, z up, forward to the right), the slope as a tilted
// ground line. Points come in the ground frame (x along the slope, z its
// normal; the core's `joints_m`/`parts_m`) and are turned by the slope here,
// which is what the core's gravity frame is (Virgala et al. 2022 eqs 20–38); the
// total CoG comes in the gravity frame as the core gives it.
//
// The feet are rectangles of the sole length with a post up to the ankle
// pivot; each leg's two rocker levers run from the ankle to the top pivot
// (the parallelogram); the upper part (the linear actuator's body) stands
// on the top pivot; the linear actuator's rod runs from the top pivot to
// the base, a horizontal bar at point Z with the part H on it. Every
// part's CoG is a dot labelled with its symbol (CH_L, N_L, …), the total
// CoG the page's CoG marker with its plumb line to the ground, and the
// target x_T and the support interval are marked on the ground.
import { Frame, clippedScene, drawGrid, niceStep } from "../shared/svg-frame";
import { comMarker, el } from "../shared/svg";
import { fixed, signed, radToDeg } from "../shared/format";
import type { ParallelogramModel } from "../shared/schema";

/** A window of the gravity frame (m). */
export interface Window {
  h0: number;
  h1: number;
  v0: number;
  v1: number;
}

/** One pose to draw. */
export interface FigurePose {
  /** The seven joint points, ground frame (m), in `joint_names` order. */
  joints: readonly (readonly number[])[];
  /** The eight part CoGs, ground frame (m), in `part_names` order. */
  parts: readonly (readonly number[])[];
  /** The total CoG, gravity frame (m). */
  cog: readonly number[];
}

/** What is marked on the ground (all along the ground, ground frame, m). */
export interface FigureGround {
  slope: number;
  /** The height of the ground line (the support sole's plane) in the ground frame. */
  z: number;
  /** Where the CoG's vertical meets the ground line. */
  projection: number;
  /** The CoG target x_T, if any. */
  target?: number;
  /** The soles in contact: rear and front end. */
  support?: readonly [number, number];
  /** Feet off the ground (drawn dashed). */
  lifted?: { left: boolean; right: boolean };
}

/** Extra drawing: a CoG trail (gravity frame) and labels. */
export interface FigureOptions {
  labels?: boolean;
  trail?: readonly (readonly number[])[];
  clipId: string;
  width: number;
  /** The symbols of the parts, in `part_names` order (CH_L, N_L, …). */
  symbols: readonly string[];
}

const J = { leftSole: 0, leftAnkle: 1, leftTop: 2, base: 3, rightTop: 4, rightAnkle: 5, rightSole: 6 } as const;

/** A ground-frame point in the gravity frame: turned by the slope (counter-clockwise, x towards z). */
export function toGravity(x: number, z: number, slope: number): [number, number] {
  const c = Math.cos(slope);
  const s = Math.sin(slope);
  return [c * x - s * z, s * x + c * z];
}

/** The explorer's fixed window: wide enough for the legs' reach and the slopes the sliders give, from the model's lever length. */
export function modelWindow(model: ParallelogramModel): Window {
  const l = model.dimensions_m.l;
  return { h0: -2.4 * l, h1: 2.8 * l, v0: -0.95 * l, v1: 2.75 * l };
}

/** The window that holds every point of a set of poses (gravity frame) and the ground at 0, padded, widened to at least `aspect` (width / height). */
export function fitWindow(points: Iterable<readonly [number, number]>, pad: number, aspect = 1): Window {
  let h0 = Infinity;
  let h1 = -Infinity;
  let v0 = Infinity;
  let v1 = -Infinity;
  for (const [h, v] of points) {
    h0 = Math.min(h0, h);
    h1 = Math.max(h1, h);
    v0 = Math.min(v0, v);
    v1 = Math.max(v1, v);
  }
  if (!Number.isFinite(h0)) return { h0: -0.2, h1: 0.2, v0: -0.05, v1: 0.25 };
  const w: Window = { h0: h0 - pad, h1: h1 + pad, v0: Math.min(v0, 0) - pad, v1: v1 + pad };
  const extra = aspect * (w.v1 - w.v0) - (w.h1 - w.h0);
  if (extra > 0) {
    w.h0 -= extra / 2;
    w.h1 += extra / 2;
  }
  return w;
}

const point = (p: readonly number[] | undefined): [number, number] => [p?.[0] ?? 0, p?.[1] ?? 0];

/** A symbol like `CH_L` as SVG text with its subscript. */
function symbolText(symbol: string, x: number, y: number, anchor: "start" | "end" | "middle"): SVGElement {
  const [main = symbol, sub] = symbol.split("_");
  const text = el("text", { x, y, "text-anchor": anchor, class: "pg-part-label" });
  text.append(document.createTextNode(main));
  if (sub !== undefined) {
    const tspan = el("tspan", { dy: 3, class: "pg-sub" }, sub);
    text.append(tspan);
  }
  return text;
}

/**
 * Draws the robot into `svg` (cleared first) in `window`; returns the SVG
 * units per metre. `pose` null draws the ground only.
 */
export function drawParallelogram(svg: SVGSVGElement, window: Window, model: ParallelogramModel, pose: FigurePose | null, ground: FigureGround, opts: FigureOptions): number {
  svg.replaceChildren();
  const margin = { left: 50, right: 12, top: 12, bottom: 40 };
  const k = (opts.width - margin.left - margin.right) / (window.h1 - window.h0);
  const frame = new Frame(window.h0, window.v0, window.h1 - window.h0, window.v1 - window.v0, k, margin);
  svg.setAttribute("viewBox", `0 0 ${opts.width} ${frame.height.toFixed(0)}`);
  drawGrid(svg, frame, { h: "horizontal [mm] (forward →)", v: "vertical [mm]" }, niceStep(window.h1 - window.h0, 10));
  const scene = clippedScene(svg, frame, opts.clipId);
  const slope = ground.slope;
  const P = (x: number, z: number): [number, number] => {
    const [h, v] = toGravity(x, z, slope);
    return [frame.sx(h), frame.sy(v)];
  };
  const Pg = (h: number, v: number): [number, number] => [frame.sx(h), frame.sy(v)];
  const d = (pts: readonly [number, number][], close = false): string => pts.map(([x, y], i) => `${i === 0 ? "M" : "L"}${x.toFixed(1)} ${y.toFixed(1)}`).join("") + (close ? "Z" : "");

  // The ground: the support sole's plane, hatched below; the level for reference.
  const far = 4 * (window.h1 - window.h0);
  const g0 = P(-far, ground.z);
  const g1 = P(far, ground.z);
  const hatchId = `${opts.clipId}-hatch`;
  const defs = el("defs");
  const hatch = el("pattern", { id: hatchId, width: 8, height: 8, patternUnits: "userSpaceOnUse", patternTransform: "rotate(45)" });
  hatch.append(el("line", { x1: 0, y1: 0, x2: 0, y2: 8, class: "hatch-line" }));
  defs.append(hatch);
  svg.prepend(defs);
  scene.append(el("path", { d: `M${g0[0]} ${g0[1]}L${g1[0]} ${g1[1]}L${g1[0]} ${frame.height + 2000}L${g0[0]} ${frame.height + 2000}Z`, fill: `url(#${hatchId})`, class: "ground-fill" }));
  scene.append(el("line", { x1: frame.sx(window.h0), y1: frame.sy(0), x2: frame.sx(window.h1), y2: frame.sy(0), class: "level-line" }));
  scene.append(el("line", { x1: g0[0], y1: g0[1], x2: g1[0], y2: g1[1], class: "ground pg-ground" }));
  if (Math.abs(slope) > 1e-4) {
    const r = 0.22 * (window.h1 - window.h0);
    const [ax, ay] = P(r, 0);
    scene.append(el("path", { d: `M${frame.sx(r)} ${frame.sy(0)}A${r * k} ${r * k} 0 0 ${slope > 0 ? 0 : 1} ${ax} ${ay}`, class: "slope-arc" }));
    const [lx, ly] = Pg(...toGravity(r + 0.01, 0, slope / 2));
    scene.append(el("text", { x: lx + 4, y: ly + (slope >= 0 ? -2 : 10), class: "slope-label" }, `φ = ${signed(radToDeg(slope), 1)}°`));
  }
  if (ground.support !== undefined) {
    const [a, b] = ground.support;
    const [s0, s1] = [P(a, ground.z), P(b, ground.z)];
    scene.append(el("line", { x1: s0[0], y1: s0[1], x2: s1[0], y2: s1[1], class: "support-extent pg-support" }));
  }
  if (opts.trail !== undefined && opts.trail.length > 1) {
    scene.append(el("path", { d: d(opts.trail.map((p) => Pg(p[0] ?? 0, p[1] ?? 0))), class: "com-trail pg-trail", stroke: "#111827" }));
  }
  if (ground.target !== undefined) {
    const [tx, ty] = P(ground.target, ground.z);
    const mark = el("g", { class: "pg-target" });
    mark.append(el("path", { d: `M${tx} ${ty}l-6 11h12z` }));
    mark.append(el("text", { x: tx, y: ty + 23, "text-anchor": "middle" }, "x"));
    mark.lastChild?.appendChild(el("tspan", { dy: 3, class: "pg-sub" }, "T"));
    scene.append(mark);
  }
  svg.dataset.slopeDeg = fixed(radToDeg(slope), 3);
  if (pose === null) return k;

  const { n, h, l } = model.dimensions_m;
  const sole = model.sole_length_m;
  const plate = Math.max(0.15 * n, 0.006);
  const leverGap = Math.min(0.12 * l, 0.014);
  const figure = el("g", { class: "pg-figure" });
  const joints = pose.joints.map(point);
  const parts = pose.parts.map(point);
  const get = (i: number): [number, number] => joints[i] ?? [0, 0];

  const leg = (side: "left" | "right"): SVGElement => {
    const g = el("g", { class: `pg-leg pg-leg-${side}${ground.lifted?.[side] ? " pg-lifted" : ""}` });
    const [sx, sz] = get(side === "left" ? J.leftSole : J.rightSole);
    const [ax, az] = get(side === "left" ? J.leftAnkle : J.rightAnkle);
    const [tx, tz] = get(side === "left" ? J.leftTop : J.rightTop);
    const [bx, bz] = get(J.base);
    // The foot: a sole plate of the sole length, a post to the ankle pivot (h ahead, n up).
    g.append(el("path", { d: d([P(sx - sole / 2, sz), P(sx + sole / 2, sz), P(sx + sole / 2, sz + plate), P(sx - sole / 2, sz + plate)], true), class: "pg-foot" }));
    g.append(el("path", { d: d([P(sx + h, sz + plate), P(ax, az)]), class: "pg-post" }));
    // The two rocker levers of the parallelogram and the links that keep foot and top level.
    g.append(el("path", { d: d([P(ax - leverGap, az), P(tx - leverGap, tz)]), class: "pg-lever pg-lever-back" }));
    g.append(el("path", { d: d([P(ax, az), P(tx, tz)]), class: "pg-lever" }));
    g.append(el("path", { d: d([P(ax - leverGap, az), P(ax, az)]) + d([P(tx - leverGap, tz), P(tx, tz)]), class: "pg-link" }));
    // The upper part (the linear actuator's body) on the top pivot, reaching as far past its CoG again.
    const u = parts[side === "left" ? 2 : 5] ?? [tx, tz];
    const top = Math.max(tz + 2 * (u[1] - tz), tz + 0.02);
    const w = 0.006;
    g.append(el("path", { d: d([P(tx - w, tz), P(tx + w, tz), P(tx + w, top), P(tx - w, top)], true), class: "pg-upper" }));
    // The linear actuator's rod, from the top pivot to the base.
    g.append(el("path", { d: d([P(tx, tz), P(bx, bz)]), class: "pg-rod" }));
    for (const [x, z] of [
      [ax, az],
      [tx, tz],
    ] as const) {
      const [px, py] = P(x, z);
      g.append(el("circle", { cx: px, cy: py, r: 3, class: "pg-pivot" }));
    }
    return g;
  };
  figure.append(leg("left"));
  // The base: a horizontal bar at Z, the part H on it.
  const [bx, bz] = get(J.base);
  const barHalf = 0.35 * sole;
  const bar = 0.008;
  const hPart = parts[4] ?? [bx, bz];
  const hTop = Math.max(bz + 2 * (hPart[1] - bz), bz + bar + 0.01);
  figure.append(el("path", { d: d([P(bx - 0.5 * barHalf, bz), P(bx + 0.5 * barHalf, bz), P(bx + 0.5 * barHalf, hTop), P(bx - 0.5 * barHalf, hTop)], true), class: "pg-base-top" }));
  figure.append(el("path", { d: d([P(bx - barHalf, bz - bar / 2), P(bx + barHalf, bz - bar / 2), P(bx + barHalf, bz + bar / 2), P(bx - barHalf, bz + bar / 2)], true), class: "pg-base" }));
  figure.append(leg("right"));
  {
    const [px, py] = P(bx, bz);
    figure.append(el("rect", { x: px - 3.5, y: py - 3.5, width: 7, height: 7, class: "base-node" }));
  }

  // Part CoGs, labelled; left parts labelled to the left, right ones to the right, the base's above.
  const cogs = el("g", { class: "pg-cogs" });
  parts.forEach(([x, z], i) => {
    const [px, py] = P(x, z);
    const side = i < 3 ? "left" : i > 4 ? "right" : "centre";
    cogs.append(el("circle", { cx: px, cy: py, r: 2.6, class: `pg-part-cog side-${side}` }));
    if (opts.labels !== false) {
      const symbol = opts.symbols[i] ?? "";
      const dx = side === "left" ? -6 : 6;
      const anchor = side === "left" ? "end" : "start";
      // The levers' labels (N_L, N_P) sit above-left and below-right, clear of each other and of the base bar.
      const dy = side === "centre" ? (i === 3 ? 12 : -4) : i === 1 ? -6 : i === 6 ? 14 : 4;
      cogs.append(symbolText(symbol, px + (side === "centre" ? 7 : dx), py + dy, side === "centre" ? "start" : anchor));
    }
  });
  figure.append(cogs);
  scene.append(figure);

  // The total CoG, its vertical to the ground line (the projection).
  const [ch, cv] = point(pose.cog);
  const cog = Pg(ch, cv);
  const foot = P(ground.projection, ground.z);
  scene.append(el("line", { x1: cog[0], y1: cog[1], x2: foot[0], y2: foot[1], class: "com-plumb pg-plumb" }));
  const inside = ground.support === undefined || (ground.projection >= ground.support[0] && ground.projection <= ground.support[1]);
  scene.append(el("path", { d: `M${foot[0] - 6} ${foot[1] - 9}L${foot[0]} ${foot[1]}L${foot[0] + 6} ${foot[1] - 9}`, class: `projection-mark ${inside ? "inside" : "outside"}` }));
  scene.append(comMarker(cog[0], cog[1], 7));
  // Gravity.
  const gx = frame.margin.left + frame.plotWidth - 24;
  const gy = frame.margin.top + 12;
  scene.append(el("path", { d: `M${gx} ${gy}V${gy + 30}M${gx - 5} ${gy + 22}L${gx} ${gy + 30}L${gx + 5} ${gy + 22}`, class: "gravity-arrow" }));
  scene.append(el("text", { x: gx - 8, y: gy + 18, "text-anchor": "end", class: "gravity-label" }, "g"));
  return k;
}
