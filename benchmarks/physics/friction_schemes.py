"""Can the explicit friction converge at 120 Hz? Three ways to pick its velocity, every family.

``benchmarks/physics/convergence.py`` finds the default 120 Hz physics of ``SnakeForward-v4``
within 5 % of 960 Hz for the serpenoid and sidewinding gaits but not for rolling, Bezier or
modes, and ``benchmarks/physics/friction_timestep.py`` puts the error in the env's explicit Coulomb
friction. The friction is a force applied before each physics step, so everything turns on the
contact velocity it is computed for. This script runs each family's committed scripted gait
(reset seeds 0-4, 200 steps) at 120, 240, 480 and 960 Hz with the friction's velocity taken
four ways (the others run through the robot's friction hook, for the run only):

- ``predicted`` (the env as it is): the joints at the rate their motors aim for, the head's
  twist extrapolated linearly from the last two substeps;
- ``start``: the velocity the substep starts with (plain explicit Euler; the env's
  ``friction_velocity="start"``, which was added after this table was first made with a patch
  that gives the same numbers to the last digit);
- ``implicit``: the joints at their motors' aim and the head's planar twist (x, y velocity, yaw
  rate) solved by Newton's method so that the whole snake's horizontal momentum and vertical
  angular momentum change over the substep by exactly the friction (plus the normal forces'
  horizontal part) at the end-of-substep contact velocities it gives: backward Euler for the
  friction in the planar momentum balance (the joints' motor forces are internal; gravity and
  the flat ground's normal forces are vertical). Checked by hand on the Bezier gait, PyBullet's
  substeps follow the balance to 2 % (y momentum, yaw) at 960 Hz and 6 % at 120 Hz, the x
  momentum less well (15 % and 65 % of its change per substep).
  The head's other twist components are taken at the start of the substep;
- ``trial step``: the velocity a trial substep (with the env's friction) ends with, read from
  PyBullet after the trial, which is then undone (``saveState`` / ``restoreState``): backward
  Euler for the friction through PyBullet's own step, one fixed-point iteration. About ten
  times the cost, so run at 120 and 240 Hz only and held against ``predicted`` at 960 Hz. If
  even this does not converge at 120 Hz, the error is in the 120 Hz step, not in the friction's
  velocity.

Last, with the env's friction as it is, the RMS error of each contact's lateral velocity as the
env predicts it and as the substep starts with, against the velocity the substep ends with
(reset seeds 0-1, 100 steps, each rate; ``velocity_errors`` in the JSON).

Each other scheme is held against its own 960 Hz run (the 960 Hz runs agree within a few per
cent: the schemes differ by O(dt)). One diagnostic row more per family: ``predicted`` at 960 Hz
with the friction recomputed only every 8th substep and held in between (the friction updated
at 120 Hz, the rest of the physics at 960 Hz), against ``predicted`` at 960 Hz; if it matches,
the error is not in how often the friction is updated but in what the 120 Hz step does with it.

The schemes are friction strategies run through the robot's public hook
(:func:`snake_env.robot.use_friction`), for the run only; the env's own friction is untouched.

    .venv/bin/python -m benchmarks.physics.friction_schemes   # -> results/friction_schemes.json
    (``--shapes serpenoid --seeds 1 --steps 10`` for a short run)
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from agents.formatting import write_json
from benchmarks.common import ENV_ID, FAMILIES, RESULTS, run_meta, scripted_gaits
from benchmarks.physics.convergence import REF_ITERATIONS, run_gait
from snake_env._kernels import chain_kinematics, coulomb_friction
from snake_env.bullet import pybullet
from snake_env.robot import CROSS_MASS, FRICTION_EPS, SnakeRobot, joint_arrays, use_friction

SCHEMES = ("predicted", "start", "implicit", "trial step")
RATES = (120.0, 240.0, 480.0)
#: the trial-step scheme costs a PyBullet save/step/restore per substep: run at the low rates
#: only and held against ``predicted`` at 960 Hz
TRIAL_RATES = (120.0, 240.0)
REF_HZ = 960.0
ITERATIONS = 50
#: substeps the friction is held over in the diagnostic row (960 / 8 = 120 Hz updates)
HOLD = 8


def _planar_momentum(robot: SnakeRobot, seg: np.ndarray, cross: np.ndarray, o):
    """The snake's momentum (x, y) and angular momentum about the vertical through ``o``."""
    sp = robot.spec
    m, mc = sp.mass, CROSS_MASS
    ixx, iyy = sp.principal_inertia()  # the simulated (and the URDF's)
    x, w = seg[:, 3:6], seg[:, 9:12]
    iw_z = iyy * w[:, 2] + (ixx - iyy) * x[:, 2] * np.sum(x * w, axis=1)
    d, v = seg[:, 0:3] - o, seg[:, 6:9]
    dc, vc = cross[:, 0:3] - o, cross[:, 3:6]
    return np.array(
        [
            m * v[:, 0].sum() + mc * vc[:, 0].sum(),
            m * v[:, 1].sum() + mc * vc[:, 1].sum(),
            iw_z.sum()
            + m * (d[:, 0] * v[:, 1] - d[:, 1] * v[:, 0]).sum()
            + mc * (dc[:, 0] * vc[:, 1] - dc[:, 1] * vc[:, 0]).sum(),
        ]
    )


