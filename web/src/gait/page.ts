// The Gait page: walk parameters (or a paper's preset) in, a gait plan out —
// computed by the WASM core in the worker, for one generator and optionally
// a second one on the same input — shown as plots against time, the x–y
// plane, a walking figure, diagnostics, downloads and a permalink. With
// `com_ik` in the request both plans carry joint trajectories: they are
// plotted against time, and the figure draws the main plan's robot by
// forward kinematics at every frame (`gait/fk.ts`).
import type { CoreClient } from "../core";
import { clamp } from "../shared/fields";
import { LatestRequest, type Run } from "../shared/latest";
import { byId, copyText, fileSafe, html, saveText } from "../shared/dom";
import { type ErrorBox, problemOf, warningItems } from "../shared/errors";
import { fixed, mm, ms, small } from "../shared/format";
import type { PlannedGait } from "./columns";
import { WalkFigure } from "./figure";
import { FkLegs } from "./fk";
import { GaitForm, type PlanRole } from "./form";
import { PLAN_DASH, phaseAt, QUANTITIES, type ShownPlan, type Soles } from "./plan";
import { PlanePlot } from "./plane";
import { Playback } from "../shared/playback";
import { TimePlots } from "./plots";
import { compareRequest, decodeInput, encodeInput, type GaitInput, PRESETS } from "./state";
import { stateParam } from "../shared/permalink";
import { generatorLabel, generatorSpec } from "./generators";
import type { DiagnosticsOut, GaitPlanRequest, Problem, RobotModel, RobotRef, SideName } from "../shared/schema";

/** Re-plan this long after the last keystroke (ms). */
const ERROR_SOURCE = "gait";
const FK_ERROR_SOURCE = "gait-fk";

function svgById(id: string): SVGSVGElement {
  return byId(id) as unknown as SVGSVGElement;
}

/** Legend names: the generators' short names, with A/B when both plans use the same one. */
function planNames(input: GaitInput): Record<PlanRole, string> {
  const main = input.request.generator?.type ?? "lipm";
  const compare = input.compare?.type;
  const short = (type: string): string => generatorSpec(type)?.short ?? type;
  if (compare === undefined || compare !== main) return { main: short(main), compare: compare === undefined ? "" : short(compare) };
  return { main: `${short(main)} (A)`, compare: `${short(compare)} (B)` };
}

export function solesOf(model: RobotModel): Soles {
  const outline = (side: "left" | "right"): number[][] => model.feet.find((foot) => foot.side === side)?.sole_polygon_m ?? [[0, 0]];
  return { left: outline("left"), right: outline("right") };
}

/** Each leg's joints, hip to ankle: the joints on the chain from the base link to the foot's link. */
function legJoints(model: RobotModel): Partial<Record<SideName, string[]>> {
  const parentJoint = new Map(model.joints.map((joint) => [joint.child_link, joint]));
  const legs: Partial<Record<SideName, string[]>> = {};
  for (const foot of model.feet) {
    const chain: string[] = [];
    let link = foot.link;
    for (let guard = 0; guard <= model.joints.length; guard++) {
      const joint = parentJoint.get(link);
      if (joint === undefined) break;
      chain.unshift(joint.name);
      link = joint.parent_link;
    }
    legs[foot.side] = chain;
  }
  return legs;
}

/** The largest value of a column and its index. */
function argMax(column: Float64Array): { value: number; index: number } {
  let index = 0;
  for (let i = 1; i < column.length; i++) if ((column[i] ?? -Infinity) > (column[index] ?? -Infinity)) index = i;
  return { value: column[index] ?? Number.NaN, index };
}

const IK_METHOD: Record<string, string> = { newton: "Newton", ccgd: "CCGD" };

