"""Issue 29's hybrid friction: PyBullet's implicit isotropic friction plus an axial correction.

The candidate for a coarse step that converges: let PyBullet's solver handle the ground
friction implicitly, isotropic at the lateral coefficient (``lateralFriction`` 0.3 on every
link, the ground's 1.0, cone friction on), and push only the difference along each segment's
axis explicitly, so that a segment sliding along its axis meets the axial coefficient
(``0.3 / friction_ratio``). The correction at a contact is

    f = (mu_lateral - mu_axial) N v_t / sqrt(|v|^2 + eps^2) t,

``v`` the contact point's slip in the tangent plane at the substep's start, ``v_t`` its part
along the segment's axis ``t``: the implicit cone's ``-mu_lateral N v / |v|`` plus ``f`` is
``-N (mu_axial v_t t + mu_lateral v_s s) / |v|``, an anisotropic Coulomb law with the
friction's direction set by the slip's (Hu et al.'s form). The correction is below the
implicit limit, so it cannot make a sticking contact slide by itself.

It runs through the robot's friction hook (:func:`snake_env.robot.use_friction`) for the run
only, on the committed scripted serpenoid (:func:`benchmarks.common.scripted_gaits`), and
prints the horizontal COM speed (mean over the seeds, steps ``SKIP..STEPS``) beside the env's
own friction at its default rate, for both solvers, several rates and two start headings.

    .venv/bin/python -m benchmarks.physics.friction_hybrid   # -> results/friction_hybrid.json
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from benchmarks.common import ENV_ID, RESULTS, gait_action, run_meta, scripted_gaits
from snake_env._kernels import ground_friction
from snake_env.robot import FRICTION_EPS, SnakeRobot, use_friction

STEPS, SKIP = 100, 30
SHAPE = "serpenoid"
#: (solver, physics rate in Hz, start heading in deg) of each hybrid row
SETTINGS = (
    ("dantzig", 120, 0),
    ("dantzig", 120, 45),
    ("dantzig", 480, 0),
    ("pgs", 120, 0),
    ("pgs", 120, 45),
    ("pgs", 480, 0),
)


def hybrid_friction(robot: SnakeRobot, cid: int, states: list, row: list, rate: list) -> None:
    """A friction hook: the axial correction on top of PyBullet's implicit friction."""
    contacts, table = robot.ground_contacts(cid)
    if not contacts:
        return
    base, joints = robot._kernel_state(cid, states)
    scratch = np.empty((len(contacts), 3))
    mu_lat = robot.mu_lateral
    mu_ax = mu_lat / robot.friction_ratio
    # called for the chain kinematics at the substep's start (ahead 0); its forces are dropped
    ground_friction(
        base,
        robot._twist_prev,
        0.0,
        joints,
        np.asarray(row, dtype=float),
        np.asarray(rate, dtype=float),
        robot.kp_rate,
        robot.spec.max_speed,
        robot.spec.length,
        table,
        robot.segment_kinematics,
        robot.cross_kinematics,
        mu_ax,
        mu_lat,
        FRICTION_EPS,
        scratch,
    )
    seg = robot.segment_kinematics
    out = np.zeros((len(contacts), 3))
    for i in range(len(contacts)):
        r = (int(table[i, 0]) + 1) // 2
        point, normal, load = table[i, 1:4], table[i, 4:7], table[i, 7]
        v = seg[r, 6:9] + np.cross(seg[r, 9:12], point - seg[r, 0:3])
        v -= v.dot(normal) * normal
        t = seg[r, 3:6] - seg[r, 3:6].dot(normal) * normal
        t /= np.linalg.norm(t)
        slip = math.sqrt(v.dot(v) + FRICTION_EPS**2)
        out[i] = (mu_lat - mu_ax) * load * v.dot(t) / slip * t
    robot.push_at_contacts(cid, contacts, out)


def implicit_friction_on(env: gym.Env) -> None:
    """PyBullet's own isotropic friction at the lateral coefficient, cone friction on."""
    u = env.unwrapped
    u.client.setPhysicsEngineParameter(enableConeFriction=1)
    robot = u.robot
    for link in [-1, *range(robot.n_joints)]:
        u.client.changeDynamics(robot.body_id, link, lateralFriction=robot.mu_lateral)


def speeds(hybrid: bool, solver: str, hz: float | None, heading: float, seeds: list[int]):
    """Mean horizontal COM speed (m/s) per seed over steps ``SKIP..STEPS``."""
    env = gym.make(ENV_ID, shape=SHAPE, physics_hz=hz, solver=solver)
    action = gait_action(env, scripted_gaits((SHAPE,))[SHAPE])
    out = []
    try:
        for seed in seeds:
            env.reset(seed=seed)
            if hybrid:
                implicit_friction_on(env)
            env.unwrapped.robot.turn(math.radians(heading))
            with use_friction(hybrid_friction if hybrid else None):
                v = [env.step(action)[4]["horizontal_speed"] for _ in range(STEPS)]
            out.append(float(np.mean(v[SKIP:])))
    finally:
        env.close()
    return out


def main() -> None:
    """Run the rows and write the JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--out", type=Path, default=RESULTS / "friction_hybrid.json")
    args = ap.parse_args()
    seeds = list(range(args.seeds))
    rows: list[dict[str, Any]] = []
    print("| friction | solver | rate (Hz) | heading (deg) | speed (m/s) | per seed |")
    print("|---|---|---:|---:|---:|---|")
    plan = [(False, "dantzig", None, 0), (False, "dantzig", None, 45)]
    plan += [(True, *s) for s in SETTINGS]
    for hybrid, solver, hz, heading in plan:
        per = speeds(hybrid, solver, hz, heading, seeds)
        row = {
            "friction": "hybrid" if hybrid else "env (coulomb, midpoint)",
            "solver": solver,
            "physics_hz": hz if hz is not None else "family default (480)",
            "heading_deg": heading,
            "speed": float(np.mean(per)),
            "per_seed": per,
        }
        rows.append(row)
        cells = ", ".join(f"{s:.3f}" for s in per)
        print(
            f"| {row['friction']} | {solver} | {row['physics_hz']} | {heading} | "
            f"{row['speed']:.3f} | {cells} |",
            flush=True,
        )
    meta = run_meta(env_id=ENV_ID, shape=SHAPE, seeds=seeds, steps=STEPS, averaged_from_step=SKIP)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"meta": meta, "rows": rows}, indent=1) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
