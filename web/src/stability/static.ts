// The Stability page's static slope check: a robot preset in a pose (hip,
// knee and ankle pitch of both legs; standing or crouched), standing on a
// slope φ (φ > 0 walks uphill), checked by `static_check` in the core: the
// CoG's projection along gravity, its margin to the support polygon, seed
// 000 eq 55's CoG shift, the tip-over and slip limits and the verdict. The
// side view draws the slope, the robot by forward kinematics (in the slope
// frame, moved to where the check puts it), the CoG, gravity's line and the
// support extent; a gauge under the slope slider marks the limits.
import type { CoreClient } from "../core";
import { LatestRequest, type Run } from "../shared/latest";
import { byId, html } from "../shared/dom";
import { type ErrorBox, problemOf, warningItems } from "../shared/errors";
import { deg, degToRad, fixed, mm, radToDeg, signed } from "../shared/format";
import { clamp, readNumber } from "../shared/fields";
import { Frame, clippedScene, drawGrid, niceStep, polygonPath } from "../shared/svg-frame";
import { comMarker, el } from "../shared/svg";
import { linkSides } from "../robot/views";
import type { FieldError, ForwardKinematicsResponse, RobotSummary, SideName, StaticRequest, StaticResponse } from "../shared/schema";

const SOURCE = "stability-static";
const SLOPE_RANGE_DEG = 30;

type PitchJoint = "hip" | "knee" | "ankle";
const PITCH: Record<PitchJoint, { label: string; pattern: RegExp }> = {
  hip: { label: "Hip pitch", pattern: /hip.*pitch/i },
  knee: { label: "Knee", pattern: /knee/i },
  ankle: { label: "Ankle pitch", pattern: /ankle.*pitch/i },
};

const BINDING: Record<string, string> = { tip_forward: "tips forward", tip_backward: "tips backward", slip: "slips" };

interface Pose {
  /** The joints each slider moves (both legs). */
  joints: Record<PitchJoint, string[]>;
  /** Slider range (°), from the left leg's joint limits. */
  range: Record<PitchJoint, [number, number]>;
  /** +1 when the knee bends with positive angles, −1 otherwise. */
  kneeSign: number;
}

function poseOf(robot: RobotSummary): Pose {
  const joints: Record<PitchJoint, string[]> = { hip: [], knee: [], ankle: [] };
  const range: Record<PitchJoint, [number, number]> = { hip: [-90, 90], knee: [-150, 150], ankle: [-60, 60] };
  const byName = new Map(robot.joints.map((j) => [j.name, j]));
  for (const leg of robot.legs) {
    for (const key of Object.keys(PITCH) as PitchJoint[]) {
      const name = leg.joints.find((n) => PITCH[key].pattern.test(n));
      if (name === undefined) continue;
      joints[key].push(name);
      const joint = byName.get(name);
      if (leg.side === "left" && joint !== undefined) range[key] = [joint.lower == null ? -180 : radToDeg(joint.lower), joint.upper == null ? 180 : radToDeg(joint.upper)];
    }
  }
  const [kneeLo, kneeHi] = range.knee;
  return { joints, range, kneeSign: kneeHi > -kneeLo ? 1 : -1 };
}

/** A slope-frame point (x along the slope, z normal to it) in the world's vertical plane (x horizontal, z up). */
function toWorld(x: number, z: number, phi: number): [number, number] {
  return [x * Math.cos(phi) - z * Math.sin(phi), x * Math.sin(phi) + z * Math.cos(phi)];
}

export class StaticSection {
  private readonly robotSelect = byId<HTMLSelectElement>("static-robot");
  private readonly slope = byId<HTMLInputElement>("static-slope");
  private readonly slopeNumber = byId<HTMLInputElement>("static-slope-number");
  private readonly mu = byId<HTMLInputElement>("static-mu");
  private readonly section = byId<HTMLElement>("stab-static");
  private readonly robots = new Map<string, RobotSummary>();
  private pose: Pose | undefined;
  private readonly angles: Record<PitchJoint, number> = { hip: 0, knee: 0, ankle: 0 };
  private sliders: Partial<Record<PitchJoint, { range: HTMLInputElement; number: HTMLInputElement }>> = {};
  private readonly scheduler = new LatestRequest((run) => this.run(run));
  private checks = 0;
  /** The side view's window, per robot (so the drawing never rescales while the slope moves). */
  private window: { robot: string; half: number; z0: number; z1: number } | undefined;
  private started = false;

