// The Robot page: pick a preset or import a URDF, move the joints, and see
// the forward kinematics (frames, centre of mass, soles, support polygon)
// computed by the WASM core in a worker.
import type { CoreClient } from "../core";
import { LatestRequest, type Run } from "../shared/latest";
import { byId, html } from "../shared/dom";
import { type ErrorBox, problemOf, warningItems } from "../shared/errors";
import { fixed, fromWire, jointUnit, mm, pointMm, toWire } from "../shared/format";
import type {
  InertiaHandling,
  ForwardKinematicsRequest,
  ForwardKinematicsResponse,
  JointType,
  RobotModel,
  RobotRef,
  SideName,
} from "../shared/schema";
import { guessFootLink, listUrdfLinks } from "./urdf";
import { drawViews, type Fit, fitTo, type ViewKind } from "./views";

/** A joint as the sliders need it; limits in wire units (rad | m). */
interface JointInfo {
  name: string;
  type: JointType;
  lower?: number | null;
  upper?: number | null;
}

/** A robot the page can evaluate: a preset or an imported model. */
interface RobotEntry {
  key: string;
  label: string;
  ref: RobotRef;
  info: string;
  joints: JointInfo[];
  legs: { side: SideName; joints: string[] }[];
}

/** Slider range when a joint has no limit: ±180° or ±200 mm. */
const UNLIMITED_DISPLAY: Record<JointType, number> = { revolute: 180, prismatic: 200 };
const SLIDER_STEP = 0.5;

/** The joints of each leg of an inline model: the chain from the base to each foot link. */
function legsOfModel(model: RobotModel): RobotEntry["legs"] {
  const jointByChild = new Map(model.joints.map((joint) => [joint.child_link, joint]));
  return model.feet.map((foot) => {
    const chain: string[] = [];
    let link = foot.link;
    for (let guard = 0; guard <= model.joints.length; guard++) {
      const joint = jointByChild.get(link);
      if (joint === undefined) break;
      chain.unshift(joint.name);
      link = joint.parent_link;
    }
    return { side: foot.side, joints: chain };
  });
}

export class RobotPage {
  private readonly entries = new Map<string, RobotEntry>();
  private entry: RobotEntry | undefined;
  /** Slider positions in display units (° | mm), by joint name. */
  private readonly positions = new Map<string, number>();
  private fit: Fit | undefined;
  /** FK of the current state: at most one request in flight, the last state wins; reset when the robot changes, so late answers for the old one are dropped. */
  private readonly fk = new LatestRequest((run) => this.evaluate(run));
  private lastRequest: ForwardKinematicsRequest | undefined;
  private lastResponse: ForwardKinematicsResponse | undefined;
  private importCount = 0;
  private urdfText = "";
  private urdfFileName = "";

  private readonly select = byId<HTMLSelectElement>("robot-select");
  private readonly sliders = byId<HTMLDivElement>("joint-sliders");
  private readonly svgs: Record<ViewKind, SVGSVGElement> = {
    front: byId("front-view") as unknown as SVGSVGElement,
    side: byId("side-view") as unknown as SVGSVGElement,
    top: byId("top-view") as unknown as SVGSVGElement,
  };

  /**
   * @param onImport called with each model imported from a URDF, so other
   *   pages (the Gait page) can offer it too.
   */
  constructor(
    private readonly core: CoreClient,
    private readonly errors: ErrorBox,
    private readonly onImport: (model: RobotModel, label: string) => void = () => undefined,
  ) {
    this.select.addEventListener("change", () => void this.selectRobot(this.select.value));
    byId("reset-joints").addEventListener("click", () => this.resetJoints());
    for (const id of ["contact-left", "contact-right"]) byId(id).addEventListener("change", () => this.fk.now());
    byId("urdf-file").addEventListener("change", () => void this.readUrdfFile());
    byId("urdf-import").addEventListener("click", () => void this.importUrdf());
    byId("download-fk").addEventListener("click", () => this.downloadFk());
    byId("copy-curl").addEventListener("click", () => void this.copyCurl());
  }

