// The Actuators page (`#/actuators`, `#/actuators?s=<permalink state>`): a
// gait (a preset, or the Gait page's plan) sized joint by joint against
// actuator ratings by the core's `size_actuators` — the overall verdict,
// energy per step and per metre, cost of transport and the samples the feet
// cannot carry; the table of verdicts with each joint's drive and actuator
// pickers (`actuators/table.ts`, `actuators/joints.ts`); per joint the
// torque–speed plane and effort against time (`actuators/plots.ts`); the
// knee-drive curves (`actuators/knee.ts`) and the catalogue with its sources
// (`actuators/catalogue.ts`). The unit toggles change the display only: the
// request, the CSV and the JSON stay SI.
import { renderCatalogue } from "./catalogue";
import { Latest, LatestRequest, type Run } from "../shared/latest";
import { JointRows } from "./joints";
import { KneeCurves } from "./knee";
import { JointPlots } from "./plots";
import {
  type ActuatorsInput,
  DEFAULT_SAFETY_FACTOR,
  GAIT_SOURCE,
  LINK_SOURCE,
  SIZING_PRESETS,
  decodeActuators,
  encodeActuators,
  presetRequest,
  recommendOnly,
} from "./state";
import { JointTable, type Sized, tableCsv } from "./table";
import type { CoreClient } from "../core";
import { badge } from "../shared/verdict";
import { byId, copyText, html, saveText } from "../shared/dom";
import { type ErrorBox, type ShownProblem, problemOf } from "../shared/errors";
import { DEFAULT_EFFORT_UNITS, type EffortUnits, fixed, sig4 } from "../shared/format";
import { numberField, readNumber } from "../shared/fields";
import type { GaitInput } from "../gait/state";
import { stateParam } from "../shared/permalink";
import type { ActuatorSpec, FieldError, GaitPlanRequest, RobotRef, SizingRequest } from "../shared/schema";
import { Models, planSummary } from "../stability/plan";

const SOURCE = "actuators";

type Problems = FieldError[];

export class ActuatorsPage {
  private readonly section = byId<HTMLElement>("page-actuators");
  private readonly source = byId<HTMLSelectElement>("act-source");
  private readonly torqueUnit = byId<HTMLSelectElement>("act-torque-unit");
  private readonly speedUnit = byId<HTMLSelectElement>("act-speed-unit");
  private readonly safety: HTMLInputElement;
  private readonly supply: HTMLInputElement;
  private readonly models: Models;
  private catalogue: ActuatorSpec[] = [];
  private rows: JointRows | undefined;
  private table: JointTable | undefined;
  private readonly plots = new JointPlots(byId("act-plots"), byId<HTMLSelectElement>("act-plot-filter"), byId<HTMLSelectElement>("act-plane-fit"));
  private knee: KneeCurves | undefined;
  /** The plan of the source shown (a preset's, the Gait page's, a link's). */
  private plan: GaitPlanRequest | undefined;
  private sized: Sized | undefined;
  private param: string | null = null;
  /** The permalink's encoding after a unit toggle (asynchronous): the newest wins. */
  private readonly linking = new Latest();
  private started = false;
  private shownOnce = false;
  private readonly scheduler = new LatestRequest((run) => this.run(run));
  private runs = 0;
  /** The sources' loading: a newer source wins over one still loading. */
  private readonly loading = new Latest();

