// The Actuators page's joint groups: what each row of the table asks the
// core to size. A group is one joint (or an ankle's pitch and roll behind a
// parallel ankle) with its drive — direct, gear, Zhu & Thomas 2023's ball-screw knee
// or parallel ankle, a linear actuator on a link — and its actuator: a
// catalogue entry that fits the drive (`fitsDrive`), none (a recommendation
// only), or a custom one typed in (`actuators/custom.ts`: a servo's
// torque–speed line or a joint drive's two limits). Each input carries the JSON pointer of the request
// field it fills, relative to its group, so a problem's pointer
// (`/joints/3/actuator/ratings/0/stall_torque_nm`) finds it.
import { shortName } from "./catalogue";
import { CustomForm } from "./custom";
import { type DriveType, FORREST_KNEE_MOTOR, fitsDrive } from "./state";
import { html } from "../shared/dom";
import type { EffortUnits } from "../shared/format";
import { numberField, readNumber, shownDefault } from "../shared/fields";
import { SPEC_DEFAULTS } from "../spec-defaults";
import type { ActuatorRef, ActuatorSpec, DriveSpec, FieldError, JointSizingIn, JointType } from "../shared/schema";

type Problems = FieldError[];
type Json = Record<string, unknown>;

export const NONE = "";
export const CUSTOM = "custom";

const DRIVE_LABEL: Record<DriveType, string> = {
  direct: "direct",
  gear: "gear / harmonic drive",
  ball_screw_knee: "ball-screw knee (Zhu & Thomas 2023, FORREST)",
  parallel_ankle: "parallel ankle (Zhu & Thomas 2023, FORREST)",
  linear_link: "linear actuator on a link",
};

const KIND_GROUP: Record<ActuatorSpec["kind"], string> = {
  rotary_servo: "Servos and motors (torque–speed line)",
  joint_drive: "Joint drives (rated at the joint)",
  linear_actuator: "Linear actuators",
};

/** What a joint of the robot is, for the drives it can take. */
export interface JointInfo {
  name: string;
  type: JointType;
}

/** The roll joint that pairs with an ankle pitch joint (`l_ankle_pitch` → `l_ankle_roll`), if the robot has it. */
export function ankleRollOf(pitch: string, joints: readonly JointInfo[]): string | undefined {
  if (!/ankle_pitch$/.test(pitch)) return undefined;
  const roll = pitch.replace(/pitch$/, "roll");
  return joints.some((j) => j.name === roll) ? roll : undefined;
}

/** A drive setting: a number input of the drive's request object. */
interface DriveField {
  /** Pointer relative to the group, e.g. `/drive/ratio`. */
  pointer: string;
  input: HTMLInputElement;
  unit: "plain" | "mm";
}

/**
 * The settings each drive reads. Gear: the ratio and, optionally, both
 * efficiencies; linear link: the stroke and where the actuator is pinned
 * (across a revolute joint: a pin on each link and the retracted length;
 * on a prismatic one: its extension at q = 0).
 */
function driveFields(type: DriveType, joint: JointType | undefined): { label: string; unit: "plain" | "mm"; pointer: string; title: string; placeholder?: string; initial?: string }[] {
  switch (type) {
    case "gear":
      return [
        { label: "Ratio N", unit: "plain", pointer: "/drive/ratio", title: "Reduction N = motor speed / joint speed, > 0.", initial: "100" },
        { label: "η motoring", unit: "plain", pointer: "/drive/efficiency/forward", title: "Motoring efficiency in (0, 1]; give both or neither (lossless).", placeholder: "1" },
        { label: "η back-driven", unit: "plain", pointer: "/drive/efficiency/backward", title: "Back-driven efficiency in (0, 1]; give both or neither (lossless).", placeholder: "1" },
      ];
    case "linear_link": {
      const stroke = { label: "Stroke", unit: "mm" as const, pointer: "/drive/stroke_m", title: `The actuator's stroke; default ${shownDefault(SPEC_DEFAULTS.LinearLinkDrive.stroke_m, "mm")} mm (the L12-100).`, placeholder: shownDefault(SPEC_DEFAULTS.LinearLinkDrive.stroke_m, "mm") };
      if (joint === "prismatic") {
        return [stroke, { label: "Extension at q = 0", unit: "mm", pointer: "/drive/geometry/extension_at_zero_m", title: "The rod's extension when the joint is at zero.", initial: "0" }];
      }
      return [
        stroke,
        { label: "Parent pin x", unit: "mm", pointer: "/drive/geometry/parent_point_m/0", title: "The actuator's rear pin on the parent link, in the joint's plane of motion (axis at the origin).", initial: "200" },
        { label: "Parent pin y", unit: "mm", pointer: "/drive/geometry/parent_point_m/1", title: "The rear pin's second coordinate.", initial: "40" },
        { label: "Child pin x", unit: "mm", pointer: "/drive/geometry/child_point_m/0", title: "The rod-end pin on the child link at q = 0.", initial: "-50" },
        { label: "Child pin y", unit: "mm", pointer: "/drive/geometry/child_point_m/1", title: "The rod-end pin's second coordinate.", initial: "40" },
        { label: "Retracted length", unit: "mm", pointer: "/drive/geometry/retracted_length_m", title: "Pin-to-pin length fully retracted (the L12-100: 152 mm).", initial: "152" },
      ];
    }
    default:
      return [];
  }
}