export class GaitPage {
  private readonly section = byId<HTMLElement>("page-gait");
  private readonly form: GaitForm;
  private readonly plots: TimePlots;
  private readonly plane: PlanePlot;
  private readonly figure: WalkFigure;
  private readonly fk: FkLegs;
  private readonly models = new Map<string, RobotModel>();
  private plans: ShownPlan[] = [];
  private lastInput: GaitInput | undefined;
  /** The permalink parameter of the input last planned (or being planned). */
  private param: string | null = null;
  private started = false;
  private shownOnce = false;
  /** At most one planning in flight; the last input always wins. */
  private readonly scheduler = new LatestRequest((run) => this.run(run));
  private plansComputed = 0;
  private imported = 0;

  // Animation: the frame shown.
  private frame = 0;
  private hover: number | null = null;

  private readonly slider = byId<HTMLInputElement>("gait-time");
  private readonly playButton = byId<HTMLButtonElement>("gait-play");
  private readonly speed = byId<HTMLSelectElement>("gait-speed");
  private readonly playback = new Playback(this.playButton, {
    frame: () => this.frame,
    last: () => (this.plans[0]?.gait.plan.samples ?? 0) - 1,
    dt: () => this.dt(),
    speed: () => Number(this.speed.value),
    show: (k) => {
      this.frame = k;
      this.drawFrame();
    },
  });

  constructor(
    private readonly core: CoreClient,
    private readonly errors: ErrorBox,
  ) {
    this.form = new GaitForm(() => this.changed());
    this.plots = new TimePlots(byId("gait-time-plots"), {
      hover: (k) => {
        this.hover = k;
        this.plane.setTime(k ?? this.frame);
      },
      pick: (k) => this.setFrame(k, true),
    });
    this.plane = new PlanePlot(svgById("gait-plane"));
    this.figure = new WalkFigure(svgById("gait-side"), svgById("gait-top"));
    this.fk = new FkLegs(
      core,
      (k) => {
        if (k === this.frame) this.figure.draw(k);
      },
      (problem) => this.errors.show({ ...problem, detail: `The walking figure falls back to straight legs: ${problem.detail}` }, FK_ERROR_SOURCE),
    );
    this.figure.setLegSource(this.fk.source);

    const presets = byId("gait-presets");
    for (const preset of PRESETS) {
      const button = html("button", { className: "preset", text: preset.label, title: preset.title });
      button.type = "button";
      button.dataset.preset = preset.id;
      button.addEventListener("click", () => {
        this.form.writeMain(structuredClone(preset.request));
        this.changed(true);
      });
      presets.append(button);
    }
    byId("gait-run").addEventListener("click", () => this.scheduler.now());
    byId("gait-auto").addEventListener("change", () => this.changed());
    this.section.addEventListener("keydown", (event) => {
      if (event.key === "Enter" && event.target instanceof HTMLInputElement && event.target.type === "number") this.scheduler.now();
    });
    this.playButton.addEventListener("click", () => this.playback.toggle());
    this.speed.addEventListener("change", () => {
      if (this.playback.active) this.playback.play();
    });
    this.slider.addEventListener("input", () => this.setFrame(Number(this.slider.value), this.playback.active));
    byId("gait-copy-link").addEventListener("click", () => void this.copyLink());
  }

  /** Loads the robots; plans nothing until the page is shown. */
  async start(): Promise<void> {
    const list = await this.core.call("list_robots", null);
    for (const robot of list.robots) {
      this.form.addRobot({
        key: `preset:${robot.id}`,
        label: `${robot.id} — ${robot.description.split(",")[0] ?? robot.id}`,
        ref: { preset: robot.id },
        info: `${robot.description}. ${robot.dof} joints, ${fixed(robot.total_mass_kg, 2)} kg. Source: ${robot.source}.`,
      });
    }
    this.started = true;
  }

  /** Offers a model imported on the Robot page. */
  addModel(model: RobotModel, label: string): void {
    this.form.addRobot({
      key: `model:${++this.imported}`,
      label,
      ref: { model },
      info: `An imported model: ${model.joints.length} joints, ${model.links.length} links. Permalinks carry the whole model.`,
    });
  }

