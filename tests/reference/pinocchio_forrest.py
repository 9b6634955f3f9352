#!/usr/bin/env python3
"""Reference values for gaitlab's recursive Newton–Euler algorithm, from Pinocchio.

Writes ``pinocchio_forrest.json`` beside this script: the inputs and outputs of
Pinocchio's RNEA (fixed base and free-flyer base, with and without external
wrenches at the soles) and its generalised gravity, at a set of configurations
of FORREST; and ``pinocchio_biped12.json``, the same for the URDF test biped
``tests/data/biped12.urdf`` as Pinocchio's URDF parser reads it. ``core/src/dynamics/rnea.rs`` compares gaitlab's RNEA with them;
the Rust tests read the committed JSON and never need Python.

How to run (Python 3.11, from the repository root):

    pip install pin==4.1.0          # Pinocchio 4.1.0 and its numpy
    python3 tests/reference/pinocchio_forrest.py

The model is built here **independently** of gaitlab's Rust code, from the
numbers of Zhu & Thomas 2023 (Zhu & Thomas, Robotics 2023, 12, 82), Table 4, with the
readings documented in ``core/src/model/presets/forrest.rs``:

- the base (Table 4's link 6) is the free-flyer body, x forward, y left, z up;
- every joint rotates about its own z axis (Pinocchio's ``JointModelRZ``);
  link i's joint frame is ``T_parent · T_i^p · Rz(q_i)``;
- ``T_trans([0, 0, -0.405])`` of links 10/11 and 16/17 is read as 0.405 m along
  the parent's −x axis (straight down at the zero pose);
- masses, CoMs and diagonal inertias as printed (products of inertia 0; link 10
  0.1 and link 16 0.01 as printed);
- the sole frame (gaitlab's choice, the paper has none): 0.105 m along the foot
  link's −x, with axes x_sole = z_foot, y_sole = −y_foot, z_sole = x_foot.

Conventions of the JSON (gaitlab's, REP 103, SI units):

- ``gravity``: 9.80665 m/s² along world −z (``model.gravity`` is set to it).
- Joints are listed by name in ``joint_names``; every joint vector follows that
  order (Pinocchio's, which here is gaitlab's too: left leg then right leg).
- ``base``: the base's pose and motion as gaitlab's ``BaseMotion`` has them,
  all in the **world** frame: position of the base origin, orientation as a
  unit quaternion ``[x, y, z, w]``, the origin's linear velocity v₀, the
  angular velocity ω₀, the **classical** linear acceleration a₀ = p̈₀ and ω̇₀.
- Pinocchio's free-flyer velocity is expressed in the **local** base frame and
  its acceleration is the **spatial** one (the time derivative of the local
  velocity vector). The script converts (R the base orientation):

      v_pin[0:3] = Rᵀ v₀                 v_pin[3:6] = Rᵀ ω₀
      a_pin[0:3] = Rᵀ (a₀ − ω₀ × v₀)     a_pin[3:6] = Rᵀ ω̇₀

  and checks the conversion against ``pin.getClassicalAcceleration``. The raw
  Pinocchio vectors are stored too (``pinocchio_q``, ``pinocchio_v``,
  ``pinocchio_a``).
- ``tau`` of the free-flyer model has 6 + 12 entries: the first six are the
  wrench (force, then moment about the base origin) that would have to act on
  the base, expressed in the **local** base frame (Pinocchio's convention);
  the rest are the joint torques [N·m].
- ``external``: wrenches the environment applies to the robot at the sole
  frames, given in the world frame with the moment about the sole origin
  (gaitlab's ``ExternalWrench``); the script converts each to Pinocchio's
  ``fext`` (the force on the foot joint, in that joint's local frame, about its
  origin).
"""

from __future__ import annotations

import json
import math
import pathlib

import numpy as np
import pinocchio as pin

PINOCCHIO_VERSION = "4.1.0"
GRAVITY = 9.80665
SEGMENT = 0.405
FOOT_HEIGHT = 0.105
HERE = pathlib.Path(__file__).resolve().parent


