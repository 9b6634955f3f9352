#!/usr/bin/env python3
"""Reference values for the example-robot-data humanoids, from Pinocchio 4.1.0.

For every URDF of ``tests/data/example-robot-data.json`` (fetched by
``./dev.sh robot-data`` into ``target/example-robot-data/``), writes
``tests/reference/example-robot-data/<name>.json``: at five random
configurations with random base orientations, the centre of mass, the CoM
Jacobian, fixed-base RNEA and free-flyer RNEA, as Pinocchio's own URDF parser
reads the file (``mimic=True``: Pinocchio 3+'s mimic joints, which have no
coordinate of their own; see ``readable_copy`` for the two edits that make
Pinocchio 4.1.0 read every file's mimic joints). The same for ``tests/data/biped12_mimic.urdf`` (mimic joints Pinocchio
reads) in ``pinocchio_biped12_mimic.json``. ``core/tests/pinocchio_real_robots.rs`` compares
gaitlab with them; the Rust tests read the committed JSON and never need
Python.

How to run (from the repository root):

    python3 -m venv target/pin-venv
    target/pin-venv/bin/pip install pin==4.1.0
    ./dev.sh robot-data
    target/pin-venv/bin/python tests/reference/pinocchio_real_robots.py

Conventions of the JSON (gaitlab's, REP 103, SI units; see
``pinocchio_forrest.py`` for the free-flyer conversions, the same here):

- ``gravity``: 9.80665 m/s² along world −z.
- ``joint_names``: Pinocchio's independent joints (mimic joints left out), in
  its order; every joint vector follows it. A continuous joint's position is
  its angle (Pinocchio's (cos, sin) pair is made from it).
- The floating base is the URDF's root link, or, when that root is a massless
  link whose only joint is ``floating`` (a ``world`` link), that joint's child
  (Pinocchio then reads the URDF's floating joint as its free flyer; gaitlab
  drops the root and adds its own).
- ``base``: the base's pose and motion in the world frame, as gaitlab's
  ``BaseMotion``: position, quaternion ``[x, y, z, w]``, v₀, ω₀, the classical
  linear acceleration a₀ = p̈₀ and ω̇₀.
- ``com``: the centre of mass in the world at (``base``'s pose, ``q``).
- ``com_jacobian``: 3 × (6 + n) row-major, gaitlab's columns: the base's
  world-frame linear velocity, its world-frame angular velocity, then the
  joints. Pinocchio's free-flyer columns act on the local base velocity
  (``v_pin = (Rᵀ v₀, Rᵀ ω₀)``), so ours are Pinocchio's times Rᵀ.
- ``fixed_tau``: RNEA with the base fixed at the identity (``q``, ``v``,
  ``a``).
- ``floating_tau``: 6 + n: the base wrench in the local base frame about its
  origin (Pinocchio's convention), then the joint torques, for the base motion
  ``base`` and (``q``, ``v``, ``a``).

Every number is written with ``repr`` (the shortest string that reads back to
the same double).
"""

from __future__ import annotations

import json
import pathlib
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
G = 9.80665
CASES = 5


def free_flyer_root(path: pathlib.Path) -> bool:
    """Whether the URDF's root is a massless link whose only joint is floating."""
    robot = ET.parse(path).getroot()
    children = {j.find("child").get("link") for j in robot.findall("joint")}
    roots = [l for l in robot.findall("link") if l.get("name") not in children]
    assert len(roots) == 1, path
    root = roots[0]
    joints = [j for j in robot.findall("joint") if j.find("parent").get("link") == root.get("name")]
    mass = root.find("inertial/mass")
    massless = mass is None or float(mass.get("value")) == 0.0
    return massless and len(joints) == 1 and joints[0].get("type") == "floating"


MIMIC_PREFIX = "~"