  /**
   * The router shows the page: restores the input of a `#/gait?s=…` link and
   * plans it; without one, plans the first preset the first time.
   */
  async show(hash: string): Promise<void> {
    if (!this.started) return;
    const param = stateParam(hash);
    if (param !== null && param !== this.param) {
      const decoded = await decodeInput(param);
      if ("error" in decoded) {
        this.errors.show({ title: "The link cannot be read", detail: `The link's state was ignored: ${decoded.error}.` }, ERROR_SOURCE);
      } else {
        this.form.write(decoded);
        this.param = param;
        this.shownOnce = true;
        this.scheduler.now();
        return;
      }
    }
    if (!this.shownOnce) {
      this.shownOnce = true;
      const first = PRESETS[0];
      if (first !== undefined) this.form.write({ request: structuredClone(first.request), compare: null });
      this.scheduler.now();
      return;
    }
    this.syncUrl();
  }

  /** The router hides the page: the animation stops. */
  hide(): void {
    this.playback.pause();
  }

  /** An input changed: re-plan soon if auto is on (or now, for a preset). */
  private changed(now = false): void {
    if (now) this.scheduler.now();
    else if (byId<HTMLInputElement>("gait-auto").checked) this.scheduler.soon();
    else {
      this.scheduler.cancel();
      this.status("Inputs changed: press Plan to re-plan.", "stale");
    }
  }

  private async run(run: Run): Promise<void> {
    const read = this.form.read();
    this.form.clearMarks();
    if ("problem" in read) {
      this.errors.show(read.problem, ERROR_SOURCE, (p) => this.form.locate(p, "main"));
      this.form.mark((read.problem.errors ?? []).map((e) => e.pointer), "main");
      this.status("Nothing planned: an input is not a number.", "failed");
      return;
    }
    const input = read.input;
    this.param = null; // A link opened while this one is encoded is restored, even the last one.
    this.param = await encodeInput(input);
    this.status(input.compare === null ? "Planning…" : "Planning both generators…", "busy");
    const requests: [PlanRole, GaitPlanRequest][] = [["main", input.request]];
    const other = compareRequest(input);
    if (other !== null) requests.push(["compare", other]);
    try {
      const [results, model] = await Promise.all([
        Promise.allSettled(requests.map(([, request]) => this.plan(request))),
        this.modelFor(input.request.robot).catch(() => undefined),
      ]);
      if (run.stale()) return; // A newer input is waiting: do not draw this one.
      const names = planNames(input);
      const shown: ShownPlan[] = [];
      let failure: { role: PlanRole; problem: Problem } | undefined;
      results.forEach((result, i) => {
        const [role, request] = requests[i] ?? ["main", input.request];
        if (result.status === "fulfilled") {
          shown.push({ role, name: names[role], request, gait: result.value.gait, roundTripS: result.value.roundTripS });
        } else if (failure === undefined) {
          failure = { role, problem: problemOf(result.reason) };
        }
      });
      this.plansComputed += shown.length;
      this.section.dataset.plans = String(this.plansComputed);
      const main = shown[0];
      const mainOk = main?.role === "main";
      if (mainOk && main !== undefined && model !== undefined) {
        // The figure's first frame by FK (and its height) before anything is drawn.
        this.errors.clear(FK_ERROR_SOURCE);
        const figureTop = await this.fk.setPlan(main, Math.min(this.frame, main.gait.plan.samples - 1));
        this.lastInput = input;
        this.render(shown, model, figureTop);
      }
      if (failure !== undefined) {
        const { role, problem } = failure;
        const which = role === "main" ? "" : `Comparison plan (${generatorLabel(input.compare?.type ?? "")}): `;
        this.errors.show({ ...problem, detail: which + problem.detail }, ERROR_SOURCE, (p) => this.form.locate(p, role));
        this.form.mark((problem.errors ?? []).map((e) => e.pointer), role);
        this.status(mainOk ? "The comparison plan failed: see the problem above." : "Planning failed: see the problem above; the plots show the last plan that succeeded.", "failed");
      } else {
        this.errors.clear(ERROR_SOURCE);
        this.status(this.summary(shown), "ready");
      }
      this.syncUrl();
    } catch (error) {
      this.errors.show(problemOf(error), ERROR_SOURCE);
      this.status("Planning failed.", "failed");
    }
  }