  /** Loads the presets and shows the first one. */
  async start(): Promise<void> {
    const list = await this.core.call("list_robots", null);
    this.select.replaceChildren();
    for (const robot of list.robots) {
      const entry: RobotEntry = {
        key: robot.id,
        label: robot.id,
        ref: { preset: robot.id },
        info: `${robot.description}. Source: ${robot.source}. ${robot.dof} joints, ${robot.links} links, ${fixed(robot.total_mass_kg, 2)} kg.`,
        joints: robot.joints,
        legs: robot.legs,
      };
      this.entries.set(entry.key, entry);
      this.select.append(new Option(`${robot.id} — ${robot.description.split(",")[0] ?? robot.id}`, robot.id));
    }
    this.select.disabled = false;
    const first = list.robots[0];
    if (first !== undefined) await this.selectRobot(first.id);
  }

  private async selectRobot(key: string): Promise<void> {
    const entry = this.entries.get(key);
    if (entry === undefined) return;
    this.select.value = key;
    this.entry = entry;
    const current = this.fk.reset();
    this.fit = undefined;
    byId("robot-info").textContent = entry.info;
    this.exportStatus("");
    this.buildSliders(entry);
    try {
      // The views' scale is fitted once, to the zero configuration.
      const zero = await this.core.call("forward_kinematics", { robot: entry.ref, joint_positions: {}, com_jacobian: false });
      if (!current()) return;
      this.fit = fitTo(zero);
      this.errors.clear("robot");
    } catch (error) {
      if (current()) this.errors.show(problemOf(error), "robot");
      return;
    }
    this.fk.now();
  }

  private buildSliders(entry: RobotEntry): void {
    this.positions.clear();
    const jointByName = new Map(entry.joints.map((joint) => [joint.name, joint]));
    const grouped = new Set<string>();
    const groups: { title: string; joints: JointInfo[] }[] = [];
    for (const leg of entry.legs) {
      const joints = leg.joints.flatMap((name) => jointByName.get(name) ?? []);
      joints.forEach((joint) => grouped.add(joint.name));
      groups.push({ title: `${leg.side} leg`, joints });
    }
    const others = entry.joints.filter((joint) => !grouped.has(joint.name));
    if (others.length > 0) groups.push({ title: "other", joints: others });

    const nodes: HTMLElement[] = [];
    for (const group of groups) {
      const fieldset = html("fieldset", { className: "joint-group" }, html("legend", { text: group.title }));
      for (const joint of group.joints) fieldset.append(this.jointRow(joint));
      nodes.push(fieldset);
    }
    if (nodes.length === 0) nodes.push(html("p", { className: "muted small", text: "This model has no joints." }));
    this.sliders.replaceChildren(...nodes);
    byId<HTMLButtonElement>("reset-joints").disabled = entry.joints.length === 0;
  }

  private jointRow(joint: JointInfo): HTMLElement {
    const unit = jointUnit(joint.type);
    const unlimited = UNLIMITED_DISPLAY[joint.type];
    const lower = joint.lower == null ? -unlimited : Math.ceil(fromWire(joint.type, joint.lower) / SLIDER_STEP - 1e-9) * SLIDER_STEP;
    const upper = joint.upper == null ? unlimited : Math.floor(fromWire(joint.type, joint.upper) / SLIDER_STEP + 1e-9) * SLIDER_STEP;

    const slider = html("input");
    slider.id = `joint-${joint.name.replace(/[^A-Za-z0-9_-]/g, "_")}`;
    slider.type = "range";
    slider.dataset.joint = joint.name;
    slider.min = String(lower);
    slider.max = String(Math.max(lower, upper));
    slider.step = String(SLIDER_STEP);
    slider.value = "0";
    slider.setAttribute("aria-label", `${joint.name} [${unit}]`);

    const number = html("input", { className: "joint-number" });
    number.type = "number";
    number.step = String(SLIDER_STEP);
    number.dataset.jointNumber = joint.name;
    number.setAttribute("aria-label", `${joint.name} value [${unit}]`);

    const limitsText =
      joint.lower == null && joint.upper == null
        ? `unlimited (slider ±${unlimited} ${unit})`
        : `limits ${joint.lower == null ? "−∞" : fixed(fromWire(joint.type, joint.lower), 1)} … ${joint.upper == null ? "∞" : fixed(fromWire(joint.type, joint.upper), 1)} ${unit}`;

    const label = html("label", { className: "joint-name", text: joint.name, title: `${joint.name} (${joint.type})` });
    label.htmlFor = slider.id;
    const row = html(
      "div",
      { className: "joint-row" },
      label,
      slider,
      html("span", { className: "joint-value" }, number, html("span", { className: "unit", text: unit })),
      html("span", { className: "joint-limits", text: limitsText }),
    );
    row.dataset.jointRow = joint.name;

    const set = (display: number, from: "slider" | "number"): void => {
      this.positions.set(joint.name, display);
      if (from === "number") slider.value = String(display);
      else number.value = fixed(display, 1).replace("\u2212", "-");
      this.fk.now();
    };
    slider.addEventListener("input", () => set(Number(slider.value), "slider"));
    number.addEventListener("input", () => {
      if (number.value.trim() === "" || !Number.isFinite(Number(number.value))) return;
      set(Number(number.value), "number");
    });
    // The browser clamps 0 into the slider's range: start from what it shows.
    this.positions.set(joint.name, Number(slider.value));
    number.value = fixed(Number(slider.value), 1).replace("\u2212", "-");
    return row;
  }

