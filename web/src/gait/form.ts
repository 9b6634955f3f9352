// The Gait page's inputs: every field is declared once, by the JSON pointer
// of the request field it fills and its display unit, so reading the form,
// restoring it from a permalink and pointing at a field a problem names are
// one table walk each. The page converts units and nothing else: whether a
// value is allowed is the core's to say (an empty required field is left
// out, and the core's problem names it). The generators' settings and the
// CoM IK option (`/com_ik/…`: none, Newton or CCGD, with their optional
// tolerance, step and iteration cap) are tables of the same kind, switched by
// their selectors.
import { byId, html } from "../shared/dom";
import type { ShownProblem } from "../shared/errors";
import { INPUT_UNITS, type InputUnit } from "../shared/format";
import { type FieldSpec, getPointer, numberField, readNumber, setPointer } from "../shared/fields";
import { GENERATOR_LIST, type GeneratorSpec, generatorSpec } from "./generators";
import type { GaitInput } from "./state";
import type { ComIkIn, ComIkMethod, FieldError, GaitPlanRequest, GeneratorIn, RobotModel, RobotRef } from "../shared/schema";
import { SPEC_DEFAULTS } from "../spec-defaults";

/** The core's defaults of the plan's and the walk's fields, for placeholders. */
const PLAN = SPEC_DEFAULTS.GaitPlanRequest;
const WALK = SPEC_DEFAULTS.WalkIn;

const WALK_FIELDS: FieldSpec[] = [
  { pointer: "/walk/steps", label: "Steps", unit: "count", step: 1, title: "Number of steps, 1–1000; the last one closes the feet side by side." },
  { pointer: "/walk/step_length_m", label: "Step length", unit: "mm", step: 5, title: "Distance between successive footprints along the path." },
  { pointer: "/walk/step_width_m", label: "Step width", unit: "mm", step: 5, title: "Lateral distance between the feet (sole origins)." },
  { pointer: "/walk/turn_rad", label: "Turn per step", unit: "deg", step: 1, placeholder: "0", title: "Heading change per step, within ±90°; 0 walks straight." },
  { pointer: "/walk/single_support_s", label: "Single support", unit: "s", step: 0.05, title: "Single-support (swing) duration of each step." },
  { pointer: "/walk/double_support_s", label: "Double support", unit: "s", step: 0.05, title: "Double-support duration between steps." },
  { pointer: "/walk/initial_double_support_s", label: "Initial double support", unit: "s", step: 0.1, placeholder: String(WALK.initial_double_support_s), title: `Double support before the first step; default ${WALK.initial_double_support_s} s.` },
  { pointer: "/walk/final_double_support_s", label: "Final double support", unit: "s", step: 0.1, placeholder: String(WALK.final_double_support_s), title: `Double support after the last step; default ${WALK.final_double_support_s} s.` },
];

const BODY_FIELDS: FieldSpec[] = [
  { pointer: "/com_height_m", label: "CoM height", unit: "mm", step: 5, title: "Walking CoM height above the ground (the pendulum length)." },
  { pointer: "/step_height_m", label: "Step height", unit: "mm", step: 5, placeholder: String(PLAN.step_height_m * 1000), title: `Swing-foot apex height; default ${PLAN.step_height_m * 1000} mm.` },
  { pointer: "/dt_s", label: "Sample period dt", unit: "ms", step: 1, placeholder: String(PLAN.dt_s * 1000), title: `Sample period; default ${PLAN.dt_s * 1000} ms. A plan has at most 60,000 samples.` },
  { pointer: "/gravity_mps2", label: "Gravity", unit: "mps2", step: 0.01, placeholder: String(PLAN.gravity_mps2), title: `Gravity along −z; default ${PLAN.gravity_mps2} m/s².` },
];

const FIRST_SWING = "/walk/first_swing";

/** A CoM IK setting: a wire field of `ComIkIn` other than the method. */
type ComIkKey = Exclude<keyof ComIkIn, "method">;

interface ComIkSetting {
  key: ComIkKey;
  label: string;
  unit: InputUnit;
  step: number;
  title: string;
}

/**
 * The CoM IK choices (`com_ik` of the request, for both plans): none, or a
 * method with the settings it reads and the core's defaults as placeholders.
 */