  private async plan(request: GaitPlanRequest): Promise<{ gait: PlannedGait; roundTripS: number }> {
    const t0 = performance.now();
    const gait = await this.core.call("gait_plan", request);
    return { gait, roundTripS: (performance.now() - t0) / 1000 };
  }

  private async modelFor(ref: RobotRef): Promise<RobotModel> {
    if ("model" in ref) return ref.model;
    let model = this.models.get(ref.preset);
    if (model === undefined) {
      model = await this.core.call("get_robot", ref.preset);
      this.models.set(ref.preset, model);
    }
    return model;
  }

  private summary(plans: readonly ShownPlan[]): string {
    return plans
      .map((p) => `${p.name}: ${p.gait.plan.samples.toLocaleString("en")} samples, solved in ${ms(p.gait.plan.diagnostics.solve_time_s)} ms (${ms(p.roundTripS, 0)} ms with the transfer)`)
      .join(" · ");
  }

  private status(text: string, state: "ready" | "busy" | "failed" | "stale"): void {
    const node = byId("gait-status");
    node.textContent = text;
    node.dataset.state = state;
  }

  private render(plans: ShownPlan[], model: RobotModel, figureTop: number | undefined): void {
    this.plans = plans;
    const main = plans[0];
    if (main === undefined) return;
    const soles: Soles = solesOf(model);
    this.plots.setPlans(plans, { legs: legJoints(model) });
    this.plane.setPlans(plans, soles);
    this.figure.setPlans(plans, soles, figureTop);
    this.section.dataset.series = String(this.plots.seriesCount("x"));
    this.section.dataset.jointSeries = String(this.plots.seriesCount("joints"));
    const last = main.gait.plan.samples - 1;
    this.slider.max = String(Math.max(last, 0));
    this.slider.disabled = last <= 0;
    this.playButton.disabled = last <= 0;
    this.setFrame(Math.min(this.frame, last), this.playback.active);
    this.renderReadouts(plans);
    this.renderDiagnostics(plans);
    this.renderExports(plans);
    this.renderLegend(plans);
  }

  // Animation

  private dt(): number {
    return this.plans[0]?.gait.plan.dt_s ?? 0;
  }

  private setFrame(k: number, keepPlaying: boolean): void {
    const main = this.plans[0];
    if (main === undefined) return;
    const last = main.gait.plan.samples - 1;
    this.frame = clamp(Math.round(k), 0, last);
    if (keepPlaying) this.playback.restart();
    this.drawFrame();
  }

  private drawFrame(): void {
    const main = this.plans[0];
    if (main === undefined) return;
    const k = this.frame;
    this.slider.value = String(k);
    this.figure.draw(k);
    this.plane.setTime(this.hover ?? k);
    const t = main.gait.trajectory.t_s[k] ?? 0;
    this.plots.setInstant(k, t);
    const phase = phaseAt(main.gait.plan.phases, k);
    const end = main.gait.trajectory.t_s[main.gait.plan.samples - 1] ?? 0;
    let what = "";
    if (phase !== undefined) {
      what = phase.support === "double" ? "double support" : `${phase.support} support`;
      if (phase.step != null) what += `, step ${phase.step + 1} of ${main.gait.plan.footsteps.length} (${main.gait.plan.footsteps[phase.step]?.side ?? ""} foot swings)`;
    }
    byId("gait-time-readout").textContent = `t = ${fixed(t, 3)} s of ${fixed(end, 3)} s · ${what}`;
  }