const DRIVE_NOTE: Partial<Record<DriveType, string>> = {
  ball_screw_knee:
    "Zhu & Thomas 2023's ball-screw knee with FORREST's geometry (eqs 1–9: pivots, 4 mm lead, series spring, η = 0.9): the actuator is the screw's motor, so pick a servo or a custom motor.",
  parallel_ankle:
    "Zhu & Thomas 2023's two-slider parallel ankle with FORREST's geometry (eqs 10–17) on the pitch and roll joints together: the actuator is each of the two cable-drum motors (one rating for both).",
  linear_link: "A linear actuator pinned across the joint; the geometry is yours to give (the defaults are a placeholder, not a robot's).",
};

/** One row of the table: a joint group, its drive and its actuator. */
export class GroupControl {
  readonly driveSelect = html("select");
  readonly actuatorSelect = html("select");
  /** The drive's settings and the custom form (shown in the row's details). */
  readonly settings = html("div", { className: "act-settings" });
  private readonly driveBox = html("div", { className: "act-drive-settings" });
  private driveInputs: DriveField[] = [];
  private readonly custom: CustomForm;
  /** What was typed into each drive's settings, by pointer, kept while switching drives. */
  private readonly typed = new Map<string, string>();
  private lastCatalogue: string = NONE;

  constructor(
    public joints: string[],
    private readonly info: { type: JointType | undefined; canKnee: boolean; ankleRoll: string | undefined },
    private readonly catalogue: readonly ActuatorSpec[],
    initial: JointSizingIn,
    units: EffortUnits,
    private readonly onChange: () => void,
    /** The drive switched to or from the parallel ankle: the rows must be rebuilt. */
    private readonly onRegroup: (group: GroupControl) => void,
    /** The group's settings were just asked for (a custom actuator, a drive with settings): show them. */
    private readonly onReveal: (group: GroupControl) => void,
  ) {
    this.custom = new CustomForm(`custom_${joints[0] ?? "joint"}`, units, onChange);
    this.driveSelect.dataset.pointer = "/drive/type";
    this.actuatorSelect.dataset.pointer = "/actuator";
    this.driveSelect.className = "act-drive";
    this.actuatorSelect.className = "act-actuator";
    this.driveSelect.title = "How the actuator drives the joint";
    this.actuatorSelect.title = "The actuator: a catalogue entry that fits the drive, none (a recommendation only), or your own";
    const drives: DriveType[] = ["direct", "gear"];
    if (info.canKnee) drives.push("ball_screw_knee");
    if (info.ankleRoll !== undefined || joints.length === 2) drives.push("parallel_ankle");
    drives.push("linear_link");
    for (const type of drives) this.driveSelect.append(new Option(type === "parallel_ankle" ? `${DRIVE_LABEL[type]}, with ${info.ankleRoll ?? joints[1]}` : DRIVE_LABEL[type], type));
    const drive: DriveSpec = initial.drive ?? { type: "direct" };
    this.driveSelect.value = drive.type;
    this.writeDrive(drive);
    this.buildActuators();
    this.writeActuator(initial.actuator ?? null);
    this.driveSelect.addEventListener("change", () => {
      const type = this.driveSelect.value as DriveType;
      if (type === "parallel_ankle" || this.joints.length === 2) {
        this.onRegroup(this);
        return;
      }
      this.buildDriveInputs();
      this.buildActuators();
      if (this.driveBox.childElementCount > 0) this.onReveal(this);
      this.onChange();
    });
    this.actuatorSelect.addEventListener("change", () => {
      const value = this.actuatorSelect.value;
      if (value === CUSTOM) this.custom.write(this.catalogue.find((a) => a.id === this.lastCatalogue));
      else this.lastCatalogue = value;
      this.showCustom();
      if (value === CUSTOM) this.onReveal(this);
      this.onChange();
    });
  }