  constructor(
    private readonly core: CoreClient,
    private readonly errors: ErrorBox,
  ) {
    this.robotSelect.addEventListener("change", () => this.selectRobot(this.robotSelect.value));
    byId("static-standing").addEventListener("click", () => this.setPose({ hip: 0, knee: 0, ankle: 0 }));
    byId("static-crouch").addEventListener("click", () => {
      const s = this.pose?.kneeSign ?? 1;
      this.setPose({ hip: -20 * s, knee: 40 * s, ankle: -20 * s });
    });
    for (const id of ["static-contact-left", "static-contact-right"]) byId(id).addEventListener("change", () => this.scheduler.now());
    this.mu.addEventListener("input", () => this.scheduler.now());
    this.mu.dataset.pointer = "/mu";
    this.slope.dataset.pointer = "/slope_rad";
    this.slope.min = String(-SLOPE_RANGE_DEG);
    this.slope.max = String(SLOPE_RANGE_DEG);
    this.slope.addEventListener("input", () => {
      this.slopeNumber.value = this.slope.value;
      this.scheduler.now();
    });
    this.slopeNumber.addEventListener("input", () => {
      const v = Number(this.slopeNumber.value);
      if (this.slopeNumber.value.trim() === "" || !Number.isFinite(v)) return;
      this.slope.value = String(v);
      this.scheduler.now();
    });
  }

  async start(): Promise<void> {
    const list = await this.core.call("list_robots", null);
    for (const robot of list.robots) {
      this.robots.set(robot.id, robot);
      this.robotSelect.append(new Option(`${robot.id} — ${robot.description.split(",")[0] ?? robot.id}`, robot.id));
    }
    this.robotSelect.disabled = false;
    const first = list.robots[0];
    if (first !== undefined) this.selectRobot(first.id, false);
  }

  /** The page is shown: checks the first pose the first time. */
  show(): void {
    if (this.started) return;
    this.started = true;
    this.scheduler.now();
  }

  private selectRobot(id: string, check = true): void {
    const robot = this.robots.get(id);
    if (robot === undefined) return;
    this.robotSelect.value = id;
    this.pose = poseOf(robot);
    this.window = undefined;
    byId("static-robot-info").textContent = `${robot.description}. ${fixed(robot.total_mass_kg, 2)} kg. The sliders move both legs' ${Object.values(this.pose.joints)
      .flat()
      .filter((n) => n.startsWith("l_") || !n.startsWith("r_"))
      .join(", ")} (and the right leg's twins) together.`;
    this.buildSliders(this.pose);
    if (check) this.scheduler.now();
  }

  private buildSliders(pose: Pose): void {
    const rows: HTMLElement[] = [];
    this.sliders = {};
    for (const key of Object.keys(PITCH) as PitchJoint[]) {
      const [lo, hi] = pose.range[key];
      const range = html("input");
      range.type = "range";
      range.min = String(Math.ceil(lo));
      range.max = String(Math.floor(hi));
      range.step = "0.5";
      range.value = "0";
      range.id = `static-${key}`;
      range.dataset.joint = key;
      range.setAttribute("aria-label", `${PITCH[key].label} [°]`);
      const number = html("input", { className: "joint-number" });
      number.type = "number";
      number.step = "0.5";
      number.value = "0";
      number.setAttribute("aria-label", `${PITCH[key].label} value [°]`);
      const label = html("label", { className: "joint-name", text: PITCH[key].label, title: pose.joints[key].join(", ") || "no such joint" });
      label.htmlFor = range.id;
      range.disabled = number.disabled = pose.joints[key].length === 0;
      range.addEventListener("input", () => {
        number.value = range.value;
        this.angles[key] = Number(range.value);
        this.scheduler.now();
      });
      number.addEventListener("input", () => {
        const v = Number(number.value);
        if (number.value.trim() === "" || !Number.isFinite(v)) return;
        range.value = String(v);
        this.angles[key] = Number(range.value);
        this.scheduler.now();
      });
      this.sliders[key] = { range, number };
      this.angles[key] = Number(range.value);
      rows.push(html("div", { className: "joint-row" }, label, range, html("span", { className: "joint-value" }, number, html("span", { className: "unit", text: "°" })), html("span", { className: "joint-limits", text: `limits ${fixed(lo, 1)} … ${fixed(hi, 1)} °` })));
    }
    byId("static-pose-sliders").replaceChildren(...rows);
  }