def _planar_wrench(table: np.ndarray, forces: np.ndarray, o: np.ndarray) -> np.ndarray:
    d = table[:, 1:4] - o
    return np.array(
        [
            forces[:, 0].sum(),
            forces[:, 1].sum(),
            (d[:, 0] * forces[:, 1] - d[:, 1] * forces[:, 0]).sum(),
        ]
    )


def _implicit():
    """A friction hook (``SnakeRobot.friction_hook``): the friction by backward Euler in the
    planar momentum balance (the module docstring's ``implicit``)."""

    def apply(self, cid: int, joint_states: list, set_point: list, set_point_rate: list) -> None:
        body = self.body_id
        vel, omega = (np.array(a) for a in pybullet.getBaseVelocity(body, physicsClientId=cid))
        contacts, table = self.ground_contacts(cid)
        if not contacts:
            return
        pos, quat = pybullet.getBasePositionAndOrientation(body, physicsClientId=cid)
        pos = np.array(pos)
        rot = np.array(pybullet.getMatrixFromQuaternion(quat)).reshape(3, 3)
        q, dq, _ = joint_arrays(joint_states)
        mu_ax, mu_lat = self.mu_lateral / self.friction_ratio, self.mu_lateral
        eps, dt = FRICTION_EPS, 1.0 / self.physics_hz
        out = np.empty((len(contacts), 3))

        def kin(v, w, rates):
            seg = np.empty_like(self.segment_kinematics)
            cross = np.empty_like(self.cross_kinematics)
            chain_kinematics(pos, rot, np.asarray(v, float), np.asarray(w, float), q, rates,
                             self.spec.length, seg, cross)  # fmt: skip
            return seg, cross

        aim = np.clip(
            np.asarray(set_point_rate) + self.kp_rate * (np.asarray(set_point) - q),
            -self.spec.max_speed,
            self.spec.max_speed,
        )
        h0 = _planar_momentum(self, *kin(vel, omega, dq), pos)
        fixed, fixed_cross = kin([0, 0, vel[2]], [omega[0], omega[1], 0], aim)
        units = [kin(e[:3], e[3:], np.zeros_like(q)) for e in np.eye(6)[[0, 1, 5]]]
        # momentum and contact velocities are linear in u = (v_x, v_y, w_z) of the head
        hf = _planar_momentum(self, fixed, fixed_cross, pos)
        k = np.array([_planar_momentum(self, s, c, pos) for s, c in units]).T
        normal = _planar_wrench(table, table[:, 4:7] * table[:, 7:8], pos)

        def residual(u):
            seg = fixed.copy()
            for i in range(3):
                seg[:, 6:12] += u[i] * units[i][0][:, 6:12]
            coulomb_friction(table, seg, mu_ax, mu_lat, eps, out)
            return hf + k @ u - h0 - dt * (_planar_wrench(table, out, pos) + normal)

        u = np.array([vel[0], vel[1], omega[2]])
        r = residual(u)
        for _ in range(20):  # damped Newton, finite-difference Jacobian
            jac = np.empty((3, 3))
            for i in range(3):
                du = np.zeros(3)
                du[i] = 1e-7
                jac[:, i] = (residual(u + du) - r) / 1e-7
            step = np.linalg.lstsq(jac, -r, rcond=None)[0]
            scale, norm = 1.0, np.abs(r).max()
            while True:
                trial = residual(u + scale * step)
                if np.abs(trial).max() < norm or scale < 1e-3:
                    break
                scale *= 0.5
            u, r = u + scale * step, trial
            if np.abs(scale * step).max() < 1e-10:
                break
        residual(u)  # leaves the friction at the solution in ``out``
        self.push_at_contacts(cid, contacts, out)

    return apply


