"""Smoke test of the Python client openapi-python-client generates from
openapi/openapi.json (run by tests/tests/generated_clients.rs).

Usage: smoke.py BASE_URL GENERATED_DIR. Makes three calls with the
generated models and functions, as a user of the client would, and prints
one JSON line of the numbers they returned for the Rust test to compare
with core's own answers.
"""

import json
import sys

sys.path.insert(0, sys.argv[2])

from gaitlab_client import Client  # noqa: E402
from gaitlab_client.api.gait import gait_plan  # noqa: E402
from gaitlab_client.api.kinematics import forward_kinematics  # noqa: E402
from gaitlab_client.api.robots import list_robots  # noqa: E402
from gaitlab_client.models import (  # noqa: E402
    ExtendedCapturePointGenerator,
    ExtendedCapturePointGeneratorType,
    ForwardKinematicsRequest,
    ForwardKinematicsRequestJointPositions,
    ForwardKinematicsResponse,
    GaitPlanRequest,
    GaitPlanResponse,
    GeneratorName,
    RobotList,
    RobotRefPreset,
    WalkIn,
)

client = Client(base_url=sys.argv[1], raise_on_unexpected_status=True)

robots = list_robots.sync(client=client)
assert isinstance(robots, RobotList), robots
forrest = next(r for r in robots.robots if r.id == "forrest")

positions = ForwardKinematicsRequestJointPositions()
positions["l_knee"] = 0.4
fk = forward_kinematics.sync(
    client=client,
    body=ForwardKinematicsRequest(robot=RobotRefPreset(preset="forrest"), joint_positions=positions),
)
assert isinstance(fk, ForwardKinematicsResponse), fk

plan = gait_plan.sync(
    client=client,
    body=GaitPlanRequest(
        robot=RobotRefPreset(preset="itu-biped"),
        walk=WalkIn(steps=2, step_length_m=0.2, step_width_m=0.065, single_support_s=0.8, double_support_s=0.2),
        com_height_m=0.45,
        generator=ExtendedCapturePointGenerator(type_=ExtendedCapturePointGeneratorType.EXTENDED_CAPTURE_POINT),
    ),
)
assert isinstance(plan, GaitPlanResponse), plan
assert plan.generator == GeneratorName.EXTENDED_CAPTURE_POINT, plan.generator

print(
    json.dumps(
        {
            "robots": len(robots.robots),
            "forrest_total_mass_kg": forrest.total_mass_kg,
            "fk_com_m": fk.com_m,
            "plan_samples": plan.samples,
            "plan_max_zmp_error_m": plan.diagnostics.max_zmp_error_m,
        }
    )
)