  // Readouts, diagnostics, exports

  private renderReadouts(plans: readonly ShownPlan[]): void {
    const main = plans[0];
    if (main === undefined) return;
    const p = main.gait.plan;
    const duration = (p.samples - 1) * p.dt_s;
    // From the midpoint of the initial soles to the midpoint of the final ones.
    const end = p.samples - 1;
    const t = main.gait.trajectory;
    const midX = ((t.left_foot[0]?.[end] ?? 0) + (t.right_foot[0]?.[end] ?? 0)) / 2;
    const midY = ((t.left_foot[1]?.[end] ?? 0) + (t.right_foot[1]?.[end] ?? 0)) / 2;
    const distance = Math.hypot(midX - (p.initial_left.x_m + p.initial_right.x_m) / 2, midY - (p.initial_left.y_m + p.initial_right.y_m) / 2);
    const perPlan = (label: string, value: (plan: ShownPlan) => string, cls = ""): HTMLElement =>
      html(
        "div",
        { className: `readout ${cls}`.trim() },
        html("span", { className: "readout-label", text: label }),
        ...plans.map((plan) =>
          html("output", { className: `plan-value plan-${plan.role}`, title: plan.name }, ...(plans.length > 1 ? [lineKey(plan.role)] : []), html("span", { text: value(plan) })),
        ),
      );
    const warnings = plans.reduce((n, plan) => n + plan.gait.plan.warnings.length, 0);
    byId("gait-readouts").replaceChildren(
      html(
        "div",
        { className: "readout" },
        html("span", { className: "readout-label", text: "Walk" }),
        html("output", { text: `${p.footsteps.length} steps · ${mm(distance, 0)} mm · ${fixed(duration, 2)} s` }),
        html("span", { className: "readout-sub", text: `${p.samples.toLocaleString("en")} samples at ${ms(p.dt_s, 1)} ms · ${p.robot}` }),
      ),
      perPlan("Max |ZMP error|", (plan) => `${small(plan.gait.plan.diagnostics.max_zmp_error_m * 1000, 2)} mm`, "readout-zmp-error"),
      perPlan("Worst ZMP margin", (plan) => `${fixed(plan.gait.plan.diagnostics.worst_zmp_margin_m * 1000, 2)} mm`),
      perPlan("ZMP outside", (plan) => `${fixed(plan.gait.plan.diagnostics.time_outside_s, 3)} s`),
      perPlan("Solve time", (plan) => `${ms(plan.gait.plan.diagnostics.solve_time_s)} ms`),
      html(
        "div",
        { className: `readout readout-warnings${warnings > 0 ? " has-warnings" : ""}` },
        html("span", { className: "readout-label", text: "Warnings" }),
        html("output", { text: warnings === 0 ? "none" : `${warnings} (see diagnostics)` }),
      ),
    );
  }

