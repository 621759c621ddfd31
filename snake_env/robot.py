"""The PyBullet snake: M rigid segments joined by M - 1 universal (pitch-then-yaw) joints.

The model is generated in code (a URDF string), so the segment count is a parameter. It uses the
discretizer's convention exactly: segment ``k`` spans joint points ``Q_{k-1} -> Q_k`` along its
local x-axis, each universal joint is a revolute joint about the local **y**-axis (pitch)
followed at the same point by one about the local **z**-axis (yaw), and
``link_lengths = [L, 0, L, 0, ..., L]`` describes the chain. The head is the base link; its frame
sits at the head tip with x pointing along the body towards the tail, so the snake moves
*head first* when it moves along the base frame's **-x**.

Default dimensions (:data:`SEA_SNAKE`) come from the CMU SEA Snake (Rollinson et al., 2014;
published specifications of the 16-module robot): each module is 0.0639 m long, 0.051 m in
diameter, 0.206 kg, with a single joint of range +-pi/2, 7 N m peak torque and 2.209 rad/s top
speed, alternating pitch and yaw. One segment of this model is a pitch module plus a yaw module,
so a segment is 0.1278 m long and 0.412 kg, and the default 8 segments are the 16-module
robot (1.02 m). Joint torque and speed limits are the module's.

Actuator model (:class:`ModuleSpec`, physical units, independent of the physics timestep). Each
joint is a torque- and speed-limited servo: PyBullet's motor constraint is a velocity
constraint, used here as the module's stiff inner velocity loop, with a position loop on top,

    commanded joint rate = v_d + bandwidth * (q_d - q),  |rate| <= max_speed,  |tau| <= max_torque,

with ``q_d``, ``v_d`` the set point and its rate (feed-forward) and ``bandwidth`` in 1/s (a
position error decays as ``exp(-bandwidth t)`` while no limit is active). The PyBullet gains are
derived from it and the timestep: ``positionGain = 1 - exp(-bandwidth dt)`` (the error's exact
decay over one step), ``velocityGain = 1``. Before
2026-12-15 the gains were fixed (0.3 and 1 per solver step), so the loop's bandwidth was
``0.3 / dt`` -- 72 /s at 240 Hz, 144 /s at 480 Hz -- and the actuator's power grew with the
physics rate. The default bandwidth keeps the old 72 /s, so gaits track as before at the old
default rate. Sources: torque and speed limit, the SEA Snake's module specification (above);
bandwidth, this project's calibration (the old default's). Not modelled: the modules' series
spring (a load below the torque limit does not deflect the joint). An explicit spring-damper
torque loop (TORQUE_CONTROL, e.g. 30 N m/rad, 0.5 N m s/rad) would model it, but it is unstable
at every rate up to 480 Hz with this chain (measured 2026-12-15: every tuned-gait episode blew
up at 120 and 240 Hz, and at 480 Hz with damping 0.5; with 0.05 N m s/rad and realistic cross
link inertia it stayed bounded but chattered at the torque limit, 63 W instead of ~12 W).

Ground contact (``friction="coulomb"``, default): anisotropic Coulomb friction in each segment's
frame, computed here and applied as external forces at the contact points before every
physics step (PyBullet's own contact friction is off). The lateral coefficient ``mu_lateral = 0.3``
acts across the segment and ``mu_lateral / friction_ratio`` along it, each axis its own Coulomb law
``-N mu sat(v)`` with the sign smoothed over :data:`FRICTION_EPS` = 0.01 m/s (a wheel or a scale
that grips sideways whatever the speed along it; :func:`snake_env._kernels.coulomb_friction`), for
the contact velocity the env's ``friction_velocity`` names (v7: the substep's start)
(:meth:`SnakeRobot.apply_friction`). The plane's normal force is, since v7, a spring-damper of
the robot's own (:meth:`SnakeRobot.use_spring_ground`: :data:`CONTACT_STIFFNESS` 5000 N/m and
:data:`CONTACT_DAMPING` 30 N s/m at each end sphere of a segment's capsule that dips into the
plane), computed from the substep's state with the friction in one compiled call; PyBullet's
collisions with the plane are filtered out, so its solver handles only the motors and the
terrain's features (the pole, steps, pegs), whose contacts stay PyBullet's rigid ones with
their normal forces of the step before. Until v6 the plane's contact was PyBullet's too: its
normal forces, solved anew each substep, are what made the explicit friction need 480-1920 Hz.
``friction="pybullet"`` uses PyBullet's anisotropic friction
instead, which scales two friction directions fixed to the world's x and y axes: the same gait is
then faster or slower depending on its heading (``benchmarks/physics/friction_heading.py``). The
default ratio 10 stands for a snake on passive wheels (as Hirose's ACM robots) or a skin with
strongly directional scales; biological snake scales are nearer 2-3 (about 0.3 across vs 0.1
forward), where lateral undulation is slow; isotropic friction (ratio 1) cannot propel a planar
wave.
"""

from __future__ import annotations

import contextlib
import math
import numbers
import os
import tempfile
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from snake_env._kernels import (
    chain_com_state,
    coulomb_friction,
    ground_friction,
    isotropic_friction,
    spring_ground,
)
from snake_env.bullet import BulletClient, pybullet

ArrayF = np.ndarray


