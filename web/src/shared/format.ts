// Display units. The wire and the core speak SI and radians (ARCHITECTURE.md,
// invariant 1); degrees, millimetres and rounding live here and only here.
import type { JointType } from "./schema";

const MINUS = "\u2212";

/** `value` with `digits` decimals, a true minus sign, and no "−0.0". */
export function fixed(value: number, digits: number): string {
  const text = value.toFixed(digits);
  if (Number(text) === 0) return (0).toFixed(digits);
  return text.replace("-", MINUS);
}

/** Metres shown as millimetres. */
export function mm(metres: number, digits = 1): string {
  return fixed(metres * 1000, digits);
}

/** Metres shown as centimetres. */
export function cm(metres: number, digits = 1): string {
  return fixed(metres * 100, digits);
}

/** Radians shown as degrees. */
export function deg(radians: number, digits = 1): string {
  return fixed((radians * 180) / Math.PI, digits);
}

/** Degrees (a display value) to radians (the wire's). */
export function degToRad(degrees: number): number {
  return (degrees * Math.PI) / 180;
}

/** Radians (the wire's) to degrees (a display value). */
export function radToDeg(radians: number): number {
  return (radians * 180) / Math.PI;
}

/** `fixed`, with a "+" on positive values (slopes: + uphill, − downhill). */
export function signed(value: number, digits: number): string {
  const text = fixed(value, digits);
  return Number(text) > 0 ? `+${text}` : text;
}

/** A point (m, world) as `x …, y …, z … mm`. */
export function pointMm(p: readonly number[]): string {
  const [x = 0, y = 0, z = 0] = p;
  return `x ${mm(x)} mm, y ${mm(y)} mm, z ${mm(z)} mm`;
}

/** The unit a joint's slider shows. */
export function jointUnit(type: JointType): string {
  return type === "prismatic" ? "mm" : "°";
}

/** Joint position from the slider's unit (° or mm) to the wire's (rad or m). */
export function toWire(type: JointType, display: number): number {
  return type === "prismatic" ? display / 1000 : (display * Math.PI) / 180;
}

/** Joint position from the wire's unit (rad or m) to the slider's (° or mm). */
export function fromWire(type: JointType, wire: number): number {
  return type === "prismatic" ? wire * 1000 : (wire * 180) / Math.PI;
}

const SUPERSCRIPT: Record<string, string> = {
  "-": "\u207b",
  "0": "\u2070",
  "1": "\u00b9",
  "2": "\u00b2",
  "3": "\u00b3",
  "4": "\u2074",
  "5": "\u2075",
  "6": "\u2076",
  "7": "\u2077",
  "8": "\u2078",
  "9": "\u2079",
};

/**
 * `value` with `digits` decimals, or in scientific notation (`5.6 × 10⁻¹⁴`)
 * when it is non-zero but would print as zero, so a closed form's round-off
 * stays visible next to a numerical method's error.
 */
export function small(value: number, digits: number): string {
  if (value === 0 || Math.abs(value) >= 0.5 * 10 ** -digits) return fixed(value, digits);
  const [mantissa = "0", exponent = "0"] = value.toExponential(1).split("e");
  const power = String(Number(exponent)).replace(/./g, (c) => SUPERSCRIPT[c] ?? c);
  return `${mantissa.replace("-", MINUS)} × 10${power}`;
}

/** Seconds shown as milliseconds. */
export function ms(seconds: number, digits = 1): string {
  return fixed(seconds * 1000, digits);
}

/** Display units of the Gait and Stability pages' inputs, and their conversion to the wire's SI units. */
export type InputUnit = "mm" | "s" | "ms" | "deg" | "count" | "mps2" | "plain" | "ns" | "newton" | "kg" | "per_s";

/** Rounds away binary noise (0.065 m → 65 mm, not 65.00000000000001). */
const clean = (value: number): number => Number(value.toPrecision(12));

export const INPUT_UNITS: Record<InputUnit, { label: string; toWire: (display: number) => number; fromWire: (wire: number) => number }> = {
  mm: { label: "mm", toWire: (d) => d / 1000, fromWire: (w) => clean(w * 1000) },
  s: { label: "s", toWire: (d) => d, fromWire: clean },
  ms: { label: "ms", toWire: (d) => d / 1000, fromWire: (w) => clean(w * 1000) },
  deg: { label: "°", toWire: (d) => (d * Math.PI) / 180, fromWire: (w) => clean((w * 180) / Math.PI) },
  count: { label: "", toWire: (d) => d, fromWire: (w) => w },
  mps2: { label: "m/s²", toWire: (d) => d, fromWire: clean },
  plain: { label: "", toWire: (d) => d, fromWire: clean },
  ns: { label: "N·s", toWire: (d) => d, fromWire: clean },
  newton: { label: "N", toWire: (d) => d, fromWire: clean },
  kg: { label: "kg", toWire: (d) => d, fromWire: clean },
  per_s: { label: "1/s", toWire: (d) => d, fromWire: clean },
};

/**
 * How a CoM IK joint column is shown, from its wire unit (`rad` or `m`):
 * revolute joints in degrees (and °/s), prismatic ones in millimetres (mm/s).
 */
export function jointScale(wireUnit: string): { factor: number; unit: string } {
  return wireUnit === "m" ? { factor: 1000, unit: "mm" } : { factor: 180 / Math.PI, unit: "°" };
}

/** 1 kg·cm in N·m (a kilogram-force at one centimetre, standard gravity). */
export const NM_PER_KGCM = 0.0980665;

/** The Actuators page's torque and speed display units (its toggles). */
export interface EffortUnits {
  torque: "nm" | "kgcm";
  speed: "radps" | "rpm";
}

export const DEFAULT_EFFORT_UNITS: EffortUnits = { torque: "nm", speed: "radps" };

/**
 * How a wire quantity in `wireUnit` (the unit strings of the sizing
 * response: `N·m`, `N`, `rad/s`, `m/s`, `1`) is shown: torque in N·m or
 * kg·cm, rotary speed in rad/s or rpm, force in N, linear speed in mm/s,
 * fractions in per cent. Display = wire × factor.
 */
export function effortScale(wireUnit: string, units: EffortUnits): { factor: number; unit: string } {
  switch (wireUnit) {
    case "N·m":
      return units.torque === "kgcm" ? { factor: 1 / NM_PER_KGCM, unit: "kg·cm" } : { factor: 1, unit: "N·m" };
    case "rad/s":
      return units.speed === "rpm" ? { factor: 60 / (2 * Math.PI), unit: "rpm" } : { factor: 1, unit: "rad/s" };
    case "m/s":
      return { factor: 1000, unit: "mm/s" };
    case "1":
      return { factor: 100, unit: "%" };
    default:
      return { factor: 1, unit: wireUnit };
  }
}

/** `value` with four significant digits at most (and at most four decimals): 58.37, 595.3, 0.6000. */
export function sig4(value: number): string {
  if (value === 0 || !Number.isFinite(value)) return fixed(value, 2);
  const decimals = Math.min(4, Math.max(0, 3 - Math.floor(Math.log10(Math.abs(value)))));
  return fixed(value, decimals);
}

/** A sizing margin (available / demand) as `×1.23`; beyond ×100 as `×>100` (a joint that barely moves). */
export function marginText(margin: number): string {
  if (margin >= 100) return "×>100";
  return `×${fixed(margin, margin >= 10 ? 1 : 2)}`;
}