def readable_copy(path: pathlib.Path) -> pathlib.Path:
    """A copy of the URDF that Pinocchio 4.1.0 reads with its mimic joints.

    Two edits, neither of which changes the robot gaitlab imports from the
    original file:
    - a ``<mimic>`` naming no joint of the robot is removed (gaitlab drops it
      with a warning and imports the joint as independent; Alex's Psyonic
      hands name ``index_q1`` for ``Left_index_q1``);
    - every mimic joint is renamed ``~name``: urdfdom visits a link's child
      joints in the order of their names, and Pinocchio refuses a mimic joint
      visited before its source (Talos's and Romeo's grippers); ``~`` sorts
      after every letter. The names written to the JSON have the prefix
      removed.
    """
    tree = ET.parse(path)
    robot = tree.getroot()
    names = {j.get("name") for j in robot.findall("joint")}
    for j in robot.findall("joint"):
        m = j.find("mimic")
        if m is None or j.get("type") == "fixed":
            continue
        if m.get("joint") not in names:
            j.remove(m)
        else:
            j.set("name", MIMIC_PREFIX + j.get("name"))
    out = ROOT / "target" / "pinocchio-urdf" / path.name
    out.parent.mkdir(parents=True, exist_ok=True)
    tree.write(out)
    return out


def name(model: pin.Model, i: int) -> str:
    n = model.names[i]
    return n[len(MIMIC_PREFIX) :] if n.startswith(MIMIC_PREFIX) else n


def load(path: pathlib.Path) -> pin.Model:
    copy = readable_copy(path)
    if free_flyer_root(path):
        model = pin.buildModelFromUrdf(str(copy), mimic=True)
        assert model.joints[1].shortname() == "JointModelFreeFlyer", path
    else:
        model = pin.buildModelFromUrdf(str(copy), pin.JointModelFreeFlyer(), mimic=True)
    model.gravity = pin.Motion(np.array([0.0, 0.0, -G]), np.zeros(3))
    return model


def independent(model: pin.Model) -> list[int]:
    """Joint ids of the independent joints below the free flyer, in Pinocchio's order."""
    return [i for i in range(2, model.njoints) if model.joints[i].shortname() != "JointModelMimic"]


def configuration(model: pin.Model, ids: list[int], base_q: np.ndarray, angles: np.ndarray) -> np.ndarray:
    q = pin.neutral(model)
    q[:7] = base_q
    for i, angle in zip(ids, angles):
        j = model.joints[i]
        if j.nq == 2:  # continuous: (cos, sin)
            q[j.idx_q : j.idx_q + 2] = [np.cos(angle), np.sin(angle)]
        else:
            assert j.nq == 1 and j.nv == 1, model.names[i]
            q[j.idx_q] = angle
    return q


def tangent(model: pin.Model, ids: list[int], base_v: np.ndarray, values: np.ndarray) -> np.ndarray:
    v = np.zeros(model.nv)
    v[:6] = base_v
    for i, x in zip(ids, values):
        v[model.joints[i].idx_v] = x
    return v


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    return pin.Quaternion(q[3], q[0], q[1], q[2]).toRotationMatrix()


def floats(x) -> list[float]:
    return [float(v) for v in np.asarray(x).ravel()]


