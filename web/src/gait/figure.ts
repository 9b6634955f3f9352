// The walking figure: a side view (x–z, seen from the robot's right) over a
// top view (x–y), on one scale and one x window that follows the CoM, drawn
// at one sample of the plan: the CoM, the soles, the legs, the support
// polygon, and the ZMP and capture-point markers. The legs come from a
// `LegSource`: the robot's links by forward kinematics when the plan has
// CoM IK joints (`gait/fk.ts`), else straight lines from the CoM to the soles.
import { fixed } from "../shared/format";
import type { PlanRole } from "./form";
import { phaseAt, type Quantity, QUANTITIES, type ShownPlan, SIDE_COLOR, type Soles, soleAt } from "./plan";
import { footAt, placements } from "./plane";
import { Frame, clippedScene, drawGrid, niceStep, polygonPath, polyline } from "../shared/svg-frame";
import { marker } from "./markers";
import { comMarker, el } from "../shared/svg";
import type { SideName } from "../shared/schema";

export type Vec3 = [number, number, number];

/** One leg as drawn: world points (m) from the hip (or the CoM) down to the sole. */
export interface LegChain {
  side: SideName;
  points: Vec3[];
}

/** Which part of the robot a bone or a node belongs to. */
export type BodyPart = SideName | "centre";

/**
 * The robot at one sample by forward kinematics (world, m): each link drawn
 * from its parent's origin (zero-length ones left out), the foot links'
 * stems down to the soles, the soles' outlines, the joints and the base.
 */
export interface FkFigure {
  /** The sample this is the robot at. */
  sample: number;
  bones: { part: BodyPart; from: Vec3; to: Vec3 }[];
  soles: { side: SideName; outline: Vec3[] }[];
  /** Joint centres (link origins, coincident ones once) and the base origin. */
  nodes: { part: BodyPart; at: Vec3; base: boolean; name: string }[];
  com: Vec3;
  /** The highest point drawn, and the base's height (m): for the window's height. */
  top: number;
  baseZ: number;
}

/** What a `LegSource` gives the figure at a sample. */
export type LegView = { kind: "virtual"; legs: LegChain[] } | { kind: "fk"; figure: FkFigure };

/**
 * Where the figure's legs come from, at sample `k` of a plan. An FK source
 * may answer with the robot at a nearby sample while the exact one is on
 * its way (it then redraws); `virtualLegs` is the fallback for plans
 * without joints. Install one with `WalkFigure.setLegSource`.
 */
export type LegSource = (plan: ShownPlan, k: number) => LegView;

/** Each leg as the straight line from the CoM to its sole: the pendulum the generators plan with. */
export const virtualLegs: LegSource = (plan, k) => {
  const com = plan.gait.trajectory.com_m;
  const c: Vec3 = [com[0]?.[k] ?? 0, com[1]?.[k] ?? 0, com[2]?.[k] ?? 0];
  return {
    kind: "virtual",
    legs: (["left", "right"] as const).map((side) => {
      const [x, y, z] = footAt(plan, side, k);
      return { side, points: [c, [x, y, z]] };
    }),
  };
};

const PART_COLOR: Record<BodyPart, string> = { ...SIDE_COLOR, centre: "#374151" };

const PLOT_WIDTH = 560;
const MARGIN = { left: 50, right: 12, top: 10, bottom: 38 } as const;
/** Room around the walk (m). */
const PAD_M = 0.08;
/** How far below the ground the side view shows (m). */
const BELOW_GROUND_M = 0.06;
/** How much of the CoM's past path the top view shows (s). */
const TRAIL_S = 3;
/** Drawn thickness of a sole in the side view (SVG units). */
const SOLE_STROKE = 4.5;

interface Layout {
  k: number;
  spanH: number;
  /** The x range the window may travel over (m). */
  xMin: number;
  xMax: number;
  sideV0: number;
  sideSpanV: number;
  topSpanV: number;
  yMin: number;
  yMax: number;
  step: number;
}

export class WalkFigure {
  private plans: readonly ShownPlan[] = [];
  private soles: Soles | undefined;
  private layout: Layout | undefined;
  private legSource: LegSource = virtualLegs;
  private placed: ReturnType<typeof placements> = [];

  constructor(
    private readonly side: SVGSVGElement,
    private readonly top: SVGSVGElement,
  ) {}

  setLegSource(source: LegSource): void {
    this.legSource = source;
  }

