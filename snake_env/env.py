"""The Gymnasium environment: a PyBullet snake driven by curve shapes.

``SnakeEnv`` composes a :class:`~snake_env.robot.SnakeRobot` (physics), a
:class:`~snake_env.control.Controller` (action -> joint targets) and a
:class:`~snake_env.tasks.Task` (reward). Registered ids (``snake_env.ENV_IDS``):
``SnakeForward-v7`` (task ``"forward"``), ``SnakeGoal-v7`` (``"goal"``), ``SnakePath-v7``
(``"path"``), ``SnakePole-v7`` (``"climb"`` with ``shape="helix"``, ``terrain="pole"``, 12
segments), ``SnakeSlope-v7`` (``"uphill"`` with ``shape="sidewinding"`` and its turn on a
5 deg slope, a random start heading and ``backward_friction=0.3``), and any id a plugin
registers with :func:`snake_env.register_task`. The env names no task: the task object gives
the observation part, the reward terms, its ``info`` entries and the termination.
"""

from __future__ import annotations

import math
import numbers
from collections import deque
from collections.abc import Mapping, Sequence
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces
from gymnasium.utils import EzPickle

from snake_env import render as look
from snake_env.bullet import connect, pybullet, quiet_stdout
from snake_env.control import SETPOINTS, TargetInterpolator, make_controller
from snake_env.metrics import GRAVITY, cost_of_transport, slip_ratio
from snake_env.robot import (
    FRICTION_MODELS,
    FRICTION_VELOCITIES,
    SEA_SNAKE,
    SnakeRobot,
    check_segments,
)
from snake_env.shapes import default_physics_hz, resolve_family
from snake_env.steering import ResidualSteering, bearing
from snake_env.tasks import MIRROR_VECTOR, SnakeState, body_axis, resolve_task
from snake_env.terrain import GROUND_FRICTION, make_terrain

ArrayF = np.ndarray

MAX_SPEED = 5.0  # m/s: faster than this is a physics blow-up
MAX_RISE = 0.5  # m: a COM this far above its height at reset is a physics blow-up
MAX_JOINT_SPEED_OBS = 20.0  # rad/s, observation bound (motors top out at 2.2 rad/s)
RESET_CLEARANCE = 0.002  # m, gap between the ground and the body's lowest point at reset
#: Constraint-force mixing added to every constraint row: a tiny regularisation that keeps the
#: Dantzig LCP solve well posed (without it the direct solve fails and PyBullet falls back).
GLOBAL_CFM = 1e-6
#: ``ground_contact`` argument: the plane's contact as the robot's spring-damper (``"spring"``,
#: v7) or PyBullet's rigid contact (``"pybullet"``, v6 and earlier).
GROUND_CONTACTS = ("spring", "pybullet")
#: ``solver`` argument -> PyBullet ``constraintSolverType`` (``None``: PyBullet's default).
SOLVERS = {"dantzig": pybullet.CONSTRAINT_SOLVER_LCP_DANTZIG, "pgs": None}


#: The observation's parts, in their order (``observe`` keeps a subset, in this order).
OBS_PARTS = (
    "joint_angles",
    "joint_velocities",
    "gravity",
    "com_velocity",
    "previous_action",
    "phase",
    "task",
)


def _check_observe(value: Any, has_phase: bool) -> tuple[str, ...]:
    """``observe``: None (every part) or a non-empty list of distinct :data:`OBS_PARTS` names.

    Returns the parts kept, in :data:`OBS_PARTS` order; ``"phase"`` only where the controller
    has a gait phase (asking for it elsewhere is an error rather than a silently shorter
    observation).
    """
    if value is None:
        return tuple(p for p in OBS_PARTS if p != "phase" or has_phase)
    if isinstance(value, str) or not isinstance(value, Sequence) or not value:
        raise ValueError(
            f"observe must be None or a non-empty list of {list(OBS_PARTS)}, got {value!r}"
        )
    names = [str(v) for v in value]
    unknown = [n for n in names if n not in OBS_PARTS]
    if unknown:
        raise ValueError(f"unknown observation parts {unknown}; choose from {list(OBS_PARTS)}")
    if len(set(names)) != len(names):
        raise ValueError(f"observe lists a part twice: {names}")
    if "phase" in names and not has_phase:
        raise ValueError("observe asks for 'phase', but this action space has no gait phase")
    return tuple(p for p in OBS_PARTS if p in names)


#: The options :meth:`SnakeEnv.reset` takes.
RESET_OPTIONS = ("phase", "joint_noise")


def _check_heading(value: Any) -> float | str | None:
    """``start_heading``: None, a finite number (rad) or ``"random"``; else a one-line error."""
    if value is None or value == "random":
        return value
    if isinstance(value, bool) or not isinstance(value, int | float | np.number):
        raise ValueError(f"start_heading must be None, a number (rad) or 'random', got {value!r}")
    if not math.isfinite(value):
        raise ValueError(f"start_heading must be finite, got {value!r}")
    return float(value)


def _reset_options(options: Any) -> dict[str, float]:
    """``reset``'s ``options`` checked: known keys, finite numbers (``joint_noise`` >= 0)."""
    if options is None:
        return {}
    if not isinstance(options, Mapping):
        raise ValueError(f"reset options must be a dict, got {type(options).__name__}")
    unknown = sorted(map(str, set(options) - set(RESET_OPTIONS)))
    if unknown:
        raise ValueError(f"unknown reset options {unknown}; SnakeEnv takes {list(RESET_OPTIONS)}")
    out = {}
    for key, value in options.items():
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise ValueError(f"reset option {key!r} must be a number, got {value!r}")
        if not math.isfinite(value):
            raise ValueError(f"reset option {key!r} must be finite, got {value!r}")
        if key == "joint_noise" and value < 0:
            raise ValueError(f"reset option 'joint_noise' must be >= 0, got {value!r}")
        out[key] = float(value)
    return out


