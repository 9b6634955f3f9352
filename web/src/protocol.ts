// The messages between the page and the worker that runs the WASM core.
//
// Every operation mirrors one HTTP route; its argument and its body are the
// route's request and response bodies, so the page speaks the API's schema
// without ever calling the server.
import type { PlannedGait } from "./gait/columns";
import type {
  ActuatorList,
  ComIkRequest,
  ComIkResponse,
  DriveEvaluateRequest,
  DriveEvaluateResponse,
  ForwardKinematicsRequest,
  ForwardKinematicsResponse,
  FtCsvQuery,
  FtZmpRequest,
  FtZmpResponse,
  GaitPlanRequest,
  InverseDynamicsRequest,
  JacobianRequest,
  JacobianResponse,
  InverseDynamicsResponse,
  Health,
  MassMatrixRequest,
  MassMatrixResponse,
  MultibodyZmpRequest,
  MultibodyZmpResponse,
  ParallelogramConfigurationRequest,
  ParallelogramConfigurationResponse,
  ParallelogramForwardRequest,
  ParallelogramForwardResponse,
  ParallelogramGaitRequest,
  ParallelogramGaitResponse,
  ParallelogramPreset,
  ParallelogramTurnRequest,
  ParallelogramTurnResponse,
  Problem,
  PushRequest,
  PushResponse,
  RobotList,
  RobotModel,
  RneaRequest,
  RneaResponse,
  SizingRequest,
  SizingResponse,
  StaticRequest,
  StaticResponse,
  UrdfImportRequest,
  UrdfImportResponse,
  ZmpCheckRequest,
  ZmpCheckResponse,
} from "./shared/schema";

/** Operation name → argument and result, one entry per WASM export. */
export interface Operations {
  /** `GET /healthz`. */
  health: { arg: null; body: Health };
  /** `GET /v1/robots`. */
  list_robots: { arg: null; body: RobotList };
  /** `GET /v1/robots/{id}`; the argument is the preset id. */
  get_robot: { arg: string; body: RobotModel };
  /** `POST /v1/robots/import/urdf`. */
  import_urdf: { arg: UrdfImportRequest; body: UrdfImportResponse };
  /** `POST /v1/kinematics/forward`. */
  forward_kinematics: { arg: ForwardKinematicsRequest; body: ForwardKinematicsResponse };
  /** `POST /v1/kinematics/com-ik`: joint angles that put the CoM on each target, the soles held. */
  com_ik: { arg: ComIkRequest; body: ComIkResponse };
  /** `POST /v1/kinematics/jacobian`: a link's or frame's 6D Jacobian in the world, local or local-world-aligned frame. */
  jacobian: { arg: JacobianRequest; body: JacobianResponse };
  /**
   * `POST /v1/gait/plan`: the response, with its per-sample arrays (the
   * trajectory's, and the CoM IK joints' when `com_ik` is given) as
   * transferred columns and its JSON text (see `gait/columns.ts`).
   */
  gait_plan: { arg: GaitPlanRequest; body: PlannedGait };
  /** `POST /v1/gait/plan/csv`: the plan as CSV text. */
  gait_plan_csv: { arg: GaitPlanRequest; body: string };
  /** `POST /v1/stability/zmp-check`: margins of given points, or of a plan's implied ZMP and capture point. */
  zmp_check: { arg: ZmpCheckRequest; body: ZmpCheckResponse };
  /** `POST /v1/stability/multibody-zmp`: the ZMP of the whole multibody motion, and its distance to the plan's. */
  multibody_zmp: { arg: MultibodyZmpRequest; body: MultibodyZmpResponse };
  /** `POST /v1/stability/ft-zmp` (JSON): CoPs, ZMP and friction from F/T readings. */
  ft_zmp: { arg: FtZmpRequest; body: FtZmpResponse };
  /** `POST /v1/stability/ft-zmp/csv`: the CSV text, and the query string's parameters. */
  ft_zmp_csv: { arg: { csv: string; query: FtCsvQuery }; body: FtZmpResponse };
  /** `POST /v1/stability/static`: a pose (or a CoG over a polygon) on a slope. */
  static_check: { arg: StaticRequest; body: StaticResponse };
  /** `POST /v1/stability/push`: a push during a planned walk, with capture-point control. */
  push_test: { arg: PushRequest; body: PushResponse };
  /** `POST /v1/dynamics/inverse`: joint torques, foot wrenches and CoPs along a plan or a trajectory. */
  inverse_dynamics: { arg: InverseDynamicsRequest; body: InverseDynamicsResponse };
  /** `POST /v1/dynamics/rnea`: joint torques (and the base wrench) of given states, fixed or floating base. */
  rnea: { arg: RneaRequest; body: RneaResponse };
  /** `POST /v1/dynamics/mass-matrix`: M(q) by CRBA and h(q, v) = RNEA(q, v, 0) of given states. */
  mass_matrix: { arg: MassMatrixRequest; body: MassMatrixResponse };
  /** `GET /v1/actuators`: the catalogue, with every entry's ratings and sources. */
  list_actuators: { arg: null; body: ActuatorList };
  /** `POST /v1/actuators/size`: a gait's joint loads held against actuator ratings, per joint group. */
  size_actuators: { arg: SizingRequest; body: SizingResponse };
  /** `POST /v1/drives/evaluate`: a drive (ratio, lever arm, limits at the joint) along its range. */
  evaluate_drive: { arg: DriveEvaluateRequest; body: DriveEvaluateResponse };
  /** `GET /v1/parallelogram/preset`: Virgala et al. 2022's parallelogram biped as the core models it, and the names of its points. */
  parallelogram_preset: { arg: null; body: ParallelogramPreset };
  /** `POST /v1/parallelogram/configuration`: α, β, v_L, v_P that put the CoG's vertical projection on x_T (two-pass or exact). */
  parallelogram_configuration: { arg: ParallelogramConfigurationRequest; body: ParallelogramConfigurationResponse };
  /** `POST /v1/parallelogram/forward`: every point of given coordinates, flat or on a slope. */
  parallelogram_forward: { arg: ParallelogramForwardRequest; body: ParallelogramForwardResponse };
  /** `POST /v1/parallelogram/gait`: Virgala et al. 2022's static gait (Fig. 10), its margins, loads and actuator sizing. */
  parallelogram_gait: { arg: ParallelogramGaitRequest; body: ParallelogramGaitResponse };
  /** `POST /v1/parallelogram/turn`: a turn on the rotating foot pad (Virgala et al. 2022 §7.1): the pad servo's angle and torque, grip, sizing. */
  parallelogram_turn: { arg: ParallelogramTurnRequest; body: ParallelogramTurnResponse };
}

export type Op = keyof Operations;

/** Page → worker. */
export type WorkerRequest = {
  [K in Op]: { id: number; op: K; arg: Operations[K]["arg"] };
}[Op];

/** Worker → page: the body, or an RFC 9457 problem. */
export type WorkerResponse =
  | { id: number; ok: true; body: unknown }
  | { id: number; ok: false; problem: Problem };
