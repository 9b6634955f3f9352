// Front, side and top views of one forward-kinematics result, as inline SVG.
//
// Pure display code: every position comes from the core's response (m,
// world, REP 103: x forward, y left, z up); this file only projects, scales
// and draws. All three views share one scale (px per metre), fitted once to
// the robot at its zero configuration so the figure never rescales while a
// slider moves.
import { fixed } from "../shared/format";
import type { ForwardKinematicsResponse, SideName } from "../shared/schema";
import { comMarker, el } from "../shared/svg";

export type ViewKind = "front" | "side" | "top";

type Vec = readonly number[];

/** The world window every view shows: a cube of `span_m` around `center_m`. */
export interface Fit {
  center_m: [number, number, number];
  span_m: number;
}

/** Plot area (px, SVG user units) and the margins around it for the axes. */
const PLOT = 300;
const MARGIN = { left: 46, right: 14, top: 14, bottom: 44 } as const;
export const VIEW_WIDTH = MARGIN.left + PLOT + MARGIN.right;
export const VIEW_HEIGHT = MARGIN.top + PLOT + MARGIN.bottom;

/** Grid spacing and scale-bar length (m). */
const GRID_M = 0.1;
const SCALE_BAR_M = 0.1;

interface Projection {
  /** Screen-right coordinate of a world point (m). */
  h: (p: Vec) => number;
  /** Screen-up coordinate of a world point (m). */
  v: (p: Vec) => number;
  /** The world value a horizontal tick at `h` stands for. */
  hValue: (h: number) => number;
  /** Axis titles. */
  hTitle: string;
  vTitle: string;
  /** Words at the two ends of the horizontal axis. */
  hEnds: [string, string];
  /** Whether the view looks horizontally and so has a ground line. */
  ground: boolean;
}

const x = (p: Vec): number => p[0] ?? 0;
const y = (p: Vec): number => p[1] ?? 0;
const z = (p: Vec): number => p[2] ?? 0;

const PROJECTIONS: Record<ViewKind, Projection> = {
  // Looking at the robot's front (along −x): its left (+y) is on the viewer's right.
  front: {
    h: y,
    v: z,
    hValue: (h) => h,
    hTitle: "y [m]",
    vTitle: "z [m]",
    hEnds: ["← robot's right", "robot's left →"],
    ground: true,
  },
  // Looking at the robot's right side (along +y): forward (+x) to the right.
  side: {
    h: x,
    v: z,
    hValue: (h) => h,
    hTitle: "x [m]",
    vTitle: "z [m]",
    hEnds: ["← back", "forward →"],
    ground: true,
  },
  // Looking down (along −z): forward (+x) up, the robot's left (+y) on the left.
  top: {
    h: (p) => -y(p),
    v: x,
    hValue: (h) => -h,
    hTitle: "y [m]",
    vTitle: "x [m] (forward ↑)",
    hEnds: ["← robot's left", "robot's right →"],
    ground: false,
  },
};

/** Every point of a result worth keeping in view. */
function resultPoints(fk: ForwardKinematicsResponse): Vec[] {
  const points: Vec[] = [fk.com_m];
  for (const link of fk.links) points.push(link.pose.position_m, link.com_m);
  for (const frame of fk.frames) points.push(frame.pose.position_m);
  for (const foot of fk.feet) points.push(...foot.sole_polygon_m);
  return points;
}

/**
 * The window for a robot, from its zero-configuration result: the bounding
 * cube of the robot with room around it for limbs that swing out.
 */
export function fitTo(zero: ForwardKinematicsResponse): Fit {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (const p of resultPoints(zero)) {
    for (let i = 0; i < 3; i++) {
      const value = p[i] ?? 0;
      lo[i] = Math.min(lo[i] ?? value, value);
      hi[i] = Math.max(hi[i] ?? value, value);
    }
  }
  const extent = Math.max(...lo.map((l, i) => (hi[i] ?? l) - l), 0.2);
  const center = lo.map((l, i) => (l + (hi[i] ?? l)) / 2);
  return { center_m: [center[0] ?? 0, center[1] ?? 0, center[2] ?? 0], span_m: extent * 1.18 };
}