  /**
   * Takes the plans to draw; `figureTop` (m), when the legs come from FK, is
   * the highest the robot reaches, so the side view shows all of it.
   */
  setPlans(plans: readonly ShownPlan[], soles: Soles, figureTop?: number): void {
    this.plans = plans;
    this.soles = soles;
    const main = plans[0];
    if (main === undefined) {
      this.layout = undefined;
      this.side.replaceChildren();
      this.top.replaceChildren();
      return;
    }
    let xMin = Infinity;
    let xMax = -Infinity;
    let yMin = Infinity;
    let yMax = -Infinity;
    this.placed = placements(main);
    for (const p of this.placed) {
      for (const [x, y] of soleAt(soles[p.side], p.x, p.y, p.yaw)) {
        xMin = Math.min(xMin, x);
        xMax = Math.max(xMax, x);
        yMin = Math.min(yMin, y);
        yMax = Math.max(yMax, y);
      }
    }
    let zMax = 0;
    for (const plan of plans) {
      for (const z of plan.gait.trajectory.com_m[2] ?? []) zMax = Math.max(zMax, z);
      for (const z of plan.gait.trajectory.left_foot[2] ?? []) zMax = Math.max(zMax, z);
    }
    // A window about 2.4 pendulum lengths wide: a step or two around the robot. With the
    // robot drawn by FK, as tall as the robot and a third wider than tall.
    const sideSpanV = Math.max(zMax, figureTop ?? 0) + 0.12 + BELOW_GROUND_M;
    const spanH =
      figureTop === undefined
        ? Math.min(Math.max(2.4 * zMax + 0.2, 0.9), Math.max(xMax - xMin + 2 * PAD_M, 0.9), 3)
        : Math.min(Math.max(1.3 * sideSpanV, 0.9), 3);
    const k = PLOT_WIDTH / spanH;
    const topSpanV = Math.min(Math.max(yMax - yMin + 2 * PAD_M, 0.3), spanH * 0.75);
    this.layout = {
      k,
      spanH,
      xMin: xMin - PAD_M,
      xMax: xMax + PAD_M,
      sideV0: -BELOW_GROUND_M,
      sideSpanV,
      topSpanV,
      yMin: yMin - PAD_M,
      yMax: yMax + PAD_M,
      step: niceStep(spanH, 8),
    };
  }

  /** Draws sample `k` of the main plan (the comparison at the same sample). */
  draw(k: number): void {
    const main = this.plans[0];
    const { layout, soles } = this;
    if (main === undefined || layout === undefined || soles === undefined) return;
    const com = main.gait.trajectory.com_m;
    const cx = com[0]?.[k] ?? 0;
    const cy = com[1]?.[k] ?? 0;
    const h0 = follow(cx, layout.spanH, layout.xMin, layout.xMax);
    const topV0 = follow(cy, layout.topSpanV, layout.yMin, layout.yMax);
    const sideFrame = new Frame(h0, layout.sideV0, layout.spanH, layout.sideSpanV, layout.k, MARGIN);
    const topFrame = new Frame(h0, topV0, layout.spanH, layout.topSpanV, layout.k, MARGIN);
    const view = this.legSource(main, k);
    this.drawSide(sideFrame, main, soles, k, layout.step, view);
    this.drawTop(topFrame, main, soles, k, layout.step, view);
  }