  get driveType(): DriveType {
    return this.driveSelect.value as DriveType;
  }

  /** The row's key: its first joint. */
  get key(): string {
    return this.joints[0] ?? "";
  }

  /** Whether the row's details hold inputs the user should see (drive settings or the custom form). */
  get hasSettings(): boolean {
    return this.driveInputs.length > 0 || this.actuatorSelect.value === CUSTOM;
  }

  /** The actuator select's value: a catalogue id, NONE or CUSTOM. */
  get choice(): string {
    return this.actuatorSelect.value;
  }

  /** Picks a catalogue entry (the recommendation's "use" button). */
  pick(id: string): void {
    this.writeActuator(id);
    this.onChange();
  }

  /** The catalogue options that fit the current drive, none, and custom. */
  private buildActuators(): void {
    const keep = this.actuatorSelect.value;
    const drive = this.driveType;
    const groups = new Map<string, HTMLOptGroupElement>();
    const options: (HTMLOptionElement | HTMLOptGroupElement)[] = [new Option("none — recommend", NONE)];
    for (const spec of this.catalogue) {
      if (!fitsDrive(spec.kind, drive)) continue;
      let group = groups.get(spec.kind);
      if (group === undefined) {
        group = html("optgroup");
        group.label = KIND_GROUP[spec.kind];
        groups.set(spec.kind, group);
        options.push(group);
      }
      const option = new Option(shortName(spec.name), spec.id);
      option.title = spec.name;
      group.append(option);
    }
    options.push(new Option("custom…", CUSTOM));
    this.actuatorSelect.replaceChildren(...options);
    const still = [...this.actuatorSelect.options].some((o) => o.value === keep);
    this.actuatorSelect.value = still ? keep : NONE;
    if (keep === CUSTOM && this.custom.kind === "joint_drive" && drive !== "direct") this.actuatorSelect.value = NONE;
    this.showCustom();
  }

  private writeActuator(actuator: ActuatorRef | null): void {
    if (actuator === null) this.actuatorSelect.value = NONE;
    else if (typeof actuator === "string") {
      this.actuatorSelect.value = actuator;
      if (this.actuatorSelect.value !== actuator) this.actuatorSelect.value = NONE;
      else this.lastCatalogue = actuator;
    } else {
      this.custom.write(actuator);
      this.actuatorSelect.value = CUSTOM;
    }
    this.showCustom();
  }

  /** Sets a custom servo (the FORREST knee motor of Zhu & Thomas 2023). */
  useServo(name: string, stallNm: number, noLoadRadps: number): void {
    this.custom.writeServo(name, stallNm, noLoadRadps);
    this.actuatorSelect.value = CUSTOM;
    this.showCustom();
    this.onReveal(this);
    this.onChange();
  }

  private showCustom(): void {
    const parts: HTMLElement[] = [this.driveBox];
    if (this.actuatorSelect.value === CUSTOM) parts.push(this.custom.root);
    this.settings.replaceChildren(...parts);
  }

  private writeDrive(drive: DriveSpec): void {
    this.typed.clear();
    const flat = (prefix: string, value: unknown): void => {
      if (typeof value === "number") this.typed.set(prefix, String(value));
      else if (value !== null && typeof value === "object") for (const [k, v] of Object.entries(value as Json)) flat(`${prefix}/${k}`, v);
    };
    flat("/drive", drive);
    // Stored as typed: millimetre fields show millimetres.
    for (const [pointer, text] of this.typed) {
      const field = driveFields(drive.type, this.info.type).find((f) => f.pointer === pointer);
      if (field?.unit === "mm") this.typed.set(pointer, String(Number((Number(text) * 1000).toPrecision(12))));
    }
    this.buildDriveInputs();
  }

