// Number inputs of the Actuators page whose display unit follows the page's
// torque and speed toggles (N·m ↔ kg·cm, rad/s ↔ rpm): the value is kept in
// the wire's SI unit and re-shown when the unit changes, so toggling back
// and forth never drifts. The conversions are `shared/format.ts`'s.
import { html } from "../shared/dom";
import type { FieldError } from "../shared/schema";
import { type EffortUnits, effortScale } from "../shared/format";

/** Rounds away binary noise in a converted display value. */
const clean = (value: number): number => Number(value.toPrecision(7));

export class EffortInput {
  readonly field: HTMLLabelElement;
  readonly input: HTMLInputElement;
  private readonly unitLabel: HTMLElement;
  private factor = 1;
  /** The value in wire units, or undefined when the field is empty or not a number. */
  private wire: number | undefined;

  constructor(
    spec: { label: string; title: string; placeholder?: string; step?: number },
    /** The wire unit: `N·m` or `rad/s` (or any unit `effortScale` passes through, e.g. `N`, `V`, `kg`). */
    private readonly wireUnit: string,
    pointer: string,
    units: EffortUnits,
    onInput: () => void,
  ) {
    this.input = html("input");
    this.input.type = "number";
    this.input.step = String(spec.step ?? "any");
    this.input.inputMode = "decimal";
    this.input.dataset.pointer = pointer;
    this.input.placeholder = spec.placeholder ?? "";
    this.unitLabel = html("small", { className: "unit-label" });
    this.field = html("label", { className: "field", title: spec.title }, html("span", {}, spec.label, " ", this.unitLabel), this.input);
    this.input.addEventListener("input", () => {
      const text = this.input.value.trim();
      const display = Number(text);
      this.wire = text === "" || !Number.isFinite(display) ? undefined : display / this.factor;
      onInput();
    });
    this.setUnits(units);
  }

  /** Shows the value in the units' display unit. */
  setUnits(units: EffortUnits): void {
    const { factor, unit } = effortScale(this.wireUnit, units);
    this.factor = factor;
    this.unitLabel.textContent = `[${unit}]`;
    if (this.wire !== undefined) this.input.value = String(clean(this.wire * factor));
  }

  /** Sets the value (wire units); undefined empties the field. */
  write(wire: number | null | undefined): void {
    this.wire = wire ?? undefined;
    this.input.value = this.wire === undefined ? "" : String(clean(this.wire * this.factor));
  }

  /** The value in wire units; undefined when empty. A field that is not a number is reported in `problems`. */
  read(problems: FieldError[], required = false): number | undefined {
    const text = this.input.value.trim();
    const pointer = this.input.dataset.pointer ?? "";
    if (this.input.validity.badInput || (text !== "" && !Number.isFinite(Number(text)))) {
      problems.push({ pointer, message: `“${text}” is not a number` });
      return undefined;
    }
    if (text === "") {
      if (required) problems.push({ pointer, message: "needs a number" });
      return undefined;
    }
    return this.wire;
  }
}