  private drawSide(frame: Frame, main: ShownPlan, soles: Soles, k: number, step: number, view: LegView): void {
    const svg = this.side;
    svg.replaceChildren();
    svg.setAttribute("viewBox", `0 0 ${frame.width.toFixed(0)} ${frame.height.toFixed(0)}`);
    drawGrid(svg, frame, { h: "x [mm] (forward →)", v: "z [mm]" }, step);
    const scene = clippedScene(svg, frame, "gait-side-clip");
    const gy = frame.sy(0);
    const left = frame.margin.left;
    const width = frame.plotWidth;
    scene.append(el("rect", { x: left, y: gy, width, height: Math.max(0, frame.margin.top + frame.plotHeight - gy), class: "ground-fill-plain" }));
    scene.append(el("line", { x1: left, y1: gy, x2: left + width, y2: gy, class: "ground" }));

    // Every foothold in the window, faint, on the ground line.
    for (const p of this.inWindow(this.placed, frame)) {
      const xs = soleAt(soles[p.side], p.x, p.y, p.yaw).map(([x]) => x);
      scene.append(el("line", { x1: frame.sx(Math.min(...xs)), y1: gy + 3, x2: frame.sx(Math.max(...xs)), y2: gy + 3, class: "foothold", stroke: SIDE_COLOR[p.side] }));
    }

    // Legs and soles: the left (far) side first.
    svg.dataset.sample = String(k);
    svg.dataset.legs = view.kind;
    if (view.kind === "fk") {
      svg.dataset.fkSample = String(view.figure.sample);
      this.drawFkSide(scene, frame, view.figure);
    } else {
      delete svg.dataset.fkSample;
      for (const side of ["left", "right"] as const) {
        const [x, y, z, yaw] = footAt(main, side, k);
        const swing = z > 1e-4;
        const leg = view.legs.find((l) => l.side === side);
        if (leg !== undefined) {
          const d = leg.points.map(([px, , pz], i) => `${i === 0 ? "M" : "L"}${frame.sx(px).toFixed(1)} ${frame.sy(pz).toFixed(1)}`).join("");
          scene.append(el("path", { d, class: `leg leg-${side}${swing ? " leg-swing" : ""}`, stroke: SIDE_COLOR[side] }));
        }
        const xs = soleAt(soles[side], x, y, yaw).map(([px]) => px);
        scene.append(
          el("line", {
            x1: frame.sx(Math.min(...xs)),
            y1: frame.sy(z) - SOLE_STROKE / 2,
            x2: frame.sx(Math.max(...xs)),
            y2: frame.sy(z) - SOLE_STROKE / 2,
            class: "sole-side",
            stroke: SIDE_COLOR[side],
            "stroke-width": SOLE_STROKE,
          }),
        );
      }
    }

    // The comparison's CoM as a ghost, then the main one with its plumb line.
    for (const plan of [...this.plans].reverse()) {
      const kk = Math.min(k, plan.gait.plan.samples - 1);
      const c = plan.gait.trajectory.com_m;
      const [sx, sy] = [frame.sx(c[0]?.[kk] ?? 0), frame.sy(c[2]?.[kk] ?? 0)];
      if (plan.role === "main") {
        scene.append(el("line", { x1: sx, y1: sy, x2: sx, y2: gy, class: "com-plumb" }));
        scene.append(comMarker(sx, sy, 7.5));
      } else {
        scene.append(marker("com", sx, sy, "compare"));
      }
      for (const q of ["zmpRef", "zmp", "cp"] as const) {
        const x = this.value(plan, q, 0, kk);
        scene.append(marker(q, frame.sx(x), gy, plan.role));
      }
    }
  }

  private drawTop(frame: Frame, main: ShownPlan, soles: Soles, k: number, step: number, view: LegView): void {
    const svg = this.top;
    svg.replaceChildren();
    svg.setAttribute("viewBox", `0 0 ${frame.width.toFixed(0)} ${frame.height.toFixed(0)}`);
    drawGrid(svg, frame, { h: "x [mm] (forward →)", v: "y [mm]" }, step);
    const scene = clippedScene(svg, frame, "gait-top-clip");

    for (const p of this.inWindow(this.placed, frame)) {
      const outline = soleAt(soles[p.side], p.x, p.y, p.yaw).map(([x, y]) => [frame.sx(x), frame.sy(y)] as const);
      scene.append(el("path", { d: polygonPath(outline), class: "footprint footprint-faint", stroke: SIDE_COLOR[p.side] }));
    }
    const phase = phaseAt(main.gait.plan.phases, k);
    if (phase !== undefined && phase.support_polygon_m.length > 0) {
      scene.append(el("path", { d: polygonPath(phase.support_polygon_m.map(([x = 0, y = 0]) => [frame.sx(x), frame.sy(y)] as const)), class: "support-polygon" }));
    }
    if (view.kind === "fk") {
      for (const sole of view.figure.soles) {
        const outline = sole.outline.map(([px, py]) => [frame.sx(px), frame.sy(py)] as const);
        const lifted = Math.min(...sole.outline.map(([, , pz]) => pz)) > 1e-4;
        scene.append(el("path", { d: polygonPath(outline), class: lifted ? "foot-now foot-swing" : "foot-now", stroke: SIDE_COLOR[sole.side] }));
      }
      const bones = el("g", { class: "fk-figure fk-figure-top" });
      for (const part of ["centre", "left", "right"] as const) {
        for (const bone of view.figure.bones) {
          if (bone.part !== part) continue;
          bones.append(
            el("line", { x1: frame.sx(bone.from[0]), y1: frame.sy(bone.from[1]), x2: frame.sx(bone.to[0]), y2: frame.sy(bone.to[1]), class: `leg-bone part-${part}`, stroke: PART_COLOR[part] }),
          );
        }
      }
      scene.append(bones);
    } else {
      for (const side of ["left", "right"] as const) {
        const [x, y, z, yaw] = footAt(main, side, k);
        const outline = soleAt(soles[side], x, y, yaw).map(([px, py]) => [frame.sx(px), frame.sy(py)] as const);
        scene.append(el("path", { d: polygonPath(outline), class: z > 1e-4 ? "foot-now foot-swing" : "foot-now", stroke: SIDE_COLOR[side] }));
      }
    }
    // The CoM's path over the last few seconds, faint.
    const [xs, ys] = main.gait.trajectory.com_m;
    if (xs !== undefined && ys !== undefined) {
      const from = Math.max(0, k - Math.round(TRAIL_S / main.gait.plan.dt_s));
      scene.append(el("path", { d: polyline(frame, xs.subarray(from, k + 1), ys.subarray(from, k + 1)), class: "com-trail", stroke: QUANTITIES.com.color }));
    }
    for (const plan of [...this.plans].reverse()) {
      const kk = Math.min(k, plan.gait.plan.samples - 1);
      for (const q of ["zmpRef", "zmp", "cp", "com"] as const) {
        scene.append(marker(q, frame.sx(this.value(plan, q, 0, kk)), frame.sy(this.value(plan, q, 1, kk)), plan.role as PlanRole));
      }
    }
    const t = main.gait.trajectory.t_s[k] ?? 0;
    scene.append(el("text", { x: frame.margin.left + 8, y: frame.margin.top + 15, class: "instant-label" }, `t = ${fixed(t, 3)} s`));
  }