def rot_x(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def se3(rotation: np.ndarray | None = None, translation=(0.0, 0.0, 0.0)) -> pin.SE3:
    r = np.eye(3) if rotation is None else rotation
    return pin.SE3(r, np.array(translation, dtype=float))


def leg_rows(side: str):
    """Table 4, links 7–12 (left) or 13–18 (right): (joint, T_i^p, mass, CoM, I_d)."""
    y = 0.12 if side == "l" else -0.12
    calf = [0.0, 0.1, 0.1] if side == "l" else [0.0, 0.01, 0.01]
    return [
        ("hip_yaw", se3(translation=(0.0, y, 0.0)), 2.26, [-0.13, 0.0, 0.02], [0.01, 0.06, 0.05]),
        ("hip_roll", se3(rot_y(-math.pi / 2)), 4.22, [0.0, 0.0, 0.0], [0.01, 0.01, 0.01]),
        ("hip_pitch", se3(rot_x(math.pi / 2)), 4.06, [-0.21, 0.0, 0.0], [0.01, 0.22, 0.22]),
        ("knee", se3(translation=(-SEGMENT, 0.0, 0.0)), 1.95, [-0.17, 0.0, 0.0], calf),
        ("ankle_pitch", se3(translation=(-SEGMENT, 0.0, 0.0)), 0.08, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
        ("ankle_roll", se3(rot_x(math.pi / 2)), 1.46, [-0.07, 0.0, 0.01], [0.01, 0.02, 0.01]),
    ]


def sole_placement() -> pin.SE3:
    # Columns: the sole axes in the foot frame.
    r = np.array([[0.0, 0.0, 1.0], [0.0, -1.0, 0.0], [1.0, 0.0, 0.0]])
    return se3(r, (-FOOT_HEIGHT, 0.0, 0.0))


def forrest(floating: bool) -> pin.Model:
    """FORREST from Table 4: a free-flyer base (floating) or a base fixed to the world."""
    model = pin.Model()
    model.name = "forrest"
    model.gravity = pin.Motion(np.array([0.0, 0.0, -GRAVITY]), np.zeros(3))
    root = 0
    if floating:
        root = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "root_joint")
        base_inertia = pin.Inertia(4.45, np.array([0.0, 0.0, 0.44]), np.diag([0.23, 0.18, 0.06]))
        model.appendBodyToJoint(root, base_inertia, pin.SE3.Identity())
    for side in ("l", "r"):
        parent = root
        for name, placement, mass, com, inertia in leg_rows(side):
            j = model.addJoint(parent, pin.JointModelRZ(), placement, f"{side}_{name}")
            model.appendBodyToJoint(j, pin.Inertia(mass, np.array(com), np.diag(inertia)), pin.SE3.Identity())
            parent = j
        model.addFrame(pin.Frame(f"{side}_sole", parent, sole_placement(), pin.FrameType.OP_FRAME))
    return model


def quaternion_xyzw(r: np.ndarray) -> list[float]:
    q = pin.Quaternion(r)
    q.normalize()
    return [q.x, q.y, q.z, q.w]


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    axis = rng.normal(size=3)
    axis /= np.linalg.norm(axis)
    return pin.exp3(axis * rng.uniform(0.2, 1.2))


def pinocchio_free_flyer(base: dict) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """gaitlab's world-frame classical base motion → Pinocchio's (q, v, a) of the free-flyer."""
    r = pin.Quaternion(*[base["quaternion_xyzw"][i] for i in (3, 0, 1, 2)]).toRotationMatrix()
    v0, w0 = np.array(base["linear_velocity"]), np.array(base["angular_velocity"])
    a0, wd0 = np.array(base["linear_acceleration"]), np.array(base["angular_acceleration"])
    q = np.concatenate([base["position"], base["quaternion_xyzw"]])
    v = np.concatenate([r.T @ v0, r.T @ w0])
    a = np.concatenate([r.T @ (a0 - np.cross(w0, v0)), r.T @ wd0])
    return q, v, a


def external_forces(model: pin.Model, data: pin.Data, wrenches: list[dict]) -> list[pin.Force]:
    """World wrenches at sole frames (moment about the sole origin) → Pinocchio's fext (joint-local)."""
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    for w in wrenches:
        frame_id = model.getFrameId(w["frame"])
        frame = model.frames[frame_id]
        p = data.oMf[frame_id].translation
        f = np.array(w["force"])
        n_origin = np.array(w["moment"]) + np.cross(p, f)
        world = pin.Force(f, n_origin)  # world axes, about the world origin
        fext[frame.parentJoint] += data.oMi[frame.parentJoint].actInv(world)
    return fext


def case(
    rng: np.random.Generator,
    name: str,
    scale_v: float,
    scale_a: float,
    fixed: pin.Model,
    free: pin.Model,
    soles: tuple[str, str] = ("l_sole", "r_sole"),
):
    nj = fixed.nv
    q = rng.uniform(-0.6, 0.6, nj)
    v = scale_v * rng.uniform(-1.5, 1.5, nj)
    a = scale_a * rng.uniform(-5.0, 5.0, nj)

    dfix = fixed.createData()
    tau_fixed = pin.rnea(fixed, dfix, q, v, a).copy()
    gravity = pin.computeGeneralizedGravity(fixed, dfix, q).copy()

    r = random_rotation(rng)
    base = {
        "position": [0.1, -0.2, 0.9] + rng.uniform(-0.1, 0.1, 3),
        "quaternion_xyzw": quaternion_xyzw(r),
        "linear_velocity": scale_v * rng.uniform(-0.5, 0.5, 3),
        "angular_velocity": scale_v * rng.uniform(-1.0, 1.0, 3),
        "linear_acceleration": scale_a * rng.uniform(-2.0, 2.0, 3),
        "angular_acceleration": scale_a * rng.uniform(-3.0, 3.0, 3),
    }
    base = {k: [float(x) for x in val] for k, val in base.items()}
    q_ff, v_ff, a_ff = pinocchio_free_flyer(base)
    q_pin, v_pin, a_pin = np.concatenate([q_ff, q]), np.concatenate([v_ff, v]), np.concatenate([a_ff, a])

    dfree = free.createData()
    tau_free = pin.rnea(free, dfree, q_pin, v_pin, a_pin).copy()
    # Self-check of the free-flyer conversion: the base's classical acceleration.
    pin.forwardKinematics(free, dfree, q_pin, v_pin, a_pin)
    pin.updateFramePlacements(free, dfree)
    classical = pin.getClassicalAcceleration(free, dfree, 1, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).linear
    assert np.allclose(classical, base["linear_acceleration"], atol=1e-12), (classical, base)

    weight = sum(i.mass for i in free.inertias) * GRAVITY
    wrenches = [
        {
            "frame": frame,
            "force": [float(x) for x in rng.uniform(-0.2, 0.2, 3) * weight + np.array([0.0, 0.0, share * weight])],
            "moment": [float(x) for x in rng.uniform(-15.0, 15.0, 3)],
        }
        for frame, share in zip(soles, (0.6, 0.4))
    ]
    fext = external_forces(free, dfree, wrenches)
    tau_ext = pin.rnea(free, pin.Data(free), q_pin, v_pin, a_pin, fext).copy()

    return {
        "name": name,
        "q": q.tolist(),
        "v": v.tolist(),
        "a": a.tolist(),
        "fixed": {"tau": tau_fixed.tolist(), "gravity": gravity.tolist()},
        "floating": {
            "base": base,
            "pinocchio_q": q_pin.tolist(),
            "pinocchio_v": v_pin.tolist(),
            "pinocchio_a": a_pin.tolist(),
            "tau": tau_free.tolist(),
            "external": wrenches,
            "tau_with_external": tau_ext.tolist(),
        },
    }


def main() -> None:
    assert pin.__version__ == PINOCCHIO_VERSION, f"pin {pin.__version__}; run pip install pin=={PINOCCHIO_VERSION}"
    fixed, free = forrest(False), forrest(True)
    assert abs(sum(i.mass for i in free.inertias) - 32.51) < 1e-12
    rng = np.random.default_rng(20230082)
    cases = [case(rng, "at rest (gravity only)", 0.0, 0.0, fixed, free)]
    cases += [case(rng, f"random motion {k}", 1.0, 1.0, fixed, free) for k in range(1, 6)]
    out = {
        "description": "Pinocchio's RNEA on FORREST (Zhu & Thomas 2023 Table 4), built independently by "
        "tests/reference/pinocchio_forrest.py; compared in core/src/dynamics/rnea.rs",
        "pinocchio_version": pin.__version__,
        "gravity": GRAVITY,
        "joint_names": list(fixed.names)[1:],
        "free_flyer_joint_names": list(free.names)[2:],
        "cases": cases,
    }
    assert out["joint_names"] == out["free_flyer_joint_names"]
    path = HERE / "pinocchio_forrest.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path} ({len(cases)} cases)")
    biped12()


