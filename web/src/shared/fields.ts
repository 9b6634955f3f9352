// Form fields every page builds: a number input in a `.field` label with its
// display unit (the value on the wire is SI, `INPUT_UNITS` converts), its
// reading into wire units (an empty field leaves the value to the core; a
// field that is not a number becomes a `FieldError` at its JSON pointer),
// JSON pointers into a request, and clamping a value into a slider's range.
import { html } from "./dom";
import { INPUT_UNITS, type InputUnit } from "./format";
import type { FieldError } from "./schema";

/** A number field: its label, display unit, arrow step (display units), the core's default and a tooltip. */
export interface NumberFieldSpec {
  label: string;
  unit: InputUnit;
  step: number;
  /** The core's default, shown when the field is empty (which leaves the value to the core). */
  placeholder?: string;
  title: string;
}

/** A number field that fills the request field at a JSON pointer, e.g. `/walk/step_length_m`. */
export interface FieldSpec extends NumberFieldSpec {
  pointer: string;
}

/** A number input in a `.field` label: its unit after the label, its default as placeholder. */
export function numberField(spec: NumberFieldSpec, pointer: string): {
  field: HTMLLabelElement;
  input: HTMLInputElement;
} {
  const input = html("input");
  input.type = "number";
  input.step = String(spec.step);
  input.inputMode = "decimal";
  input.dataset.pointer = pointer;
  input.placeholder = spec.placeholder === undefined ? "" : `${spec.placeholder} (default)`;
  const unit = INPUT_UNITS[spec.unit].label;
  const caption = html("span", {}, spec.label, ...(unit === "" ? [] : [" ", html("small", { className: "unit-label", text: `[${unit}]` })]));
  const field = html("label", { className: "field", title: spec.title }, caption, input);
  return { field, input };
}

/** A core default (wire units) as a field shows it: the placeholder of an empty field. */
export function shownDefault(wire: number, unit: InputUnit): string {
  return String(INPUT_UNITS[unit].fromWire(wire));
}

/** A number input's value in wire units; undefined when empty (the core's default) or not a number. */
export function readNumber(input: HTMLInputElement, unit: InputUnit, problems: FieldError[]): number | undefined {
  if (input.validity.badInput) {
    problems.push({ pointer: input.dataset.pointer ?? "", message: "not a number" });
    return undefined;
  }
  const text = input.value.trim();
  if (text === "") return undefined;
  const display = Number(text);
  if (!Number.isFinite(display)) {
    problems.push({ pointer: input.dataset.pointer ?? "", message: `“${text}” is not a finite number` });
    return undefined;
  }
  return INPUT_UNITS[unit].toWire(display);
}

export type Json = Record<string, unknown>;

/** The value at a JSON pointer of `root` (undefined where the path stops). */
export function getPointer(root: unknown, pointer: string): unknown {
  let node: unknown = root;
  for (const part of pointer.split("/").slice(1)) {
    if (node === null || typeof node !== "object") return undefined;
    node = (node as Json)[part];
  }
  return node;
}

/** Sets the value at a JSON pointer of `root`, making the objects on the way. */
export function setPointer(root: Json, pointer: string, value: unknown): void {
  const parts = pointer.split("/").slice(1);
  let node = root;
  for (const part of parts.slice(0, -1)) {
    const next = node[part];
    if (next === null || typeof next !== "object") node[part] = {};
    node = node[part] as Json;
  }
  const last = parts[parts.length - 1];
  if (last !== undefined) node[last] = value;
}

/** `value` clamped into [lo, hi]. */
export function clamp(value: number, lo: number, hi: number): number {
  return Math.max(lo, Math.min(hi, value));
}