def _trial_step() -> object:
    """Friction at the velocity a trial substep ends with (the env's friction in the trial).

    One fixed-point iteration of backward Euler done by PyBullet itself: save the state, step
    with the env's predicted friction, read every contact point's end velocity, restore, and
    apply the friction of that velocity for the real substep.
    """
    apply = SnakeRobot.apply_friction

    def trial(self, cid: int, joint_states: list, set_point: list, set_point_rate: list) -> None:
        body = self.body_id
        contacts, table = self.ground_contacts(cid)
        if not contacts:
            return apply(self, cid, joint_states, set_point, set_point_rate)
        state = pybullet.saveState(physicsClientId=cid)
        apply(self, cid, joint_states, set_point, set_point_rate)
        twist = self.prev_twist  # the prediction's history, as if the trial had not run
        pybullet.stepSimulation(physicsClientId=cid)
        vel, omega = pybullet.getBaseVelocity(body, physicsClientId=cid)
        pos, quat = pybullet.getBasePositionAndOrientation(body, physicsClientId=cid)
        rot = np.array(pybullet.getMatrixFromQuaternion(quat)).reshape(3, 3)
        states = pybullet.getJointStates(body, self.joint_indices, physicsClientId=cid)
        q, dq, _ = joint_arrays(states)
        seg, cross = self.segment_kinematics, self.cross_kinematics
        chain_kinematics(np.array(pos), rot, np.array(vel), np.array(omega), q, dq,
                         self.spec.length, seg, cross)  # fmt: skip
        out = np.empty((len(contacts), 3))
        coulomb_friction(table, self.segment_kinematics, self.mu_lateral / self.friction_ratio,
                         self.mu_lateral, FRICTION_EPS, out)  # fmt: skip
        pybullet.restoreState(stateId=state, physicsClientId=cid)
        pybullet.removeState(state, physicsClientId=cid)
        self.prev_twist = twist
        self.push_at_contacts(cid, contacts, out)

    return trial


def _velocity_spy(record: list):
    """The env's friction, recording each contact's predicted and start-of-substep lateral
    velocity and, one substep later, the velocity the same material point ended with."""
    apply = SnakeRobot.apply_friction
    pending: list = []

    def spy(self, cid: int, joint_states: list, set_point: list, set_point_rate: list) -> None:
        body = self.body_id
        vel, omega = pybullet.getBaseVelocity(body, physicsClientId=cid)
        pos, quat = pybullet.getBasePositionAndOrientation(body, physicsClientId=cid)
        rot = np.array(pybullet.getMatrixFromQuaternion(quat)).reshape(3, 3)
        q, dq, _ = joint_arrays(joint_states)
        now, cross = np.empty_like(self.segment_kinematics), np.empty_like(self.cross_kinematics)
        chain_kinematics(np.array(pos), rot, np.array(vel), np.array(omega), q, dq,
                         self.spec.length, now, cross)  # fmt: skip

        def lateral(seg: np.ndarray, r: int, offset: np.ndarray, across: np.ndarray) -> float:
            return float(across @ (seg[r, 6:9] + np.cross(seg[r, 9:12], offset)))

        for r, offset, across, predicted, start in pending:
            actual = lateral(now, r, offset, across)
            record.append((predicted - actual, start - actual, actual))
        pending.clear()
        apply(self, cid, joint_states, set_point, set_point_rate)  # fills self.segment_kinematics
        for ct in self.ground_contacts(cid)[0]:
            r = (ct[3] + 1) // 2
            offset = np.array(ct[5]) - now[r, 0:3]
            across = np.cross(ct[7], now[r, 3:6])
            if np.linalg.norm(across) < 1e-6:
                continue
            across /= np.linalg.norm(across)
            pending.append((r, offset, across, lateral(self.segment_kinematics, r, offset, across),
                            lateral(now, r, offset, across)))  # fmt: skip

    return spy


def velocity_errors(shape: str, gait: dict, seeds: list[int], steps: int, hz: float) -> dict:
    """RMS error of the contacts' lateral velocity as the env predicts it and as the substep
    starts with, against the velocity the substep ends with (m/s; the env's friction runs)."""
    record: list = []
    with use_friction(_velocity_spy(record)):
        run_gait(shape, gait, seeds, steps=steps, physics_hz=hz, solver_iterations=ITERATIONS)
    err = np.array(record)
    rms = np.sqrt(np.mean(err**2, axis=0))
    return {"predicted": rms[0], "start": rms[1], "lateral_velocity": rms[2], "samples": len(err)}


def _velocity_table(shapes: list[str], gaits: dict, seeds: list[int]) -> dict:
    """:func:`velocity_errors` per family and rate (reset seeds ``seeds[:2]``, 100 steps)."""
    errors = {}
    for shape in shapes:
        errors[shape] = {
            f"{hz:.0f}": velocity_errors(shape, gaits[shape], seeds[:2], 100, hz) for hz in RATES
        }
        cells = ", ".join(
            f"{hz} Hz {e['predicted']:.3f} / {e['start']:.3f}" for hz, e in errors[shape].items()
        )
        print(f"{shape}: contacts' lateral velocity error (m/s rms), predicted / start: {cells}")
    return errors


