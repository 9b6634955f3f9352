// The walking figure's legs by forward kinematics: for the sample shown, the
// CoM IK joint positions (`joints.q[k]`, by `joints.names`) and the base pose
// (`base_m[k]`, yaw `base_yaw_rad[k]`, level) go to the core's
// `forward_kinematics` in the worker, and the answer is drawn link by link.
//
// Smooth animation: at most one FK request is in flight; while it is, the
// figure shows the robot at the latest sample that came back (a frame
// behind at most), and when the answer is for the sample on screen the page
// redraws. Recent frames are kept (least recently used out), so scrubbing
// back and replaying cost no calls. A plan without joints, or a failed FK,
// falls back to `virtualLegs`.
import type { CoreClient } from "../core";
import { LatestRequest, type Run } from "../shared/latest";
import { problemOf, type ShownProblem } from "../shared/errors";
import { type BodyPart, type FkFigure, type LegSource, type Vec3, virtualLegs } from "./figure";
import type { ShownPlan } from "./plan";
import type { ForwardKinematicsRequest, ForwardKinematicsResponse } from "../shared/schema";
import { linkSides } from "../robot/views";

/** Frames kept: a whole Şanlıtürk & Kocabaş 2024 walk (1,561 samples) and then some. */
const CACHE_FRAMES = 2048;
/** Bones shorter than this are not drawn (coincident joint frames, m). */
const MIN_BONE_M = 1e-6;

const vec = (p: readonly number[]): Vec3 => [p[0] ?? 0, p[1] ?? 0, p[2] ?? 0];
const far = (a: Vec3, b: Vec3): boolean => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]) > MIN_BONE_M;

/** The FK request for sample `k` of a plan with joints. */
export function fkRequest(plan: ShownPlan, k: number): ForwardKinematicsRequest | null {
  const joints = plan.gait.joints;
  if (joints === null) return null;
  const joint_positions: Record<string, number> = {};
  joints.names.forEach((name, j) => {
    joint_positions[name] = joints.q[j]?.[k] ?? 0;
  });
  const [bx, by, bz] = joints.base_m;
  return {
    robot: plan.request.robot,
    joint_positions,
    base: { xyz_m: [bx?.[k] ?? 0, by?.[k] ?? 0, bz?.[k] ?? 0], rpy_rad: [0, 0, joints.base_yaw_rad[k] ?? 0] },
    com_jacobian: false,
  };
}

/** What the figure draws of one FK answer. */
export function fkFigure(fk: ForwardKinematicsResponse, sample: number): FkFigure {
  const sides = linkSides(fk);
  const links = new Map(fk.links.map((link) => [link.name, link]));
  const frameLink = new Map(fk.frames.map((frame) => [frame.name, frame.link]));
  const partOf = (name: string): BodyPart => sides.get(name) ?? "centre";
  const bones: FkFigure["bones"] = [];
  const nodes: FkFigure["nodes"] = [];
  const seen = new Set<string>();
  let baseZ = 0;
  for (const link of fk.links) {
    const at = vec(link.pose.position_m);
    const parent = link.parent == null ? undefined : links.get(link.parent);
    if (parent === undefined) {
      baseZ = at[2];
      nodes.push({ part: "centre", at, base: true, name: link.name });
      continue;
    }
    const from = vec(parent.pose.position_m);
    if (far(from, at)) bones.push({ part: partOf(link.name), from, to: at });
    const key = at.map((c) => c.toFixed(4)).join(",");
    if (!seen.has(key)) {
      seen.add(key);
      nodes.push({ part: partOf(link.name), at, base: false, name: link.name });
    }
  }
  const soles = fk.feet.map((foot) => {
    const footLink = links.get(frameLink.get(foot.frame) ?? "");
    const sole = vec(foot.sole.position_m);
    if (footLink !== undefined && far(vec(footLink.pose.position_m), sole)) bones.push({ part: foot.side, from: vec(footLink.pose.position_m), to: sole });
    return { side: foot.side, outline: foot.sole_polygon_m.map(vec) };
  });
  let top = -Infinity;
  for (const bone of bones) top = Math.max(top, bone.from[2], bone.to[2]);
  for (const node of nodes) top = Math.max(top, node.at[2]);
  return { sample, bones, soles, nodes, com: vec(fk.com_m), top: Number.isFinite(top) ? top : baseZ, baseZ };
}