  private resetJoints(): void {
    for (const slider of this.sliders.querySelectorAll<HTMLInputElement>("input[data-joint]")) {
      slider.value = "0";
      slider.dispatchEvent(new Event("input"));
    }
  }

  private request(entry: RobotEntry): ForwardKinematicsRequest {
    const jointPositions: Record<string, number> = {};
    for (const joint of entry.joints) jointPositions[joint.name] = toWire(joint.type, this.positions.get(joint.name) ?? 0);
    const contact: SideName[] = [];
    if (byId<HTMLInputElement>("contact-left").checked) contact.push("left");
    if (byId<HTMLInputElement>("contact-right").checked) contact.push("right");
    return { robot: entry.ref, joint_positions: jointPositions, contact, com_jacobian: false };
  }

  private async evaluate(run: Run): Promise<void> {
    const entry = this.entry;
    if (entry === undefined || this.fit === undefined) return;
    const request = this.request(entry);
    try {
      const response = await this.core.call("forward_kinematics", request);
      if (!run.cancelled() && this.fit !== undefined) {
        this.render(request, response, this.fit);
        this.errors.clear("fk");
      }
    } catch (error) {
      if (!run.cancelled()) this.errors.show(problemOf(error), "fk");
    }
  }

  private render(request: ForwardKinematicsRequest, fk: ForwardKinematicsResponse, fit: Fit): void {
    this.lastRequest = request;
    this.lastResponse = fk;
    drawViews(this.svgs, fk, fit);
    byId("com-readout").textContent = pointMm(fk.com_m);
    byId("mass-readout").textContent = `${fixed(fk.total_mass_kg, 3)} kg`;
    const area = fk.support_polygon.vertices_m.length === 0 ? "no foot in contact" : `${fixed(fk.support_polygon.area_m2 * 1e4, 1)} cm²`;
    byId("area-readout").textContent = area;
    byId("fk-warnings").replaceChildren(...warningItems(fk.warnings, "none"));
    const warned = new Set(fk.warnings.flatMap((w) => (w.pointer?.startsWith("/joint_positions/") ? [w.pointer.slice(17)] : [])));
    for (const row of this.sliders.querySelectorAll<HTMLElement>("[data-joint-row]")) {
      row.classList.toggle("warn", warned.has(row.dataset.jointRow ?? ""));
    }
    this.renderTable(fk);
    byId("curl-text").textContent = this.curl(request);
    byId<HTMLButtonElement>("download-fk").disabled = false;
    byId<HTMLButtonElement>("copy-curl").disabled = false;
  }

  private renderTable(fk: ForwardKinematicsResponse): void {
    const table = byId<HTMLTableElement>("link-table");
    const cells = (values: string[], numeric: boolean[]): HTMLTableCellElement[] =>
      values.map((value, i) => html("td", { className: numeric[i] ? "num" : "", text: value }));
    const numeric = [false, false, true, true, true, true];
    table.tBodies[0]?.replaceChildren(
      ...fk.links.map((link) => {
        const [x = 0, y = 0, z = 0] = link.com_m;
        return html("tr", {}, ...cells([link.name, link.parent ?? "— (base)", fixed(link.mass_kg, 3), mm(x), mm(y), mm(z)], numeric));
      }),
    );
    const [x = 0, y = 0, z = 0] = fk.com_m;
    table.tFoot?.replaceChildren(
      html("tr", {}, ...cells(["whole body", "", fixed(fk.total_mass_kg, 3), mm(x), mm(y), mm(z)], numeric)),
    );
  }

  private curl(request: ForwardKinematicsRequest): string {
    const body = JSON.stringify(request).replaceAll("'", "'\\''");
    return `curl -X POST ${location.protocol}//${location.host}/v1/kinematics/forward -H 'content-type: application/json' -d '${body}'`;
  }