@dataclass(frozen=True)
class ModuleSpec:
    """Physical parameters of one segment (two 1-DOF modules: a pitch and a yaw one)."""

    length: float = 2 * 0.0639  # m
    radius: float = 0.051 / 2  # m
    mass: float = 2 * 0.206  # kg
    joint_limit: float = np.pi / 2  # rad, symmetric
    max_torque: float = 7.0  # N m
    max_speed: float = 2.209  # rad/s
    joint_damping: float = 0.01  # N m s / rad
    #: position-loop bandwidth (1/s): a position error decays as exp(-bandwidth t)
    tracking_bandwidth: float = 72.0

    def principal_inertia(self) -> tuple[float, float]:
        """The segment's moments of inertia (kg m^2) about its axis and across it.

        Those PyBullet simulates: ``loadURDF`` (without ``URDF_USE_INERTIA_FROM_FILE``, as
        every version has loaded the snake) replaces a link's URDF inertia by that of the box
        bounding its collision shape, grown by the shape's collision margin
        (:data:`COLLISION_MARGIN` on each side): the capsule's ``2 r x 2 r x L`` box,
        ``m (2 (2 r + 2 e)^2) / 12`` about the axis and ``m ((2 r + 2 e)^2 + (L + 2 e)^2) / 12``
        across it -- 1.93e-4 and 6.75e-4 kg m^2 for the SEA Snake's segment, where a solid
        cylinder would have 1.34e-4 and 6.28e-4 (before 2026-12-24 the URDF and this method
        stated the cylinder's, which was never simulated). The URDF writes these values, so it
        says what is simulated; ``tests/test_robot.py`` checks PyBullet's against them.
        """
        r, ell, m, e = self.radius, self.length, self.mass, COLLISION_MARGIN
        across = 2 * r + 2 * e
        return m * 2 * across * across / 12.0, m * (across * across + (ell + 2 * e) ** 2) / 12.0


SEA_SNAKE = ModuleSpec()

#: Mass of the (massless in the model) cross link between the pitch and yaw joint of a pair.
CROSS_MASS = 0.01
#: PyBullet's collision margin of a convex shape (m); it sizes the box whose inertia PyBullet
#: gives each link (:meth:`ModuleSpec.principal_inertia`).
COLLISION_MARGIN = 0.001
#: The cross link's moment of inertia (kg m^2) about each axis, as simulated: it has no
#: collision shape, and PyBullet gives it that of a cube of side ``2 e`` (the margin), 6.7e-9.
CROSS_INERTIA = CROSS_MASS * 2 * (2 * COLLISION_MARGIN) ** 2 / 12.0

#: ``friction`` argument of :class:`SnakeRobot`: how the ground's friction is computed.
FRICTION_MODELS = ("coulomb", "pybullet")
#: ``friction_velocity`` argument of :class:`SnakeRobot`: the contact velocity the explicit
#: Coulomb friction is computed for (see :meth:`SnakeRobot.apply_friction`).
FRICTION_VELOCITIES = ("midpoint", "predicted", "start")
#: how far into a physics step each ``friction_velocity`` takes the contact velocity (0: its
#: start, 1: its predicted end)
_AHEAD = {"midpoint": 0.5, "predicted": 1.0, "start": 0.0}
#: Velocity (m/s) over which the Coulomb friction's sign is smoothed (see :class:`SnakeRobot`).
FRICTION_EPS = 0.01
#: The spring ground's stiffness (N/m) and damping (N s/m) per contact point (an end sphere of a
#: segment's capsule on the plane; :meth:`SnakeRobot.use_spring_ground`). A segment lying flat
#: rests on two points, so it sinks 0.4 mm under its weight; the damping ratio is about 0.3 on
#: a segment's mass. Both are well inside what an explicit step of 1/240 s integrates stably.
CONTACT_STIFFNESS = 5000.0
CONTACT_DAMPING = 30.0


def _urdf(n_segments: int, spec: ModuleSpec) -> str:
    r, ell, m = spec.radius, spec.length, spec.mass
    cyl = max(ell - 2 * r, 1e-3)
    ixx, iyy = spec.principal_inertia()
    ic = CROSS_INERTIA

    def segment(name: str) -> str:
        return f"""
  <link name="{name}">
    <inertial><origin xyz="{ell / 2} 0 0"/><mass value="{m}"/>
      <inertia ixx="{ixx}" iyy="{iyy}" izz="{iyy}" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="{ell / 2} 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="{r}" length="{cyl}"/></geometry>
      <material name="scale"><color rgba="0.35 0.55 0.25 1"/></material></visual>
    <collision><origin xyz="{ell / 2} 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="{r}" length="{cyl}"/></geometry></collision>
  </link>"""

    lim = spec.joint_limit
    parts = ['<?xml version="1.0"?>', '<robot name="snake">', segment("seg0")]
    for k in range(n_segments - 1):
        parts.append(
            f"""
  <link name="cross{k}">
    <inertial><origin xyz="0 0 0"/><mass value="{CROSS_MASS}"/>
      <inertia ixx="{ic}" iyy="{ic}" izz="{ic}" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="pitch{k}" type="revolute"><parent link="seg{k}"/><child link="cross{k}"/>
    <origin xyz="{ell} 0 0"/><axis xyz="0 1 0"/>
    <limit lower="{-lim}" upper="{lim}" effort="{spec.max_torque}" velocity="{spec.max_speed}"/>
    <dynamics damping="{spec.joint_damping}"/></joint>"""
        )
        parts.append(segment(f"seg{k + 1}"))
        parts.append(
            f"""
  <joint name="yaw{k}" type="revolute"><parent link="cross{k}"/><child link="seg{k + 1}"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="{-lim}" upper="{lim}" effort="{spec.max_torque}" velocity="{spec.max_speed}"/>
    <dynamics damping="{spec.joint_damping}"/></joint>"""
        )
    parts.append("</robot>")
    return "\n".join(parts)