  private setPose(angles: Record<PitchJoint, number>): void {
    for (const key of Object.keys(angles) as PitchJoint[]) {
      const slider = this.sliders[key];
      if (slider === undefined) continue;
      slider.range.value = String(angles[key]);
      slider.number.value = slider.range.value;
      this.angles[key] = Number(slider.range.value);
    }
    this.scheduler.now();
  }

  private request(): { request: StaticRequest; joints: Record<string, number>; contact: SideName[] } | { problem: { title: string; detail: string; errors: FieldError[] } } {
    const robot = this.robotSelect.value;
    const joints: Record<string, number> = {};
    for (const key of Object.keys(PITCH) as PitchJoint[]) for (const name of this.pose?.joints[key] ?? []) joints[name] = degToRad(this.angles[key]);
    const contact: SideName[] = [];
    if (byId<HTMLInputElement>("static-contact-left").checked) contact.push("left");
    if (byId<HTMLInputElement>("static-contact-right").checked) contact.push("right");
    const problems: FieldError[] = [];
    const mu = readNumber(this.mu, "plain", problems);
    if (problems.length > 0) return { problem: { title: "An input is not a number", detail: "μ could not be read as a number; nothing was checked.", errors: problems } };
    const request: StaticRequest = { pose: { robot: { preset: robot }, joint_positions: joints, contact }, slope_rad: degToRad(Number(this.slope.value)) };
    if (mu !== undefined) request.mu = mu;
    return { request, joints, contact };
  }

  private locate(pointer: string): HTMLElement | null {
    if (pointer === "/mu") return this.mu;
    if (pointer === "/slope_rad") return this.slope;
    if (pointer.startsWith("/pose/contact")) return byId("static-contact-left");
    if (pointer.startsWith("/pose/robot")) return this.robotSelect;
    return null;
  }

  private async run(run: Run): Promise<void> {
    if (!this.started) return;
    const read = this.request();
    this.mu.closest(".field")?.classList.remove("invalid");
    if ("problem" in read) {
      this.mu.closest(".field")?.classList.add("invalid");
      this.errors.show(read.problem, SOURCE, (p) => this.locate(p));
      return;
    }
    const robot = this.robotSelect.value;
    try {
      const [result, fk] = await Promise.all([
        this.core.call("static_check", read.request),
        this.core.call("forward_kinematics", { robot: { preset: robot }, joint_positions: read.joints, contact: read.contact, com_jacobian: false }),
      ]);
      if (run.stale()) return;
      this.checks += 1;
      this.section.dataset.checks = String(this.checks);
      this.errors.clear(SOURCE);
      this.render(result, fk, read.request.slope_rad, robot);
    } catch (error) {
      if (run.stale()) return;
      this.errors.show(problemOf(error), SOURCE, (p) => this.locate(p));
      this.section.dataset.verdict = "";
      byId("static-verdict").textContent = "—";
    }
  }

