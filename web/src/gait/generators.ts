// The gait generators the page offers, and the inputs of each one's settings.
//
// This table is the only place the page lists generators: the two selectors
// ("generator" and "compare with"), their settings fields and the permalink
// all come from it. It is keyed by the generated `GeneratorIn["type"]`, so
// when the API gains a generator and `npm run gen:types` is run, `tsc` fails
// right here until it has an entry (that is how `zmp_qp` came in); adding one
// is a few lines: a label, a description and its settings (each a wire field
// of that generator, with its display unit and the core's default as the
// placeholder).
import type { InputUnit } from "../shared/format";
import type { GeneratorIn } from "../shared/schema";

export type GeneratorType = GeneratorIn["type"];

/** The settings fields of one generator: every key of its `GeneratorIn` variant except `type`. */
type SettingKey<T extends GeneratorType> = Exclude<keyof Extract<GeneratorIn, { type: T }>, "type">;

export interface SettingSpec<T extends GeneratorType = GeneratorType> {
  /** Wire field name (also the last segment of the field's JSON pointer, `/generator/<key>`). */
  key: SettingKey<T>;
  label: string;
  unit: InputUnit;
  /** Step of the number input's arrows, in display units. */
  step: number;
  /** Shown when the field is empty: the core's default, which an empty field leaves to the core. */
  placeholder: string;
  title: string;
}

export interface GeneratorSpec<T extends GeneratorType = GeneratorType> {
  type: T;
  /** Name in the selectors. */
  label: string;
  /** Name in legends and table heads. */
  short: string;
  /** One sentence: what it is and where it comes from. */
  description: string;
  settings: SettingSpec<T>[];
}

export const GENERATORS: { [T in GeneratorType]: GeneratorSpec<T> } = {
  lipm: {
    type: "lipm",
    short: "LIPM",
    label: "LIPM (closed form)",
    description:
      "3D linear inverted pendulum (Şanlıtürk & Kocabaş 2024, eqs 12–14), solved in closed form per phase as one boundary-value problem, at rest at both ends.",
    settings: [],
  },
  preview_control: {
    type: "preview_control",
    short: "preview control",
    label: "ZMP preview control",
    description: "Kajita et al. 2003: ZMP preview control on the cart-table model (an LQ servo with a finite preview of the reference ZMP).",
    settings: [
      { key: "preview_horizon_s", label: "Preview horizon", unit: "s", step: 0.1, placeholder: "1.6", title: "How far ahead the controller sees the reference ZMP (s); default 1.6." },
      { key: "zmp_weight", label: "ZMP weight Qe", unit: "plain", step: 0.1, placeholder: "1", title: "Weight of the ZMP tracking error Qe (1/m²); default 1." },
      { key: "jerk_weight", label: "Jerk weight R", unit: "plain", step: 1e-7, placeholder: "1e-6", title: "Weight of the CoM jerk R; default 1e-6." },
    ],
  },
  capture_point: {
    type: "capture_point",
    short: "capture point",
    label: "Capture point",
    description: "Englsberger et al. 2011: a constant ZMP per step, the capture point planned backwards from the last step, the CoM from the capture point.",
    settings: [],
  },
  extended_capture_point: {
    type: "extended_capture_point",
    short: "extended CP",
    label: "Extended capture point",
    description: "Zhu & Thomas 2023 (FORREST), eqs 37–48: a three-phase ZMP per step (ramp P0→P1, hold P1, ramp P1→P2), optionally lowering the CoM at the start.",
    settings: [
      {
        key: "ramp_in_s",
        label: "ZMP ramp-in T1",
        unit: "s",
        step: 0.05,
        placeholder: "auto",
        title: "T1, the ZMP ramp at the start of each single support (s). Empty: the double-support duration, capped at half the single support.",
      },
      {
        key: "initial_com_height_m",
        label: "Initial CoM height",
        unit: "mm",
        step: 5,
        placeholder: "= CoM height",
        title: "The CoM moves from this height to the walking CoM height during the initial double support (Zhu & Thomas 2023 lower FORREST's CoM this way). Empty: no change.",
      },
    ],
  },
  zmp_qp: {
    type: "zmp_qp",
    short: "ZMP QP",
    label: "ZMP-constrained QP",
    description:
      "Wieber 2006 style: one quadratic program over the whole plan (CoM jerk per sample), the ZMP kept inside each support polygon shrunk by a margin as hard constraints; solved with Clarabel.",
    settings: [
      { key: "margin_m", label: "Polygon margin", unit: "mm", step: 1, placeholder: "10", title: "Inward margin on every support-polygon edge; default 10 mm." },
      { key: "zmp_weight", label: "ZMP weight", unit: "plain", step: 0.1, placeholder: "1", title: "ZMP tracking weight (1/m²); default 1." },
      { key: "jerk_weight", label: "Jerk weight", unit: "plain", step: 1e-9, placeholder: "1e-8", title: "Weight of the CoM jerk; default 1e-8." },
    ],
  },
};

/** The generators in the order the selectors list them. */
export const GENERATOR_LIST: readonly GeneratorSpec[] = Object.values(GENERATORS) as GeneratorSpec[];

export function generatorSpec(type: string): GeneratorSpec | undefined {
  return GENERATOR_LIST.find((spec) => spec.type === type);
}

export function generatorLabel(type: string): string {
  return generatorSpec(type)?.label ?? type;
}