  private buildDriveInputs(): void {
    const type = this.driveType;
    const specs = driveFields(type, this.info.type);
    this.driveInputs = specs.map((spec) => {
      const { field, input } = numberField({ ...spec, step: spec.unit === "mm" ? 1 : 0.01 }, spec.pointer);
      const memo = `${spec.pointer}`;
      input.value = this.typed.get(memo) ?? spec.initial ?? "";
      input.addEventListener("input", () => {
        this.typed.set(memo, input.value);
        this.onChange();
      });
      field.dataset.pointer = spec.pointer;
      return { pointer: spec.pointer, input, unit: spec.unit, field } as DriveField & { field: HTMLLabelElement };
    });
    const note = DRIVE_NOTE[type];
    const parts: HTMLElement[] = [];
    if (note !== undefined || this.driveInputs.length > 0) parts.push(html("h4", { text: `Drive: ${DRIVE_LABEL[type]}` }));
    if (note !== undefined) parts.push(html("p", { className: "muted small", text: note }));
    if (this.driveInputs.length > 0) parts.push(html("div", { className: "field-grid act-drive-grid" }, ...this.driveInputs.map((d) => d.input.closest("label") ?? d.input)));
    if (type === "ball_screw_knee") {
      const button = html("button", { text: `Use the FORREST knee motor of Zhu & Thomas 2023 (${FORREST_KNEE_MOTOR.effort} N·m, ${FORREST_KNEE_MOTOR.speed} rad/s)`, title: "The motor Table 2's 195 N·m and 1.65 rad/s at the knee imply through the ball screw at its lever-arm peak, as a custom servo." });
      button.type = "button";
      button.className = "act-knee-motor";
      button.addEventListener("click", () => this.useServo("FORREST knee motor (Zhu & Thomas 2023, implied by Table 2)", FORREST_KNEE_MOTOR.effort, FORREST_KNEE_MOTOR.speed));
      parts.push(button);
    }
    this.driveBox.replaceChildren(...parts);
  }

  /** The drive as the wire wants it; bad numbers go to `problems` with the group's pointer prefix. */
  private readDrive(prefix: string, problems: Problems): DriveSpec {
    const drive: Json = { type: this.driveType };
    const local: Problems = [];
    for (const field of this.driveInputs) {
      const value = readNumber(field.input, field.unit, local);
      if (value === undefined) continue;
      const parts = field.pointer.split("/").slice(2);
      let node = drive;
      parts.slice(0, -1).forEach((part, i) => {
        const next = parts[i + 1] ?? "";
        if (node[part] === undefined) node[part] = /^\d+$/.test(next) ? [] : {};
        node = node[part] as Json;
      });
      const last = parts[parts.length - 1] ?? "";
      node[last] = value;
    }
    if (this.driveType === "linear_link" && drive.geometry !== undefined) {
      (drive.geometry as Json).type = this.info.type === "prismatic" ? "prismatic" : "revolute";
    }
    const efficiency = drive.efficiency as Json | undefined;
    if (efficiency !== undefined && (efficiency.forward === undefined || efficiency.backward === undefined)) {
      local.push({ pointer: efficiency.forward === undefined ? "/drive/efficiency/forward" : "/drive/efficiency/backward", message: "give both efficiencies, or neither (lossless)" });
      delete drive.efficiency;
    }
    for (const p of local) problems.push({ pointer: `${prefix}${p.pointer}`, message: p.message });
    return drive as unknown as DriveSpec;
  }

  /** The group as the wire wants it (`index`: its place in `/joints`). */
  read(index: number, problems: Problems): JointSizingIn {
    const prefix = `/joints/${index}`;
    const out: JointSizingIn = { joints: [...this.joints], drive: this.readDrive(prefix, problems) };
    const choice = this.actuatorSelect.value;
    if (choice === CUSTOM) {
      const local: Problems = [];
      out.actuator = this.custom.read(local);
      for (const p of local) problems.push({ pointer: `${prefix}${p.pointer}`, message: p.message });
    } else if (choice !== NONE) {
      out.actuator = choice;
    }
    return out;
  }

  setUnits(units: EffortUnits): void {
    this.custom.setUnits(units);
  }