def case(rng: np.random.Generator, model: pin.Model, ids: list[int]) -> dict:
    n = len(ids)
    qj = rng.uniform(-0.8, 0.8, n)
    vj = rng.uniform(-1.5, 1.5, n)
    aj = rng.uniform(-5.0, 5.0, n)
    r = random_rotation(rng)
    quat = pin.Quaternion(r)
    quat.normalize()
    base = {
        "position": rng.uniform(-0.5, 0.5, 3) + [0.0, 0.0, 1.0],
        "quaternion_xyzw": [quat.x, quat.y, quat.z, quat.w],
        "linear_velocity": rng.uniform(-0.5, 0.5, 3),
        "angular_velocity": rng.uniform(-1.0, 1.0, 3),
        "linear_acceleration": rng.uniform(-2.0, 2.0, 3),
        "angular_acceleration": rng.uniform(-3.0, 3.0, 3),
    }
    base = {k: floats(v) for k, v in base.items()}
    data = model.createData()

    # Fixed base: the free flyer at the identity, at rest.
    identity = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
    q0 = configuration(model, ids, identity, qj)
    tau = pin.rnea(model, data, q0, tangent(model, ids, np.zeros(6), vj), tangent(model, ids, np.zeros(6), aj))
    fixed_tau = [tau[model.joints[i].idx_v] for i in ids]

    q = configuration(model, ids, np.concatenate([base["position"], base["quaternion_xyzw"]]), qj)
    com = pin.centerOfMass(model, data, q)
    jac = pin.jacobianCenterOfMass(model, data, q)
    ours = np.zeros((3, 6 + n))
    ours[:, 0:3] = jac[:, 0:3] @ r.T
    ours[:, 3:6] = jac[:, 3:6] @ r.T
    for k, i in enumerate(ids):
        ours[:, 6 + k] = jac[:, model.joints[i].idx_v]

    v0, w0 = np.array(base["linear_velocity"]), np.array(base["angular_velocity"])
    a0, wd0 = np.array(base["linear_acceleration"]), np.array(base["angular_acceleration"])
    v = tangent(model, ids, np.concatenate([r.T @ v0, r.T @ w0]), vj)
    a = tangent(model, ids, np.concatenate([r.T @ (a0 - np.cross(w0, v0)), r.T @ wd0]), aj)
    tau = pin.rnea(model, data, q, v, a)
    floating_tau = list(tau[:6]) + [tau[model.joints[i].idx_v] for i in ids]
    return {
        "q": floats(qj),
        "v": floats(vj),
        "a": floats(aj),
        "base": base,
        "com": floats(com),
        "com_jacobian": floats(ours),
        "fixed_tau": floats(fixed_tau),
        "floating_tau": floats(floating_tau),
    }


def main() -> None:
    manifest = json.loads((ROOT / "tests/data/example-robot-data.json").read_text())
    out_dir = HERE / "example-robot-data"
    out_dir.mkdir(exist_ok=True)
    for k, f in enumerate(manifest["files"]):
        path = ROOT / "target/example-robot-data" / f["path"]
        model = load(path)
        ids = independent(model)
        rng = np.random.default_rng(1000 + k)
        out = {
            "description": f"Pinocchio's CoM, CoM Jacobian and RNEA on example-robot-data 6.0.0's {f['name']} "
            "(tests/reference/pinocchio_real_robots.py; conventions in its header)",
            "pinocchio_version": pin.__version__,
            "urdf_sha256": f["sha256"],
            "gravity": G,
            "mass": float(sum(model.inertias[i].mass for i in range(model.njoints))),
            "joint_names": [name(model, i) for i in ids],
            "mimic_joints": [name(model, i) for i in range(2, model.njoints) if i not in ids],
            "cases": [case(rng, model, ids) for _ in range(CASES)],
        }
        (out_dir / f"{f['name']}.json").write_text(json.dumps(out, separators=(",", ":")) + "\n")
        print(f["name"], len(ids), "joints,", len(out["mimic_joints"]), "mimic")
    mimic_biped()


def mimic_biped() -> None:
    """tests/data/biped12_mimic.urdf: biped12 with arms on mimic joints (a
    revolute, an unaligned revolute and a prismatic one)."""
    path = ROOT / "tests/data/biped12_mimic.urdf"
    model = load(path)
    ids = independent(model)
    rng = np.random.default_rng(7)
    out = {
        "description": "Pinocchio's CoM, CoM Jacobian and RNEA on tests/data/biped12_mimic.urdf "
        "(tests/reference/pinocchio_real_robots.py; conventions in its header)",
        "pinocchio_version": pin.__version__,
        "gravity": G,
        "mass": float(sum(model.inertias[i].mass for i in range(model.njoints))),
        "joint_names": [name(model, i) for i in ids],
        "mimic_joints": [name(model, i) for i in range(2, model.njoints) if i not in ids],
        "cases": [case(rng, model, ids) for _ in range(CASES)],
    }
    (HERE / "pinocchio_biped12_mimic.json").write_text(json.dumps(out, separators=(",", ":")) + "\n")
    print("biped12_mimic", len(ids), "joints,", len(out["mimic_joints"]), "mimic")


if __name__ == "__main__":
    main()
