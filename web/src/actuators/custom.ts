// The Actuators page's custom-actuator form, one per joint group: a name,
// how it is rated — a servo or motor (a torque–speed line from its stall
// torque to its no-load speed, at a supply voltage) or a joint drive (a box:
// peak torque and maximum speed, direct drive only) — its continuous torque
// and mass where known. It starts from the catalogue entry chosen before,
// and reads back into the request's inline `ActuatorSpec`; its inputs
// follow the page's unit toggles.
import { shortName } from "./catalogue";
import { EffortInput } from "./inputs";
import { html } from "../shared/dom";
import type { EffortUnits } from "../shared/format";
import type { ActuatorSpec, FieldError } from "../shared/schema";

type Problems = FieldError[];
type Json = Record<string, unknown>;

/** The custom actuator form: name, shape, ratings, mass. */
export class CustomForm {
  readonly root: HTMLElement;
  private readonly name = html("input");
  private readonly shape = html("select");
  private readonly supply: EffortInput;
  private readonly peak: EffortInput;
  private readonly speed: EffortInput;
  private readonly continuous: EffortInput;
  private readonly mass: EffortInput;

  constructor(
    private readonly id: string,
    units: EffortUnits,
    onChange: () => void,
  ) {
    this.name.type = "text";
    this.name.value = "Custom actuator";
    this.name.dataset.pointer = "/actuator/name";
    this.name.addEventListener("input", onChange);
    this.shape.append(new Option("servo or motor: a line from stall torque to no-load speed", "rotary_servo"), new Option("joint drive: peak torque and maximum speed (a box; direct drive only)", "joint_drive"));
    this.shape.dataset.pointer = "/actuator/kind";
    this.shape.addEventListener("change", () => {
      this.relabel();
      onChange();
    });
    this.supply = new EffortInput({ label: "Supply", title: "The supply voltage this rating holds at (a servo's rating names one).", placeholder: "12" }, "V", "/actuator/ratings/0/supply_v", units, onChange);
    this.peak = new EffortInput({ label: "Stall torque", title: "Torque at zero speed: the peak check's rating." }, "N·m", "/actuator/ratings/0/stall_torque_nm", units, onChange);
    this.speed = new EffortInput({ label: "No-load speed", title: "Speed at zero torque; empty: only the peak is checked." }, "rad/s", "/actuator/ratings/0/no_load_speed_radps", units, onChange);
    this.continuous = new EffortInput({ label: "Continuous torque", title: "Torque sustained indefinitely: the RMS check's rating; empty: not rated.", placeholder: "not rated" }, "N·m", "/actuator/continuous_torque_nm", units, onChange);
    this.mass = new EffortInput({ label: "Mass", title: "Mass (kg), for the record; empty: unknown.", placeholder: "unknown" }, "kg", "/actuator/mass_kg", units, onChange);
    const nameField = html("label", { className: "field act-custom-name" }, html("span", { text: "Name" }), this.name);
    const shapeField = html("label", { className: "field act-custom-shape" }, html("span", { text: "Rated as" }), this.shape);
    this.root = html(
      "fieldset",
      { className: "act-custom" },
      html("legend", { text: "Custom actuator" }),
      nameField,
      shapeField,
      html("div", { className: "field-grid act-custom-grid" }, this.peak.field, this.speed.field, this.continuous.field, this.mass.field, this.supply.field),
    );
    this.relabel();
  }

  private relabel(): void {
    const servo = this.shape.value === "rotary_servo";
    this.supply.field.hidden = !servo;
    const [peakLabel, speedLabel] = servo ? ["Stall torque", "No-load speed"] : ["Peak torque", "Maximum speed"];
    const peakCaption = this.peak.field.querySelector("span")?.firstChild;
    const speedCaption = this.speed.field.querySelector("span")?.firstChild;
    if (peakCaption) peakCaption.textContent = peakLabel;
    if (speedCaption) speedCaption.textContent = speedLabel;
    const base = `/actuator/ratings/0/`;
    this.peak.input.dataset.pointer = `${base}${servo ? "stall_torque_nm" : "max_torque_nm"}`;
    this.speed.input.dataset.pointer = `${base}${servo ? "no_load_speed_radps" : "max_speed_radps"}`;
  }