  /** The input a pointer relative to the group names (`/actuator/…`, `/drive/…`, `/joints`). */
  locate(rest: string): HTMLElement | null {
    if (rest.startsWith("/actuator")) {
      if (this.actuatorSelect.value === CUSTOM && rest !== "/actuator") return this.custom.locate(rest) ?? this.actuatorSelect;
      return this.actuatorSelect;
    }
    if (rest.startsWith("/drive")) {
      const exact = this.driveInputs.find((d) => d.pointer === rest || rest.startsWith(`${d.pointer}/`));
      return exact?.input ?? this.driveSelect;
    }
    return this.driveSelect;
  }
}


/** Every row: built from a request's `joints` and the robot's joints, read back into one. */
export class JointRows {
  groups: GroupControl[] = [];
  private joints: readonly JointInfo[] = [];

  constructor(
    private readonly catalogue: readonly ActuatorSpec[],
    private units: EffortUnits,
    private readonly onChange: () => void,
    /** The rows were rebuilt (a parallel ankle joined or split). */
    private readonly onRebuilt: () => void,
    /** A group's settings should show. */
    private readonly onReveal: (group: GroupControl) => void,
  ) {}

  /** Builds the rows of `request` (each group's joints, drive, actuator) for a robot with `joints`. */
  set(joints: readonly JointInfo[], request: readonly JointSizingIn[]): void {
    this.joints = joints;
    const types = new Map(joints.map((j) => [j.name, j.type]));
    this.groups = request.map(
      (group) =>
        new GroupControl(
          [...group.joints],
          {
            type: types.get(group.joints[0] ?? ""),
            canKnee: /knee/i.test(group.joints[0] ?? ""),
            ankleRoll: group.joints.length === 1 ? ankleRollOf(group.joints[0] ?? "", joints) : undefined,
          },
          this.catalogue,
          group,
          this.units,
          this.onChange,
          (g) => this.regroup(g),
          (g) => this.onReveal(g),
        ),
    );
  }

  /** The request's `joints`; bad numbers go to `problems`. */
  read(problems: Problems): JointSizingIn[] {
    return this.groups.map((g, i) => g.read(i, problems));
  }

  /** A pitch joint joins its roll joint behind a parallel ankle, or a parallel ankle splits back into two direct joints. */
  private regroup(group: GroupControl): void {
    const current = this.read([]);
    const at = this.groups.indexOf(group);
    const own = current[at];
    if (own === undefined) return;
    const type = group.driveSelect.value as DriveType;
    const keep = (actuator: ActuatorRef | null | undefined, drive: DriveType): ActuatorRef | undefined => {
      if (actuator == null) return undefined;
      const kind = typeof actuator === "string" ? this.catalogue.find((a) => a.id === actuator)?.kind : actuator.kind;
      return kind !== undefined && fitsDrive(kind, drive) ? actuator : undefined;
    };
    const next = [...current];
    if (type === "parallel_ankle" && own.joints.length === 1) {
      const roll = ankleRollOf(own.joints[0] ?? "", this.joints);
      if (roll === undefined) return;
      const merged: JointSizingIn = { joints: [own.joints[0] ?? "", roll], drive: { type: "parallel_ankle" } };
      const actuator = keep(own.actuator, "parallel_ankle");
      if (actuator !== undefined) merged.actuator = actuator;
      next.splice(at, 1, merged);
      const rollAt = next.findIndex((g, i) => i !== at && g.joints.length === 1 && g.joints[0] === roll);
      if (rollAt >= 0) next.splice(rollAt, 1);
    } else if (own.joints.length === 2) {
      const [pitch = "", roll = ""] = own.joints;
      const split: JointSizingIn = { joints: [pitch], drive: { type } as DriveSpec };
      const actuator = keep(own.actuator, type);
      if (actuator !== undefined) split.actuator = actuator;
      next.splice(at, 1, split, { joints: [roll], drive: { type: "direct" } });
    }
    this.set(this.joints, next);
    this.onRebuilt();
    const regrouped = this.groups[at];
    if (regrouped !== undefined && regrouped.driveType === "parallel_ankle") this.onReveal(regrouped);
    this.onChange();
  }

  setUnits(units: EffortUnits): void {
    this.units = units;
    for (const g of this.groups) g.setUnits(units);
  }

  /** The input a `/joints/…` pointer names. */
  locate(pointer: string): HTMLElement | null {
    const match = /^\/joints\/(\d+)(.*)$/.exec(pointer);
    if (match === null) return this.groups[0]?.actuatorSelect ?? null;
    const group = this.groups[Number(match[1])];
    return group?.locate(match[2] ?? "") ?? null;
  }
}
