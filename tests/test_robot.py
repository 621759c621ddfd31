"""The PyBullet model matches the discretizer, and its friction propels it the right way."""

import gymnasium as gym
import numpy as np
import pybullet
import pytest
from pybullet_utils.bullet_client import BulletClient

import snake_env  # noqa: F401  (registers the ids)
from snake_env.discretization import discretize
from snake_env.robot import CROSS_INERTIA, CROSS_MASS, SnakeRobot
from snake_env.shapes import make_family


@pytest.fixture
def client():
    c = BulletClient(connection_mode=pybullet.DIRECT)
    c.setGravity(0, 0, -9.81)
    c.setTimeStep(1 / 240)
    plane = c.createCollisionShape(pybullet.GEOM_PLANE)
    ground = c.createMultiBody(0, plane)
    c.changeDynamics(ground, -1, lateralFriction=1.0)
    yield c
    c.disconnect()


@pytest.mark.parametrize("shape", ["serpenoid", "sidewinding", "bezier", "modes"])
@pytest.mark.parametrize("n_segments", [3, 8])
def test_joint_positions_lie_on_the_fitted_curve(client, shape, n_segments):
    robot = SnakeRobot(client, n_segments)
    family = make_family(shape, n_segments, robot.body_length)
    rng = np.random.default_rng(n_segments)
    params = family.from_normalized(rng.uniform(-1, 1, family.dim))
    curve = family.curve(params, 0.7)
    fit = discretize(curve, robot.link_lengths, theta_x0=0.4)
    # place the head somewhere arbitrary: the comparison is in the head frame
    robot.reset(fit.joint_angles[1:-1], [0.3, -0.2, 0.5], 0.8)
    tip, rot = robot.head_pose()
    measured = (robot.joint_points() - tip) @ rot  # rows: R^T (p - tip)
    base = fit.base_angles
    r_w1 = (
        _rot("z", base[0]) @ _rot("y", base[1]) @ _rot("x", base[2])
    )  # the discretizer's head frame
    distinct = np.vstack([fit.points[0], fit.points[1:-1:2], fit.points[-1]])
    expected = (distinct - fit.points[0]) @ r_w1
    # the tail end point is not a joint in PyBullet: compare head tip + universal joints
    np.testing.assert_allclose(measured, expected[:-1], atol=1e-6)


def _rot(axis, a):
    c, s = np.cos(a), np.sin(a)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _decel(client, robot, velocity):
    """Deceleration (m/s^2) of the straight body launched at ``velocity``, over 0.025 s.

    Short enough that a body pushed across does not yet roll without slipping (a round body
    sliding sideways spins up; from 0.3 m/s it stops slipping after a third of the speed).
    """
    robot.reset(np.zeros(robot.n_joints), [0, 0, robot.spec.radius], 0.0)
    hold = np.zeros((1, robot.n_joints))
    robot.command(hold[0])
    for _ in range(5):
        robot.run(hold, hold)
    client.resetBaseVelocity(robot.body_id, list(velocity), [0, 0, 0])
    for j in robot.joint_indices:
        client.resetJointState(robot.body_id, j, 0.0, 0.0)
    robot.run(hold, hold)  # one step for the contacts' normal forces to settle
    v0 = np.linalg.norm(robot.com_state()[1])
    robot.run(np.zeros((6, robot.n_joints)), np.zeros((6, robot.n_joints)))
    return (v0 - np.linalg.norm(robot.com_state()[1])) / (6 / 240)


def _robot(client, ground, **kwargs):
    """A 4-segment robot on the fixture's plane (body 0), its contact ``ground``'s."""
    if ground == "spring":
        robot = SnakeRobot(client, 4, friction="coulomb", **kwargs)
        robot.use_spring_ground(0)
        robot.obstacles = False
        return robot
    return SnakeRobot(client, 4, friction=ground, **kwargs)


@pytest.mark.parametrize("friction", ["coulomb", "pybullet", "spring"])
def test_friction_is_low_along_the_body_and_set_by_the_ratio(client, friction):
    robot = _robot(client, friction, friction_ratio=10.0)
    along = _decel(client, robot, [0.3, 0, 0])  # the body lies along world x
    across = _decel(client, robot, [0, 0.3, 0])
    client.removeBody(robot.body_id)
    iso = _robot(client, friction, friction_ratio=1.0)
    iso_along = _decel(client, iso, [0.3, 0, 0])
    g = 9.81
    # sliding decelerates at about mu g: 0.3 g across the body and when isotropic, 0.03 g
    # along a ratio-10 body
    assert 0.9 * 0.3 * g < iso_along < 1.1 * 0.3 * g
    assert 0.9 * 0.3 * g < across < 1.1 * 0.3 * g
    assert along < 0.06 * g and along < iso_along / 5
    if friction != "pybullet":  # exactly the law's coefficient
        assert along == pytest.approx(0.03 * g, rel=0.1)