/** Which leg each link belongs to: the links on the chain from the base to a foot (the Gait page's figure uses it too). */
export function linkSides(fk: ForwardKinematicsResponse): Map<string, SideName> {
  const parentOf = new Map(fk.links.map((link) => [link.name, link.parent ?? null]));
  const frameLink = new Map(fk.frames.map((frame) => [frame.name, frame.link]));
  const sides = new Map<string, SideName>();
  for (const foot of fk.feet) {
    let link = frameLink.get(foot.frame) ?? null;
    while (link !== null && parentOf.get(link) != null) {
      sides.set(link, foot.side);
      link = parentOf.get(link) ?? null;
    }
  }
  return sides;
}

/** World (m) → screen (px) for one view. */
class Screen {
  readonly k: number;
  private readonly hc: number;
  private readonly vc: number;

  constructor(
    readonly proj: Projection,
    readonly fit: Fit,
  ) {
    this.k = PLOT / fit.span_m;
    this.hc = proj.h(fit.center_m);
    this.vc = proj.v(fit.center_m);
  }

  /** Screen x of a horizontal world coordinate (m). */
  sx(h: number): number {
    return MARGIN.left + PLOT / 2 + (h - this.hc) * this.k;
  }

  /** Screen y of a vertical world coordinate (m). */
  sy(v: number): number {
    return MARGIN.top + PLOT / 2 - (v - this.vc) * this.k;
  }

  point(p: Vec): [number, number] {
    return [this.sx(this.proj.h(p)), this.sy(this.proj.v(p))];
  }

  /** The world range of the horizontal and vertical axes (m). */
  hRange(): [number, number] {
    return [this.hc - this.fit.span_m / 2, this.hc + this.fit.span_m / 2];
  }

  vRange(): [number, number] {
    return [this.vc - this.fit.span_m / 2, this.vc + this.fit.span_m / 2];
  }
}

function pathOf(points: readonly (readonly [number, number])[], close: boolean): string {
  if (points.length === 0) return "";
  const body = points.map(([px, py], i) => `${i === 0 ? "M" : "L"}${px.toFixed(1)} ${py.toFixed(1)}`).join(" ");
  return close ? `${body} Z` : body;
}

/** Multiples of `step` inside `[lo, hi]`, as integer counts of `step`. */
function ticks(lo: number, hi: number, step: number): number[] {
  const out: number[] = [];
  for (let i = Math.ceil(lo / step - 1e-9); i * step <= hi + 1e-9; i++) out.push(i);
  return out;
}

function drawAxes(svg: SVGElement, screen: Screen, kind: ViewKind): void {
  const { proj } = screen;
  const left = MARGIN.left;
  const top = MARGIN.top;
  const right = MARGIN.left + PLOT;
  const bottom = MARGIN.top + PLOT;
  const grid = el("g", { class: "grid" });
  const labels = el("g", { class: "tick-labels" });
  const [h0, h1] = screen.hRange();
  for (const i of ticks(h0, h1, GRID_M)) {
    const px = screen.sx(i * GRID_M);
    grid.append(el("line", { x1: px, y1: top, x2: px, y2: bottom, class: i === 0 ? "grid-zero" : "" }));
    if (i % 2 === 0) {
      labels.append(el("text", { x: px, y: bottom + 13, "text-anchor": "middle" }, fixed(proj.hValue(i * GRID_M), 1)));
    }
  }
  const [v0, v1] = screen.vRange();
  for (const i of ticks(v0, v1, GRID_M)) {
    const py = screen.sy(i * GRID_M);
    grid.append(el("line", { x1: left, y1: py, x2: right, y2: py, class: i === 0 ? "grid-zero" : "" }));
    if (i % 2 === 0) {
      labels.append(el("text", { x: left - 5, y: py + 3.5, "text-anchor": "end" }, fixed(i * GRID_M, 1)));
    }
  }
  svg.append(el("rect", { x: left, y: top, width: PLOT, height: PLOT, class: "plot-bg" }), grid);
  svg.append(el("rect", { x: left, y: top, width: PLOT, height: PLOT, class: "plot-frame" }), labels);

  const axisTitles = el("g", { class: "axis-title" });
  axisTitles.append(el("text", { x: left + PLOT / 2, y: bottom + 28, "text-anchor": "middle" }, proj.hTitle));
  axisTitles.append(el("text", { x: left, y: bottom + 40, "text-anchor": "start", class: "axis-end" }, proj.hEnds[0]));
  axisTitles.append(el("text", { x: right, y: bottom + 40, "text-anchor": "end", class: "axis-end" }, proj.hEnds[1]));
  const vx = 12;
  const vy = top + PLOT / 2;
  axisTitles.append(
    el("text", { x: vx, y: vy, "text-anchor": "middle", transform: `rotate(-90 ${vx} ${vy})` }, proj.vTitle),
  );
  svg.append(axisTitles);
  svg.setAttribute("data-view", kind);
}