  private render(r: StaticResponse, fk: ForwardKinematicsResponse, phi: number, robot: string): void {
    const verdict = r.stands ? "stands" : [r.tips_over ? "tips" : "", r.slips ? "slips" : ""].filter((s) => s !== "").join(" ");
    this.section.dataset.verdict = verdict;
    const words = r.stands ? "stands" : r.tips_over && r.slips ? "tips over and slips" : r.tips_over ? "tips over" : "slips";
    const node = byId("static-verdict");
    node.textContent = words;
    node.className = `verdict verdict-${r.stands ? "stands" : r.tips_over ? "tips" : "slips"}`;
    byId("static-verdict-sub").textContent = `at φ = ${signed(radToDeg(phi), 1)}° (${phi > 0 ? "uphill" : phi < 0 ? "downhill" : "level"})`;
    const limit = (l: StaticResponse["steepest_uphill"]): [string, string] => (l == null ? ["—", "no limit within ±90°"] : [`${signed(radToDeg(l.slope_rad), 1)}°`, BINDING[l.binding] ?? l.binding]);
    const [up, upWhy] = limit(r.steepest_uphill);
    const [down, downWhy] = limit(r.steepest_downhill);
    const [a = [], b = []] = r.nearest_edge_m;
    const h = r.cog_m[2] ?? 0;
    const set = (id: string, value: string, sub: string, bad = false): void => {
      byId(id).textContent = value;
      byId(`${id}-sub`).textContent = sub;
      byId(id).classList.toggle("bad", bad);
    };
    set("static-margin", `${mm(r.margin_m, 1)} mm`, `to the edge (${mm(a[0] ?? 0, 0)}, ${mm(a[1] ?? 0, 0)}) → (${mm(b[0] ?? 0, 0)}, ${mm(b[1] ?? 0, 0)}) mm`, r.margin_m < 0);
    set("static-shift", `${mm(r.cog_shift_m, 1)} mm`, `x_N = h tan φ, h = ${mm(h, 1)} mm`);
    set("static-up", up, upWhy);
    set("static-down", down, downWhy);
    set("static-slip", `±${deg(r.slip_limit_rad, 1)}°`, "atan μ");
    byId("static-warnings").replaceChildren(...warningItems(r.warnings, "no warnings"));
    this.drawGauge(r, phi);
    this.drawSide(r, fk, phi, robot);
    this.drawTop(r);
  }

  /** The slider's scale: where the pose stands (green), tips (red) or slips (amber), and the limits. */
  private drawGauge(r: StaticResponse, phi: number): void {
    const svg = byId("static-gauge") as unknown as SVGSVGElement;
    svg.replaceChildren();
    const width = 1000;
    const inset = 10; // The range input's thumb half-width, so the scale lines up with the track.
    const x = (d: number): number => inset + ((d + SLOPE_RANGE_DEG) / (2 * SLOPE_RANGE_DEG)) * (width - 2 * inset);
    const clampDeg = (d: number): number => clamp(d, -SLOPE_RANGE_DEG, SLOPE_RANGE_DEG);
    svg.setAttribute("viewBox", `0 0 ${width} 66`);
    const tipF = r.tip_forward_rad == null ? -Infinity : radToDeg(r.tip_forward_rad);
    const tipB = r.tip_backward_rad == null ? Infinity : radToDeg(r.tip_backward_rad);
    const slip = radToDeg(r.slip_limit_rad);
    // Two bands: tip-over above (where the projection leaves the polygon), slip below (|φ| > atan μ).
    const band = (y: number, bad: (d: number) => boolean, cls: string, what: string): void => {
      const cuts = [-SLOPE_RANGE_DEG, ...[tipF, tipB, -slip, slip].filter((d) => Math.abs(d) < SLOPE_RANGE_DEG), SLOPE_RANGE_DEG].sort((a, b) => a - b);
      for (let i = 0; i + 1 < cuts.length; i++) {
        const from = cuts[i] ?? 0;
        const to = cuts[i + 1] ?? 0;
        if (to - from < 1e-9) continue;
        const isBad = bad((from + to) / 2);
        const rect = el("rect", { x: x(from), y, width: x(to) - x(from), height: 6, class: `gauge-zone ${isBad ? cls : "zone-stands"}` });
        rect.append(el("title", {}, `${signed(from, 1)}° … ${signed(to, 1)}°: ${isBad ? what : `does not ${what === "tips over" ? "tip over" : "slip"}`}`));
        svg.append(rect);
      }
    };
    band(3, (d) => d < tipF || d > tipB, "zone-tips", "tips over");
    band(10, (d) => Math.abs(d) > slip, "zone-slips", "slips");
    for (let d = -SLOPE_RANGE_DEG; d <= SLOPE_RANGE_DEG; d += 5) {
      svg.append(el("line", { x1: x(d), y1: 16, x2: x(d), y2: d % 10 === 0 ? 22 : 19, class: "gauge-tick" }));
      if (d % 10 === 0) svg.append(el("text", { x: x(d), y: 32, "text-anchor": "middle", class: "gauge-label" }, `${signed(d, 0)}°`));
    }
    const mark = (d: number, label: string, cls: string, anchor: "start" | "end", y0: number, row: number): void => {
      if (!Number.isFinite(d) || Math.abs(d) > SLOPE_RANGE_DEG) return;
      svg.append(el("line", { x1: x(d), y1: y0, x2: x(d), y2: row - 10, class: `gauge-limit ${cls}` }));
      svg.append(el("text", { x: x(d) + (anchor === "start" ? 4 : -4), y: row, "text-anchor": anchor, class: `gauge-limit-label ${cls}` }, label));
    };
    mark(tipF, `tips forward ${signed(tipF, 1)}°`, "limit-tips", "end", 1, 48);
    mark(tipB, `tips backward ${signed(tipB, 1)}°`, "limit-tips", "start", 1, 48);
    mark(-slip, `slips ${signed(-slip, 1)}°`, "limit-slips", "start", 9, 62);
    mark(slip, `slips ${signed(slip, 1)}°`, "limit-slips", "end", 9, 62);
    const now = clampDeg(radToDeg(phi));
    svg.append(el("path", { d: `M${x(now)} 15l-5 -9h10z`, class: "gauge-now" }));
    svg.dataset.tipForwardDeg = Number.isFinite(tipF) ? tipF.toFixed(3) : "";
    svg.dataset.tipBackwardDeg = Number.isFinite(tipB) ? tipB.toFixed(3) : "";
    svg.dataset.slipDeg = slip.toFixed(3);
    const off = [Math.abs(slip) > SLOPE_RANGE_DEG ? `slip limit ±${fixed(slip, 1)}° (atan μ) is off the scale` : "", !Number.isFinite(tipF) || Math.abs(tipF) > SLOPE_RANGE_DEG ? "no forward tip-over within ±30°" : "", !Number.isFinite(tipB) || Math.abs(tipB) > SLOPE_RANGE_DEG ? "no backward tip-over within ±30°" : ""].filter((s) => s !== "");
    byId("static-gauge-note").textContent = off.length === 0 ? "" : `${off.join("; ")}.`;
  }