class SnakeEnv(gym.Env, EzPickle):
    r"""A snake robot on flat ground whose actions are curve shapes.

    Each step, the action (normalized shape parameters) becomes a 3-D curve, the Andersson
    discretizer fits the snake's joints to it, and position-controlled motors track the joint
    targets over ``frame_skip`` physics substeps (set points continuous in position and
    velocity along a gait, speed-limited; see ``setpoints``).

    ## Action space
    ``Box(-1, 1, (k,), float32)``; values outside are clipped, NaN/inf or a wrong shape raise
    ``ValueError`` (the env state is untouched).

    | shape         | k         | parameters (see ``snake_env.shapes``)                         |
    |---------------|-----------|----------------------------------------------------------------|
    | `serpenoid`   | 4         | amplitude, waves per body, turn, frequency                     |
    | `sidewinding` | 5         | horizontal/vertical amplitude, waves, vertical offset, freq.   |
    | `rolling`     | 2         | arc bend, roll frequency (drives theta_x0)                     |
    | `bezier`      | 3 deg + 1 | control points relative to the head (default degree 4), freq.  |
    | `modes`       | ny + np + 1 | modal curvature weights (default 3 + 2), frequency           |
    | `joint`       | 2 (M - 1) | joint targets directly, scaled to the joint limits (baseline)  |

    Every curve family has a gait phase that advances by its frequency, so a constant action is
    a periodic gait: serpenoid and sidewinding travel their waves, rolling rolls, and Bezier and
    modes travel their curve along the body (``shape_kwargs={"travelling": False}`` gives their
    static forms, without the frequency, where a constant action is a frozen shape; see
    ``snake_env.shapes``). ``theta_x0`` is ``"upright"`` except for ``rolling``.

    ## Observation space
    ``Box(-high, high, (d,), float32)``, in this order (values are clipped to the bounds):

    | part                          | size       | unit  | bound |
    |-------------------------------|------------|-------|-------|
    | joint angles (pitch, yaw, ...)| 2 (K - 1)  | rad   | pi    |
    | joint velocities              | 2 (K - 1)  | rad/s | 20    |
    | gravity direction, head frame | 3          | 1     | 1     |
    | COM velocity, head frame      | 3          | m/s   | 5     |
    | previous action               | k          | 1     | 1     |
    | phase (sin, cos)              | 2 if phase | 1     | 1     |
    | forward: target heading, head frame | 3    | 1     | 1     |
    | goal: goal vector, head frame | 3          | m     | 50    |
    | path: next path points        | 3 lookahead| m     | 20    |

    The goal and path tasks take ``frame="body"``: their vectors then start at the centre of
    mass and are expressed in the body-axis frame (x from the COM to the head tip, z up), which
    does not swing with the gait phase as the head frame does.

    ``K = n_segments``, or ``fixed_obs_segments`` when given: the joint profile is then
    resampled along the body to ``K`` segments, so a policy trained on one length runs on
    snakes of other lengths.

    ``observe`` keeps some of the parts, in the order above: their names are ``OBS_PARTS``
    (``"joint_angles"``, ``"joint_velocities"``, ``"gravity"``, ``"com_velocity"``,
    ``"previous_action"``, ``"phase"``, ``"task"``). E.g. ``observe=["previous_action",
    "task"]`` with ``frame="body"`` gives a goal seeker what the scripted yardstick sees: the
    goal, in a frame that does not swing with the gait, and no part that does. The dynamics
    and rewards are the same whatever is observed.

    ## Rewards (every term is also in ``info``)
    - forward: ``reward_forward = forward_weight * v`` (the COM's travel over the control step
      along the heading / dt, m/s; the heading is the horizontal direction from the COM to the
      head tip at reset) and ``reward_energy =
      -energy_weight * power`` (``power = sum |tau * omega|``, W, averaged over the substeps).
    - goal: ``reward_progress = progress_weight * (d_prev - d) / dt``, ``reward_bearing =
      bearing_weight * (|b_prev| - |b|) / dt`` (``b`` the bearing from the body axis to the
      goal; weight 0 by default; with ``turn_radius``, ``d`` in the progress term is the
      length of the shortest path from the COM that turns no tighter than it),
      ``reward_success = success_bonus`` when the head is within
      ``success_radius`` of the goal, ``reward_time = -time_cost`` (0 by default) and
      ``reward_energy``; terminates on success.

    ``info`` also has ``forward_velocity`` (m/s), ``body_lengths_per_s``,
    ``applied_action`` (with ``residual``: the action run, the policy's correction added to the
    steered gait; the observation's previous action stays the policy's own),
    ``lateral_velocity`` (the COM's travel across the heading over the step / dt, m/s, to the
    left; with ``forward_velocity`` it gives the episode's net travel), ``power`` (W),
    ``cost_of_transport`` (``power / (m g |v|)``, ``inf`` when the snake does not move),
    ``horizontal_speed`` (the COM's horizontal travel over the step / dt, m/s),
    ``slip_ratio`` (``horizontal_speed / wave_speed``, with ``wave_speed`` the body-wave speed
    in m/s; both only for the families with a travelling wave, i.e. all but rolling, joint
    and the static forms: the keys are absent for the others
    rather than NaN, because Gymnasium's checker compares infos with ``==`` and NaN never
    equals itself; tools report them as NaN/null). The per-step ratio is large when the
    commanded wave nearly stops, so over an episode prefer ``mean(horizontal_speed) /
    mean(wave_speed)`` (what ``snake evaluate`` reports),
    ``fit_failed`` (the curve could not be fitted and the previous targets were kept),
    ``limit_clipped`` (joints clipped to their limits), ``physics_blowup``, and for the goal
    task ``is_success`` and ``distance_to_goal``. On a pole the skin grips (``terrain="pole"``
    with ``skin_friction > 0``) also the squeeze: ``pole_normal_force`` (N, the normal forces
    of the contacts with the pole summed, mean over the step's substeps) and
    ``joint_torque_max`` (N m, the largest motor torque after the step's last substep).

    ## Arguments
    | argument             | default       | meaning                                           |
    |----------------------|---------------|---------------------------------------------------|
    | `task`               | set by the id | a registered task (`"forward"`, `"goal"`, ...) or  |
    |                      |               | `"package.module:TaskClass"`                       |
    | `shape`              | `"serpenoid"` | one of `snake_env.SHAPES` or                       |
    |                      |               | `"package.module:FamilyClass"`                     |
    | `n_segments`         | 8             | rigid segments (8 = the 16-module SEA Snake)       |
    | `friction_ratio`     | 10.0          | lateral / longitudinal friction                    |
    | `friction`           | `"coulomb"`   | ground friction model: `"coulomb"` (the env's own  |
    |                      |               | anisotropic Coulomb law, see "Physics") or         |
    |                      |               | `"pybullet"` (PyBullet's anisotropic friction,     |
    |                      |               | v2's; depends on the world heading)                |
    | `friction_velocity`  | `"start"`     | contact velocity of the Coulomb law: `"start"`     |
    |                      |               | (the substep's, v7), `"midpoint"` (halfway through |
    |                      |               | it, v5, v6) or `"predicted"` (its end: joints at   |
    |                      |               | their motors' aim, head twist extrapolated; v4)    |
    | `backward_friction`  | None          | axial coefficient while a segment slides tail-     |
    |                      |               | first (a snake's scales); None: the same both ways |
    | `ground_contact`     | None          | the plane's normal force: `"spring"` (the env's    |
    |                      |               | spring-damper, v7) or `"pybullet"` (its rigid      |
    |                      |               | contact, v6 and earlier); None: `"spring"` with    |
    |                      |               | `friction="coulomb"`, else `"pybullet"`            |
    | `control_hz`         | 10.0          | env steps per second (`frame_skip = physics_hz /   |
    |                      |               | control_hz`)                                       |
    | `physics_hz`         | None          | physics rate (Hz); None: the family's own          |
    |                      |               | (`ShapeFamily.physics_hz`: 240, rolling 1920); a   |
    |                      |               | mapping: a rate per family with a `"default"`      |
    |                      |               | (the v6 ids'); see "Physics"                       |
    | `solver_iterations`  | 50            | PyBullet `numSolverIterations` (iterative solves)  |
    | `solver`             | `"dantzig"`   | `"dantzig"` (direct LCP) or `"pgs"` (PyBullet's    |
    |                      |               | default sequential impulses, the v0 solver)        |
    | `setpoints`          | `"continuous"`| set points between the 0.1 s knots: `"continuous"` |
    |                      |               | (cubic Hermite through each knot at the gait's     |
    |                      |               | joint velocity) or `"smoothstep"` (at rest at every|
    |                      |               | knot, v1's)                                        |
    | `energy_weight`      | 0.01          | reward per W of mechanical power                   |
    | `render_mode`        | None          | `"rgb_array"` (headless) or `"human"` (GUI)        |
    | `render_width`,      | 640, 480      | `rgb_array` frame size in pixels                   |
    | `render_height`      |               |                                                    |
    | `camera`             | `"follow"`    | `"follow"` (oblique), `"top"` or `"side"`          |
    | `shape_kwargs`       | None          | family options (Bezier `degree`, modes `n_yaw`,    |
    |                      |               | `travelling` for both, sidewinding `turn`, ...);   |
    |                      |               | any family takes                                   |
    |                      |               | `bounds={"frequency": (-3, 3)}`: other parameter   |
    |                      |               | ranges for the same [-1, 1] action box             |
    | `fixed_obs_segments` | None          | resample the joint observation to this many segs  |
    | `terrain`            | `"flat"`      | `"flat"`, `"rough"`, `"slope"`, `"stairs"`,        |
    |                      |               | `"pegs"` or `"pole"` (`snake_env.terrain`; the     |
    |                      |               | pole needs a coiled body); seeded per reset        |
    | `start_heading`      | None          | the body's heading at reset, rad from world -x     |
    |                      |               | (None: 0), or `"random"` (drawn per reset)         |
    | `terrain_kwargs`     | None          | e.g. rough `amplitude` (m), slope `angle` (deg),   |
    |                      |               | stairs `rise`/`run` (m), pegs `radius`/`spacing`,  |
    |                      |               | pole `radius`/`height` (m), `skin_friction`        |
    |                      |               | (isotropic skin-on-pole coefficient; 0: ground's)  |
    | `residual`           | None          | residual actions on the task's scripted steering: |
    |                      |               | `{"gait": [...], "gain": 1.0, "scale": 0.25}`; the |
    |                      |               | env runs `clip(steered + scale * action, -1, 1)`, |
    |                      |               | `steered` the gait with its steering parameter     |
    |                      |               | (`turn`; modes: `yaw0`) set by the                 |
    |                      |               | yardsticks' law (`snake_env.steering`), so a zero  |
    |                      |               | action is the yardstick                            |
    | `observe`            | None          | the observation's parts to keep (`OBS_PARTS`,      |
    |                      |               | in their order); None: every part                  |
    | `task_kwargs`        | (task's own)  | e.g. `forward_weight`; goal: `goal_distance`,      |
    |                      |               | `success_radius`, `progress_weight`, `success_bonus`|
    |                      |               | `frame`, `goal_bearing`, `bearing_weight`,          |
    |                      |               | `time_cost`, `turn_radius`, `turn_reach`; path:     |
    |                      |               | `corridor`, `lateral_weight`,                       |
    |                      |               | `frame`, `end_off_corridor` (`snake_env.tasks`)    |

    ## Physics
    Ground friction (``friction="coulomb"``, default) is anisotropic Coulomb friction in each
    segment's frame, computed by the env and applied as external forces at the contact points
    every substep (``snake_env.robot``): ``mu = 0.3`` across the segment, ``0.3 /
    friction_ratio`` along it, each axis its own Coulomb law with the sign smoothed over 0.01
    m/s, for the contact velocity the substep starts with (``friction_velocity="start"``, v7;
    ``"midpoint"``, v5 and v6, the mean of that and the one it is predicted to end with). The
    plane's normal force is the env's own too (``ground_contact="spring"``, v7): a
    spring-damper (5000 N/m, 30 N s/m) at each end sphere of a segment's capsule that dips into
    the plane, from the substep's state, so a segment lying flat sinks 0.4 mm; PyBullet's
    collisions with the plane are filtered out and its solver handles only the motors and the
    terrain's features (pole, steps, pegs; their contacts stay PyBullet's rigid ones). With
    ``ground_contact="pybullet"`` (v6 and earlier) the plane is PyBullet's rigid contact too,
    the friction from the normal forces it solved in the step before. PyBullet's own contact
    friction is off (its cone-friction rows too: they would solve for a zero coefficient).
    PyBullet's own anisotropic friction (``friction="pybullet"``, which implies
    ``ground_contact="pybullet"``) scales friction directions fixed to the world's x and y
    axes, so the same gait is faster or slower depending on where it heads, with a 90 deg
    period: one reset seed of the make-train reference serpenoid ran 0.75 m/s facing one way
    and 0.98 m/s turned by 45 deg (``benchmarks/physics/friction_heading.py``). The Coulomb law
    is the same in every direction (the tests check a serpenoid's velocity after turning it).

    With ``solver="dantzig"`` (default) the contact and motor constraints of each substep are
    solved as one mixed LCP by PyBullet's direct Dantzig solver
    (``constraintSolverType=CONSTRAINT_SOLVER_LCP_DANTZIG``, global CFM 1e-6), and
    ``solver_iterations`` only bounds the iterative solver PyBullet falls back on when a direct
    solve fails. ``solver="pgs"`` is PyBullet's default sequential-impulse solver (v0's), whose
    answer depends on ``solver_iterations``. The actuator (``snake_env.robot``) is specified in
    physical units, so its behaviour does not depend on ``physics_hz``.

    Convergence (``python -m benchmarks.physics.convergence``; the table is in the docs'
    Physics page): every curve family -- each one's committed scripted gait, its fastest
    committed learned policy and a second constant gait; the rolling arc at bend 1.75 rad; the
    helix on the pole -- against a reference at 8x the family's rate (100 solver iterations, the
    start-of-substep velocity), 5 reset seeds x 200 steps; held: mean step speed and net travel
    within 5 %, travel direction within 5 deg, power within 10 % (a gait whose net travel is
    below 0.8 of its step speed: its turning rate within 5 % instead). On the spring ground
    every family meets it at **240 Hz** but rolling, whose direction of travel needs
    **1920 Hz** (``physics_hz=None``: the family's own rate, ``ShapeFamily.physics_hz``; the
    scripted rolling gait heads -98 / -85 / -76 / -73 deg at 240 / 480 / 1920 / 15360 Hz). A
    rate given explicitly wins, so compare families at their defaults or at one explicit rate.
    On PyBullet's rigid plane (v6) the same tolerance needed 480 Hz (sidewinding 960 Hz,
    rolling 1920 Hz), and v4's 120 Hz was 7-25 % off for every family at gaits other than the
    two it was chosen on. The throughput against v4's is measured by
    ``python -m benchmarks.physics.throughput`` (the docs' Physics page).

    ## Fallbacks
    A curve that cannot be fitted keeps the previous targets (``info["fit_failed"]``); angles
    beyond the joint limits are clipped (``info["limit_clipped"]``). A non-finite state, a
    centre of mass thrown more than 0.5 m above its height at reset, or moving faster than
    5 m/s, truncates the episode with ``info["physics_blowup"] = True``.

    ## Version history
    - v7 (2026-12-24): the plane's normal force is a spring-damper of the env's own
      (``ground_contact="spring"``: 5000 N/m and 30 N s/m per end sphere of a segment's capsule)
      instead of PyBullet's rigid contact, and the friction takes the substep's starting
      velocity (``friction_velocity="start"``); the default rate is 240 Hz for every family
      but rolling (1920 Hz). Every convergence case is within issue 29's tolerance (see
      "Physics"), and PyBullet's solver no longer carries the plane's contacts (about 70 % of a
      ``stepSimulation`` at 8 segments), so an env step costs 0.78-0.85x v4's (v6: 0.18-0.36x;
      rolling 0.19x against 0.11x). The dynamics changed where contacts land or roll: constant
      planar gaits (serpenoid, Bezier, modes) move within 2 % of v6's, sidewinding turns about a
      third slower (6.5 against 9.5 deg/s for its scripted gait: its lifted segments land on a
      compliant plane), and rolling heads and travels as on v6 at an eighth of the power (v6's
      rolling power grew with the rate). Spaces, rewards and info are unchanged; the ids are
      ``Snake*-v7``. The v6 ids stay registered with v6's physics
      (``snake_env.V6_PHYSICS``: PyBullet's contact, each family at its v6 rate, the midpoint
      velocity), the v5 and v4 ids with theirs; none is in ``ENV_IDS``.
    - v6 (2026-12-19): each shape family has its own default physics rate (``physics_hz=None``,
      ``ShapeFamily.physics_hz``): sidewinding 960 Hz and rolling 1920 Hz, the rest 480 Hz as in
      v5, so every family's convergence case is within issue 29's tolerance (see "Physics"; v5
      missed rolling's direction of travel by 8-16.5 deg and sidewinding's turning rate by 7 %).
      The serpenoid, Bezier, modes, helix and joint dynamics are v5's to the last bit; spaces,
      rewards and info are unchanged; the ids are ``Snake*-v6``. The v5 ids stay registered
      with v5's physics (``physics_hz=480`` for every family, ``snake_env.V5_PHYSICS``), the v4
      ids with v4's; neither is in ``ENV_IDS``. SnakePath: arriving at the path's end still
      ends the episode, but it is a success (and pays the bonus) only if the COM stayed within
      ``corridor`` body lengths (default 0.5) of the path the whole way; before, arriving 3 m
      off a 2-5 body-length path counted (``info`` adds ``max_lateral_error`` and
      ``in_corridor``); the v4 and v5 SnakePath ids keep the old rule (``corridor=inf``).
      Later additions that leave the registered ids' dynamics as they were (2026-12-20): the
      kwargs ``backward_friction`` and ``start_heading``, the pole's ``skin_friction`` and
      SnakePath's ``tracking_scale`` (each off by default, the rollouts unchanged to the last
      bit), and the id ``SnakeSlope-v6`` (task ``"uphill"``), which turns the first two on;
      2026-12-22, the kwarg ``residual`` (off by default).
    - v5 (2026-12-19): the physics is converged for every curve family but rolling's
      direction of travel (see "Physics"; issue 29). The default rate is 480 Hz (v4: 120 Hz)
      and the Coulomb friction is computed for the contact velocity halfway through each
      substep (``friction_velocity="midpoint"``; v4: ``"predicted"``, its end). At v4's
      defaults the mean step speed of constant gaits other than the two v4 was chosen on was
      7-25 % off 960 Hz for every family (net travel up to 59 %, rolling's direction by 134
      deg). Spaces, rewards and info are unchanged; the ids are ``Snake*-v5``. The v4 ids stay
      registered with v4's physics (``physics_hz=120, friction_velocity="predicted"``,
      ``snake_env.V4_PHYSICS``), so results made on v4 re-run as they were; they are not in
      ``ENV_IDS``. Also: PyBullet's cone-friction rows are off under the env's friction (the
      rollout is the same to the last bit) and the friction is one compiled call per substep,
      so a substep costs less than v4's; an env step still costs 2-3.5x v4's (4x the
      substeps).
    - v4 (2026-12-17): speeds are the centre of mass's travel over the control step / dt
      (``forward_velocity``, the forward reward, ``horizontal_speed``, ``slip_ratio``), not
      the instantaneous COM velocity after the step's last substep: the solver's velocities
      alternate from substep to substep (rolling: 0.16 / 0.18 m/s) and include motion the
      contacts undo, so over 20 s the sample read +1.6 % above the distance travelled per
      second for the tuned serpenoid and +12-14 % for the scripted rolling gait (3 reset seeds;
      the same at 10, 20 and 40 Hz control). The observation keeps the instantaneous
      velocity. ``rolling``'s roll frequency is bounded by +-1.5 Hz (v3: +-1 Hz, below its
      fastest constant gaits, ``benchmarks/results/rolling_limit.json``). Spaces are unchanged (a
      rolling action now means 1.5x the frequency); v3 ids are no longer registered.
      Later additions that leave the dynamics, spaces and rewards as they are (so the id
      stays v4): the ``friction_velocity`` kwarg (default ``"predicted"``, v4's law) and
      ``info["lateral_velocity"]`` (2026-12-17), from which tools take an episode's net
      travel.
    - v3 (2026-12-16): ground friction is the env's anisotropic Coulomb law (``friction=
      "coulomb"``; see "Physics"), the same in every direction, instead of PyBullet's, whose
      friction depended on the heading relative to the world axes (one reset seed of the
      tuned serpenoid: 0.75 or 0.98 m/s depending on the heading). Also fixed: 7 of 8
      segments had PyBullet's default friction 0.5 instead of 0.3 (a damping argument in the
      same ``changeDynamics`` call made PyBullet drop the friction). ``friction="pybullet"``
      keeps PyBullet's law (with the 0.3 fix).
    - v2 (2026-12-16): the set points between control knots are continuous in velocity along
      a gait (``setpoints="continuous"``: a cubic Hermite segment through each knot at the
      joints' velocity along the gait; before, a smoothstep that stopped every joint at every
      0.1 s knot). Tuned scripted serpenoid, 5 reset seeds: horizontal speed 0.890 -> 0.933
      m/s, power 11.9 -> 8.7 W; sidewinding 0.387 -> 0.397 m/s, 14.1 -> 12.8 W. The forward
      task observes its target heading in the head frame (3 more observation entries), and the
      heading is the body axis at reset (COM to head tip) instead of the head's own heading,
      which swings with the reset phase (tuned serpenoid: travel 20-45 deg off it). Bezier
      and modes travel their curve along the body by default (one more action entry, the
      frequency); ``shape_kwargs={"travelling": False}`` is v1's static form.
    - v1 (2026-12-15): the dynamics changed. The actuator's PyBullet gains are derived from a
      physical position-loop bandwidth (72 /s) and the timestep (before: fixed per-step gains,
      so stiffness and power grew with ``physics_hz``), set points carry their rate as a
      feed-forward, the constraints are solved by the direct Dantzig LCP solver (before:
      sequential impulses, whose answer changed with the iteration count: power 6.7 / 8.3 /
      9.8 W at 20 / 50 / 100 iterations), the default physics rate is 120 Hz (before 240), and
      ``solver_iterations`` is an env argument. Results made with v0 are not comparable.
    - v0: first release. Changes before release: 2026-12-13, the motors gained the module's
      ``maxVelocity`` (earlier the position loop could drive joints at several times
      2.209 rad/s); 2026-12-14, ``reset`` rests the body on the ground with the shape's
      vertical up (earlier the head was placed flat at a fixed height, so 3-D shapes and joint
      noise started up to 0.46 m (8 segments) to 2.5 m (32) below the ground and were launched
      at up to 6 / 77 m/s), and the blow-up height is measured from the reset height.
    """

    metadata: ClassVar[dict] = {"render_modes": ["human", "rgb_array"], "render_fps": 10}

    def __init__(
        self,
        task: str = "forward",
        shape: str = "serpenoid",
        n_segments: int = 8,
        friction_ratio: float = 10.0,
        friction: str = "coulomb",
        friction_velocity: str = "start",
        backward_friction: float | None = None,
        ground_contact: str | None = None,
        control_hz: float = 10.0,
        physics_hz: float | Mapping[str, float] | None = None,
        solver_iterations: int = 50,
        solver: str = "dantzig",
        setpoints: str = "continuous",
        energy_weight: float = 0.01,
        render_mode: str | None = None,
        render_width: int = 640,
        render_height: int = 480,
        camera: str = "follow",
        shape_kwargs: dict | None = None,
        fixed_obs_segments: int | None = None,
        terrain: str = "flat",
        terrain_kwargs: dict | None = None,
        start_heading: float | str | None = None,
        residual: Mapping[str, Any] | None = None,
        observe: Sequence[str] | None = None,
        **task_kwargs: Any,
    ) -> None:
        EzPickle.__init__(
            self,
            task=task,
            shape=shape,
            n_segments=n_segments,
            friction_ratio=friction_ratio,
            friction=friction,
            friction_velocity=friction_velocity,
            backward_friction=backward_friction,
            ground_contact=ground_contact,
            control_hz=control_hz,
            physics_hz=physics_hz,
            solver_iterations=solver_iterations,
            solver=solver,
            setpoints=setpoints,
            energy_weight=energy_weight,
            render_mode=render_mode,
            render_width=render_width,
            render_height=render_height,
            camera=camera,
            shape_kwargs=shape_kwargs,
            fixed_obs_segments=fixed_obs_segments,
            terrain=terrain,
            terrain_kwargs=terrain_kwargs,
            start_heading=start_heading,
            residual=residual,
            observe=observe,
            **task_kwargs,
        )
        task_cls = resolve_task(task)
        if shape != "joint":
            resolve_family(shape)
        if physics_hz is None:  # the family's own rate (v6; ShapeFamily.physics_hz)
            physics_hz = default_physics_hz(shape)
        elif isinstance(physics_hz, Mapping):  # a rate per family (an earlier version's ids)
            physics_hz = default_physics_hz(shape, physics_hz)
        if isinstance(physics_hz, bool) or not isinstance(physics_hz, (int, float, np.number)):
            raise ValueError(f"physics_hz must be a number (Hz) or None, got {physics_hz!r}")
        if render_mode not in (None, "human", "rgb_array"):
            raise ValueError(
                f"render_mode must be None, 'human' or 'rgb_array', not {render_mode!r}"
            )
        if camera not in look.CAMERAS:
            raise ValueError(f"unknown camera {camera!r}; choose from {list(look.CAMERAS)}")
        n_segments = check_segments(n_segments)  # before int() would turn 2.5 into 2, True into 1
        for name, size in (("render_width", render_width), ("render_height", render_height)):
            if int(size) != size or not 16 <= size <= 4096:
                raise ValueError(f"{name} must be an integer in [16, 4096], got {size!r}")
        if not (np.isfinite(control_hz) and control_hz > 0 and physics_hz >= control_hz):
            raise ValueError("need 0 < control_hz <= physics_hz")
        if int(solver_iterations) != solver_iterations or solver_iterations < 1:
            raise ValueError(
                f"solver_iterations must be an integer >= 1, got {solver_iterations!r}"
            )
        if solver not in SOLVERS:
            raise ValueError(f"unknown solver {solver!r}; choose from {sorted(SOLVERS)}")
        if friction not in FRICTION_MODELS:
            raise ValueError(f"unknown friction {friction!r}; choose from {list(FRICTION_MODELS)}")
        if friction_velocity not in FRICTION_VELOCITIES:
            raise ValueError(
                f"unknown friction_velocity {friction_velocity!r}; "
                f"choose from {list(FRICTION_VELOCITIES)}"
            )
        if ground_contact is None:
            ground_contact = "spring" if friction == "coulomb" else "pybullet"
        if ground_contact not in GROUND_CONTACTS:
            raise ValueError(
                f"unknown ground_contact {ground_contact!r}; choose from {list(GROUND_CONTACTS)}"
            )
        if ground_contact == "spring" and friction != "coulomb":
            raise ValueError("ground_contact='spring' needs friction='coulomb' (the env's own law)")
        if setpoints not in SETPOINTS:
            raise ValueError(f"unknown setpoints {setpoints!r}; choose from {list(SETPOINTS)}")
        frame_skip = physics_hz / control_hz
        if abs(frame_skip - round(frame_skip)) > 1e-9:
            raise ValueError(
                f"physics_hz / control_hz must be a whole number, got {physics_hz}/{control_hz}"
            )
        if fixed_obs_segments is not None:
            fixed_obs_segments = check_segments(fixed_obs_segments, "fixed_obs_segments")
        if fixed_obs_segments is not None and shape == "joint" and fixed_obs_segments != n_segments:
            raise ValueError("shape 'joint' cannot resample: its action is one target per joint")
        self.terrain = make_terrain(terrain, **(terrain_kwargs or {}))
        self.start_heading = _check_heading(start_heading)
        self.terrain_bodies: list[int] = []
        self.task_name, self.shape = task, shape
        self.frame_skip = round(frame_skip)
        self.control_hz, self.physics_hz = float(control_hz), float(physics_hz)
        self.solver_iterations = int(solver_iterations)
        self.solver = solver
        self.setpoints = setpoints
        self.dt = 1.0 / self.control_hz
        self.render_mode = render_mode
        self.render_width, self.render_height = int(render_width), int(render_height)
        self.camera = camera
        self._trail: deque = deque(maxlen=max(2, round(look.TRAIL_SECONDS * control_hz) + 1))
        self.metadata = {**self.metadata, "render_fps": self.control_hz}
        self.task = task_cls(energy_weight=energy_weight, **task_kwargs)
        self._obs_segments = int(fixed_obs_segments or n_segments)

        mode = pybullet.GUI if render_mode == "human" else pybullet.DIRECT
        self.client = connect(mode)
        self._closed = False
        self._n_segments, self._friction_ratio = int(n_segments), float(friction_ratio)
        self.friction = friction
        self.friction_velocity = friction_velocity
        self.backward_friction = backward_friction
        self.ground_contact = ground_contact
        self._build_world()
        robot = self.robot
        self.n_segments = robot.n_segments
        self.controller = make_controller(
            shape,
            robot.n_segments,
            robot.body_length,
            robot.link_lengths,
            robot.joint_limits,
            shape_kwargs,
            gait_rate=setpoints == "continuous",
        )
        self.interp = TargetInterpolator(
            self.frame_skip,
            1.0 / self.physics_hz,
            robot.spec.max_speed,
            setpoints,
        )
        family = getattr(self.controller, "family", None)
        names = [p.name for p in family.params] if family is not None else []
        steer = family.steering if family is not None else None
        try:
            self.residual = (
                None if residual is None else ResidualSteering.from_kwarg(residual, names, steer)
            )
        except ValueError:
            self.close()
            raise
        k = self.controller.action_dim
        self.action_space = spaces.Box(-1.0, 1.0, (k,), np.float32)
        try:
            self.observe = _check_observe(observe, self.controller.has_phase)
        except ValueError:
            self.close()
            raise
        nj = 2 * (self._obs_segments - 1)
        bounds = {
            "joint_angles": np.full(nj, np.pi),  # rad
            "joint_velocities": np.full(nj, MAX_JOINT_SPEED_OBS),  # rad/s
            "gravity": np.ones(3),  # the gravity direction
            "com_velocity": np.full(3, MAX_SPEED),  # m/s
            "previous_action": np.ones(k),
            "phase": np.ones(2),
            "task": np.full(self.task.obs_dim, self.task.obs_bound),
        }
        high = self._concat_parts(bounds).astype(np.float32)
        self.observation_space = spaces.Box(-high, high, dtype=np.float32)
        self._prev_action = np.zeros(k)
        self._state: SnakeState | None = None
        self._com_height0 = 0.0

    # -- world ----------------------------------------------------------------------------------
    def _build_world(self) -> None:
        c = self.client
        c.resetSimulation()
        c.setGravity(*self.terrain.gravity(GRAVITY))
        c.setTimeStep(1.0 / self.physics_hz)
        c.setPhysicsEngineParameter(
            deterministicOverlappingPairs=1, numSolverIterations=self.solver_iterations
        )
        if self.friction == "coulomb":
            # the contacts carry no friction of PyBullet's (ours is applied as forces), so its
            # cone-friction rows solve for nothing: off, the rollout is the same to the last
            # bit and a solver step is cheaper
            c.setPhysicsEngineParameter(enableConeFriction=0)
        if SOLVERS[self.solver] is not None:
            with quiet_stdout():  # PyBullet prints a line when the solver is switched
                c.setPhysicsEngineParameter(
                    constraintSolverType=SOLVERS[self.solver], globalCFM=GLOBAL_CFM
                )
        self.ground = None
        if self.terrain.needs_plane():
            plane = c.createCollisionShape(pybullet.GEOM_PLANE)
            vis = look.ground_visual(c)  # visual only: rendering does not change the physics
            self.ground = c.createMultiBody(0, plane, vis, basePosition=[0, 0, 0])
            c.changeDynamics(self.ground, -1, lateralFriction=GROUND_FRICTION)
        self.terrain_bodies = []
        self.robot = SnakeRobot(
            c,
            self._n_segments,
            SEA_SNAKE,
            friction_ratio=self._friction_ratio,
            friction=self.friction,
            friction_velocity=self.friction_velocity,
            backward_friction=self.backward_friction,
        )
        self.robot.obstacles = False  # until a terrain's features are built (reset)
        if self.ground_contact == "spring" and self.ground is not None:
            self.robot.use_spring_ground(self.ground)
        if self.render_mode is not None and self.ground is not None:  # visual only
            look.texture(c, self.ground)
        if self.render_mode is not None:
            c.changeVisualShape(self.robot.body_id, -1, rgbaColor=list(look.HEAD_RGBA))

    @property
    def body_length(self) -> float:
        """Length of the snake (m)."""
        return self.robot.body_length

    # -- observation ----------------------------------------------------------------------------
    def _measure(
        self,
        power: float,
        joints: tuple[ArrayF, ArrayF] | None,
        previous: SnakeState | None = None,
    ) -> SnakeState:
        """The state after a step; ``previous`` (the state before it) gives the step velocity."""
        base = self.robot.base_pose()
        com, vel = self.robot.com_state(base, joints)
        head, rot = self.robot.head_pose(base)
        travelled = (com - previous.com) / self.dt if previous is not None else np.zeros(3)
        return SnakeState(com, vel, head, rot, power, self.dt, self.robot.body_length, travelled)

    def _resample(self, values: ArrayF) -> ArrayF:
        """Resample a per-joint profile (pitch, yaw interleaved) to the observation's length."""
        if self._obs_segments == self.n_segments:
            return values
        src = np.arange(1, self.n_segments) / self.n_segments
        dst = np.arange(1, self._obs_segments) / self._obs_segments
        out = np.empty(2 * (self._obs_segments - 1))
        out[0::2] = np.interp(dst, src, values[0::2])
        out[1::2] = np.interp(dst, src, values[1::2])
        return out

    def _concat_parts(self, parts: Mapping[str, Any]) -> ArrayF:
        """``parts`` (one entry per observation part, by name) joined in the observation's order.

        The order and the choice of parts is :data:`OBS_PARTS` filtered by ``observe``: the
        bounds, the values and the mirror signs are all joined here, so they cannot disagree.
        """
        return np.concatenate([np.asarray(parts[name], dtype=float) for name in self.observe])

    def _observation(self, state: SnakeState, q: ArrayF, dq: ArrayF) -> ArrayF:
        rot = state.head_rotation
        values = {
            "joint_angles": lambda: self._resample(q),
            "joint_velocities": lambda: self._resample(dq),
            "gravity": lambda: -rot[2],  # the gravity direction in the head frame: R^T (0, 0, -1)
            "com_velocity": lambda: state.com_velocity @ rot,  # R^T v
            "previous_action": lambda: self._prev_action,
            "phase": lambda: (math.sin(self.controller.phase), math.cos(self.controller.phase)),
            "task": lambda: self.task.observation(state),
        }
        obs = self._concat_parts({name: values[name]() for name in self.observe})
        obs = obs.astype(np.float32)
        space = self.observation_space
        return np.minimum(np.maximum(obs, space.low, out=obs), space.high, out=obs)

    # -- gym API ---------------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None) -> tuple[ArrayF, dict]:
        """The family's neutral shape resting on the ground, head at the origin facing world -x.

        The joints start at the neutral targets (all normalized parameters 0) plus uniform
        noise, at a random gait phase. The head takes the fitted shape's pitch and roll, so the
        shape's vertical is the world's (a sidewinding wave or a rolling arc does not cut into
        the ground), and the body is lowered or lifted until its lowest point is 2 mm above the
        ground; the head's heading (its -x on the ground) is world -x, turned by
        ``start_heading`` (drawn from the seed for ``"random"``).

        ``options`` may give ``"phase"`` (rad, a finite number) and ``"joint_noise"`` (rad,
        a number >= 0, default 0.05); any other key is a ``ValueError`` (a misspelt option would
        otherwise be ignored), raised before anything changes, the seed included.
        """
        self._check_open()
        options = _reset_options(options)
        super().reset(seed=seed)
        self._build_world()
        noise = options.get("joint_noise", 0.05)
        phase = float(options.get("phase", self.np_random.uniform(0.0, 2.0 * np.pi)))
        targets = self.controller.reset(phase)
        q0 = targets + self.np_random.uniform(-noise, noise, targets.shape)
        q0 = np.clip(q0, *self.robot.joint_limits)
        pitch, roll = self.controller.base_tilt()
        yaw = self.start_heading
        if yaw == "random":  # drawn last, so the other draws are those of a fixed heading
            yaw = float(self.np_random.uniform(-np.pi, np.pi))
        self.robot.reset(q0, [0.0, 0.0, 0.0], float(yaw or 0.0), pitch, roll)
        if self.terrain.name == "flat":
            self.robot.rest_on_ground(RESET_CLEARANCE)
        else:  # seeded features keep clear of the posed body; then rest on their surface
            body_xy = self.robot.body_points()[:, :2]
            self.terrain_bodies = self.terrain.build(
                self.client, self.np_random, body_xy, visual=self.render_mode is not None
            )
            self.robot.obstacles = bool(self.terrain_bodies)
            if self.ground is None and self.terrain_bodies:  # the terrain is the ground
                self.ground = self.terrain_bodies[0]
                if self.render_mode is not None:  # a checker stretched over 10 m hides bumps
                    self.client.changeVisualShape(self.ground, -1, rgbaColor=[0.78, 0.74, 0.66, 1])
            self.robot.rest_on_ground(RESET_CLEARANCE, self.terrain.height)
            if self.friction == "coulomb":
                self.robot.grip = self.terrain.grip(self.terrain_bodies)
        self.robot.command(q0)
        self.interp.reset(q0)  # the joints start at rest
        self._prev_action = np.zeros(self.action_space.shape[0])
        q, dq, _ = self.robot.joint_state()
        state = self._measure(0.0, (q, dq))
        self._com_height0 = float(state.com[2])
        self.task.see_terrain(self.terrain)
        self.task.reset(self.np_random, state)
        self._state = state
        if self.render_mode is not None:
            for marker in self.task.markers():
                look.add_marker(self.client, marker)
            self._trail.clear()
            self._trail.append(state.com.copy())
        return self._observation(state, q, dq), self.task.reset_info(state)

    def _validate(self, action: Any) -> ArrayF:
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError) as err:
            raise ValueError(
                f"action must be a numeric array, got {type(action).__name__}"
            ) from err
        if a.shape != self.action_space.shape:
            raise ValueError(
                f"action must have shape {self.action_space.shape} for shape family "
                f"{self.shape!r}, got {a.shape}"
            )
        finite = np.isfinite(a)
        if not finite.all():
            bad = np.flatnonzero(~finite).tolist()
            raise ValueError(f"action has non-finite entries at indices {bad}")
        return np.minimum(np.maximum(a, -1.0), 1.0)

    def _residual_action(self, action: ArrayF) -> ArrayF:
        """The action run for the policy's ``action`` under ``residual``.

        The steered gait (the bearing from the body axis to the task's steering target at the
        step's start) plus the scaled action.
        """
        state = self._state
        target = self.task.steering_target(state)
        return self.residual.apply(action, bearing(body_axis(state), state.com, target))

    def step(self, action: Any) -> tuple[ArrayF, float, bool, bool, dict]:
        """Advance one control step (``frame_skip`` physics substeps)."""
        self._check_open()
        if self._state is None:
            raise RuntimeError("call reset() before step()")
        a = self._validate(action)
        run = a if self.residual is None else self._residual_action(a)
        targets, cinfo = self.controller.step(run, self.dt)
        robot = self.robot
        power, q, dq = robot.run(*self.interp.plan(targets, self.controller.target_rate))
        self._prev_action = a
        state = self._measure(power, (q, dq), self._state)
        com, vel = state.com, state.com_velocity
        # the sums are NaN or inf if any entry is (finite physical values cannot overflow)
        blown = not (
            math.isfinite(com.sum() + vel.sum() + q.sum())
            and com[2] < self._com_height0 + MAX_RISE
            and math.sqrt(vel @ vel) < MAX_SPEED
        )
        self._state = state
        reward, terms = self.task.reward(state)
        v = self.task.forward_velocity(state)
        speed = math.hypot(state.step_velocity[0], state.step_velocity[1])
        wave = self.controller.wave_speed()
        info: dict[str, Any] = {
            **terms,
            "forward_velocity": v,
            "body_lengths_per_s": v / self.body_length,
            "lateral_velocity": self.task.lateral_velocity(state),
            "power": power,
            "horizontal_speed": speed,
            "cost_of_transport": cost_of_transport(power, self.robot.mass, v),
            "physics_blowup": blown,
            **cinfo,
        }
        if np.isfinite(wave):
            info["wave_speed"] = abs(wave)
            info["slip_ratio"] = slip_ratio(speed, wave)
        if self.residual is not None:
            info["applied_action"] = run
        if robot.grip:  # a pole the skin grips: the squeeze
            info["pole_normal_force"] = robot.take_grip_load()
            info["joint_torque_max"] = float(np.max(np.abs(robot.last_torques)))
        info.update(self.task.info(state))
        terminated = bool(self.task.terminated(state))
        if blown:
            reward = 0.0
            obs = np.zeros(self.observation_space.shape, np.float32)
        else:
            obs = self._observation(state, q, dq)
        if self.render_mode is not None:
            self._trail.append(com.copy())
        if self.render_mode == "human":
            self._follow_camera(state)
        return obs, float(reward), bool(terminated), bool(blown), info

    # -- rendering -------------------------------------------------------------------------------
    def _follow_camera(self, state: SnakeState) -> None:
        target, dist, yaw, pitch = look.camera_pose(self.camera, state.com, self.body_length)
        c = self.client
        c.resetDebugVisualizerCamera(dist, yaw, pitch, target)
        if len(self._trail) >= 2:
            a, b = (np.array([p[0], p[1], look.TRAIL_HEIGHT]) for p in list(self._trail)[-2:])
            rgb = [x / 255 for x in look.TRAIL_RGB]
            c.addUserDebugLine(a, b, rgb, lineWidth=2, lifeTime=look.TRAIL_SECONDS)

    def mirror_signs(self) -> tuple[ArrayF, ArrayF]:
        """Signs (+-1) that mirror an observation and an action of this env left for right.

        Reflect the world in the vertical plane through the body's axis: the yaw joints' angles
        and speeds change sign and the pitch joints' do not; the gravity and the COM velocity
        seen from the head lose the sign of their lateral component; the action's parameters
        named by the family's :meth:`~snake_env.shapes.ShapeFamily.mirror` change sign and the
        gait phase advances by its shift; the task's part is the task's own
        (:meth:`~snake_env.tasks.Task.mirror_signs`). The mirrored episode then sees
        ``obs * obs_signs`` where this one sees ``obs``, runs ``action * action_signs``, and
        earns the same reward, up to the solver's own left-right asymmetry
        (``tests/test_mirror.py`` measures it). A mirror-symmetric policy (:mod:`agents.mirror`)
        is built on these.

        Returns:
            ``(obs_signs, action_signs)``, float32 arrays of the observation's and the
            action's sizes.

        Raises:
            ValueError: the family, the task or the env's options have no declared mirror
                (joint space, residual actions, a task without :meth:`mirror_signs`).
        """
        family = getattr(self.controller, "family", None)
        mirror = None if family is None else family.mirror_signs()
        if mirror is None:
            raise ValueError(f"shape {self.shape!r} has no declared mirror symmetry")
        if self.residual is not None:
            raise ValueError("residual actions have no declared mirror symmetry")
        task = self.task.mirror_signs()
        if task is None:
            raise ValueError(f"task {self.task_name!r} has no declared mirror symmetry")
        action, shift = mirror
        joints = np.tile([1.0, -1.0], self._obs_segments - 1)  # pitch, yaw interleaved
        signs = {
            "joint_angles": joints,
            "joint_velocities": joints,
            "gravity": MIRROR_VECTOR,
            "com_velocity": MIRROR_VECTOR,
            "previous_action": action,
            "phase": [np.cos(shift)] * 2,  # the sin and cos of the phase advanced by the shift
            "task": task,
        }
        return self._concat_parts(signs).astype(np.float32), action.astype(np.float32)

    def render(self) -> ArrayF | None:
        """``rgb_array``: a ``(render_height, render_width, 3)`` uint8 frame.

        The camera (``camera``: ``"follow"``, ``"top"`` or ``"side"``) looks at the centre of
        mass; the frame shows the 0.1 m checker ground, the orange head, the task's markers
        and the COM trail of the last 5 s (``snake_env.render``).
        """
        self._check_open()
        if self.render_mode != "rgb_array":
            return None
        c, w, h = self.client, self.render_width, self.render_height
        view, proj = self.camera_matrices()
        _, _, rgba, depth, _ = c.getCameraImage(
            w, h, view, proj, renderer=pybullet.ER_TINY_RENDERER
        )
        frame = np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)[:, :, :3].copy()
        if len(self._trail) >= 2:
            pts = np.array(self._trail)
            pts[:, 2] = look.TRAIL_HEIGHT  # on the ground, under the body
            pix = look.project(pts, view, proj, w, h)
            look.draw_trail(frame, look.linear_depth(depth).reshape(h, w), pix)
        return frame

    def camera_matrices(self) -> tuple[list, list]:
        """PyBullet view and projection matrices of the ``rgb_array`` camera right now."""
        state = self._state if self._state is not None else self._measure(0.0, None)
        target, dist, yaw, pitch = look.camera_pose(self.camera, state.com, self.body_length)
        c = self.client
        view = c.computeViewMatrixFromYawPitchRoll(target, dist, yaw, pitch, 0.0, 2)
        aspect = self.render_width / self.render_height
        return view, c.computeProjectionMatrixFOV(60.0, aspect, look.NEAR, look.FAR)

    # -- lifetime --------------------------------------------------------------------------------
    def _check_open(self) -> None:
        if self._closed:
            raise RuntimeError("the env is closed")

    def close(self) -> None:
        """Disconnect the physics client (safe to call twice)."""
        if not getattr(self, "_closed", True):
            self._closed = True
            try:
                self.client.disconnect()
            except pybullet.error:  # already gone
                pass