def joint_arrays(states: Sequence[Sequence]) -> tuple[ArrayF, ArrayF, ArrayF]:
    """Positions, velocities and applied torques from PyBullet's ``getJointStates`` tuples."""
    arr = np.array([(s[0], s[1], s[3]) for s in states])
    return arr[:, 0], arr[:, 1], arr[:, 2]


def check_segments(value: object, name: str = "n_segments") -> int:
    """``value`` as a number of segments: an integer >= 2 (``8`` or ``8.0``).

    Args:
        value: the number given.
        name: the argument's name, for the error.

    Returns:
        ``value`` as an ``int``.

    Raises:
        ValueError: ``value`` is a bool, a string, a non-whole number or below 2; the message
            shows the value as given.
    """
    whole = isinstance(value, numbers.Integral) or (
        isinstance(value, numbers.Real) and float(value).is_integer()
    )
    if isinstance(value, bool) or not whole or value < 2:  # type: ignore[operator]
        raise ValueError(f"{name} must be an integer >= 2, got {value!r}")
    return int(value)  # type: ignore[call-overload]


#: A friction strategy (:attr:`SnakeRobot.friction_hook`):
#: ``hook(robot, cid, joint_states, set_point, set_point_rate)``.
FrictionHook = Callable[["SnakeRobot", int, list, list, list], object]


@contextlib.contextmanager
def use_friction(hook: FrictionHook | None) -> Iterator[None]:
    """Run every :class:`SnakeRobot`'s friction through ``hook`` inside the block.

    Sets :attr:`SnakeRobot.friction_hook` and restores the one before on leaving (also on an
    error); ``None`` leaves the built-in friction (:meth:`SnakeRobot.apply_friction`). A hook
    may call ``robot.apply_friction`` itself, e.g. with another ``eps``.

    Args:
        hook: the friction strategy, or ``None``.
    """
    before = SnakeRobot.friction_hook
    SnakeRobot.friction_hook = hook
    try:
        yield
    finally:
        SnakeRobot.friction_hook = before