  private exportStatus(text: string): void {
    byId("export-status").textContent = text;
  }

  private downloadFk(): void {
    if (this.lastResponse === undefined) return;
    const blob = new Blob([JSON.stringify(this.lastResponse, null, 2)], { type: "application/json" });
    const url = URL.createObjectURL(blob);
    const a = html("a");
    a.href = url;
    a.download = `gaitlab-fk-${this.lastResponse.robot.replace(/[^A-Za-z0-9_.-]+/g, "_")}.json`;
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 10_000);
    this.exportStatus(`Saved ${a.download}.`);
  }

  private async copyCurl(): Promise<void> {
    if (this.lastRequest === undefined) return;
    const text = this.curl(this.lastRequest);
    try {
      if (navigator.clipboard === undefined) throw new Error("no clipboard");
      await navigator.clipboard.writeText(text);
      this.exportStatus("Copied the curl command for the current request.");
    } catch {
      byId<HTMLDetailsElement>("curl-details").open = true;
      this.exportStatus("The clipboard is not available here: copy the command below.");
    }
  }

  private async readUrdfFile(): Promise<void> {
    const input = byId<HTMLInputElement>("urdf-file");
    const file = input.files?.[0];
    const left = byId<HTMLSelectElement>("urdf-left-foot");
    const right = byId<HTMLSelectElement>("urdf-right-foot");
    const button = byId<HTMLButtonElement>("urdf-import");
    left.replaceChildren();
    right.replaceChildren();
    left.disabled = right.disabled = button.disabled = true;
    byId("urdf-warnings").replaceChildren();
    if (file === undefined) return;
    this.urdfText = await file.text();
    this.urdfFileName = file.name;
    const parsed = listUrdfLinks(this.urdfText);
    if ("error" in parsed) {
      byId("urdf-status").textContent = "";
      this.errors.show({ title: `Cannot read ${file.name}`, detail: parsed.error }, "urdf");
      return;
    }
    this.errors.clear("urdf");
    for (const [select, side] of [
      [left, "left"],
      [right, "right"],
    ] as const) {
      select.append(...parsed.links.map((link) => new Option(link, link)));
      const guess = guessFootLink(parsed.links, side);
      if (guess !== undefined) select.value = guess;
      select.disabled = false;
    }
    button.disabled = false;
    byId("urdf-status").textContent = `${file.name}: robot “${parsed.robotName}”, ${parsed.links.length} links. Choose the foot links, then import.`;
  }

  private async importUrdf(): Promise<void> {
    const left = byId<HTMLSelectElement>("urdf-left-foot").value;
    const right = byId<HTMLSelectElement>("urdf-right-foot").value;
    const status = byId("urdf-status");
    status.textContent = "Importing…";
    try {
      const imported = await this.core.call("import_urdf", {
        urdf: this.urdfText,
        inertia: byId<HTMLSelectElement>("urdf-inertia").value as InertiaHandling,
        feet: [
          { side: "left", link: left },
          { side: "right", link: right },
        ],
      });
      this.errors.clear("urdf");
      const model = imported.model;
      this.importCount += 1;
      const key = `urdf:${this.importCount}`;
      const totalMass = model.links.reduce((sum, link) => sum + link.mass_kg, 0);
      this.entries.set(key, {
        key,
        label: model.name,
        ref: { model },
        info: `Imported from ${this.urdfFileName}: ${model.joints.length} joints, ${model.links.length} links, ${fixed(totalMass, 3)} kg; feet ${left} and ${right}.`,
        joints: model.joints.map((joint) => ({
          name: joint.name,
          type: joint.type,
          lower: joint.limits?.lower ?? null,
          upper: joint.limits?.upper ?? null,
        })),
        legs: legsOfModel(model),
      });
      this.select.append(new Option(`${model.name} — imported URDF`, key));
      this.onImport(model, `${model.name} — imported from ${this.urdfFileName}`);
      status.textContent = `Imported “${model.name}” (${imported.warnings.length} warning${imported.warnings.length === 1 ? "" : "s"}).`;
      byId("urdf-warnings").replaceChildren(...warningItems(imported.warnings, "no warnings"));
      await this.selectRobot(key);
    } catch (error) {
      status.textContent = "Import failed: see the problem shown above.";
      this.errors.show(problemOf(error), "urdf");
    }
  }
}
