// What the Gait page's displays share: a plan as shown (its role, its name in
// legends, the request it answers), the colours and line styles of each
// quantity, and small lookups over a plan (phase at a sample, sole outline at
// a pose). Display code only; every number comes from the core's response.
import type { PlannedGait } from "./columns";
import type { PlanRole } from "./form";
import type { GaitPlanRequest, PhaseOut, SideName } from "../shared/schema";

export interface ShownPlan {
  role: PlanRole;
  /** The name in legends and table heads. */
  name: string;
  request: GaitPlanRequest;
  gait: PlannedGait;
  /** Page → worker → page, including the transfer (s). */
  roundTripS: number;
}

/** The quantities drawn against time and in the plane, and how. */
export const QUANTITIES = {
  com: { label: "CoM", color: "#111827", width: 1.8 },
  zmpRef: { label: "ZMP reference", color: "#7c3aed", width: 1.6 },
  zmp: { label: "ZMP implied", color: "#db2777", width: 1.1 },
  cp: { label: "capture point", color: "#0e7490", width: 1.5 },
} as const;

export type Quantity = keyof typeof QUANTITIES;

/** Line dash per plan: the main plan solid, the comparison dashed (canvas and SVG units: px). */
export const PLAN_DASH: Record<PlanRole, number[]> = { main: [], compare: [7, 4] };

export const SIDE_COLOR: Record<SideName, string> = { left: "#1d63c9", right: "#c2410c" };

/** Support shading: double support grey, single support tinted by the stance foot. */
export const SUPPORT_FILL = {
  double: "rgba(100, 116, 139, 0.13)",
  left: "rgba(29, 99, 201, 0.06)",
  right: "rgba(194, 65, 12, 0.06)",
} as const;

/** Sole outlines in the sole frame (x toward the toe, y left; m), per side, from the robot model. */
export type Soles = Record<SideName, number[][]>;

/** A sole outline placed at (x, y, yaw): world x–y vertices (m). */
export function soleAt(outline: readonly number[][], x: number, y: number, yaw: number): [number, number][] {
  const c = Math.cos(yaw);
  const s = Math.sin(yaw);
  return outline.map(([u = 0, v = 0]) => [x + c * u - s * v, y + s * u + c * v]);
}

/** The phase holding sample `k` (phases are in time order and cover every sample). */
export function phaseAt(phases: readonly PhaseOut[], k: number): PhaseOut | undefined {
  let lo = 0;
  let hi = phases.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if ((phases[mid]?.start_sample ?? 0) <= k) lo = mid;
    else hi = mid - 1;
  }
  return phases[lo];
}

/** A column scaled into display units (m → mm), computed once per plan. */
export function scaled(column: Float64Array | undefined, factor: number): Float64Array {
  if (column === undefined) return new Float64Array(0);
  const out = new Float64Array(column.length);
  for (let i = 0; i < column.length; i++) out[i] = (column[i] ?? 0) * factor;
  return out;
}
