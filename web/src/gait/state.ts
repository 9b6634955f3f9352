// The Gait page's whole input, its presets, and its permalink encoding.
//
// The input is the `POST /v1/gait/plan` request of the main plan, exactly as
// it is sent (SI units, fields left out where the core's default applies),
// plus the generator to compare with. A permalink is `#/gait?s=` followed by
// that JSON, compressed (`shared/permalink`); loading it restores every field and runs the plan.
// The CoM IK option (`com_ik`) is a field of the request like any other, so
// links carry it, and the comparison plan (the same request with another
// generator) is solved with it too; links from before it have none.
import { decodeState, encodeState } from "../shared/permalink";
import type { GaitPlanRequest, GeneratorIn } from "../shared/schema";

export interface GaitInput {
  /** The main plan's request. */
  request: GaitPlanRequest;
  /** The generator of the comparison plan, run on the same request; null for none. */
  compare: GeneratorIn | null;
}

/** The permalink format's version, so old links can be read when the format changes. */
const VERSION = 1;

/**
 * A paper's walk. The presets ask for joint trajectories by exact Newton CoM
 * IK (gaitlab's choice, so the walking figure shows the robot's legs);
 * a walk typed in by hand keeps whatever the form's selector says.
 */
export interface GaitPreset {
  id: string;
  label: string;
  /** Where each value comes from, and what the paper leaves open. */
  title: string;
  request: GaitPlanRequest;
}

export const PRESETS: readonly GaitPreset[] = [
  {
    id: "sanliturk-kocabas-2024",
    label: "Şanlıtürk & Kocabaş 2024 (ITU Biped)",
    title:
      "Şanlıtürk & Kocabaş 2024, section 2.3 (Figure 3) and Table 3: 6 steps of 0.3 m, 0.065 m between the feet, CoG height 0.45 m, " +
      "step height 0.075 m, first step with the right leg, 3D-LIPM. The paper gives no step timing: " +
      "0.8 s single + 0.2 s double support are gaitlab's choice. Joint trajectories: Newton CoM IK (gaitlab's choice; the paper's CCGD is in the selector).",
    request: {
      robot: { preset: "itu-biped" },
      walk: {
        steps: 6,
        step_length_m: 0.3,
        step_width_m: 0.065,
        single_support_s: 0.8,
        double_support_s: 0.2,
        first_swing: "right",
      },
      com_height_m: 0.45,
      step_height_m: 0.075,
      dt_s: 0.005,
      generator: { type: "lipm" },
      com_ik: { method: "newton" },
    },
  },
  {
    id: "zhu-thomas-2023",
    label: "Zhu & Thomas 2023 (FORREST)",
    title:
      "Zhu & Thomas 2023 (FORREST), sections 5 and 6.3: steps of 20 cm, 1 s per step (here 0.8 s single + 0.2 s double support), " +
      "two steps from 1 s to 3 s, the extended capture-point generator, and the CoM lowered from its initial height to a constant one. " +
      "The heights (0.77 m → 0.70 m), the step width (0.24 m) and the step height (0.05 m) are gaitlab's readings of the figures " +
      "and the model, not numbers printed in the text. Joint trajectories: Newton CoM IK (gaitlab's choice).",
    request: {
      robot: { preset: "forrest" },
      walk: {
        steps: 2,
        step_length_m: 0.2,
        step_width_m: 0.24,
        single_support_s: 0.8,
        double_support_s: 0.2,
      },
      com_height_m: 0.7,
      step_height_m: 0.05,
      dt_s: 0.005,
      generator: { type: "extended_capture_point", initial_com_height_m: 0.77 },
      com_ik: { method: "newton" },
    },
  },
];

/** The comparison plan's request: the main one with the other generator. */
export function compareRequest(input: GaitInput): GaitPlanRequest | null {
  return input.compare === null ? null : { ...input.request, generator: input.compare };
}

/** The `s` parameter of a permalink. */
export function encodeInput(input: GaitInput): Promise<string> {
  return encodeState({ v: VERSION, request: input.request, compare: input.compare });
}

/**
 * Reads an `s` parameter. Only the envelope is checked here; the request
 * itself is the core's to judge, and its problems show like any other.
 */
export async function decodeInput(text: string): Promise<GaitInput | { error: string }> {
  let parsed: unknown;
  try {
    parsed = await decodeState(text);
  } catch (error) {
    return { error: error instanceof Error ? error.message : String(error) };
  }
  if (parsed === null || typeof parsed !== "object") return { error: "the link's state is not a JSON object" };
  const { v, request, compare } = parsed as { v?: unknown; request?: unknown; compare?: unknown };
  if (v !== VERSION) return { error: `the link's state has version ${JSON.stringify(v)}; this page reads version ${VERSION}` };
  if (request === null || typeof request !== "object" || Array.isArray(request)) return { error: "the link's state has no request object" };
  if (compare != null && (typeof compare !== "object" || Array.isArray(compare))) return { error: "the link's comparison generator is not an object" };
  return { request: request as GaitPlanRequest, compare: (compare ?? null) as GeneratorIn | null };
}