  /** The robot by FK in the side view: far leg, centre, near leg; then the joints; the soles on top. */
  private drawFkSide(scene: SVGElement, frame: Frame, figure: FkFigure): void {
    const group = el("g", { class: "fk-figure" });
    for (const part of ["left", "centre", "right"] as const) {
      const layer = el("g", { class: `fk-part part-${part}` });
      for (const bone of figure.bones) {
        if (bone.part !== part) continue;
        const line = el("line", {
          x1: frame.sx(bone.from[0]),
          y1: frame.sy(bone.from[2]),
          x2: frame.sx(bone.to[0]),
          y2: frame.sy(bone.to[2]),
          class: `leg leg-bone part-${part}`,
          stroke: PART_COLOR[part],
        });
        line.dataset.side = part;
        layer.append(line);
      }
      for (const node of figure.nodes) {
        if (node.part !== part) continue;
        const [cx, cy] = [frame.sx(node.at[0]), frame.sy(node.at[2])];
        const mark = node.base
          ? el("rect", { x: cx - 4.5, y: cy - 4.5, width: 9, height: 9, class: "base-node" })
          : el("circle", { cx, cy, r: 3, class: "fk-joint", stroke: PART_COLOR[part] });
        mark.append(el("title", {}, node.name));
        layer.append(mark);
      }
      for (const sole of figure.soles) {
        if (sole.side !== part) continue;
        const outline = sole.outline.map(([px, , pz]) => [frame.sx(px), frame.sy(pz) - SOLE_STROKE / 2] as const);
        layer.prepend(el("path", { d: polygonPath(outline), class: "sole-side", stroke: SIDE_COLOR[sole.side], "stroke-width": SOLE_STROKE, fill: "none" }));
      }
      group.append(layer);
    }
    scene.append(group);
  }

  /** The placements near the window (a 1000-step walk draws only the few in view). */
  private inWindow<P extends { x: number }>(all: P[], frame: Frame): P[] {
    const reach = 0.5;
    return all.filter((p) => p.x > frame.h0 - reach && p.x < frame.h0 + frame.spanH + reach);
  }

  private value(plan: ShownPlan, q: Quantity, axis: number, k: number): number {
    const t = plan.gait.trajectory;
    const column = { com: t.com_m, zmpRef: t.zmp_reference_m, zmp: t.zmp_implied_m, cp: t.capture_point_m }[q][axis];
    return column?.[k] ?? 0;
  }
}

/** The lower edge of a window of `span` centred on `centre`, kept inside [lo, hi] when the range is wider than the window. */
function follow(centre: number, span: number, lo: number, hi: number): number {
  if (hi - lo <= span) return (lo + hi) / 2 - span / 2;
  return Math.min(Math.max(centre - span / 2, lo), hi - span);
}