def _held(every: int):
    """The env's friction, recomputed every ``every`` substeps and re-applied in between."""
    apply = SnakeRobot.apply_friction
    state: dict = {"n": 0, "held": None}

    def held(self, cid: int, *args: list) -> None:
        if state["n"] % every == 0:
            state["held"] = apply(self, cid, *args)  # the contacts and forces it pushed
        else:  # keep the twist history of the prediction one substep old
            vel, omega = pybullet.getBaseVelocity(self.body_id, physicsClientId=cid)
            self.prev_twist = (np.array(vel), np.array(omega))
            if state["held"] is not None:
                self.push_at_contacts(cid, *state["held"])
        state["n"] += 1

    return held


def _cell(run: dict) -> dict[str, float]:
    return {k: run[k] for k in ("speed", "net_speed", "forward_velocity", "power", "steps_per_s")}


def main() -> None:
    """Every family x scheme x rate, the held-friction row; write the JSON, print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shapes", nargs="+", default=list(FAMILIES))
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--out", type=Path, default=RESULTS / "friction_schemes.json")
    ap.add_argument(
        "--velocity-errors-only",
        action="store_true",
        help="measure only the velocity errors and add them to the existing --out file",
    )
    args = ap.parse_args()
    seeds = list(range(args.seeds))
    gaits = scripted_gaits(tuple(args.shapes))
    if args.velocity_errors_only:
        result = json.loads(args.out.read_text())
        result["velocity_errors"] = _velocity_table(args.shapes, gaits, seeds)
        result["velocity_errors_meta"] = run_meta(env_id=ENV_ID, seeds=seeds[:2], steps=100)
        write_json(result, args.out)
        print(f"wrote {args.out}")
        return
    rows = []
    print("| family | scheme | speed error 120 / 240 / 480 Hz | net error | 960 Hz speed |")
    print("|---|---|---:|---:|---:|")
    for shape in args.shapes:

        def run(hz: float, apply=None, shape=shape, **kwargs: str) -> dict[str, float]:
            iterations = REF_ITERATIONS if hz == REF_HZ else ITERATIONS
            with use_friction(apply):
                return _cell(run_gait(shape, gaits[shape], seeds, steps=args.steps,
                                      physics_hz=hz, solver_iterations=iterations,
                                      **kwargs))  # fmt: skip

        refs: dict[str, dict[str, float]] = {}
        for scheme in SCHEMES:
            apply = {"implicit": _implicit(), "trial step": _trial_step()}.get(scheme)
            # the env's own option (identical to the patch this script used before it existed)
            kwargs = {"friction_velocity": "start"} if scheme == "start" else {}
            rates = TRIAL_RATES if scheme == "trial step" else RATES
            cells = {hz: run(hz, apply, **kwargs) for hz in rates}
            if scheme != "trial step":
                cells[REF_HZ] = refs[scheme] = run(REF_HZ, apply, **kwargs)
            ref = refs.get(scheme, refs["predicted"])
            err = {
                f"{key}_err_{hz:.0f}": cells[hz][key] / ref[key] - 1
                for hz in rates
                for key in ("speed", "net_speed")
            }
            rows.append(
                {
                    "shape": shape,
                    "scheme": scheme,
                    "reference": "predicted" if scheme == "trial step" else scheme,
                    "runs": {f"{h:.0f}": c for h, c in cells.items()},
                    **err,
                }
            )
            cols = [
                " / ".join(f"{100 * err[f'{key}_err_{hz:.0f}']:+.1f}" for hz in rates) + " %"
                for key in ("speed", "net_speed")
            ]
            print(
                f"| {shape} | {scheme} | {cols[0]} | {cols[1]} | {ref['speed']:.3f} |", flush=True
            )
            if scheme == "predicted":
                held = run(REF_HZ, _held(HOLD))
                rows.append(
                    {
                        "shape": shape,
                        "scheme": f"predicted, held {HOLD} substeps at 960 Hz",
                        "reference": "predicted",
                        "runs": {"960": held},
                        "speed_err": held["speed"] / ref["speed"] - 1,
                        "net_speed_err": held["net_speed"] / ref["net_speed"] - 1,
                    }
                )
                last = rows[-1]
                print(
                    f"| {shape} | held {HOLD} at 960 Hz | {100 * last['speed_err']:+.1f} % "
                    f"| {100 * last['net_speed_err']:+.1f} % | {held['speed']:.3f} |",
                    flush=True,
                )
    errors = _velocity_table(args.shapes, gaits, seeds)
    meta = run_meta(
        env_id=ENV_ID, gaits=gaits, seeds=seeds, steps=args.steps, hold=HOLD, iterations=ITERATIONS
    )
    write_json({"meta": meta, "rows": rows, "velocity_errors": errors}, args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