  private renderDiagnostics(plans: readonly ShownPlan[]): void {
    const head = html("tr", {}, html("th", { text: "Quantity" }), ...plans.map((plan) => html("th", { className: "num" }, lineKey(plan.role), ` ${plan.name}`)));
    type Row = [string, string, (plan: ShownPlan) => string, ((plan: ShownPlan) => boolean)?, string?];
    const d = (plan: ShownPlan) => plan.gait.plan.diagnostics;
    const ik = (plan: ShownPlan, text: (joints: NonNullable<ShownPlan["gait"]["joints"]>) => string): string => (plan.gait.joints === null ? "— (none)" : text(plan.gait.joints));
    const rows: Row[] = [
      ["Generator", "", (plan) => generatorLabel(plan.gait.plan.generator)],
      ["Max |implied − reference ZMP|", "mm", (plan) => `${small(d(plan).max_zmp_error_m * 1000, 3)} at ${fixed(d(plan).max_zmp_error_t_s, 3)} s`],
      ["Worst ZMP margin (< 0: outside)", "mm", (plan) => `${fixed(d(plan).worst_zmp_margin_m * 1000, 2)} at ${fixed(d(plan).worst_zmp_margin_t_s, 3)} s`, (plan) => d(plan).worst_zmp_margin_m < 0],
      ["Time the implied ZMP is outside", "s", (plan) => fixed(d(plan).time_outside_s, 3), (plan) => d(plan).time_outside_s > 0],
      ["Largest capture-point error at a step end", "mm", (plan) => small(Math.max(0, ...d(plan).capture_point_errors.map((e) => e.error_m)) * 1000, 3)],
      ["CoM speed at the start / end", "mm/s", (plan) => `${small(d(plan).com_speed_start_mps * 1000, 2)} / ${small(d(plan).com_speed_end_mps * 1000, 2)}`],
      ["Closed-form pieces", "", (plan) => (plan.gait.plan.segments == null ? "— (sampled)" : `${plan.gait.plan.segments.items.length}, ω = ${fixed(plan.gait.plan.segments.omega_per_s, 3)} 1/s`)],
      ["Extended-CP transfers", "", (plan) => (plan.gait.plan.transfers == null ? "—" : String(plan.gait.plan.transfers.length))],
      ["Iterative solver", "", (plan) => solverText(d(plan).solver)],
      ["CoM IK method", "", (plan) => ik(plan, (j) => ikMethodText(j.method, plan.request)), undefined, "ik-method"],
      [
        "CoM IK max |c − c*|",
        "mm",
        (plan) =>
          ik(plan, (j) => {
            const worst = argMax(j.com_residual_m);
            return `${small(j.max_residual_m * 1000, 3)} at ${fixed(plan.gait.trajectory.t_s[worst.index] ?? 0, 3)} s`;
          }),
        undefined,
        "ik-residual",
      ],
      ["CoM IK iterations per sample (mean, max)", "", (plan) => ik(plan, (j) => `${fixed(j.mean_iterations, 2)}, ${fixed(argMax(j.iterations).value, 0)}`), undefined, "ik-iterations"],
      ["Solve time in the core", "ms", (plan) => ms(d(plan).solve_time_s, 2)],
      ["Round trip (worker and transfer)", "ms", (plan) => ms(plan.roundTripS, 1)],
    ];
    const body = rows.map(([label, unit, value, bad, key]) => {
      const row = html(
        "tr",
        {},
        html("th", { className: "quantity" }, label, ...(unit === "" ? [] : [" ", html("span", { className: "unit-label", text: `[${unit}]` })])),
        ...plans.map((plan) => html("td", { className: `num${bad?.(plan) === true ? " bad" : ""}`, text: value(plan) })),
      );
      if (key !== undefined) row.dataset.row = key;
      return row;
    });
    const table = html("table", { className: "data-table diagnostics-table" }, html("thead", {}, head), html("tbody", {}, ...body));
    table.id = "gait-diagnostics-table";

    // Capture-point error at the end of each step.
    const main = plans[0];
    const steps = main?.gait.plan.diagnostics.capture_point_errors ?? [];
    const cpHead = html(
      "tr",
      {},
      html("th", { className: "num", text: "Step" }),
      html("th", { text: "Swing" }),
      html("th", { className: "num", text: "t [s]" }),
      ...plans.map((plan) => html("th", { className: "num" }, lineKey(plan.role), ` ${plan.name} [mm]`)),
    );
    const cpRows = steps.map((entry, i) =>
      html(
        "tr",
        {},
        html("td", { className: "num", text: String(entry.step + 1) }),
        html("td", { text: main?.gait.plan.footsteps[entry.step]?.side ?? "final" }),
        html("td", { className: "num", text: fixed(entry.t_s, 3) }),
        ...plans.map((plan) => {
          const error = plan.gait.plan.diagnostics.capture_point_errors[i];
          return html("td", { className: "num", text: error === undefined ? "—" : small(error.error_m * 1000, 3) });
        }),
      ),
    );
    const cpTable = html("table", { className: "data-table cp-table" }, html("thead", {}, cpHead), html("tbody", {}, ...cpRows));

    const warnings = plans.map((plan) =>
      html("div", { className: "plan-warnings" }, html("h4", {}, lineKey(plan.role), ` ${plan.name}`), html("ul", { className: "warnings" }, ...warningItems(plan.gait.plan.warnings, "no warnings"))),
    );

    byId("gait-diagnostics").replaceChildren(
      table,
      html("h4", { className: "sub-head", text: "Capture-point error at the end of each step" }),
      html("p", { className: "muted small", text: "|ξ − the next stance sole's centre| at the start of the next single support (the final midpoint for the last step)." }),
      html("div", { className: "table-scroll cp-scroll" }, cpTable),
      html("h4", { className: "sub-head", text: "Warnings" }),
      html("div", { className: "warnings-grid" }, ...warnings),
    );
  }