const COM_IK_METHODS: readonly {
  method: ComIkMethod | null;
  label: string;
  description: string;
  settings: readonly (ComIkSetting & { placeholder: string })[];
}[] = [
  { method: null, label: "none", description: "No joint angles: the figure draws each leg as the pendulum, a straight line from the CoM to the sole.", settings: [] },
  {
    method: "newton",
    label: "Newton (1e-9 m)",
    description:
      "Exact CoM IK at every sample: Newton steps on the pelvis position, both legs by analytic 6-DoF IK to the planned soles, until |c − c*| < 1e-9 m.",
    settings: [
      { key: "tolerance_m", label: "Tolerance", unit: "mm", step: 1e-6, placeholder: "1e-6", title: "Stop when |achieved CoM − target| is below this; default 1e-9 m (1e-6 mm)." },
      { key: "max_iterations", label: "Max iterations", unit: "count", step: 1, placeholder: "20", title: "Iteration cap per sample; default 20." },
    ],
  },
  {
    method: "ccgd",
    label: "CCGD (Şanlıtürk & Kocabaş 2024, a = ε = 1 mm)",
    description: "Şanlıtürk & Kocabaş 2024's CoM-constrained gradient descent: pelvis steps of a until the CoM is within ε of its target (a = ε = 1 mm by default), the legs by analytic IK.",
    settings: [
      { key: "tolerance_m", label: "Tolerance ε", unit: "mm", step: 0.1, placeholder: "1", title: "Stop when |achieved CoM − target| is below ε; default 1 mm." },
      { key: "step_m", label: "Pelvis step a", unit: "mm", step: 0.1, placeholder: "1", title: "CCGD's pelvis step a; default 1 mm." },
      { key: "max_iterations", label: "Max iterations", unit: "count", step: 100, placeholder: "500", title: "Iteration cap per sample; default 500." },
    ],
  },
];

const COM_IK = "/com_ik";

/** A robot the Gait page can plan for. */
export interface RobotOption {
  key: string;
  label: string;
  ref: RobotRef;
  info: string;
}

type Json = Record<string, unknown>;

export type PlanRole = "main" | "compare";

interface SettingInput {
  key: string;
  unit: InputUnit;
  input: HTMLInputElement;
  field: HTMLLabelElement;
}

/** One generator selector and its settings (the main plan's or the comparison's). */
class GeneratorControl {
  private settings: SettingInput[] = [];
  /** What the user typed into each generator's settings, by `type/key`, kept while switching generators. */
  private readonly typed = new Map<string, string>();

  constructor(
    readonly role: PlanRole,
    readonly select: HTMLSelectElement,
    private readonly container: HTMLElement,
    private readonly info: HTMLElement,
    private readonly onChange: () => void,
  ) {
    if (role === "compare") select.append(new Option("none", ""));
    for (const spec of GENERATOR_LIST) select.append(new Option(spec.label, spec.type));
    select.dataset.pointer = "/generator/type";
    select.addEventListener("change", () => {
      this.build();
      this.onChange();
    });
    this.build();
  }

  private spec(): GeneratorSpec | undefined {
    return generatorSpec(this.select.value);
  }

  private build(): void {
    const spec = this.spec();
    this.info.textContent = spec?.description ?? "No comparison: only the main plan is computed.";
    this.settings = (spec?.settings ?? []).map((setting) => {
      const { field, input } = numberField(setting, `/generator/${String(setting.key)}`);
      const memo = `${spec?.type}/${String(setting.key)}`;
      input.value = this.typed.get(memo) ?? "";
      input.addEventListener("input", () => {
        this.typed.set(memo, input.value);
        this.onChange();
      });
      input.dataset.plan = this.role;
      return { key: String(setting.key), unit: setting.unit, input, field };
    });
    this.container.replaceChildren(...this.settings.map((s) => s.field));
    this.container.hidden = this.settings.length === 0;
  }

  /** The generator as the wire wants it; bad numbers are reported in `problems`. */
  read(problems: FieldError[]): GeneratorIn | null {
    const spec = this.spec();
    if (spec === undefined) return null;
    const generator: Json = { type: spec.type };
    for (const setting of this.settings) {
      const value = readNumber(setting.input, setting.unit, problems);
      if (value !== undefined) generator[setting.key] = value;
    }
    return generator as GeneratorIn;
  }

  write(generator: GeneratorIn | null | undefined): void {
    const fallback = this.role === "compare" ? "" : "lipm";
    const spec = generator == null ? undefined : generatorSpec(generator.type);
    this.select.value = spec?.type ?? fallback;
    for (const setting of spec?.settings ?? []) {
      const memo = `${spec?.type}/${String(setting.key)}`;
      const wire = (generator as Json)[String(setting.key)];
      if (typeof wire === "number") this.typed.set(memo, String(INPUT_UNITS[setting.unit].fromWire(wire)));
      else this.typed.delete(memo);
    }
    this.build();
  }

  locate(pointer: string): HTMLElement | null {
    if (pointer === "/generator" || pointer === "/generator/type") return this.select;
    return this.settings.find((s) => `/generator/${s.key}` === pointer)?.input ?? null;
  }
}

/** The CoM IK selector and its settings (`com_ik`, used by both plans). */
class ComIkControl {
  private settings: { key: ComIkKey; unit: InputUnit; input: HTMLInputElement }[] = [];
  /** What the user typed, by `method/key`, kept while switching methods. */
  private readonly typed = new Map<string, string>();