def biped12() -> None:
    """The same checks on tests/data/biped12.urdf as Pinocchio's own URDF parser reads it
    (a second, independent reading of a model: gaitlab imports the same file with urdf-rs,
    merging its fixed joints), written to pinocchio_biped12.json. The URDF's floating joint
    from `world` is Pinocchio's free-flyer; the fixed-base model locks it at the identity."""
    free = pin.buildModelFromUrdf(str(HERE.parent / "data" / "biped12.urdf"))
    free.gravity = pin.Motion(np.array([0.0, 0.0, -GRAVITY]), np.zeros(3))
    fixed = pin.buildReducedModel(free, [free.getJointId("floating_base")], pin.neutral(free))
    rng = np.random.default_rng(12)
    cases = [case(rng, "at rest (gravity only)", 0.0, 0.0, fixed, free)]
    cases += [case(rng, f"random motion {k}", 1.0, 1.0, fixed, free) for k in range(1, 4)]
    out = {
        "description": "Pinocchio's RNEA on tests/data/biped12.urdf (Pinocchio's URDF parser), "
        "by tests/reference/pinocchio_forrest.py; compared in core/src/dynamics/rnea.rs",
        "pinocchio_version": pin.__version__,
        "gravity": GRAVITY,
        "joint_names": list(fixed.names)[1:],
        "free_flyer_joint_names": list(free.names)[2:],
        "cases": cases,
    }
    assert out["joint_names"] == out["free_flyer_joint_names"]
    path = HERE / "pinocchio_biped12.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {path} ({len(cases)} cases)")


if __name__ == "__main__":
    main()