  constructor(
    private readonly core: CoreClient,
    private readonly errors: ErrorBox,
    /** The Gait page's input last planned, if any. */
    private readonly gaitInput: () => GaitInput | undefined,
  ) {
    this.models = new Models(core);
    for (const preset of SIZING_PRESETS) {
      const option = new Option(preset.label, preset.id);
      option.title = preset.title;
      this.source.append(option);
    }
    this.source.append(new Option("The Gait page's plan", GAIT_SOURCE));
    const link = new Option("The linked request", LINK_SOURCE);
    link.hidden = true;
    this.source.append(link);
    const sf = numberField({ label: "Safety factor S", unit: "plain", step: 0.1, placeholder: String(DEFAULT_SAFETY_FACTOR), title: "Multiplies every effort demand (≥ 1); a check passes when its margin, available / demand, is at least 1." }, "/safety_factor");
    const supply = numberField({ label: "Supply voltage", unit: "plain", step: 0.1, placeholder: "each's strongest", title: "Picks each actuator's rating at this voltage (V); empty: each actuator's strongest rating." }, "/supply_v");
    this.safety = sf.input;
    this.supply = supply.input;
    this.safety.id = "act-safety";
    this.supply.id = "act-supply";
    byId("act-sizing-fields").replaceChildren(sf.field, supply.field);

    this.source.addEventListener("change", () => void this.useSource(this.source.value));
    for (const input of [this.safety, this.supply]) input.addEventListener("input", () => this.changed());
    for (const select of [this.torqueUnit, this.speedUnit]) select.addEventListener("change", () => this.unitsChanged());
    byId("act-run").addEventListener("click", () => this.scheduler.now());
    byId("act-auto").addEventListener("change", () => this.changed());
    for (const id of ["act-plot-filter", "act-plane-fit"]) byId<HTMLSelectElement>(id).addEventListener("change", () => this.drawPlots());
    byId("act-download-csv").addEventListener("click", () => this.downloadCsv());
    byId("act-download-json").addEventListener("click", () => this.downloadJson());
    byId("act-copy-link").addEventListener("click", () => void this.copyLink());
    for (const button of this.section.querySelectorAll<HTMLButtonElement>("[data-scroll]")) {
      button.addEventListener("click", () => {
        const target = byId(button.dataset.scroll ?? "");
        if (target instanceof HTMLDetailsElement) target.open = true;
        target.scrollIntoView({ block: "start", behavior: "smooth" });
      });
    }
    byId("act-plots-legend").replaceChildren(
      legendKey("M1 5H25", "#15803d", "", 2),
      " envelope (peak; the box of a joint drive, the line of a servo) ",
      legendKey("M1 5H25", "#15803d", "6 4", 1.4),
      " envelope ÷ S ",
      legendKey("M1 5H25", "#b45309", "3 3", 1.6),
      " continuous rating, where published ",
      legendKey("M13 5h0", "#1d4ed8", "", 5, "round"),
      " operating points (a second motor in orange) ",
      legendKey("M13 5m-4 0a4 4 0 1 0 8 0a4 4 0 1 0 -8 0", "#b91c1c", "", 1.6),
      " the torque–speed check's worst sample · in time: ",
      legendKey("M1 5H25", "#6b7280", "6 4", 1.4),
      " ± RMS ",
      legendKey("M1 5H25", "#b91c1c", "3 3", 1.4),
      " ± peak rating ÷ S ",
      legendKey("M13 0V10", "#111827", "4 3", 1.4),
      " the tightest check's worst instant",
    );
  }

  /** Loads the catalogue; the first sizing waits for the page to be shown. */
  async start(): Promise<void> {
    const list = await this.core.call("list_actuators", null);
    this.catalogue = list.actuators;
    this.table = new JointTable(byId<HTMLTableElement>("act-table").tBodies[0] as HTMLTableSectionElement, {
      use: (group, id) => group.pick(id),
      jump: (group) => this.plots.show(group.joints),
    });
    this.rows = new JointRows(
      this.catalogue,
      this.units(),
      () => this.changed(),
      () => this.renderTable(),
      (group) => this.table?.reveal(group),
    );
    this.knee = new KneeCurves(this.core, this.errors, this.units());
    renderCatalogue(byId<HTMLTableElement>("act-catalogue-table").tBodies[0] as HTMLTableSectionElement, this.catalogue, this.units());
    this.started = true;
  }