  private fileName(plan: ShownPlan, ext: string): string {
    const twin = this.plans.length > 1 && this.plans[0]?.gait.plan.generator === this.plans[1]?.gait.plan.generator && plan.role === "compare";
    return `gaitlab-gait-${fileSafe(plan.gait.plan.robot)}-${fileSafe(plan.gait.plan.generator)}${twin ? "-b" : ""}.${ext}`;
  }

  private renderExports(plans: readonly ShownPlan[]): void {
    const rows = plans.map((plan) => {
      const json = html("button", { text: "JSON", title: "The full response, as the core returned it" });
      const csv = html("button", { text: "CSV", title: "One row per sample, unit-suffixed columns (POST /v1/gait/plan/csv)" });
      const curl = html("button", { text: "Copy curl", title: `The equivalent POST /v1/gait/plan` });
      for (const button of [json, csv, curl]) {
        button.type = "button";
        button.dataset.plan = plan.role;
      }
      json.dataset.export = "json";
      csv.dataset.export = "csv";
      curl.dataset.export = "curl";
      json.addEventListener("click", () => this.exportStatus(`Saved ${saveText(plan.gait.json, this.fileName(plan, "json"), "application/json")}.`));
      csv.addEventListener("click", () => void this.downloadCsv(plan));
      curl.addEventListener("click", () => void this.copyCurl(plan));
      return html("div", { className: "export-row" }, html("span", { className: "export-name" }, lineKey(plan.role), ` ${plan.name}`), json, csv, curl);
    });
    byId("gait-export-rows").replaceChildren(...rows);
    byId("gait-curl-text").textContent = plans.map((plan) => `# ${plan.name}\n${this.curl(plan.request)}`).join("\n\n");
  }

  private renderLegend(plans: readonly ShownPlan[]): void {
    const items: HTMLElement[] = [];
    for (const q of ["com", "zmpRef", "zmp", "cp"] as const) {
      const style = QUANTITIES[q];
      items.push(html("span", { className: "key" }, swatch(style.color, []), style.label));
    }
    if (plans.length > 1) {
      for (const plan of plans) items.push(html("span", { className: "key" }, swatch("#4b5563", PLAN_DASH[plan.role]), plan.name));
    }
    items.push(
      html("span", { className: "key" }, html("span", { className: "band band-double" }), "double support"),
      html("span", { className: "key" }, html("span", { className: "band band-left" }), "left stance"),
      html("span", { className: "key" }, html("span", { className: "band band-right" }), "right stance"),
    );
    byId("gait-legend").replaceChildren(...items);
  }