def test_the_spring_ground_carries_the_weight_at_its_documented_sink(client):
    """On the spring ground a straight snake at rest presses with its weight, split over two
    points per segment, each sunk weight / (2 stiffness) into the plane; PyBullet reports no
    contact with the plane (its collisions are filtered out)."""
    from snake_env.robot import CONTACT_STIFFNESS

    robot = _robot(client, "spring")
    robot.reset(np.zeros(robot.n_joints), [0, 0, robot.spec.radius], 0.0)
    hold = np.zeros((1, robot.n_joints))
    robot.command(hold[0])
    for _ in range(240):  # 1 s: the damped spring settles
        robot.run(hold, hold)
    q, dq, _ = robot.joint_state()
    states = client.getJointStates(robot.body_id, robot.joint_indices)
    contacts, friction = robot.apply_friction(client._client, states, list(q), [0.0] * len(q))
    assert len(contacts) == 2 * robot.n_segments  # PyBullet's layout: the plane is body B
    assert {ct[2] for ct in contacts} == {0} and {ct[7] for ct in contacts} == {(0.0, 0.0, 1.0)}
    weight = robot.mass * 9.81
    assert sum(ct[9] for ct in contacts) == pytest.approx(weight, rel=0.01)
    assert np.abs(friction).max() < 1e-3 * weight  # at rest: no friction
    sink = robot.spec.radius - robot.com_state()[0][2]
    per_point = robot.spec.mass * 9.81 / 2
    assert sink == pytest.approx(per_point / CONTACT_STIFFNESS, rel=0.1)
    assert client.getContactPoints(bodyA=robot.body_id, bodyB=0) == ()


def test_every_segment_has_the_documented_friction_coefficient(client):
    # a damping argument in a link's changeDynamics call makes PyBullet drop the friction
    # (before v3: 0.5, the URDF default, on every segment but the head)
    robot = SnakeRobot(client, 4, mu_lateral=0.3, friction="pybullet")
    links = robot.segment_links
    assert [client.getDynamicsInfo(robot.body_id, k)[1] for k in links] == [0.3] * 4
    own = SnakeRobot(client, 4, friction="coulomb")  # PyBullet's contact friction off
    assert [client.getDynamicsInfo(own.body_id, k)[1] for k in links] == [0.0] * 4


def test_the_simulated_inertias_are_the_documented_ones(client):
    # PyBullet's loadURDF gives a link the inertia of its collision shape's bounding box (with
    # the margin), not the URDF's: the URDF and ModuleSpec.principal_inertia state that box's
    robot = SnakeRobot(client, 3)
    axial, across = robot.spec.principal_inertia()
    for link in robot.segment_links:
        mass, _, inertia = client.getDynamicsInfo(robot.body_id, link)[:3]
        assert mass == robot.spec.mass
        assert inertia == pytest.approx((axial, across, across), rel=1e-12)
    crosses = sorted(set(range(-1, robot.n_joints)) - set(robot.segment_links))
    assert len(crosses) == 2
    for link in crosses:
        mass, _, inertia = client.getDynamicsInfo(robot.body_id, link)[:3]
        assert mass == CROSS_MASS
        assert inertia == pytest.approx((CROSS_INERTIA,) * 3, rel=1e-12)


def _velocity_at_heading(friction, degrees, steps=40):
    """Mean COM velocity of a fixed serpenoid gait turned by ``degrees`` about z at reset,
    expressed back in the unturned frame."""
    env = gym.make("snake_env:SnakeForward-v7", shape="serpenoid", friction=friction)
    action = np.array([-0.26, -0.32, 0.0, 0.83], dtype=np.float32)
    env.reset(seed=3)
    robot = env.unwrapped.robot
    robot.turn(np.radians(degrees))
    v = np.mean([robot.com_state()[1] for _ in range(steps) if env.step(action)], axis=0)
    env.close()
    return _rot("z", -np.radians(degrees)) @ v


def test_coulomb_friction_is_the_same_in_every_direction():
    # PyBullet's anisotropic friction scales friction directions fixed to the world axes, so
    # the same gait runs faster or slower with its heading (benchmarks/physics/friction_heading.py)
    ref = _velocity_at_heading("coulomb", 0.0)
    for degrees in (30.0, 45.0):
        assert np.allclose(_velocity_at_heading("coulomb", degrees), ref, atol=1e-6)
    assert np.linalg.norm(ref[:2]) > 0.3