  get kind(): "rotary_servo" | "joint_drive" {
    return this.shape.value === "joint_drive" ? "joint_drive" : "rotary_servo";
  }

  /** Fills the form from an actuator (a catalogue entry to start from, or a custom one from a link). */
  write(spec: ActuatorSpec | undefined): void {
    if (spec === undefined || spec.kind === "linear_actuator") {
      this.shape.value = "rotary_servo";
      this.supply.write(12);
      this.peak.write(2);
      this.speed.write(6);
      this.continuous.write(undefined);
      this.mass.write(undefined);
    } else if (spec.kind === "rotary_servo") {
      const rating = spec.ratings[spec.ratings.length - 1];
      this.shape.value = "rotary_servo";
      this.supply.write(rating?.supply_v);
      this.peak.write(rating?.stall_torque_nm);
      this.speed.write(rating?.no_load_speed_radps);
      this.continuous.write(spec.continuous_torque_nm);
      this.mass.write(spec.mass_kg);
    } else {
      const rating = spec.ratings[0];
      this.shape.value = "joint_drive";
      this.supply.write(rating?.supply_v ?? 12);
      this.peak.write(rating?.max_torque_nm);
      this.speed.write(rating?.max_speed_radps);
      this.continuous.write(spec.continuous_torque_nm);
      this.mass.write(spec.mass_kg);
    }
    this.name.value = spec === undefined ? "Custom actuator" : spec.id.startsWith("custom") ? spec.name : `Custom, from ${shortName(spec.name)}`;
    this.relabel();
  }

  /** A servo with the given limits (the button for the FORREST knee motor of Zhu & Thomas 2023). */
  writeServo(name: string, stallNm: number, noLoadRadps: number): void {
    this.write(undefined);
    this.name.value = name;
    this.peak.write(stallNm);
    this.speed.write(noLoadRadps);
  }

  read(problems: Problems): ActuatorSpec {
    const name = this.name.value.trim() || "Custom actuator";
    const peak = this.peak.read(problems, true) ?? 0;
    const speed = this.speed.read(problems, this.kind === "joint_drive");
    const continuous = this.continuous.read(problems);
    const mass = this.mass.read(problems);
    const extra: Json = {};
    if (continuous !== undefined) extra.continuous_torque_nm = continuous;
    if (mass !== undefined) extra.mass_kg = mass;
    if (this.kind === "joint_drive") {
      return { kind: "joint_drive", id: this.id, name, ratings: [{ max_torque_nm: peak, max_speed_radps: speed ?? 0 }], ...extra } as ActuatorSpec;
    }
    const supply = this.supply.read(problems, true) ?? 0;
    const rating: Json = { supply_v: supply, stall_torque_nm: peak };
    if (speed !== undefined) rating.no_load_speed_radps = speed;
    return { kind: "rotary_servo", id: this.id, name, ratings: [rating], ...extra } as unknown as ActuatorSpec;
  }

  setUnits(units: EffortUnits): void {
    for (const input of [this.supply, this.peak, this.speed, this.continuous, this.mass]) input.setUnits(units);
  }

  locate(rest: string): HTMLElement | null {
    if (rest === "/actuator/name") return this.name;
    if (rest === "/actuator/kind") return this.shape;
    const inputs = [this.supply, this.peak, this.speed, this.continuous, this.mass].map((i) => i.input);
    return inputs.find((i) => i.dataset.pointer === rest) ?? inputs.find((i) => rest.startsWith(i.dataset.pointer ?? "\u0000")) ?? null;
  }
}
