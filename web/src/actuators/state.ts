// The Actuators page's input, its presets and its permalink.
//
// The input is the `POST /v1/actuators/size` request exactly as it is sent
// (SI units; `series` is the page's own and left out), plus which source the
// plan came from and the display units. A permalink is `#/actuators?s=`
// followed by that JSON, compressed (`shared/permalink`); opening it
// restores every joint's drive and actuator and re-sizes.
import { DEFAULT_EFFORT_UNITS, type EffortUnits } from "../shared/format";
import { decodeState, encodeState } from "../shared/permalink";
import { SPEC_DEFAULTS } from "../spec-defaults";
import type { ActuatorSpec, DriveSpec, GaitPlanRequest, JointSizingIn, SizingRequest } from "../shared/schema";

export type DriveType = DriveSpec["type"];

/** A robot, a walk and the actuator each joint gets. */
export interface SizingPreset {
  id: string;
  label: string;
  /** Where its numbers come from. */
  title: string;
  plan: GaitPlanRequest;
  /** The catalogue id a joint gets (null: none, recommend), by joint name. */
  actuatorOf: (joint: string) => string | null;
}

/** The joint drives of Table 2 in Zhu & Thomas 2023 (FORREST), by the FORREST preset's joint names (`l_hip_yaw` → hip 1, …). */
const TABLE_2: readonly [RegExp, string][] = [
  [/hip_yaw$/, "forrest_hip_1"],
  [/hip_roll$/, "forrest_hip_2"],
  [/hip_pitch$/, "forrest_hip_3"],
  [/knee$/, "forrest_knee"],
  [/ankle_pitch$/, "forrest_ankle_1"],
  [/ankle_roll$/, "forrest_ankle_2"],
];

export const SIZING_PRESETS: readonly SizingPreset[] = [
  {
    id: "forrest-table2",
    label: "FORREST, Zhu & Thomas 2023 walk, Table 2 drives",
    title:
      "Zhu & Thomas 2023 (FORREST): the FORREST preset walking 4 steps of 0.2 m, 0.24 m between the feet, 0.8 s single + 0.2 s double support, " +
      "CoM at 0.7 m, the extended capture-point generator (the other settings are the core's defaults). Every joint gets its Table 2 joint drive, " +
      "rated at the joint (max torque and max speed, published separately), direct: hip 1 = hip yaw, hip 2 = hip roll, hip 3 = hip pitch, knee, " +
      "ankle 1 = ankle pitch, ankle 2 = ankle roll. Safety factor 1.5.",
    plan: {
      robot: { preset: "forrest" },
      walk: { steps: 4, step_length_m: 0.2, step_width_m: 0.24, single_support_s: 0.8, double_support_s: 0.2 },
      com_height_m: 0.7,
      generator: { type: "extended_capture_point" },
    },
    actuatorOf: (joint) => TABLE_2.find(([pattern]) => pattern.test(joint))?.[1] ?? null,
  },
  {
    id: "hobby-servo",
    label: "Hobby servo biped: ITU Biped, HS-645MG everywhere",
    title:
      "The ITU Biped preset (Şanlıtürk & Kocabaş 2024) walking the Gait page's Şanlıtürk & Kocabaş 2024 preset's 6 steps of 0.3 m (0.065 m between the feet, CoG at 0.45 m, 0.075 m step height, " +
      "0.8 s + 0.2 s per step, 3D-LIPM) with a Hitec HS-645MG on every joint, directly on the horn: what a student building a servo biped would try first. " +
      "Expect it to fail, with the reason per joint.",
    plan: {
      robot: { preset: "itu-biped" },
      walk: { steps: 6, step_length_m: 0.3, step_width_m: 0.065, single_support_s: 0.8, double_support_s: 0.2, first_swing: "right" },
      com_height_m: 0.45,
      step_height_m: 0.075,
      generator: { type: "lipm" },
    },
    actuatorOf: () => "hitec_hs645mg",
  },
];

/** The safety factor of the presets: the core's default. */
export const DEFAULT_SAFETY_FACTOR: number = SPEC_DEFAULTS.SizingRequest.safety_factor;

/**
 * The FORREST knee motor of Zhu & Thomas 2023, implied by Table 2 (195 N·m and 1.65 rad/s at the
 * knee, through the ball screw at its lever-arm peak): the knee-curve view's
 * default actuator limits.
 */
export const FORREST_KNEE_MOTOR = { effort: 1.204, speed: 267.9 } as const;

/** Where the plan came from: a preset's id, the Gait page's plan, or a permalink. */
export type SourceId = string;
export const GAIT_SOURCE = "gait";
export const LINK_SOURCE = "link";

/** The page's whole input. */
export interface ActuatorsInput {
  source: SourceId;
  request: SizingRequest;
  units: EffortUnits;
}

/** A preset's request for a robot's joints: every joint in its own group, direct, with the preset's actuator. */
export function presetRequest(preset: SizingPreset, jointNames: readonly string[]): SizingRequest {
  return {
    plan: structuredClone(preset.plan),
    joints: jointNames.map((name) => {
      const actuator = preset.actuatorOf(name);
      return actuator === null ? { joints: [name], drive: { type: "direct" } } : { joints: [name], drive: { type: "direct" }, actuator };
    }),
    safety_factor: DEFAULT_SAFETY_FACTOR,
  };
}

/** Every joint in its own group, direct, no actuator (a recommendation only). */
export function recommendOnly(jointNames: readonly string[]): JointSizingIn[] {
  return jointNames.map((name) => ({ joints: [name], drive: { type: "direct" } }));
}

/**
 * Whether a catalogue entry fits a drive: a joint drive is rated at the
 * joint, so only directly; a linear actuator only behind a linear link; a
 * servo or motor behind any rotary drive.
 */
export function fitsDrive(kind: ActuatorSpec["kind"], drive: DriveType): boolean {
  switch (kind) {
    case "joint_drive":
      return drive === "direct";
    case "linear_actuator":
      return drive === "linear_link";
    case "rotary_servo":
      return drive !== "linear_link";
  }
}

/** The permalink format's version. */
const VERSION = 1;

/** The `s` parameter of a permalink. */
export function encodeActuators(input: ActuatorsInput): Promise<string> {
  return encodeState({ v: VERSION, source: input.source, request: input.request, units: input.units });
}

/** Reads an `s` parameter. Only the envelope is checked here; the request is the core's to judge. */
export async function decodeActuators(text: string): Promise<ActuatorsInput | { error: string }> {
  let parsed: unknown;
  try {
    parsed = await decodeState(text);
  } catch (error) {
    return { error: error instanceof Error ? error.message : String(error) };
  }
  if (parsed === null || typeof parsed !== "object") return { error: "the link's state is not a JSON object" };
  const { v, source, request, units } = parsed as { v?: unknown; source?: unknown; request?: unknown; units?: unknown };
  if (v !== VERSION) return { error: `the link's state has version ${JSON.stringify(v)}; this page reads version ${VERSION}` };
  if (request === null || typeof request !== "object" || Array.isArray(request)) return { error: "the link's state has no request object" };
  const u = (units ?? {}) as Partial<EffortUnits>;
  return {
    source: typeof source === "string" ? source : LINK_SOURCE,
    request: request as SizingRequest,
    units: {
      torque: u.torque === "kgcm" ? "kgcm" : DEFAULT_EFFORT_UNITS.torque,
      speed: u.speed === "rpm" ? "rpm" : DEFAULT_EFFORT_UNITS.speed,
    },
  };
}