def _mean_forward_velocity(frequency):
    env = gym.make("snake_env:SnakeForward-v7", shape="serpenoid")
    family = env.unwrapped.controller.family
    action = family.to_normalized(np.array([0.7, 1.0, 0.0, frequency])).astype(np.float32)
    env.reset(seed=0)
    v = [env.step(action)[4]["forward_velocity"] for _ in range(60)]
    env.close()
    return float(np.mean(v[20:]))


def test_a_head_to_tail_wave_moves_the_snake_head_first():
    assert _mean_forward_velocity(0.3) > 0.05
    assert _mean_forward_velocity(-0.3) < -0.05


def _slide_down(backward_friction, heading_uphill=True):
    """Metres a straight, still snake slides down a 5 deg slope in 3 s (head uphill or down)."""
    env = gym.make(
        "snake_env:SnakeForward-v7",
        terrain="slope",
        terrain_kwargs={"angle": 5.0 if heading_uphill else -5.0},
        backward_friction=backward_friction,
        max_episode_steps=30,
    )
    try:
        env.reset(seed=0)
        x0 = env.unwrapped._state.com[0]
        still = np.array([-1.0, 0.0, 0.0, 0.0], np.float32)  # the smallest amplitude, at 0 Hz
        for _ in range(30):
            env.step(still)
        return abs(env.unwrapped._state.com[0] - x0)
    finally:
        env.close()


def test_backward_friction_holds_a_slope_tail_first_only():
    """``backward_friction``: the axial coefficient while a segment slides tail-first (a snake's
    scales). 0.3 > tan 5 deg holds a body lying up the slope; head-first it still slides on 0.03,
    and without it (the same both ways, 0.03) the body slides either way."""
    assert _slide_down(None) > 0.5
    assert _slide_down(0.3) < 0.02
    assert _slide_down(0.3, heading_uphill=False) > 0.5  # head downhill: it slides head-first
    with pytest.raises(ValueError, match="backward_friction"):
        gym.make("snake_env:SnakeForward-v7", backward_friction=-0.1)


def test_motors_never_drive_a_joint_faster_than_the_module_speed_limit(client):
    # a step of 1 rad in every set point: the position loop alone would ask ~kp * 1 / dt,
    # tens of rad/s; the motor's maxVelocity must hold every joint at the module's limit
    client.setGravity(0, 0, 0)
    robot = SnakeRobot(client, n_segments=4)
    limit = robot.spec.max_speed
    peak = 0.0
    for _ in range(120):
        robot.command(np.full(robot.n_joints, 1.0))
        client.stepSimulation()
        peak = max(peak, float(np.abs(robot.joint_state()[1]).max()))
    assert 0.9 * limit < peak <= 1.01 * limit
    assert np.allclose(robot.joint_state()[0], 1.0, atol=0.05)  # and the targets are reached


@pytest.mark.parametrize("n_segments", [2, 3, 8])
def test_centre_of_mass_state_matches_pybullets_link_states(client, n_segments):
    # a tumbling snake with every joint moving: the chain kinematics must give the same COM
    # position and velocity as the mass-weighted link states PyBullet reports
    robot = SnakeRobot(client, n_segments)
    rng = np.random.default_rng(n_segments)
    quat = client.getQuaternionFromEuler(rng.uniform(-1, 1, 3).tolist())
    client.resetBasePositionAndOrientation(robot.body_id, [0.1, 0.2, 0.3], quat)
    client.resetBaseVelocity(
        robot.body_id, rng.normal(size=3).tolist(), rng.normal(size=3).tolist()
    )
    for j in robot.joint_indices:
        client.resetJointState(robot.body_id, j, float(rng.uniform(-1.5, 1.5)), float(rng.normal()))
    body = robot.body_id
    links = client.getLinkStates(
        body, robot.joint_indices, computeLinkVelocity=1, computeForwardKinematics=1
    )
    p = np.vstack([client.getBasePositionAndOrientation(body)[0], [s[0] for s in links]])
    v = np.vstack([client.getBaseVelocity(body)[0], [s[6] for s in links]])
    masses = np.array([client.getDynamicsInfo(body, j)[0] for j in [-1, *robot.joint_indices]])
    com, vel = robot.com_state()
    assert np.allclose(com, masses @ p / masses.sum(), rtol=0, atol=1e-12)
    assert np.allclose(vel, masses @ v / masses.sum(), rtol=0, atol=1e-12)
    assert np.linalg.norm(vel) > 0.1  # the state really moves


