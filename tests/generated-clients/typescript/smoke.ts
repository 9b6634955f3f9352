// Smoke test of the TypeScript client generated from openapi/openapi.json
// (openapi-typescript's types, openapi-fetch's client), run by
// tests/tests/generated_clients.rs: `tsc` type-checks these calls against
// the generated types, then `node out/smoke.js BASE_URL` makes them and
// prints one JSON line of the numbers they returned, for the Rust test to
// compare with core's own answers.

import createClient from "openapi-fetch";
import type { components, paths } from "./gen/api.js";

declare const process: { argv: string[] };

type GaitPlanRequest = components["schemas"]["GaitPlanRequest"];

const client = createClient<paths>({ baseUrl: process.argv[2] });

const robots = await client.GET("/v1/robots");
if (!robots.data) throw new Error(`list robots: ${JSON.stringify(robots.error)}`);
const forrest = robots.data.robots.find((r) => r.id === "forrest");
if (!forrest) throw new Error("no forrest preset");

const fk = await client.POST("/v1/kinematics/forward", {
  body: { robot: { preset: "forrest" }, joint_positions: { l_knee: 0.4 } },
});
if (!fk.data) throw new Error(`forward kinematics: ${JSON.stringify(fk.error)}`);

const request: GaitPlanRequest = {
  robot: { preset: "itu-biped" },
  walk: { steps: 2, step_length_m: 0.2, step_width_m: 0.065, single_support_s: 0.8, double_support_s: 0.2 },
  com_height_m: 0.45,
  generator: { type: "extended_capture_point" },
};
const planned = await client.POST("/v1/gait/plan", { body: request });
if (!planned.data) throw new Error(`gait plan: ${JSON.stringify(planned.error)}`);
const plan = planned.data;
const generator: components["schemas"]["GeneratorName"] = plan.generator;
if (generator !== "extended_capture_point") throw new Error(`generator ${generator}`);

console.log(
  JSON.stringify({
    robots: robots.data.robots.length,
    forrest_total_mass_kg: forrest.total_mass_kg,
    fk_com_m: fk.data.com_m,
    plan_samples: plan.samples,
    plan_max_zmp_error_m: plan.diagnostics.max_zmp_error_m,
  }),
);