  /** The side view: the world's vertical plane, gravity straight down, the slope tilted by φ. */
  private drawSide(r: StaticResponse, fk: ForwardKinematicsResponse, phi: number, robot: string): void {
    const svg = byId("static-side") as unknown as SVGSVGElement;
    svg.replaceChildren();
    // FK puts the base at its default place; the check rests the lowest contact sole on the slope: move FK onto it.
    const [cx = 0, cy = 0, cz = 0] = r.cog_m;
    const [fx = 0, fy = 0, fz = 0] = fk.com_m;
    const shift = [cx - fx, cy - fy, cz - fz];
    const slopePoint = (p: readonly number[]): [number, number] => toWorld((p[0] ?? 0) + (shift[0] ?? 0), (p[2] ?? 0) + (shift[2] ?? 0), phi);
    if (this.window?.robot !== robot) {
      const top = Math.max(...fk.links.map((l) => (l.pose.position_m[2] ?? 0) + (shift[2] ?? 0)), cz, 0.3);
      this.window = { robot, half: top * 0.95, z0: -top * 0.45, z1: top * 1.12 };
    }
    const w = this.window;
    const width = 640;
    const margin = { left: 52, right: 14, top: 12, bottom: 40 };
    const k = (width - margin.left - margin.right) / (2 * w.half);
    const frame = new Frame(-w.half, w.z0, 2 * w.half, w.z1 - w.z0, k, margin);
    svg.setAttribute("viewBox", `0 0 ${width} ${frame.height.toFixed(0)}`);
    drawGrid(svg, frame, { h: "horizontal [mm] (forward →)", v: "vertical [mm]" }, niceStep(2 * w.half, 10));
    const scene = clippedScene(svg, frame, "static-side-clip");
    const P = ([x, z]: readonly [number, number]): [number, number] => [frame.sx(x), frame.sy(z)];

    // The slope: a line through the origin at φ, hatched below; the level for reference, and the angle.
    const far = 3 * w.half;
    const [l0, l1] = [P(toWorld(-far, 0, phi)), P(toWorld(far, 0, phi))];
    const defs = el("defs");
    const hatch = el("pattern", { id: "static-hatch", width: 8, height: 8, patternUnits: "userSpaceOnUse", patternTransform: "rotate(45)" });
    hatch.append(el("line", { x1: 0, y1: 0, x2: 0, y2: 8, class: "hatch-line" }));
    defs.append(hatch);
    svg.prepend(defs);
    scene.append(el("path", { d: `M${l0[0]} ${l0[1]}L${l1[0]} ${l1[1]}L${l1[0]} ${frame.height + 400}L${l0[0]} ${frame.height + 400}Z`, fill: "url(#static-hatch)", class: "ground-fill" }));
    scene.append(el("line", { x1: frame.sx(-far), y1: frame.sy(0), x2: frame.sx(far), y2: frame.sy(0), class: "level-line" }));
    scene.append(el("line", { x1: l0[0], y1: l0[1], x2: l1[0], y2: l1[1], class: "ground" }));
    const arc = 0.22 * w.half;
    if (Math.abs(phi) > 1e-4) {
      const [ax, ay] = P(toWorld(arc, 0, phi));
      scene.append(el("path", { d: `M${frame.sx(arc)} ${frame.sy(0)}A${arc * k} ${arc * k} 0 0 ${phi > 0 ? 0 : 1} ${ax} ${ay}`, class: "slope-arc" }));
    }
    const [tx, ty] = P(toWorld(arc + 0.02, 0, phi / 2));
    scene.append(el("text", { x: tx + 4, y: ty + (phi >= 0 ? -2 : 10), class: "slope-label" }, `φ = ${signed(radToDeg(phi), 1)}°`));

    // Support extent along the slope, its heel and toe edges.
    const xs = r.support_polygon_m.map((p) => p[0] ?? 0);
    if (xs.length > 0) {
      const heel = Math.min(...xs);
      const toe = Math.max(...xs);
      const [h0, h1] = [P(toWorld(heel, 0, phi)), P(toWorld(toe, 0, phi))];
      scene.append(el("line", { x1: h0[0], y1: h0[1], x2: h1[0], y2: h1[1], class: "support-extent" }));
      for (const [p, name] of [
        [h0, "heel edge"],
        [h1, "toe edge"],
      ] as const) {
        scene.append(el("path", { d: `M${p[0]} ${p[1]}l-4 8h8z`, class: "edge-mark" }));
        scene.append(el("text", { x: p[0], y: p[1] + 19, "text-anchor": "middle", class: "edge-label" }, name));
      }
    }

    // The robot, by forward kinematics: bones by leg, then the soles' side outlines.
    const linkByName = new Map(fk.links.map((l) => [l.name, l]));
    const sides = linkSides(fk);
    const bones: Record<string, string[]> = { left: [], right: [], centre: [] };
    for (const link of fk.links) {
      const parent = link.parent == null ? undefined : linkByName.get(link.parent);
      if (parent === undefined) continue;
      const [a, b] = [P(slopePoint(parent.pose.position_m)), P(slopePoint(link.pose.position_m))];
      bones[sides.get(link.name) ?? "centre"]?.push(`M${a[0].toFixed(1)} ${a[1].toFixed(1)}L${b[0].toFixed(1)} ${b[1].toFixed(1)}`);
    }
    const figure = el("g", { class: "figure static-figure" });
    for (const side of ["left", "centre", "right"]) {
      const d = bones[side]?.join("") ?? "";
      if (d !== "") figure.append(el("path", { d, class: `bones side-${side}` }));
    }
    for (const foot of fk.feet) {
      const outline = foot.sole_polygon_m.map((p) => P(slopePoint(p)));
      if (outline.length > 0) figure.append(el("path", { d: polygonPath(outline), class: `sole sole-${foot.side}${foot.in_contact ? "" : " sole-free"}` }));
    }
    for (const link of fk.links) {
      const [jx, jy] = P(slopePoint(link.pose.position_m));
      figure.append(link.parent == null ? el("rect", { x: jx - 4, y: jy - 4, width: 8, height: 8, class: "base-node" }) : el("circle", { cx: jx, cy: jy, r: 2.6, class: `joint side-${sides.get(link.name) ?? "centre"}` }));
    }
    scene.append(figure);

    // CoG, its line along gravity to the slope (the projection), and the slope normal (eq 55's shift between their feet).
    const cog = P(toWorld(cx, cz, phi));
    const projection = P(toWorld(r.projection_m[0] ?? 0, 0, phi));
    const normalFoot = P(toWorld(cx, 0, phi));
    scene.append(el("line", { x1: cog[0], y1: cog[1], x2: normalFoot[0], y2: normalFoot[1], class: "slope-normal" }));
    scene.append(el("line", { x1: cog[0], y1: cog[1], x2: projection[0], y2: projection[1], class: "com-plumb gravity-line" }));
    const inside = r.margin_m >= 0;
    scene.append(el("path", { d: `M${projection[0] - 6} ${projection[1] - 9}L${projection[0]} ${projection[1]}L${projection[0] + 6} ${projection[1] - 9}`, class: `projection-mark ${inside ? "inside" : "outside"}` }));
    if (Math.abs(r.cog_shift_m) * k > 6) {
      // The shift, as a dimension along the slope a little above it, between the feet of the normal and of gravity's line.
      const off = 0.07 * w.half;
      const [d0, d1] = [P(toWorld(cx, off, phi)), P(toWorld(r.projection_m[0] ?? 0, off, phi))];
      const tick = (p: [number, number]): string => `M${p[0]} ${p[1] - 4}V${p[1] + 4}`;
      scene.append(el("path", { d: `M${d0[0]} ${d0[1]}L${d1[0]} ${d1[1]}${tick(d0)}${tick(d1)}`, class: "shift-dimension" }));
      const left = d0[0] < d1[0] ? d0 : d1;
      scene.append(el("text", { x: left[0] - 6, y: left[1] + 4, "text-anchor": "end", class: "shift-label" }, `x_N = ${mm(r.cog_shift_m, 1)} mm`));
    }
    scene.append(comMarker(cog[0], cog[1], 7));
    // Gravity.
    const gx = frame.margin.left + frame.plotWidth - 26;
    const gy = frame.margin.top + 14;
    scene.append(el("path", { d: `M${gx} ${gy}V${gy + 34}M${gx - 5} ${gy + 26}L${gx} ${gy + 34}L${gx + 5} ${gy + 26}`, class: "gravity-arrow" }));
    scene.append(el("text", { x: gx - 8, y: gy + 20, "text-anchor": "end", class: "gravity-label" }, "g"));
    svg.dataset.phi = phi.toFixed(4);
  }