  /**
   * The router shows the page: restores a `#/actuators?s=…` link and sizes
   * it; without one, sizes the first preset the first time.
   */
  async show(hash: string): Promise<void> {
    if (!this.started) return;
    const gait = this.gaitInput();
    const option = [...this.source.options].find((o) => o.value === GAIT_SOURCE);
    if (option !== undefined) {
      option.disabled = gait === undefined;
      option.textContent = gait === undefined ? "The Gait page's plan (plan one there first)" : `The Gait page's plan (${planSummary(gait.request)})`;
    }
    const param = stateParam(hash);
    if (param !== null && param !== this.param) {
      const decoded = await decodeActuators(param);
      if ("error" in decoded) {
        this.errors.show({ title: "The link cannot be read", detail: `The link's state was ignored: ${decoded.error}.` }, SOURCE);
      } else {
        this.shownOnce = true;
        this.param = param;
        void this.restore(decoded);
        return;
      }
    }
    if (!this.shownOnce) {
      this.shownOnce = true;
      void this.useSource(SIZING_PRESETS[0]?.id ?? "");
      return;
    }
    this.syncUrl();
  }

  private units(): EffortUnits {
    return {
      torque: this.torqueUnit.value === "kgcm" ? "kgcm" : DEFAULT_EFFORT_UNITS.torque,
      speed: this.speedUnit.value === "rpm" ? "rpm" : DEFAULT_EFFORT_UNITS.speed,
    };
  }

  /** The robot's movable joints, from the core's model. */
  private async jointsOf(ref: RobotRef): Promise<{ name: string; type: "revolute" | "prismatic" }[]> {
    const model = await this.models.get(ref);
    return model.joints.map((j) => ({ name: j.name, type: j.type }));
  }

  /** Switches to a plan source: its plan, and its robot's joints with the source's actuators. */
  private async useSource(id: string): Promise<void> {
    const current = this.loading.next();
    this.source.value = id;
    let plan: GaitPlanRequest | undefined;
    let info = "";
    const preset = SIZING_PRESETS.find((p) => p.id === id);
    if (preset !== undefined) {
      plan = structuredClone(preset.plan);
      info = preset.title;
    } else if (id === GAIT_SOURCE) {
      const input = this.gaitInput();
      plan = input === undefined ? undefined : structuredClone(input.request);
      info = "The main plan last made on the Gait page (its robot, walk, generator and CoM IK). A FORREST or ITU Biped plan gets that preset's actuators; any other robot starts with none (recommendations only).";
    }
    byId("act-source-info").textContent = info;
    if (plan === undefined) {
      this.errors.show({ title: "No plan to size", detail: "The Gait page has not planned a walk yet: plan one there, or pick a preset." }, SOURCE, (p) => this.locate(p));
      return;
    }
    try {
      const joints = await this.jointsOf(plan.robot);
      if (!current()) return;
      const robot = "preset" in plan.robot ? plan.robot.preset : undefined;
      const like = preset ?? SIZING_PRESETS.find((p) => "preset" in p.plan.robot && p.plan.robot.preset === robot);
      const request = like === undefined ? { plan, joints: recommendOnly(joints.map((j) => j.name)), safety_factor: DEFAULT_SAFETY_FACTOR } : { ...presetRequest(like, joints.map((j) => j.name)), plan };
      this.plan = plan;
      this.safety.value = String(request.safety_factor ?? DEFAULT_SAFETY_FACTOR);
      this.supply.value = "";
      this.rows?.set(joints, request.joints ?? []);
      this.sized = undefined;
      this.renderTable();
      this.scheduler.now();
    } catch (error) {
      this.errors.show(problemOf(error), SOURCE, (p) => this.locate(p));
      this.status("The robot could not be loaded: see the problem above.", "failed");
    }
  }

