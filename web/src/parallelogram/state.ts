// The Parallelogram page's input, the paper's numbers it is compared with,
// and its permalink.
//
// The input is the three requests exactly as they are sent (SI units and
// radians; fields left out where the core's default applies): the
// configuration explorer's `POST /v1/parallelogram/configuration`, the
// static gait's `POST /v1/parallelogram/gait` and the turn's
// `POST /v1/parallelogram/turn`. A permalink is `#/parallelogram?s=`
// followed by that JSON, compressed (`shared/permalink`); opening it
// restores every input and re-runs the three.
import { SPEC_DEFAULTS } from "../spec-defaults";
import { decodeState, encodeState } from "../shared/permalink";
import type { ParallelogramConfigurationRequest, ParallelogramGaitRequest, ParallelogramTurnRequest } from "../shared/schema";

/** The page's whole input. */
export interface ParallelogramInput {
  config: ParallelogramConfigurationRequest;
  gait: ParallelogramGaitRequest;
  turn: ParallelogramTurnRequest;
}

/** Fig. 10's legend, phase by phase (the swing foot W, the stance foot S). */
export const PHASE_LEGEND: Readonly<Record<number, string>> = {
  1: "CoG over the stance foot",
  2: "the swing foot rises",
  3: "swing forward to beside the stance foot, legs vertical",
  4: "swing on to the landing point, lowering",
  5: "the foot lowers to the ground",
  6: "the CoG moves over the new stance foot",
};

/** Where the paper's comparison numbers come from. */
export const PAPER_SOURCE = "Virgala et al. 2022 §7, SolidWorks Motion";

/**
 * Virgala et al. 2022's own results (§7 and §7.1), SI: the largest ankle-servo torque
 * of its SolidWorks Motion step (585 N·mm at 9.95 s) against the HS-645MG's
 * 9.6 kg·cm at 6 V (942 N·mm); the largest linear-actuator force (12 N)
 * against the Firgelli L12's 24.5 N; the largest pad-servo torque of its 30°
 * turn in 2 s (28.5 N·mm) against the HS-82MG's 3.4 kg·cm at 6 V (333.5 N·mm).
 */
export const PAPER = {
  ankleTorqueNm: 0.585,
  ankleTorqueTs: 9.95,
  ankleRatingNm: 0.942,
  linearForceN: 12,
  linearRatingN: 24.5,
  padTorqueNm: 0.0285,
  padRatingNm: 0.3335,
  /** §6.2: the CoG's miss after the first and the second pass. */
  pass1M: 0.001,
  pass2M: 0.0001,
} as const;

/** The core's defaults of the gait request and its actuators (the spec's `default`s), shown as placeholders. */
export const GAIT_DEFAULTS = {
  ...SPEC_DEFAULTS.ParallelogramGaitRequest,
  safety_factor: SPEC_DEFAULTS.ParallelogramActuatorsIn.safety_factor,
  supply_v: SPEC_DEFAULTS.ParallelogramActuatorsIn.supply_v,
} as const;

/** The core's defaults of the turn request. */
export const TURN_DEFAULTS = SPEC_DEFAULTS.ParallelogramTurnRequest;

/** The explorer's first configuration: the right foot 40 mm ahead, the CoG midway, flat ground. */
export const DEFAULT_CONFIG: ParallelogramConfigurationRequest = {
  x_p_m: 0.04,
  y_p_m: 0,
  v_z_m: 0.09,
  x_t_m: 0.02,
  slope_rad: 0,
  support: "left",
  method: "two_pass",
};

/** The permalink format's version. */
const VERSION = 1;

/** The `s` parameter of a permalink. */
export function encodeParallelogram(input: ParallelogramInput): Promise<string> {
  return encodeState({ v: VERSION, config: input.config, gait: input.gait, turn: input.turn });
}

const isObject = (value: unknown): value is Record<string, unknown> => value !== null && typeof value === "object" && !Array.isArray(value);

/** Reads an `s` parameter. Only the envelope is checked here; the requests are the core's to judge. */
export async function decodeParallelogram(text: string): Promise<ParallelogramInput | { error: string }> {
  let parsed: unknown;
  try {
    parsed = await decodeState(text);
  } catch (error) {
    return { error: error instanceof Error ? error.message : String(error) };
  }
  if (!isObject(parsed)) return { error: "the link's state is not a JSON object" };
  const { v, config, gait, turn } = parsed;
  if (v !== VERSION) return { error: `the link's state has version ${JSON.stringify(v)}; this page reads version ${VERSION}` };
  if (!isObject(config) || !isObject(gait)) return { error: "the link's state lacks the configuration or the gait request" };
  return {
    config: config as unknown as ParallelogramConfigurationRequest,
    gait: gait as ParallelogramGaitRequest,
    turn: (isObject(turn) ? turn : {}) as ParallelogramTurnRequest,
  };
}