function drawScaleBar(group: SVGElement, screen: Screen): void {
  const length = SCALE_BAR_M * screen.k;
  const x1 = MARGIN.left + PLOT - 12 - length;
  const x2 = MARGIN.left + PLOT - 12;
  const yBar = MARGIN.top + 22;
  const bar = el("g", { class: "scale-bar" });
  bar.append(el("rect", { x: x1 - 8, y: yBar - 18, width: length + 16, height: 22, class: "scale-bar-bg" }));
  bar.append(el("path", { d: `M${x1} ${yBar - 4} V${yBar} H${x2} V${yBar - 4}` }));
  bar.append(el("text", { x: (x1 + x2) / 2, y: yBar - 7, "text-anchor": "middle" }, `${SCALE_BAR_M} m`));
  group.append(bar);
}

/** Draws one view of a result into its `<svg>`, replacing what was there. */
export function drawView(svg: SVGSVGElement, kind: ViewKind, fk: ForwardKinematicsResponse, fit: Fit): void {
  const proj = PROJECTIONS[kind];
  const screen = new Screen(proj, fit);
  svg.replaceChildren();
  svg.setAttribute("viewBox", `0 0 ${VIEW_WIDTH} ${VIEW_HEIGHT}`);
  drawAxes(svg, screen, kind);

  const clipId = `${kind}-view-clip`;
  const defs = el("defs");
  const clip = el("clipPath", { id: clipId });
  clip.append(el("rect", { x: MARGIN.left, y: MARGIN.top, width: PLOT, height: PLOT }));
  const hatchId = `${kind}-view-hatch`;
  const hatch = el("pattern", { id: hatchId, width: 8, height: 8, patternUnits: "userSpaceOnUse", patternTransform: "rotate(45)" });
  hatch.append(el("line", { x1: 0, y1: 0, x2: 0, y2: 8, class: "hatch-line" }));
  defs.append(clip, hatch);
  svg.append(defs);
  const scene = el("g", { "clip-path": `url(#${clipId})` });
  svg.append(scene);

  const soleZ = fk.feet.flatMap((foot) => foot.sole_polygon_m.map(z));
  const groundZ = soleZ.length > 0 ? Math.min(...soleZ) : Math.min(...fk.links.map((l) => z(l.pose.position_m)));
  const support = fk.support_polygon.vertices_m.map((v): Vec => [v[0] ?? 0, v[1] ?? 0, groundZ]);

  if (proj.ground) {
    const gy = screen.sy(groundZ);
    scene.append(
      el("rect", { x: MARGIN.left, y: gy, width: PLOT, height: Math.max(0, MARGIN.top + PLOT - gy), fill: `url(#${hatchId})`, class: "ground-fill" }),
    );
    scene.append(el("line", { x1: MARGIN.left, y1: gy, x2: MARGIN.left + PLOT, y2: gy, class: "ground" }));
    if (support.length > 0) {
      const hs = support.map(proj.h);
      scene.append(
        el("line", {
          x1: screen.sx(Math.min(...hs)),
          y1: gy,
          x2: screen.sx(Math.max(...hs)),
          y2: gy,
          class: "support-extent",
        }),
      );
    }
  } else if (support.length > 0) {
    scene.append(el("path", { d: pathOf(support.map((p) => screen.point(p)), true), class: "support-polygon" }));
  }

  // Soles, then the thin line from each foot link to its sole frame.
  const linkByName = new Map(fk.links.map((link) => [link.name, link]));
  const frameByName = new Map(fk.frames.map((frame) => [frame.name, frame]));
  for (const foot of fk.feet) {
    const outline = foot.sole_polygon_m.map((p) => screen.point(p));
    scene.append(el("path", { d: pathOf(outline, true), class: foot.in_contact ? `sole sole-${foot.side}` : `sole sole-${foot.side} sole-free` }));
    const footLink = linkByName.get(frameByName.get(foot.frame)?.link ?? "");
    if (footLink !== undefined) {
      const [x1, y1] = screen.point(footLink.pose.position_m);
      const [x2, y2] = screen.point(foot.sole.position_m);
      scene.append(el("line", { x1, y1, x2, y2, class: `sole-stem side-${foot.side}` }));
    }
  }

  // Bones, far side first: in the side view (seen from the right) the left leg is behind.
  const sides = linkSides(fk);
  type Bone = [[number, number], [number, number]];
  const bones: Record<SideName | "centre", Bone[]> = { left: [], right: [], centre: [] };
  for (const link of fk.links) {
    const parent = link.parent == null ? undefined : linkByName.get(link.parent);
    if (parent === undefined) continue;
    bones[sides.get(link.name) ?? "centre"].push([screen.point(parent.pose.position_m), screen.point(link.pose.position_m)]);
  }
  const order: (SideName | "centre")[] = kind === "side" ? ["left", "centre", "right"] : ["centre", "left", "right"];
  const figure = el("g", { class: kind === "top" ? "figure figure-faint" : "figure" });
  for (const side of order) {
    const d = bones[side].map(([[ax, ay], [bx, by]]) => `M${ax.toFixed(1)} ${ay.toFixed(1)} L${bx.toFixed(1)} ${by.toFixed(1)}`).join(" ");
    if (d !== "") figure.append(el("path", { d, class: `bones side-${side}` }));
  }
  const maxMass = Math.max(...fk.links.map((link) => link.mass_kg), 1e-9);
  for (const link of fk.links) {
    if (link.mass_kg <= 0) continue;
    const [cx, cy] = screen.point(link.com_m);
    const dot = el("circle", { cx, cy, r: 1.5 + 2.5 * Math.sqrt(link.mass_kg / maxMass), class: "link-com" });
    dot.append(el("title", {}, `${link.name}: ${fixed(link.mass_kg, 3)} kg`));
    figure.append(dot);
  }
  for (const link of fk.links) {
    const [cx, cy] = screen.point(link.pose.position_m);
    const side = sides.get(link.name) ?? "centre";
    const node =
      link.parent == null
        ? el("rect", { x: cx - 4.5, y: cy - 4.5, width: 9, height: 9, class: "base-node" })
        : el("circle", { cx, cy, r: 3, class: `joint side-${side}` });
    node.append(el("title", {}, link.name));
    figure.append(node);
  }
  scene.append(figure);

  // Centre of mass, with its plumb line to the ground.
  const [comX, comY] = screen.point(fk.com_m);
  if (proj.ground) {
    const gy = screen.sy(groundZ);
    scene.append(el("line", { x1: comX, y1: comY, x2: comX, y2: gy, class: "com-plumb" }));
    scene.append(el("path", { d: `M${comX - 5} ${gy + 6} L${comX} ${gy} L${comX + 5} ${gy + 6}`, class: "com-foot" }));
  }
  scene.append(comMarker(comX, comY));
  drawScaleBar(scene, screen);
}

/** Draws every view. */
export function drawViews(svgs: Record<ViewKind, SVGSVGElement>, fk: ForwardKinematicsResponse, fit: Fit): void {
  for (const kind of Object.keys(svgs) as ViewKind[]) drawView(svgs[kind], kind, fk, fit);
}