  /** Restores a permalink's input. */
  private async restore(input: ActuatorsInput): Promise<void> {
    const current = this.loading.next();
    const plan = input.request.plan ?? undefined;
    if (plan == null) {
      this.errors.show({ title: "The link cannot be read", detail: "The link's request has no plan: this page sizes gait plans." }, SOURCE);
      return;
    }
    if (this.torqueUnit.value !== input.units.torque || this.speedUnit.value !== input.units.speed) {
      this.torqueUnit.value = input.units.torque;
      this.speedUnit.value = input.units.speed;
      this.unitsChanged();
    }
    const known = SIZING_PRESETS.some((p) => p.id === input.source);
    this.source.value = known ? input.source : LINK_SOURCE;
    byId("act-source-info").textContent = known ? (SIZING_PRESETS.find((p) => p.id === input.source)?.title ?? "") : `The plan a link carried: ${planSummary(plan)}.`;
    try {
      const joints = await this.jointsOf(plan.robot);
      if (!current()) return;
      this.plan = plan;
      this.safety.value = input.request.safety_factor == null ? "" : String(input.request.safety_factor);
      this.supply.value = input.request.supply_v == null ? "" : String(input.request.supply_v);
      const groups = (input.request.joints ?? []).length > 0 ? (input.request.joints ?? []) : recommendOnly(joints.map((j) => j.name));
      this.rows?.set(joints, groups);
      this.rows?.setUnits(this.units());
      this.sized = undefined;
      this.renderTable();
      this.scheduler.now();
    } catch (error) {
      this.errors.show(problemOf(error), SOURCE, (p) => this.locate(p));
    }
  }

  /** The request to send; problems the page can see itself (numbers that are not numbers) come back instead. */
  private request(): { request: SizingRequest } | { problem: ShownProblem } {
    if (this.plan === undefined || this.rows === undefined) return { problem: { title: "Nothing to size yet", detail: "The robot is still loading." } };
    const problems: Problems = [];
    const safety = readNumber(this.safety, "plain", problems);
    const supply = readNumber(this.supply, "plain", problems);
    const joints = this.rows.read(problems);
    if (problems.length > 0) return { problem: { title: "An input is not a number", detail: "Fix the fields below; nothing was sized.", errors: problems } };
    const request: SizingRequest = { plan: this.plan, joints };
    if (safety !== undefined) request.safety_factor = safety;
    if (supply !== undefined) request.supply_v = supply;
    return { request };
  }

  private locate(pointer: string): HTMLElement | null {
    if (pointer.startsWith("/safety_factor")) return this.safety;
    if (pointer.startsWith("/supply_v")) return this.supply;
    if (pointer.startsWith("/joints")) return this.rows?.locate(pointer) ?? null;
    if (pointer.startsWith("/plan")) return this.source;
    return null;
  }

  private changed(): void {
    if (byId<HTMLInputElement>("act-auto").checked) this.scheduler.soon();
    else {
      this.scheduler.cancel();
      this.status("Inputs changed: press Size to re-size.", "stale");
    }
  }

  /** At most one sizing in flight; the last input always wins. */
  private async run(run: Run): Promise<void> {
    const read = this.request();
    for (const marked of this.section.querySelectorAll("[aria-invalid]")) marked.removeAttribute("aria-invalid");
    if ("problem" in read) {
      this.errors.show(read.problem, SOURCE, (p) => this.locate(p));
      for (const e of read.problem.errors ?? []) this.locate(e.pointer)?.setAttribute("aria-invalid", "true");
      this.status("Nothing sized: see the problem above.", "failed");
      return;
    }
    const { request } = read;
    this.section.classList.add("act-busy");
    this.status(`Sizing ${request.joints?.length ?? 0} joint groups…`, "busy");
    const t0 = performance.now();
    try {
      const response = await this.core.call("size_actuators", request);
      const elapsed = performance.now() - t0;
      if (run.stale()) return; // A newer input is waiting: do not draw this one.
      const param = await encodeActuators({ source: this.source.value, request, units: this.units() });
      if (run.stale()) return;
      this.sized = { request, response };
      this.runs += 1;
      this.section.dataset.runs = String(this.runs);
      this.section.dataset.verdict = response.verdict;
      this.section.dataset.sizingMs = fixed(elapsed, 0);
      this.errors.clear(SOURCE);
      this.linking.next();
      this.param = param;
      this.renderTable();
      this.renderReadouts(elapsed);
      this.drawPlots();
      this.syncUrl();
      for (const id of ["act-download-csv", "act-download-json", "act-copy-link"]) byId<HTMLButtonElement>(id).disabled = false;
      this.status(`Sized ${response.joints.length} joint groups over ${response.samples.toLocaleString("en")} samples (plan, CoM IK, inverse dynamics and checks) in ${fixed(elapsed, 0)} ms.`, "ready");
    } catch (error) {
      if (run.stale()) return;
      const problem = problemOf(error);
      this.errors.show(problem, SOURCE, (p) => this.locate(p));
      for (const e of problem.errors ?? []) this.locate(e.pointer)?.setAttribute("aria-invalid", "true");
      this.status("Nothing sized: see the problem above.", "failed");
    } finally {
      this.section.classList.remove("act-busy");
    }
  }

