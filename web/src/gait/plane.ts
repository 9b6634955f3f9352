// The x–y plane seen from above (x forward to the right, y left up, one
// scale for both axes): every footprint, the CoM, ZMP and capture-point
// paths of each plan, and at the current instant the support polygon, the
// feet and the markers. Static layers are drawn once per plan; the instant
// layer is redrawn when the time changes.
import { fixed } from "../shared/format";
import type { PlanRole } from "./form";
import { phaseAt, type Quantity, type ShownPlan, SIDE_COLOR, type Soles, soleAt } from "./plan";
import { Frame, type Margins, clippedScene, drawGrid, niceStep, polygonPath, polyline } from "../shared/svg-frame";
import { curvePath, marker } from "./markers";
import { el } from "../shared/svg";
import type { SideName } from "../shared/schema";

const WIDTH = 1100;
const MARGIN = { left: 58, right: 16, top: 12, bottom: 40 } as const;
const MIN_PLOT_HEIGHT = 170;
const MAX_PLOT_HEIGHT = 440;
/** Room around the footprints and paths (m). */
const PAD_M = 0.04;

/** The pose of a sole at sample k: x, y, z (m), yaw (rad). */
export function footAt(plan: ShownPlan, side: SideName, k: number): [number, number, number, number] {
  const columns = side === "left" ? plan.gait.trajectory.left_foot : plan.gait.trajectory.right_foot;
  return [columns[0]?.[k] ?? 0, columns[1]?.[k] ?? 0, columns[2]?.[k] ?? 0, columns[3]?.[k] ?? 0];
}

/** Every placement of each sole over the walk: the initial ones, then each landing. */
export function placements(plan: ShownPlan): { side: SideName; x: number; y: number; yaw: number; step: number | null }[] {
  const { initial_left: l, initial_right: r, footsteps } = plan.gait.plan;
  return [
    { side: "left" as const, x: l.x_m, y: l.y_m, yaw: l.yaw_rad, step: null },
    { side: "right" as const, x: r.x_m, y: r.y_m, yaw: r.yaw_rad, step: null },
    ...footsteps.map((f, i) => ({ side: f.side, x: f.x_m, y: f.y_m, yaw: f.yaw_rad, step: i + 1 })),
  ];
}

const PATHS: { q: Quantity; key: "zmp_reference_m" | "zmp_implied_m" | "capture_point_m" | "com_m" }[] = [
  { q: "zmpRef", key: "zmp_reference_m" },
  { q: "zmp", key: "zmp_implied_m" },
  { q: "cp", key: "capture_point_m" },
  { q: "com", key: "com_m" },
];

/** The plane's axis titles: x forward to the right, y left up. */
export const PLANE_TITLES = { h: "x [mm] (forward →)", v: "y [mm] (left ↑)" } as const;

/**
 * An equal-scale frame `width` units wide around a world box (m): room for
 * the step numbers outside the soles (PAD_M, or 22 units at the scale it
 * gives), the plot height kept between `minHeight` and `maxHeight` units.
 */
export function fitPlane(
  box: { hMin: number; hMax: number; vMin: number; vMax: number },
  width: number,
  margin: Margins,
  minHeight: number,
  maxHeight: number,
): Frame {
  const { hMin, hMax, vMin, vMax } = box;
  const plotWidth = width - margin.left - margin.right;
  const pad = Math.max(PAD_M, (22 * (hMax - hMin + 2 * PAD_M)) / plotWidth);
  let spanH = hMax - hMin + 2 * pad;
  let spanV = vMax - vMin + 2 * pad;
  let k = plotWidth / spanH;
  if (spanV * k > maxHeight) {
    k = maxHeight / spanV;
    spanH = plotWidth / k;
  } else if (spanV * k < minHeight) {
    spanV = minHeight / k;
  }
  const h0 = (hMin + hMax) / 2 - spanH / 2;
  const v0 = (vMin + vMax) / 2 - spanV / 2;
  return new Frame(h0, v0, spanH, spanV, k, margin);
}

/** Every footprint of a plan, numbered by step (the initial ones unnumbered). */
export function footprints(frame: Frame, plan: ShownPlan, soles: Soles): SVGElement {
  const prints = el("g", { class: "footprints" });
  const labelled: [number, number][] = [];
  for (const p of placements(plan)) {
    const outline = soleAt(soles[p.side], p.x, p.y, p.yaw).map(([x, y]) => [frame.sx(x), frame.sy(y)] as const);
    prints.append(el("path", { d: polygonPath(outline), class: `footprint footprint-${p.side}`, stroke: SIDE_COLOR[p.side] }));
    if (p.step !== null) {
      // The step number just outside the sole, on the foot's outer side, clear of the paths.
      const world = soleAt(soles[p.side], p.x, p.y, p.yaw);
      const cx = world.reduce((sum, [x]) => sum + x, 0) / world.length;
      const cy = world.reduce((sum, [, y]) => sum + y, 0) / world.length;
      const out = p.side === "left" ? 1 : -1;
      const [nx, ny] = [-Math.sin(p.yaw) * out, Math.cos(p.yaw) * out];
      const reach = Math.max(...world.map(([x, y]) => (x - cx) * nx + (y - cy) * ny));
      const lx = frame.sx(cx) + nx * (reach * frame.k + 9);
      const ly = frame.sy(cy) - ny * (reach * frame.k + 9);
      // Long walks: skip numbers that would overlap one already written.
      if (labelled.every(([px, py]) => Math.abs(lx - px) >= 20 || Math.abs(ly - py) >= 12)) {
        labelled.push([lx, ly]);
        prints.append(el("text", { x: lx, y: ly + 3.5, "text-anchor": "middle", class: "footprint-label", style: `fill: ${SIDE_COLOR[p.side]}` }, String(p.step)));
      }
    }
  }
  return prints;
}