@pytest.mark.parametrize("physics_hz", [120.0, 240.0, 960.0])
def test_position_loop_bandwidth_is_physical_not_per_step(physics_hz):
    # weightless, a small held set point offset decays as exp(-bandwidth t) at every physics
    # rate (v0's fixed per-step gain decayed 2x faster at every doubling of the rate)
    c = BulletClient(connection_mode=pybullet.DIRECT)
    c.setGravity(0, 0, 0)
    c.setTimeStep(1 / physics_hz)
    robot = SnakeRobot(c, n_segments=3)  # gains from the client's time step
    assert robot.physics_hz == pytest.approx(physics_hz)
    q0 = 0.02  # rad: 72 /s * 0.02 rad = 1.4 rad/s, below the speed limit
    t = 0.025  # s: a whole number of steps at every rate tested
    for _ in range(round(t * physics_hz)):
        robot.command(np.full(robot.n_joints, q0))
        c.stepSimulation()
    err = q0 - robot.joint_state()[0]
    c.disconnect()
    expected = q0 * np.exp(-robot.spec.tracking_bandwidth * t)
    # the gains reproduce the continuous decay at every step (v0's 0.3 per step at 960 Hz: 0)
    np.testing.assert_allclose(err, expected, rtol=0.01)


def test_a_friction_hook_runs_in_place_of_the_friction_and_only_inside_its_block():
    """``use_friction`` (the benchmarks' public hook): a hook that calls the built-in friction
    gives the env's rollout to the last bit, another friction another rollout, and the env's own
    friction is back after the block."""
    from snake_env.robot import use_friction

    def rollout():
        env = gym.make("snake_env:SnakeForward-v7", shape="serpenoid")
        env.reset(seed=3)
        action = np.array([-0.26, -0.32, 0.0, 0.83], dtype=np.float32)
        obs = [env.step(action)[0] for _ in range(15)]
        env.close()
        return np.array(obs)

    calls = []

    def same(robot, *args):
        calls.append(robot.apply_friction(*args))
        return calls[-1]

    default = rollout()
    with use_friction(same):
        hooked = rollout()
    assert calls and np.array_equal(hooked, default)
    contacts, forces = next(c for c in calls if c is not None)  # what it pushed
    assert forces.shape == (len(contacts), 3)
    with use_friction(lambda robot, *args: robot.apply_friction(*args, eps=0.1)):
        smoother = rollout()
    assert not np.array_equal(smoother, default)
    assert SnakeRobot.friction_hook is None and np.array_equal(rollout(), default)


def test_spring_contacts_are_the_end_spheres_in_the_plane_with_spring_and_damper():
    """The kernel on hand-made segments: a level capsule sunk by d presses at both end spheres'
    lowest points with stiffness * d each, plus damping * the sink rate; a tilted one touches at
    its low end only; one above the plane does not touch."""
    from snake_env._kernels import spring_contacts

    r, half, k, c = 0.025, 0.04, 5000.0, 30.0
    seg = np.zeros((3, 12))
    seg[:, 3] = 1.0  # every x-axis along world x
    seg[0, 0:3] = (0.0, 0.0, r - 0.001)  # level, sunk 1 mm, sinking at 0.01 m/s
    seg[0, 8] = -0.01
    seg[1, 0:3] = (1.0, 0.0, r + 0.01)  # tilted: its low end 0.5 mm deep
    seg[1, 3:6] = (np.cos(0.3), 0.0, -np.sin(0.3))
    seg[1, 2] = r - 0.0005 + half * np.sin(0.3)
    seg[2, 0:3] = (2.0, 0.0, r + 0.001)  # 1 mm above the plane
    table = np.zeros((6, 8))
    n = spring_contacts(seg, r, half, k, c, table)
    assert n == 3
    np.testing.assert_allclose(table[:2, 7], k * 0.001 + c * 0.01)
    np.testing.assert_allclose(table[:2, 1], [-half, half])  # under each end sphere
    np.testing.assert_allclose(table[:2, 3], -0.001)  # the spheres' lowest points
    assert table[0, 0] == -1.0 and table[2, 0] == 1.0  # the head (-1), segment 1 (link 1)
    assert table[2, 1] == pytest.approx(1.0 + half * np.cos(0.3))
    assert table[2, 7] == pytest.approx(k * 0.0005)
    assert np.array_equal(table[:3, 4:7], np.tile([0.0, 0.0, 1.0], (3, 1)))