  private unitsChanged(): void {
    const units = this.units();
    this.rows?.setUnits(units);
    this.knee?.setUnits(units);
    renderCatalogue(byId<HTMLTableElement>("act-catalogue-table").tBodies[0] as HTMLTableSectionElement, this.catalogue, units);
    this.renderTable();
    if (this.sized !== undefined) this.renderReadouts(Number(this.section.dataset.sizingMs ?? 0));
    this.drawPlots();
    if (this.sized !== undefined) {
      const current = this.linking.next();
      void encodeActuators({ source: this.source.value, request: this.sized.request, units }).then((param) => {
        if (!current()) return; // A newer link is on its way.
        this.param = param;
        this.syncUrl();
      });
    }
  }

  private renderTable(): void {
    if (this.rows === undefined || this.table === undefined) return;
    this.table.render(this.rows.groups, this.sized, this.catalogue, this.units());
    byId("act-table").dataset.torqueUnit = this.units().torque;
  }

  private drawPlots(): void {
    if (this.sized !== undefined) this.plots.set(this.sized.response, this.units());
  }

  private renderReadouts(elapsedMs: number): void {
    const sized = this.sized;
    if (sized === undefined) return;
    const r = sized.response;
    const failing = r.joints.filter((j) => j.verdict === "fail");
    const given = r.joints.filter((j) => j.verdict !== "not_sized");
    const verdict = readout("Overall verdict", badge(r.verdict),
      r.verdict === "not_sized"
        ? "No actuator given: recommendations only."
        : failing.length === 0
          ? `All ${given.length} joint groups pass at safety factor ${r.safety_factor}.`
          : `${failing.length} of ${given.length} joint groups fail: ${failing.map((j) => j.joints.join("+")).join(", ")}.`,
    );
    verdict.id = "act-verdict";
    verdict.dataset.verdict = r.verdict;
    const perStep = readout("Energy per step", r.energy_per_step_j == null ? "—" : `${sig4(r.energy_per_step_j)} J`, `${sig4(r.energy_j)} J in all${r.steps == null ? "" : ` over ${r.steps} steps`}, the actuators given (positive mechanical work; copper losses where motor constants are known)`);
    perStep.id = "act-energy-step";
    const perMetre = readout("Energy per metre", r.energy_per_metre_j == null ? "—" : `${sig4(r.energy_per_metre_j)} J/m`, r.distance_m == null ? "" : `the CoM travels ${fixed(r.distance_m, 3)} m`);
    perMetre.id = "act-energy-metre";
    const cot = readout("Cost of transport", r.cost_of_transport == null ? "—" : fixed(r.cost_of_transport, 3), r.mass_kg == null ? "E / (m g d)" : `E / (m g d), m = ${fixed(r.mass_kg, 2)} kg`);
    cot.id = "act-cot";
    const unreal = readout(
      "Unrealisable samples",
      `${r.unrealisable.length} of ${r.samples.toLocaleString("en")}`,
      r.unrealisable.length === 0 ? "the feet carry the whole motion as planned" : `the feet cannot carry the plan there (their torques are still sized); first at ${fixed(r.unrealisable[0]?.t_s ?? 0, 3)} s`,
    );
    unreal.id = "act-unrealisable";
    if (r.unrealisable.length > 0) unreal.classList.add("readout-bad");
    const timing = readout("Sizing", `${fixed(elapsedMs, 0)} ms`, `${r.samples.toLocaleString("en")} samples of ${fixed(r.dt_s * 1000, 1)} ms; in the page's WebAssembly worker`);
    timing.id = "act-timing";
    byId("act-readouts").replaceChildren(verdict, perStep, perMetre, cot, unreal, timing);

    const box = byId("act-warnings");
    const items: HTMLElement[] = r.warnings.map((w) => html("li", { title: w.code }, w.message));
    if (r.unrealisable.length > 0) {
      const shownAt = r.unrealisable.slice(0, 4).map((u) => html("li", {}, html("strong", { text: `t = ${fixed(u.t_s, 3)} s: ` }), u.reason));
      const more = r.unrealisable.length > 4 ? [html("li", { className: "muted", text: `… and ${r.unrealisable.length - 4} more samples.` })] : [];
      items.push(html("li", {}, "Where the plan asks more than the feet can give:", html("ul", {}, ...shownAt, ...more)));
    }
    box.hidden = items.length === 0;
    box.replaceChildren(html("strong", { text: "Warnings" }), html("ul", { className: "warnings" }, ...items));
  }