class SnakeRobot:
    """A snake of ``n_segments`` segments in one :class:`BulletClient`.

    Joint ``i`` of PyBullet (``0 .. 2 M - 3``) is ``theta_{i+2}`` of the discretizer (array index
    ``i + 1``): even PyBullet joints pitch, odd ones yaw.

    Args:
        client: the env's BulletClient.
        n_segments: number of rigid segments ``M >= 2``.
        spec: segment dimensions and actuator limits.
        friction_ratio: lateral / longitudinal friction coefficient ratio (>= 1).
        mu_lateral: friction coefficient across the body.
        friction: ``"coulomb"`` (the module's own anisotropic Coulomb law, applied in
            :meth:`run`) or ``"pybullet"`` (PyBullet's anisotropic friction; heading-dependent).
        friction_velocity: the velocity the Coulomb law is computed for: ``"midpoint"``
            (halfway between the two others; v5's), ``"predicted"`` (the joints at their
            motors' aim, the head's twist extrapolated; v4's) or ``"start"`` (the velocity the
            physics step starts with); see :meth:`apply_friction`.
        backward_friction: the axial coefficient while a segment slides tail-first, like a
            snake's ventral scales (``None``: the same both ways, ``mu_lateral /
            friction_ratio``; ``friction="coulomb"`` only).

    The PyBullet motor gains are derived from ``spec.tracking_bandwidth`` and the client's
    time step, which must therefore be set (``setTimeStep``) before the robot is built.
    """

    #: A friction strategy run by :meth:`run` before every physics substep in place of
    #: :meth:`apply_friction` (``friction="coulomb"`` only), called as
    #: ``hook(robot, cid, joint_states, set_point, set_point_rate)``; ``None`` (the default):
    #: :meth:`apply_friction`. Class-wide, so it holds for the robots an env builds on reset;
    #: set it with :func:`use_friction`. For diagnostics (``benchmarks/physics/``): the env's
    #: dynamics are those of :meth:`apply_friction`.
    friction_hook: ClassVar[FrictionHook | None] = None

    def __init__(
        self,
        client: BulletClient,
        n_segments: int = 8,
        spec: ModuleSpec = SEA_SNAKE,
        friction_ratio: float = 10.0,
        mu_lateral: float = 0.3,
        friction: str = "coulomb",
        friction_velocity: str = "midpoint",
        backward_friction: float | None = None,
    ) -> None:
        n_segments = check_segments(n_segments)
        if backward_friction is not None and not (
            isinstance(backward_friction, int | float)
            and not isinstance(backward_friction, bool)
            and 0.0 <= backward_friction <= 5.0
        ):
            raise ValueError(
                f"backward_friction must be None or a number in [0, 5], got {backward_friction!r}"
            )
        if backward_friction is not None and friction != "coulomb":
            raise ValueError("backward_friction needs friction='coulomb' (the env's own law)")
        if not friction_ratio >= 1.0:
            raise ValueError(f"friction_ratio must be >= 1, got {friction_ratio!r}")
        if friction not in FRICTION_MODELS:
            raise ValueError(f"friction must be one of {FRICTION_MODELS}, got {friction!r}")
        if friction_velocity not in FRICTION_VELOCITIES:
            raise ValueError(
                f"friction_velocity must be one of {FRICTION_VELOCITIES}, got {friction_velocity!r}"
            )
        self.friction = friction
        self.friction_velocity = friction_velocity
        self.client = client
        self.n_segments = int(n_segments)
        self.spec = spec
        self.friction_ratio = float(friction_ratio)
        self.mu_lateral = float(mu_lateral)
        # the friction kernel's tail-first axial coefficient (-1: none, the head-first one)
        self._mu_backward = -1.0 if backward_friction is None else float(backward_friction)
        self.n_joints = 2 * (self.n_segments - 1)
        self.joint_indices = list(range(self.n_joints))
        self.segment_links = [-1] + [2 * k + 1 for k in range(self.n_segments - 1)]
        self.link_lengths = np.zeros(2 * self.n_segments - 1)
        self.link_lengths[0::2] = spec.length
        self.body_length = self.n_segments * spec.length
        self.mass = self.n_segments * spec.mass + (self.n_segments - 1) * CROSS_MASS
        self.joint_limits = (
            np.full(self.n_joints, -spec.joint_limit),
            np.full(self.n_joints, spec.joint_limit),
        )
        #: physics rate (Hz), read from the client so the gains match the step it takes
        self.physics_hz = 1.0 / client.getPhysicsEngineParameters()["fixedTimeStep"]
        # PyBullet's motor aims each solver step at the joint rate
        #   positionGain * (q_d - q) / dt + q' + velocityGain * (v_d - q'),
        # so velocityGain = 1 gives v_d + positionGain / dt * (q_d - q): over one step the error
        # shrinks by (1 - positionGain), which is exp(-bandwidth dt), the continuous loop's decay,
        # when positionGain = 1 - exp(-bandwidth dt) (about bandwidth * dt for small steps)
        if not spec.tracking_bandwidth > 0:
            raise ValueError(
                f"tracking_bandwidth must be positive, got {spec.tracking_bandwidth!r}"
            )
        gain = 1.0 - math.exp(-spec.tracking_bandwidth / self.physics_hz)
        self._kp = [gain] * self.n_joints
        self._kd = [1.0] * self.n_joints
        self._forces = [spec.max_torque] * self.n_joints
        self.body_id = self._build()
        #: the chain kinematics (per segment / per cross link) the last :meth:`apply_friction`
        #: computed the friction for (:func:`snake_env._kernels.chain_kinematics`' layout)
        self.segment_kinematics = np.empty((self.n_segments, 12))
        #: Bodies the skin grips with an isotropic Coulomb law instead of the ground's
        #: anisotropic one: PyBullet body id -> coefficient (the env sets it from the
        #: terrain, :meth:`snake_env.terrain.Terrain.grip`; ``friction="coulomb"`` only).
        self.grip: dict[int, float] = {}
        self._grip_load = 0.0  # normal force on the gripped bodies, summed over substeps
        self._grip_substeps = 0
        #: The joints' motor torques (N m) after the last substep :meth:`run` stepped.
        self.last_torques = np.zeros(self.n_joints)
        self.cross_kinematics = np.empty((self.n_segments - 1, 6))
        #: The plane z = 0 whose contact is the spring of :meth:`use_spring_ground` (its body
        #: id), or ``None``: every contact is PyBullet's.
        self.spring_plane: int | None = None
        #: Whether bodies other than the spring's plane can touch the snake (terrain features,
        #: the pole): their contacts are PyBullet's, queried every substep. The env clears it
        #: on flat ground, where the spring's plane is all there is.
        self.obstacles = True
        self._spring_table = np.empty((2 * self.n_segments, 8))
        self._spring_out = np.empty((2 * self.n_segments, 3))
        #: the position loop's gain: joint rate (rad/s) per rad of tracking error
        self.kp_rate = gain * self.physics_hz
        # the friction kernel's inputs: the head's pose and twist, and the twist of the step
        # before with a flag (index 6), which the "midpoint" and "predicted" velocities
        # extrapolate from (see prev_twist)
        self._base = np.empty(13)
        self._twist_prev = np.zeros(7)

    @property
    def prev_twist(self) -> tuple[ArrayF, ArrayF] | None:
        """The head's twist (linear, angular velocity) at the substep before.

        The ``"midpoint"`` and ``"predicted"`` friction extrapolate from it; ``None`` after a
        reset.
        """
        if self._twist_prev[6] == 0.0:
            return None
        return self._twist_prev[0:3].copy(), self._twist_prev[3:6].copy()

    @prev_twist.setter
    def prev_twist(self, twist: tuple[ArrayF, ArrayF] | None) -> None:
        if twist is None:
            self._twist_prev[:] = 0.0
        else:
            self._twist_prev[0:3], self._twist_prev[3:6], self._twist_prev[6] = *twist, 1.0

    # -- construction ---------------------------------------------------------------------
    def _build(self) -> int:
        fd, path = tempfile.mkstemp(suffix=".urdf", prefix="snake_")
        try:
            with os.fdopen(fd, "w") as f:
                f.write(_urdf(self.n_segments, self.spec))
            body = self.client.loadURDF(
                path, basePosition=[0, 0, self.spec.radius], useFixedBase=False
            )
        finally:
            os.unlink(path)
        c = self.client
        # Damping is the multibody's, set through the base. A call of its own: PyBullet drops
        # every other argument of a link's changeDynamics call that names a damping (before
        # v3 this left 7 of 8 segments at the URDF's default friction 0.5 instead of 0.3).
        c.changeDynamics(body, -1, linearDamping=0.0, angularDamping=0.0)
        own = self.friction == "coulomb"  # PyBullet's contact friction off; ours in run()
        aniso = [1.0 / self.friction_ratio, 1.0, 1.0]
        for link in [-1, *range(self.n_joints)]:
            c.changeDynamics(
                body,
                link,
                lateralFriction=0.0 if own else self.mu_lateral,
                rollingFriction=0.0,
                spinningFriction=0.0,
            )
            if not own:  # a call of its own too: combined with the above PyBullet drops it
                c.changeDynamics(body, link, anisotropicFriction=aniso)
        # Motor speed limit: the POSITION_CONTROL ``maxVelocity`` clamps the velocity the motor
        # constraint aims for (PyBullet keeps it across later setJointMotorControlArray calls,
        # which cannot set it). Without it the position loop asks for kp * error / dt: a joint
        # lagging 0.1 rad behind its set point is driven at ~7 rad/s, 3x the module's limit.
        # The force is 0 until the first command, so the joints start free. We do NOT use the
        # URDF/changeDynamics ``maxJointVelocity``: PyBullet enforces that by editing velocities,
        # which injects momentum (a clamped snake "swims" metres per second).
        for j in self.joint_indices:
            c.setJointMotorControl2(
                body,
                j,
                pybullet.POSITION_CONTROL,
                targetPosition=0.0,
                force=0.0,
                maxVelocity=self.spec.max_speed,
            )
        masses = [c.getDynamicsInfo(body, -1)[0]] + [
            c.getDynamicsInfo(body, j)[0] for j in self.joint_indices
        ]
        masses = np.array(masses)
        self._mass_weights = masses / masses.sum()
        return body

    # -- state ------------------------------------------------------------------------------
    def reset(
        self,
        joint_positions: ArrayF,
        base_position: ArrayF,
        base_yaw: float,
        base_pitch: float = 0.0,
        base_roll: float = 0.0,
    ) -> None:
        """Teleport to a pose: joints at ``joint_positions`` (zero velocity), head placed.

        Args:
            joint_positions: the ``2 (M - 1)`` joint angles (rad).
            base_position: world position of the head tip (m).
            base_yaw: head yaw (rad); the head's orientation is ``Rz(yaw) Ry(pitch) Rx(roll)``,
                the discretizer's ``theta_z0, theta_y0, theta_x0`` convention.
            base_pitch: head pitch (rad).
            base_roll: head roll (rad).
        """
        c = self.client
        quat = c.getQuaternionFromEuler([base_roll, base_pitch, base_yaw])
        # getBasePositionAndOrientation speaks of the inertial frame; offset by the COM
        com_local = np.array([self.spec.length / 2, 0.0, 0.0])
        rot = np.array(c.getMatrixFromQuaternion(quat)).reshape(3, 3)
        c.resetBasePositionAndOrientation(
            self.body_id, (np.asarray(base_position) + rot @ com_local).tolist(), quat
        )
        c.resetBaseVelocity(self.body_id, [0, 0, 0], [0, 0, 0])
        self.prev_twist = None
        for j, q in zip(self.joint_indices, joint_positions, strict=True):
            c.resetJointState(self.body_id, j, float(q), 0.0)

    def turn(self, yaw: float) -> None:
        """Rotate the whole body by ``yaw`` (rad) about the world's vertical through the origin.

        Joint angles and the base's velocity are kept as they are (velocities rotate with
        the body only when they are zero, as at a reset).
        """
        c = self.client
        pos, quat = c.getBasePositionAndOrientation(self.body_id)
        spin = c.getQuaternionFromEuler([0.0, 0.0, float(yaw)])
        c.resetBasePositionAndOrientation(
            self.body_id, *c.multiplyTransforms([0, 0, 0], spin, pos, quat)
        )

    def lowest_point(self) -> float:
        """World height of the lowest point of the body's surface (m).

        Each segment is a capsule of radius ``r`` whose axis runs between the segment's end
        points inset by ``r``; its lowest surface point lies ``r`` below the lower axis end.
        """
        pts = self.body_points()
        seg = pts[1:] - pts[:-1]
        u = seg / np.linalg.norm(seg, axis=1, keepdims=True)
        r = self.spec.radius
        ends = np.concatenate([pts[:-1] + r * u, pts[1:] - r * u])
        return float(ends[:, 2].min() - r)

    def rest_on_ground(
        self, clearance: float = 0.002, height: Callable[[ArrayF], ArrayF] | None = None
    ) -> None:
        """Shift the body vertically so its lowest surface point is ``clearance`` above ground.

        Args:
            clearance: the gap (m).
            height: surface height under horizontal points ``(n, 2)`` (m); None: the plane
                z = 0. With a surface, every capsule's axis is sampled at 8 points and the
                body is lifted until each is ``radius + clearance`` above the surface under it
                (exact for a surface that is flat under each capsule, close for gentle ones).
        """
        c = self.client
        pos, quat = c.getBasePositionAndOrientation(self.body_id)
        if height is None:
            lift = clearance - self.lowest_point()
        else:
            pts = self.body_points()
            seg = pts[1:] - pts[:-1]
            u = seg / np.linalg.norm(seg, axis=1, keepdims=True)
            r = self.spec.radius
            a, b = pts[:-1] + r * u, pts[1:] - r * u
            t = np.linspace(0.0, 1.0, 8)[None, :, None]
            axis = (a[:, None] + t * (b - a)[:, None]).reshape(-1, 3)
            lift = float(np.max(height(axis[:, :2]) + r + clearance - axis[:, 2]))
        c.resetBasePositionAndOrientation(self.body_id, [pos[0], pos[1], pos[2] + lift], quat)

    def command(self, targets: ArrayF, velocities: ArrayF | None = None) -> None:
        """Position-control set points (and their rates, rad/s) for every joint."""
        rates = [0.0] * self.n_joints if velocities is None else list(velocities)
        self.client.setJointMotorControlArray(
            self.body_id,
            self.joint_indices,
            pybullet.POSITION_CONTROL,
            targetPositions=list(targets),
            targetVelocities=rates,
            forces=self._forces,
            positionGains=self._kp,
            velocityGains=self._kd,
        )

    def run(self, set_points: ArrayF, set_point_rates: ArrayF) -> tuple[float, ArrayF, ArrayF]:
        """Step the physics once per row of ``set_points`` (with the rates ``set_point_rates``).

        Power is the mechanical power of the motors, ``sum_j |tau_j * omega_j|``, sampled after
        every substep. This is the env's inner loop, so it calls PyBullet directly (no
        BulletClient indirection) with plain lists.

        Returns:
            The mean power (W) over the substeps, and the joint positions and velocities after
            the last one (the power sample's own query, so the caller need not ask again).
        """
        cid, body, idx = self.client._client, self.body_id, self.joint_indices
        forces, kp, kd = self._forces, self._kp, self._kd
        own_friction = self.friction == "coulomb"
        hook = SnakeRobot.friction_hook
        energy = 0.0
        states = None
        if own_friction:
            states = pybullet.getJointStates(body, idx, physicsClientId=cid)
        for row, rate in zip(set_points.tolist(), set_point_rates.tolist(), strict=True):
            pybullet.setJointMotorControlArray(
                body,
                idx,
                pybullet.POSITION_CONTROL,
                targetPositions=row,
                targetVelocities=rate,
                forces=forces,
                positionGains=kp,
                velocityGains=kd,
                physicsClientId=cid,
            )
            if own_friction:
                if hook is None:
                    self.apply_friction(cid, states, row, rate, report=False)
                else:
                    hook(self, cid, states, row, rate)
            pybullet.stepSimulation(physicsClientId=cid)
            states = pybullet.getJointStates(body, idx, physicsClientId=cid)
            for s in states:
                energy += abs(s[1] * s[3])
        if states is None:
            q, dq, _ = self.joint_state()
            return 0.0, q, dq
        q, dq, self.last_torques = joint_arrays(states)
        return energy / len(set_points), q, dq

    def use_spring_ground(self, plane: int) -> None:
        """Make the contact with ``plane`` (the plane z = 0) a spring-damper of the robot's own.

        PyBullet's collisions between the plane and the snake are filtered out, so the plane's
        contacts leave PyBullet's constraint solve (about 70 % of a ``stepSimulation`` at 8
        segments). Before every substep :meth:`apply_friction` then pushes, at each end sphere of
        a segment's capsule that dips into the plane, the normal force
        ``CONTACT_STIFFNESS * depth - CONTACT_DAMPING * v_n`` (when positive) and the ground's
        Coulomb friction for it (:func:`snake_env._kernels.spring_ground`). The normal force of
        the substep's own state replaces the one PyBullet solved in the substep before.

        Args:
            plane: the plane's PyBullet body id.

        Raises:
            ValueError: the robot's friction is PyBullet's (``friction="pybullet"``).
        """
        if self.friction != "coulomb":
            raise ValueError("a spring ground needs friction='coulomb' (the env's own law)")
        cid = self.client._client
        for link in [-1, *self.joint_indices]:
            pybullet.setCollisionFilterPair(plane, self.body_id, -1, link, 0, physicsClientId=cid)
        self.spring_plane = plane

    def apply_friction(
        self,
        cid: int,
        joint_states: list,
        set_point: list,
        set_point_rate: list,
        eps: float = FRICTION_EPS,
        report: bool = True,
    ) -> tuple[list, ArrayF] | None:
        """Push the Coulomb friction of the current contacts for the next physics step.

        :meth:`run` calls it before every physics substep (``friction="coulomb"``) unless a
        :attr:`friction_hook` is set (:func:`use_friction`).

        Args:
            cid: the PyBullet client id.
            joint_states: PyBullet's ``getJointStates`` of the joints at the substep's start.
            set_point: the joints' position targets of the substep (rad).
            set_point_rate: their rates (rad/s).
            eps: the velocity (m/s) the Coulomb law's sign is smoothed over.
            report: return the contacts and forces (:meth:`run` does not ask: on the spring
                ground, building the contacts' tuples costs more than the forces).

        Returns:
            The contacts (PyBullet's ``getContactPoints`` tuples) and the friction forces
            (world frame, a row per contact) pushed at them; ``None`` without a contact (or
            with ``report=False`` on the spring ground).

        Friction is explicit (PyBullet's implicit friction is biased by the world axes, see the
        module docstring), so the contact velocity it is computed for decides how it converges
        with the step. ``"start"`` takes the velocity the step starts with (plain explicit
        Euler); ``"predicted"`` (v4's) the one it is predicted to end with: the joints at the
        rate their motors aim for (the set point's rate plus the position loop's correction,
        clamped at the speed limit) and the head's twist extrapolated linearly from the last two
        steps; ``"midpoint"`` (v5's) halfway between the two. The errors of the first two have
        opposite signs for most gaits (v4, 120 Hz against 960 Hz: serpenoid +4.4 % and -1.0 %,
        rolling -10 % and +9 %, modes +6 % and -8 %), and no choice converges every family at
        120 Hz or 240 Hz; at 480 Hz the midpoint does for all but rolling's direction of travel
        (``benchmarks/physics/convergence.py``, the docs' Physics page). The whole computation
        -- quaternion, twist extrapolation, motor aim, chain kinematics, Coulomb law -- is one
        compiled call (:func:`snake_env._kernels.ground_friction`).
        The contacts and their normal forces are those PyBullet solved in the step before; the
        forces act at the contact points and are cleared by the step.
        """
        body = self.body_id
        if self.grip:
            self._grip_substeps += 1
        if self.spring_plane is not None:
            return self._spring_friction(cid, joint_states, set_point, set_point_rate, eps, report)
        contacts, table = self.ground_contacts(cid)
        ahead = _AHEAD[self.friction_velocity]
        vel, omega = pybullet.getBaseVelocity(body, physicsClientId=cid)
        if not contacts:
            if ahead > 0.0:  # the twist history goes on without contacts
                self.prev_twist = (vel, omega)
            return None
        base, joints = self._kernel_state(cid, joint_states, (vel, omega))
        out = np.empty((len(contacts), 3))
        ground_friction(
            base,
            self._twist_prev,
            ahead,
            joints,
            np.asarray(set_point, dtype=float),
            np.asarray(set_point_rate, dtype=float),
            self.kp_rate,
            self.spec.max_speed,
            self.spec.length,
            table,
            self.segment_kinematics,
            self.cross_kinematics,
            self.mu_lateral / self.friction_ratio,
            self.mu_lateral,
            eps,
            out,
            self._mu_backward,
        )
        if self.grip:
            self._grip_friction(contacts, table, out, eps)
        self.push_at_contacts(cid, contacts, out)
        return contacts, out

    def _kernel_state(
        self, cid: int, joint_states: list, twist: tuple | None = None
    ) -> tuple[ArrayF, ArrayF]:
        """The friction kernels' state inputs: the head's pose and twist, the joints.

        Fills and returns :attr:`_base` (position, quaternion, velocity, angular velocity) and
        the joints' positions and velocities ``(2, n)`` from ``joint_states``; ``twist``: the
        head's (velocity, angular velocity) when the caller has read it already.
        """
        body = self.body_id
        vel, omega = twist or pybullet.getBaseVelocity(body, physicsClientId=cid)
        pos, quat = pybullet.getBasePositionAndOrientation(body, physicsClientId=cid)
        base = self._base
        base[0:3], base[3:7], base[7:10], base[10:13] = pos, quat, vel, omega
        return base, np.array([(st[0], st[1]) for st in joint_states]).T

    def _spring_friction(
        self,
        cid: int,
        joint_states: list,
        set_point: list,
        set_point_rate: list,
        eps: float,
        report: bool = True,
    ) -> tuple[list, ArrayF] | None:
        """:meth:`apply_friction` with the spring ground (:meth:`use_spring_ground`).

        The spring's contacts are returned in the layout of PyBullet's contact tuples (body B
        the plane, the normal force at index 9) with their friction (the normal force, pushed
        with it, is not in the forces); PyBullet's contacts with :attr:`obstacles` (if any)
        follow, their friction computed for the same kinematics.
        """
        body = self.body_id
        base, joints = self._kernel_state(cid, joint_states)
        table, out = self._spring_table, self._spring_out
        mu_axial = self.mu_lateral / self.friction_ratio
        k = spring_ground(
            base,
            self._twist_prev,
            _AHEAD[self.friction_velocity],
            joints,
            np.asarray(set_point, dtype=float),
            np.asarray(set_point_rate, dtype=float),
            self.kp_rate,
            self.spec.max_speed,
            self.spec.length,
            self.spec.radius,
            CONTACT_STIFFNESS,
            CONTACT_DAMPING,
            self.segment_kinematics,
            self.cross_kinematics,
            mu_axial,
            self.mu_lateral,
            eps,
            table,
            out,
            self._mu_backward,
        )
        frame = pybullet.WORLD_FRAME
        rows = table[:k].tolist()
        for row, f in zip(rows, out[:k].tolist(), strict=True):
            pybullet.applyExternalForce(body, int(row[0]), f, row[1:4], frame, physicsClientId=cid)
        if not (report or self.obstacles):
            return None
        # in the layout of PyBullet's contact tuples (B the plane, the normal on B +z, the
        # distance the point's height), with the friction alone as the forces
        contacts: list = []
        forces = np.empty((0, 3))
        if report:
            forces = out[:k].copy()
            forces[:, 2] -= table[:k, 7]
            plane, zero, up = self.spring_plane, (0.0, 0.0, 0.0), (0.0, 0.0, 1.0)
            for r in rows:
                point, foot = tuple(r[1:4]), (r[1], r[2], 0.0)
                contacts.append((0, body, plane, int(r[0]), -1, point, foot, up, r[3], r[7], 0.0))
                contacts[-1] += (zero, 0.0, zero)
        if self.obstacles:
            more, more_table = self.ground_contacts(cid)
            if more:
                more_out = np.empty((len(more), 3))
                coulomb_friction(
                    more_table,
                    self.segment_kinematics,
                    mu_axial,
                    self.mu_lateral,
                    eps,
                    more_out,
                    self._mu_backward,
                )
                if self.grip:
                    self._grip_friction(more, more_table, more_out, eps)
                self.push_at_contacts(cid, more, more_out)
                if report:
                    contacts += more
                    forces = np.concatenate([forces, more_out])
        return (contacts, forces) if contacts else None

    def _grip_friction(self, contacts: list, table: ArrayF, out: ArrayF, eps: float) -> None:
        """Isotropic Coulomb friction at the contacts with :attr:`grip` bodies (into ``out``).

        The segments' kinematics are the ones :func:`ground_friction` just computed.
        """
        bodies = np.array([ct[2] for ct in contacts])
        load = 0.0
        for body, mu in self.grip.items():  # one compiled call per gripped body
            rows = np.flatnonzero(bodies == body)
            if rows.size:
                part = np.empty((rows.size, 3))
                isotropic_friction(table[rows], self.segment_kinematics, mu, eps, part)
                out[rows] = part
                load += sum(table[rows, 7].tolist())
        self._grip_load += load

    def take_grip_load(self) -> float:
        """Mean normal force (N) on the :attr:`grip` bodies over the substeps since the last call.

        Substeps without any contact count as 0 N; resets the sum.
        """
        n = self._grip_substeps
        mean = self._grip_load / n if n else 0.0
        self._grip_load, self._grip_substeps = 0.0, 0
        return mean

    def ground_contacts(self, cid: int) -> tuple[list, ArrayF]:
        """The contacts the friction acts at, and their rows for the friction kernel.

        PyBullet's contacts from the step before that press (normal force > 0) and are not
        between the snake's own links; a row of the table is link, point, normal, normal force
        (:func:`snake_env._kernels.coulomb_friction`).
        """
        body = self.body_id
        contacts = [
            ct
            for ct in pybullet.getContactPoints(bodyA=body, physicsClientId=cid)
            if ct[9] > 0.0 and ct[2] != body
        ]
        return contacts, np.array([(ct[3], *ct[5], *ct[7], ct[9]) for ct in contacts])

    def push_at_contacts(self, cid: int, contacts: list, forces: ArrayF) -> None:
        """Apply ``forces`` (world frame, a row per contact) at the contacts for the next step."""
        body, frame = self.body_id, pybullet.WORLD_FRAME
        for ct, f in zip(contacts, forces.tolist(), strict=True):
            pybullet.applyExternalForce(body, ct[3], f, ct[5], frame, physicsClientId=cid)

    def joint_state(self) -> tuple[ArrayF, ArrayF, ArrayF]:
        """Joint positions, velocities and applied motor torques."""
        return joint_arrays(self.client.getJointStates(self.body_id, self.joint_indices))

    def base_pose(self) -> tuple[ArrayF, ArrayF]:
        """Head inertial-frame position and rotation matrix (one PyBullet query)."""
        pos, quat = self.client.getBasePositionAndOrientation(self.body_id)
        rot = np.array(self.client.getMatrixFromQuaternion(quat)).reshape(3, 3)
        return np.asarray(pos), rot

    def head_pose(self, base: tuple[ArrayF, ArrayF] | None = None) -> tuple[ArrayF, ArrayF]:
        """Head tip position and head rotation matrix (world from head frame).

        Args:
            base: a :meth:`base_pose` already taken this step (saves the query).
        """
        pos, rot = base if base is not None else self.base_pose()
        return pos - rot @ np.array([self.spec.length / 2, 0.0, 0.0]), rot

    def joint_points(self) -> ArrayF:
        """World positions of the head tip and every universal joint (``(M, 3)``)."""
        return self.body_points()[:-1]

    def body_points(self) -> ArrayF:
        """World positions of the head tip, every universal joint and the tail tip."""
        tip, _ = self.head_pose()
        states = self.client.getLinkStates(
            self.body_id, self.segment_links[1:], computeForwardKinematics=1
        )
        tail_pos, tail_quat = states[-1][4], states[-1][5]
        tail_rot = np.array(self.client.getMatrixFromQuaternion(tail_quat)).reshape(3, 3)
        tail = np.asarray(tail_pos) + self.spec.length * tail_rot[:, 0]
        return np.vstack([tip, np.array([s[4] for s in states]), tail])

    def com_state(
        self,
        base: tuple[ArrayF, ArrayF] | None = None,
        joints: tuple[ArrayF, ArrayF] | None = None,
    ) -> tuple[ArrayF, ArrayF]:
        """Centre-of-mass position and velocity of the whole snake (world frame).

        Computed from the head's pose and twist and the joint state by the chain's kinematics
        (:func:`snake_env._kernels.chain_com_state`; equal to PyBullet's own link states to
        rounding, as the tests check), which costs one base-velocity query instead of the link
        states with velocities of every link.

        Args:
            base: a :meth:`base_pose` already taken this step (saves the query).
            joints: joint positions and velocities already read this step (saves the query).
        """
        c = self.client
        pos, rot = base if base is not None else self.base_pose()
        if joints is None:
            q, dq, _ = self.joint_state()
        else:
            q, dq = joints
        vel, omega = c.getBaseVelocity(self.body_id)
        out = np.empty((2, 3))
        chain_com_state(
            pos,
            rot,
            np.array(vel),
            np.array(omega),
            np.ascontiguousarray(q, dtype=float),
            np.ascontiguousarray(dq, dtype=float),
            self.spec.length,
            self._mass_weights,
            out,
        )
        return out[0], out[1]