  /** The slope frame from above: the support polygon, the CoG's projection along gravity and the nearest edge. */
  private drawTop(r: StaticResponse): void {
    const svg = byId("static-top") as unknown as SVGSVGElement;
    svg.replaceChildren();
    const pts = [...r.support_polygon_m, r.projection_m, r.cog_m];
    const hs = pts.map((p) => p[0] ?? 0);
    const vs = pts.map((p) => p[1] ?? 0);
    const pad = 0.04;
    const hMin = Math.min(...hs) - pad;
    const hMax = Math.max(...hs) + pad;
    const vMin = Math.min(...vs) - pad;
    const vMax = Math.max(...vs) + pad;
    const margin = { left: 50, right: 12, top: 12, bottom: 40 };
    const size = 300;
    const k = Math.min(size / (hMax - hMin), size / (vMax - vMin));
    const frame = new Frame((hMin + hMax) / 2 - size / k / 2, (vMin + vMax) / 2 - size / k / 2, size / k, size / k, k, margin);
    svg.setAttribute("viewBox", `0 0 ${frame.width.toFixed(0)} ${frame.height.toFixed(0)}`);
    drawGrid(svg, frame, { h: "x along the slope [mm]", v: "y [mm]" }, niceStep(size / k, 6));
    const scene = clippedScene(svg, frame, "static-top-clip");
    const pt = ([x = 0, y = 0]: readonly number[]): readonly [number, number] => [frame.sx(x), frame.sy(y)];
    scene.append(el("path", { d: polygonPath(r.support_polygon_m.map(pt)), class: "support-polygon" }));
    const [a = [], b = []] = r.nearest_edge_m;
    const outside = r.margin_m < 0;
    scene.append(el("path", { d: `M${pt(a).join(" ")}L${pt(b).join(" ")}`, class: "worst-edge", stroke: outside ? "#dc2626" : "#15803d" }));
    const [gx, gy] = pt(r.cog_m);
    const [px, py] = pt(r.projection_m);
    scene.append(el("line", { x1: gx, y1: gy, x2: px, y2: py, class: "shift-dimension" }));
    scene.append(el("circle", { cx: gx, cy: gy, r: 3, class: "cog-normal" }));
    scene.append(el("circle", { cx: px, cy: py, r: 5, class: `projection-dot ${outside ? "outside" : "inside"}` }));
  }
}