export class PlanePlot {
  private plans: readonly ShownPlan[] = [];
  private soles: Soles | undefined;
  private frame: Frame | undefined;
  private instant: SVGElement | undefined;

  constructor(private readonly svg: SVGSVGElement) {}

  setPlans(plans: readonly ShownPlan[], soles: Soles): void {
    this.plans = plans;
    this.soles = soles;
    const main = plans[0];
    this.svg.replaceChildren();
    if (main === undefined) return;

    // The window: footprints and every path, with equal scales.
    let hMin = Infinity;
    let hMax = -Infinity;
    let vMin = Infinity;
    let vMax = -Infinity;
    const grow = (x: number, y: number): void => {
      hMin = Math.min(hMin, x);
      hMax = Math.max(hMax, x);
      vMin = Math.min(vMin, y);
      vMax = Math.max(vMax, y);
    };
    for (const p of placements(main)) for (const [x, y] of soleAt(soles[p.side], p.x, p.y, p.yaw)) grow(x, y);
    for (const plan of plans) {
      for (const { key } of PATHS) {
        const [xs, ys] = plan.gait.trajectory[key];
        if (xs === undefined || ys === undefined) continue;
        for (let i = 0; i < xs.length; i += 7) grow(xs[i] ?? 0, ys[i] ?? 0);
      }
    }
    const frame = fitPlane({ hMin, hMax, vMin, vMax }, WIDTH, MARGIN, MIN_PLOT_HEIGHT, MAX_PLOT_HEIGHT);
    this.frame = frame;
    this.svg.setAttribute("viewBox", `0 0 ${WIDTH} ${frame.height.toFixed(0)}`);
    drawGrid(this.svg, frame, PLANE_TITLES, niceStep(Math.max(frame.spanH, frame.spanV), 14));
    const scene = clippedScene(this.svg, frame, "gait-plane-clip");
    scene.append(footprints(frame, main, soles));

    // Paths: comparison first, so the main plan's lines lie on top.
    const curves = el("g", { class: "curves" });
    for (const plan of [...plans].reverse()) {
      for (const { q, key } of PATHS) {
        const [xs, ys] = plan.gait.trajectory[key];
        if (xs === undefined || ys === undefined) continue;
        curves.append(curvePath(polyline(frame, xs, ys), q, plan.role));
      }
    }
    scene.append(curves);

    this.instant = el("g", { class: "instant" });
    scene.append(this.instant);
  }

  /** Draws the instant `k` (a sample of the main plan); null clears it. */
  setTime(k: number | null): void {
    const { frame, instant, soles } = this;
    const main = this.plans[0];
    if (frame === undefined || instant === undefined || soles === undefined || main === undefined) return;
    instant.replaceChildren();
    if (k === null) return;
    const phase = phaseAt(main.gait.plan.phases, k);
    if (phase !== undefined && phase.support_polygon_m.length > 0) {
      const polygon = phase.support_polygon_m.map(([x = 0, y = 0]) => [frame.sx(x), frame.sy(y)] as const);
      instant.append(el("path", { d: polygonPath(polygon), class: "support-polygon" }));
    }
    for (const side of ["left", "right"] as const) {
      const [x, y, z, yaw] = footAt(main, side, k);
      const outline = soleAt(soles[side], x, y, yaw).map(([px, py]) => [frame.sx(px), frame.sy(py)] as const);
      const lifted = z > 1e-4;
      instant.append(el("path", { d: polygonPath(outline), class: lifted ? "foot-now foot-swing" : "foot-now", stroke: SIDE_COLOR[side] }));
    }
    for (const plan of [...this.plans].reverse()) {
      const kk = Math.min(k, plan.gait.plan.samples - 1);
      for (const { q, key } of PATHS) {
        const [xs, ys] = plan.gait.trajectory[key];
        if (xs === undefined || ys === undefined) continue;
        instant.append(marker(q, frame.sx(xs[kk] ?? 0), frame.sy(ys[kk] ?? 0), plan.role as PlanRole));
      }
    }
    const t = main.gait.trajectory.t_s[k] ?? 0;
    instant.append(el("text", { x: MARGIN.left + 8, y: MARGIN.top + 16, class: "instant-label" }, `t = ${fixed(t, 3)} s`));
  }
}