  constructor(
    readonly select: HTMLSelectElement,
    private readonly container: HTMLElement,
    private readonly info: HTMLElement,
    private readonly onChange: () => void,
  ) {
    for (const choice of COM_IK_METHODS) select.append(new Option(choice.label, choice.method ?? ""));
    select.dataset.pointer = `${COM_IK}/method`;
    select.addEventListener("change", () => {
      this.build();
      this.onChange();
    });
    this.build();
  }

  private choice(): (typeof COM_IK_METHODS)[number] {
    return COM_IK_METHODS.find((c) => (c.method ?? "") === this.select.value) ?? (COM_IK_METHODS[0] as (typeof COM_IK_METHODS)[number]);
  }

  private build(): void {
    const choice = this.choice();
    this.info.textContent = choice.description;
    const fields: HTMLLabelElement[] = [];
    this.settings = choice.settings.map((setting) => {
      const { field, input } = numberField(setting, `${COM_IK}/${setting.key}`);
      const memo = `${choice.method}/${setting.key}`;
      input.value = this.typed.get(memo) ?? "";
      input.addEventListener("input", () => {
        this.typed.set(memo, input.value);
        this.onChange();
      });
      fields.push(field);
      return { key: setting.key, unit: setting.unit, input };
    });
    this.container.replaceChildren(...fields);
    this.container.hidden = fields.length === 0;
  }

  /** `com_ik` as the wire wants it, or null for none; bad numbers go to `problems`. */
  read(problems: FieldError[]): ComIkIn | null {
    const method = this.choice().method;
    if (method === null) return null;
    const out: Json = { method };
    for (const setting of this.settings) {
      const value = readNumber(setting.input, setting.unit, problems);
      if (value !== undefined) out[setting.key] = value;
    }
    return out as unknown as ComIkIn;
  }

  write(comIk: ComIkIn | null | undefined): void {
    const choice = COM_IK_METHODS.find((c) => c.method !== null && c.method === comIk?.method);
    this.select.value = choice?.method ?? "";
    for (const setting of choice?.settings ?? []) {
      const memo = `${choice?.method}/${setting.key}`;
      const wire = (comIk as Json | null | undefined)?.[setting.key];
      if (typeof wire === "number") this.typed.set(memo, String(INPUT_UNITS[setting.unit].fromWire(wire)));
      else this.typed.delete(memo);
    }
    this.build();
  }

  locate(pointer: string): HTMLElement | null {
    if (pointer === COM_IK || pointer === `${COM_IK}/method`) return this.select;
    return this.settings.find((s) => `${COM_IK}/${s.key}` === pointer)?.input ?? this.select;
  }
}

export class GaitForm {
  private readonly robot = byId<HTMLSelectElement>("gait-robot");
  private readonly firstSwing = html("select");
  private readonly fields = new Map<string, { spec: FieldSpec; input: HTMLInputElement }>();
  private readonly robots = new Map<string, RobotOption>();
  private readonly generator: GeneratorControl;
  private readonly compare: GeneratorControl;
  private readonly comIk: ComIkControl;
  private linkModels = 0;

  constructor(private readonly onChange: () => void) {
    this.robot.dataset.pointer = "/robot";
    this.robot.addEventListener("change", () => {
      this.showRobotInfo();
      this.onChange();
    });
    this.build("gait-walk-fields", WALK_FIELDS);
    this.firstSwing.append(new Option("right (default)", ""), new Option("right", "right"), new Option("left", "left"));
    this.firstSwing.dataset.pointer = FIRST_SWING;
    this.firstSwing.addEventListener("change", () => this.onChange());
    byId("gait-walk-fields").append(
      html("label", { className: "field", title: "The foot that swings first (Şanlıtürk & Kocabaş 2024 starts with the right leg)." }, html("span", { text: "First swing" }), this.firstSwing),
    );
    this.build("gait-body-fields", BODY_FIELDS);
    this.generator = new GeneratorControl("main", byId("gait-generator"), byId("gait-generator-settings"), byId("gait-generator-info"), onChange);
    this.compare = new GeneratorControl("compare", byId("gait-compare"), byId("gait-compare-settings"), byId("gait-compare-info"), onChange);
    this.comIk = new ComIkControl(byId("gait-com-ik"), byId("gait-com-ik-settings"), byId("gait-com-ik-info"), onChange);
  }

  private build(containerId: string, specs: FieldSpec[]): void {
    const container = byId(containerId);
    for (const spec of specs) {
      const { field, input } = numberField(spec, spec.pointer);
      input.addEventListener("input", () => this.onChange());
      this.fields.set(spec.pointer, { spec, input });
      container.append(field);
    }
  }