export class FkLegs {
  private plan: ShownPlan | undefined;
  private readonly frames = new Map<number, FkFigure>();
  /** The latest frame that came back: shown while the exact one is on its way. */
  private latest: FkFigure | undefined;
  private wanted: number | null = null;
  /** One FK request in flight; reset with each plan, so answers for the old one are dropped. */
  private readonly fetches = new LatestRequest((run) => this.pump(run));
  private failed = false;

  constructor(
    private readonly core: CoreClient,
    /** A frame came back: the page redraws if sample `k` is the one on screen. */
    private readonly arrived: (k: number) => void,
    /** FK failed: the figure falls back to straight legs until the next plan. */
    private readonly failure: (problem: ShownProblem) => void,
  ) {}

  /**
   * Takes the main plan (the cache is emptied) and fetches sample `k`, so the
   * first drawing is already FK; resolves with the highest point the robot
   * reaches over the plan (m), or undefined without joints (or when FK fails).
   */
  async setPlan(plan: ShownPlan | undefined, k: number): Promise<number | undefined> {
    const current = this.fetches.reset();
    this.frames.clear();
    this.latest = undefined;
    this.wanted = null;
    this.failed = false;
    this.plan = plan;
    const joints = plan?.gait.joints;
    if (plan === undefined || joints == null) return undefined;
    try {
      const figure = await this.fetch(plan, k);
      if (!current()) return undefined;
      this.store(figure);
      // The figure's height above its base, on the highest base of the plan.
      let baseTop = -Infinity;
      for (const z of joints.base_m[2] ?? []) baseTop = Math.max(baseTop, z);
      return Number.isFinite(baseTop) ? baseTop + (figure.top - figure.baseZ) : figure.top;
    } catch (error) {
      if (current()) this.fail(error);
      return undefined;
    }
  }

  /** The figure's leg source. */
  readonly source: LegSource = (plan, k) => {
    if (plan !== this.plan || plan.gait.joints === null || this.failed) return virtualLegs(plan, k);
    const hit = this.frames.get(k);
    if (hit !== undefined) {
      this.frames.delete(k);
      this.frames.set(k, hit);
      return { kind: "fk", figure: hit };
    }
    this.wanted = k;
    this.fetches.now();
    return this.latest === undefined ? virtualLegs(plan, k) : { kind: "fk", figure: this.latest };
  };

  /** How many frames are cached (for tests). */
  get cached(): number {
    return this.frames.size;
  }

  /** Fetches the frame last wanted, unless it came back meanwhile. */
  private async pump(run: Run): Promise<void> {
    const plan = this.plan;
    const k = this.wanted;
    this.wanted = null;
    if (this.failed || plan === undefined || k === null || this.frames.has(k)) return;
    try {
      const figure = await this.fetch(plan, k);
      if (run.cancelled()) return;
      this.store(figure);
      this.arrived(k);
    } catch (error) {
      if (!run.cancelled()) this.fail(error);
    }
  }

  private async fetch(plan: ShownPlan, k: number): Promise<FkFigure> {
    const request = fkRequest(plan, k);
    if (request === null) throw new Error("the plan has no joints");
    return fkFigure(await this.core.call("forward_kinematics", request), k);
  }

  private store(figure: FkFigure): void {
    this.frames.set(figure.sample, figure);
    this.latest = figure;
    while (this.frames.size > CACHE_FRAMES) {
      const oldest = this.frames.keys().next();
      if (oldest.done === true) break;
      this.frames.delete(oldest.value);
    }
  }

  private fail(error: unknown): void {
    this.failed = true;
    this.failure(problemOf(error));
  }
}