  private status(text: string, state: "busy" | "ready" | "failed" | "stale"): void {
    const node = byId("act-status");
    node.textContent = text;
    node.dataset.state = state;
  }

  private fileName(ext: string): string {
    const plan = this.sized?.request.plan;
    const robot = plan == null ? "robot" : "preset" in plan.robot ? plan.robot.preset : "model";
    return `gaitlab-actuators-${robot}.${ext}`;
  }

  private downloadCsv(): void {
    if (this.sized === undefined) return;
    this.exportStatus(`Saved ${saveText(tableCsv(this.sized), this.fileName("csv"), "text/csv")} (one line per actuator, SI units).`);
  }

  private downloadJson(): void {
    if (this.sized === undefined) return;
    const text = JSON.stringify({ request: this.sized.request, response: this.sized.response }, null, 1);
    this.exportStatus(`Saved ${saveText(text, this.fileName("json"), "application/json")} (the request and the core's whole response).`);
  }

  private permalink(): string {
    return `${location.origin}${location.pathname}${location.search}#/actuators?s=${this.param ?? ""}`;
  }

  /** Keeps the address bar (and the permalink box) on the input last sized. */
  private syncUrl(): void {
    if (this.param === null) return;
    byId<HTMLInputElement>("act-permalink").value = this.permalink();
    if (location.hash.startsWith("#/actuators")) history.replaceState(null, "", `#/actuators?s=${this.param}`);
  }

  private async copyLink(): Promise<void> {
    if (await copyText(this.permalink())) this.exportStatus("Copied the link: it restores every joint's drive and actuator and re-sizes.");
    else {
      byId<HTMLInputElement>("act-permalink").select();
      this.exportStatus("The clipboard is not available here: the link is selected in the box.");
    }
  }

  private exportStatus(text: string): void {
    byId("act-export-status").textContent = text;
  }
}

function readout(label: string, value: string | Node, sub: string): HTMLElement {
  return html("div", { className: "readout" }, html("span", { className: "readout-label", text: label }), html("output", {}, value), html("span", { className: "readout-sub", text: sub }));
}

function legendKey(d: string, color: string, dash: string, width: number, cap = "butt"): SVGSVGElement {
  const svg = document.createElementNS("http://www.w3.org/2000/svg", "svg");
  svg.setAttribute("viewBox", "0 0 26 10");
  svg.setAttribute("class", "line-key");
  svg.setAttribute("aria-hidden", "true");
  const path = document.createElementNS("http://www.w3.org/2000/svg", "path");
  path.setAttribute("d", d);
  path.setAttribute("stroke", color);
  path.setAttribute("fill", "none");
  path.setAttribute("stroke-width", String(width));
  path.setAttribute("stroke-linecap", cap);
  if (dash !== "") path.setAttribute("stroke-dasharray", dash);
  svg.append(path);
  return svg;
}
