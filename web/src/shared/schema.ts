// Names for the wire types, all taken from `api-types.ts`, which
// `npm run gen:types` generates from `openapi/openapi.json`. Nothing here is
// written by hand: if the API changes, regenerate and let `tsc` point at the
// code that must follow.
import type { components, operations } from "../api-types";

type Schemas = components["schemas"];

export type Health = Schemas["Health"];
export type RobotList = Schemas["RobotList"];
export type RobotSummary = Schemas["RobotSummary"];
export type RobotModel = Schemas["RobotModel"];
export type RobotRef = Schemas["RobotRef"];
export type JointType = Schemas["JointType"];
export type SideName = Schemas["SideName"];
export type ForwardKinematicsRequest = Schemas["ForwardKinematicsRequest"];
export type ForwardKinematicsResponse = Schemas["ForwardKinematicsResponse"];
export type LinkPose = Schemas["LinkPose"];
export type FootPose = Schemas["FootPose"];
export type UrdfImportRequest = Schemas["UrdfImportRequest"];
export type UrdfImportResponse = Schemas["UrdfImportResponse"];
export type InertiaHandling = Schemas["InertiaHandling"];
export type Warning = Schemas["Warning"];
/** The page's own failures (not the core's): a worker that stopped, a WASM trap, a page bug. */
export type PageProblemCode = "worker_failure" | "wasm_failure" | "page_failure";
/** A problem: the core's (its `code` one of the spec's), or one the page makes up for its own failures. */
export type Problem = Omit<Schemas["Problem"], "code"> & { code: Schemas["Problem"]["code"] | PageProblemCode };
export type FieldError = Schemas["FieldError"];
export type GaitPlanRequest = Schemas["GaitPlanRequest"];
export type GaitPlanResponse = Schemas["GaitPlanResponse"];
export type WalkIn = Schemas["WalkIn"];
export type GeneratorIn = Schemas["GeneratorIn"];
export type TrajectoryOut = Schemas["TrajectoryOut"];
export type PhaseOut = Schemas["PhaseOut"];
export type FootstepOut = Schemas["FootstepOut"];
export type DiagnosticsOut = Schemas["DiagnosticsOut"];
export type SupportName = Schemas["SupportName"];
export type Foot = Schemas["Foot"];
export type ComIkIn = Schemas["ComIkIn"];
export type ComIkMethod = Schemas["ComIkMethodIn"];
export type ComIkRequest = Schemas["ComIkRequest"];
export type ComIkResponse = Schemas["ComIkResponse"];
export type JointsOut = Schemas["JointsOut"];
export type ZmpCheckRequest = Schemas["ZmpCheckRequest"];
export type ZmpCheckResponse = Schemas["ZmpCheckResponse"];
export type SeriesCheckOut = Schemas["SeriesCheckOut"];
export type MultibodyZmpRequest = Schemas["MultibodyZmpRequest"];
export type InverseDynamicsRequest = Schemas["InverseDynamicsRequest"];
export type InverseDynamicsResponse = Schemas["InverseDynamicsResponse"];
export type RneaRequest = Schemas["RneaRequest"];
export type RneaResponse = Schemas["RneaResponse"];
export type JacobianRequest = Schemas["JacobianRequest"];
export type JacobianResponse = Schemas["JacobianResponse"];
export type MassMatrixRequest = Schemas["MassMatrixRequest"];
export type MassMatrixResponse = Schemas["MassMatrixResponse"];
export type MultibodyZmpResponse = Schemas["MultibodyZmpResponse"];
export type FtZmpRequest = Schemas["FtZmpRequest"];
export type FtZmpResponse = Schemas["FtZmpResponse"];
export type FrictionOut = Schemas["FrictionOut"];
/** The query parameters of `POST /v1/stability/ft-zmp/csv` (the WASM export takes them as a JSON object). */
export type FtCsvQuery = NonNullable<operations["ft_zmp_csv"]["parameters"]["query"]>;
export type StaticRequest = Schemas["StaticRequest"];
export type StaticResponse = Schemas["StaticResponse"];
export type SlopeLimitOut = Schemas["SlopeLimitOut"];
export type PushRequest = Schemas["PushRequest"];
export type PushResponse = Schemas["PushResponse"];
export type ActuatorList = Schemas["ActuatorList"];
export type ActuatorSpec = Schemas["ActuatorSpec"];
export type ActuatorRef = Schemas["ActuatorRef"];
export type SourceSpec = Schemas["SourceSpec"];
export type DriveSpec = Schemas["DriveSpec"];
export type LinkGeometrySpec = Schemas["LinkGeometrySpec"];
export type SizingRequest = Schemas["SizingRequest"];
export type SizingResponse = Schemas["SizingResponse"];
export type JointSizingIn = Schemas["JointSizingIn"];
export type JointSizingOut = Schemas["JointSizingOut"];
export type ActuatorReportOut = Schemas["ActuatorReportOut"];
export type CheckOut = Schemas["CheckOut"];
export type DriveEvaluateRequest = Schemas["DriveEvaluateRequest"];
export type DriveEvaluateResponse = Schemas["DriveEvaluateResponse"];
export type DriveCurve = Schemas["DriveCurve"];
export type ParallelogramPreset = Schemas["ParallelogramPreset"];
export type ParallelogramModel = Schemas["ParallelogramModelIn"];
export type ParallelogramConfigurationRequest = Schemas["ConfigurationRequest"];
export type ParallelogramConfigurationResponse = Schemas["ConfigurationResponse"];
export type ParallelogramForwardRequest = Schemas["ParallelogramForwardRequest"];
export type ParallelogramForwardResponse = Schemas["ParallelogramForwardResponse"];
export type ParallelogramGaitRequest = Schemas["ParallelogramGaitRequest"];
export type ParallelogramGaitResponse = Schemas["ParallelogramGaitResponse"];
export type ParallelogramActuators = Schemas["ParallelogramActuatorsIn"];
export type ParallelogramCoordinates = Schemas["CoordinatesWire"];
export type ParallelogramEfforts = Schemas["EffortsOut"];
export type ParallelogramPose = Schemas["PoseOut"];
export type ParallelogramFrame = Schemas["FrameOut"];
export type ParallelogramMethod = Schemas["MethodName"];
export type PeakLoad = Schemas["PeakLoad"];
export type ParallelogramTurnRequest = Schemas["ParallelogramTurnRequest"];
export type ParallelogramTurnResponse = Schemas["ParallelogramTurnResponse"];
export type TurnProfile = Schemas["TurnProfileIn"];