  /** Offers a robot; the first one added is selected. */
  addRobot(option: RobotOption): void {
    this.robots.set(option.key, option);
    this.robot.append(new Option(option.label, option.key));
    this.robot.disabled = false;
    if (this.robots.size === 1) {
      this.robot.value = option.key;
      this.showRobotInfo();
    }
  }

  robotOption(): RobotOption | undefined {
    return this.robots.get(this.robot.value);
  }

  private showRobotInfo(): void {
    byId("gait-robot-info").textContent = this.robotOption()?.info ?? "";
  }

  /** The key of the option holding `ref`, adding one for a model that came with a link. */
  private robotKey(ref: RobotRef | undefined): string | undefined {
    if (ref === undefined || ref === null || typeof ref !== "object") return undefined;
    if ("preset" in ref) {
      const key = `preset:${ref.preset}`;
      if (!this.robots.has(key)) this.addRobot({ key, label: `${ref.preset} (unknown preset)`, ref, info: "A preset this core does not list." });
      return key;
    }
    if ("model" in ref) {
      const text = JSON.stringify(ref.model);
      for (const option of this.robots.values()) {
        if ("model" in option.ref && JSON.stringify(option.ref.model) === text) return option.key;
      }
      this.linkModels += 1;
      const model: RobotModel = ref.model;
      const key = `link:${this.linkModels}`;
      this.addRobot({ key, label: `${model.name ?? "model"} — from a link`, ref, info: `An inline model that came with the link: ${model.joints?.length ?? 0} joints, ${model.links?.length ?? 0} links.` });
      return key;
    }
    return undefined;
  }

  /** The input as the form holds it, or a problem for numbers that are not numbers. */
  read(): { input: GaitInput } | { problem: ShownProblem } {
    const problems: FieldError[] = [];
    const request: Json = { robot: this.robotOption()?.ref, walk: {} };
    for (const { spec, input } of this.fields.values()) {
      const value = readNumber(input, spec.unit, problems);
      if (value !== undefined) setPointer(request, spec.pointer, value);
    }
    if (this.firstSwing.value !== "") setPointer(request, FIRST_SWING, this.firstSwing.value);
    request.generator = this.generator.read(problems) ?? { type: "lipm" };
    const comIk = this.comIk.read(problems);
    if (comIk !== null) request.com_ik = comIk;
    const compare = this.compare.read(problems);
    if (problems.length > 0) {
      return {
        problem: {
          title: "An input is not a number",
          detail: `${problems.length} field${problems.length === 1 ? "" : "s"} could not be read as a number; nothing was planned.`,
          errors: problems,
        },
      };
    }
    return { input: { request: request as unknown as GaitPlanRequest, compare } };
  }

  /** Shows `input` in the form (from a preset or a permalink). */
  write(input: GaitInput): void {
    const key = this.robotKey(input.request.robot);
    if (key !== undefined) this.robot.value = key;
    this.showRobotInfo();
    for (const { spec, input: field } of this.fields.values()) {
      const wire = getPointer(input.request, spec.pointer);
      field.value = typeof wire === "number" ? String(INPUT_UNITS[spec.unit].fromWire(wire)) : "";
    }
    const swing = getPointer(input.request, FIRST_SWING);
    this.firstSwing.value = swing === "left" || swing === "right" ? swing : "";
    this.generator.write(input.request.generator);
    this.comIk.write(input.request.com_ik);
    this.compare.write(input.compare);
  }

  /** Puts only the main plan's fields of `input` in the form, keeping the comparison as it is. */
  writeMain(request: GaitPlanRequest): void {
    this.write({ request, compare: this.compare.read([]) });
  }

  /** The input a problem's pointer names, for the plan it came from. */
  locate(pointer: string, role: PlanRole): HTMLElement | null {
    if (pointer.startsWith("/generator")) return (role === "main" ? this.generator : this.compare).locate(pointer);
    if (pointer === COM_IK || pointer.startsWith(`${COM_IK}/`)) return this.comIk.locate(pointer);
    if (pointer === "/robot" || pointer.startsWith("/robot/")) return this.robot;
    if (pointer === FIRST_SWING) return this.firstSwing;
    return this.fields.get(pointer)?.input ?? null;
  }

  /** Highlights the inputs the pointers name. */
  mark(pointers: readonly string[], role: PlanRole): void {
    for (const pointer of pointers) {
      const input = this.locate(pointer, role);
      if (input === null) continue;
      input.setAttribute("aria-invalid", "true");
      input.closest(".field")?.classList.add("invalid");
    }
  }

  clearMarks(): void {
    for (const node of document.querySelectorAll("#page-gait [aria-invalid]")) node.removeAttribute("aria-invalid");
    for (const node of document.querySelectorAll("#page-gait .field.invalid")) node.classList.remove("invalid");
  }
}