  private async downloadCsv(plan: ShownPlan): Promise<void> {
    this.exportStatus("Writing the CSV…");
    try {
      const text = await this.core.call("gait_plan_csv", plan.request);
      this.exportStatus(`Saved ${saveText(text, this.fileName(plan, "csv"), "text/csv")}.`);
    } catch (error) {
      this.errors.show(problemOf(error), ERROR_SOURCE);
      this.exportStatus("The CSV export failed: see the problem above.");
    }
  }

  private curl(request: GaitPlanRequest): string {
    const body = JSON.stringify(request).replaceAll("'", "'\\''");
    return `curl -X POST ${location.protocol}//${location.host}/v1/gait/plan -H 'content-type: application/json' -d '${body}'`;
  }

  private async copyCurl(plan: ShownPlan): Promise<void> {
    if (await copyText(this.curl(plan.request))) {
      this.exportStatus(`Copied the curl command for ${plan.name} (post it to /v1/gait/plan/csv for the CSV).`);
    } else {
      byId<HTMLDetailsElement>("gait-curl-details").open = true;
      this.exportStatus("The clipboard is not available here: copy the command below.");
    }
  }

  private permalink(): string {
    return `${location.origin}${location.pathname}${location.search}#/gait?s=${this.param ?? ""}`;
  }

  /** Keeps the address bar (and the permalink box) on the input last planned. */
  private syncUrl(): void {
    if (this.param === null) return;
    byId<HTMLInputElement>("gait-permalink").value = this.permalink();
    byId<HTMLButtonElement>("gait-copy-link").disabled = false;
    if (location.hash.startsWith("#/gait")) history.replaceState(null, "", `#/gait?s=${this.param}`);
  }

  private async copyLink(): Promise<void> {
    const link = this.permalink();
    if (await copyText(link)) this.exportStatus("Copied the link: it restores every input and re-plans.");
    else {
      byId<HTMLInputElement>("gait-permalink").select();
      this.exportStatus("The clipboard is not available here: the link is selected in the box.");
    }
  }

  private exportStatus(text: string): void {
    byId("gait-export-status").textContent = text;
  }

  /** The input last planned successfully (for tests and future pages). */
  input(): GaitInput | undefined {
    return this.lastInput;
  }
}

/** An iterative solver's report in a line: name, status, iterations, residual. */
function solverText(solver: DiagnosticsOut["solver"]): string {
  if (solver == null) return "— (closed form)";
  return `${solver.name}: ${solver.status}, ${solver.iterations} it., residual ${small(solver.residual, 3)}`;
}

/** The CoM IK method with the settings the request gave (the core's defaults otherwise). */
function ikMethodText(method: string, request: GaitPlanRequest): string {
  const ik = request.com_ik;
  const parts: string[] = [];
  if (ik?.tolerance_m != null) parts.push(`tol. ${small(ik.tolerance_m * 1000, 3)} mm`);
  if (ik?.step_m != null) parts.push(`a = ${small(ik.step_m * 1000, 3)} mm`);
  if (ik?.max_iterations != null) parts.push(`≤ ${ik.max_iterations} it.`);
  const name = IK_METHOD[method] ?? method;
  return parts.length === 0 ? `${name} (defaults)` : `${name} (${parts.join(", ")})`;
}

/** A short line sample in a plan's dash style. */
function lineKey(role: PlanRole): SVGSVGElement {
  return swatch("#4b5563", PLAN_DASH[role]);
}

function swatch(color: string, dash: readonly number[]): SVGSVGElement {
  const svg = document.createElementNS("http://www.w3.org/2000/svg", "svg");
  svg.setAttribute("viewBox", "0 0 26 10");
  svg.setAttribute("class", "line-key");
  svg.setAttribute("aria-hidden", "true");
  const line = document.createElementNS("http://www.w3.org/2000/svg", "path");
  line.setAttribute("d", "M1 5H25");
  line.setAttribute("stroke", color);
  line.setAttribute("stroke-width", "2");
  line.setAttribute("stroke-dasharray", dash.join(" "));
  svg.append(line);
  return svg;
}
