// A planned gait as the page holds it: the `POST /v1/gait/plan` response with
// its per-sample arrays turned into columns (one `Float64Array` per scalar
// and per vector component), and the response text for download.
//
// The worker builds this (`toPlannedGait`) and transfers the columns' buffers
// to the page, so a 20,000-sample plan reaches the page without being parsed
// or copied on the UI thread. The column types are derived from the generated
// `TrajectoryOut` and `JointsOut`: a field the API adds to either appears
// here without code changes. The response's `joints` (CoM IK, when the
// request has `com_ik`) is split the same way: `q`, `qd` and `qdd` become
// one column per joint (in the order of `names`), `base_m` one per axis, and
// `base_yaw_rad`, `com_residual_m` and `iterations` one column each.
import type { GaitPlanResponse, JointsOut, TrajectoryOut } from "../shared/schema";

/** Per-sample numbers → one column; per-sample vectors → one column per component; other arrays as they are. */
export type Columns<T> = {
  [K in keyof T]: T[K] extends number[] ? Float64Array : T[K] extends number[][] ? Float64Array[] : T[K];
};

export type TrajectoryColumns = Columns<TrajectoryOut>;

/** The CoM IK joints as columns: `q[j][k]` is joint `names[j]` at sample k. */
export type JointColumns = Columns<JointsOut>;

/** What the worker's `gait_plan` operation delivers. */
export interface PlannedGait {
  /** The response without `trajectory` and `joints`. */
  plan: Omit<GaitPlanResponse, "trajectory" | "joints">;
  /** `trajectory`, as columns. */
  trajectory: TrajectoryColumns;
  /** `joints` (CoM IK), as columns; null when the request had no `com_ik`. */
  joints: JointColumns | null;
  /** The response exactly as the core returned it (JSON text), for download. */
  json: string;
}

function columnsOf(values: unknown, buffers: ArrayBuffer[]): unknown {
  if (!Array.isArray(values) || values.length === 0) return values;
  const first: unknown = values[0];
  if (typeof first === "number") {
    const column = Float64Array.from(values as number[]);
    buffers.push(column.buffer);
    return column;
  }
  if (Array.isArray(first) && typeof first[0] === "number") {
    const rows = values as number[][];
    return first.map((_, i) => {
      const column = new Float64Array(rows.length);
      for (let k = 0; k < rows.length; k++) column[k] = rows[k]?.[i] ?? Number.NaN;
      buffers.push(column.buffer);
      return column;
    });
  }
  return values;
}

/** Splits a response into summary and columns; `buffers` are the columns' buffers, to transfer. */
export function toPlannedGait(response: GaitPlanResponse, json: string): { planned: PlannedGait; buffers: ArrayBuffer[] } {
  const { trajectory, joints, ...plan } = response;
  const buffers: ArrayBuffer[] = [];
  const split = (record: object): Record<string, unknown> => {
    const columns: Record<string, unknown> = {};
    for (const [key, values] of Object.entries(record)) columns[key] = columnsOf(values, buffers);
    return columns;
  };
  const jointColumns = joints == null ? null : (split(joints) as JointColumns);
  return { planned: { plan, trajectory: split(trajectory) as TrajectoryColumns, joints: jointColumns, json }, buffers };
}
