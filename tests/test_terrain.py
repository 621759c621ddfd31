"""Terrain: every kind builds, is seeded, rests the body on its surface and passes the checkers."""

import gymnasium as gym
import numpy as np
import pytest
from checkers import assert_both_checkers_pass
from gaits import committed_gait

from snake_env.terrain import TERRAINS, make_terrain

ID = "snake_env:SnakeForward-v7"
POLE_ID = "snake_env:SnakePole-v7"  # the pole needs a coiled body: SnakePole's helix family
GAIT = committed_gait()  # the make-train scripted serpenoid, read from its committed JSON
COIL = np.array([-0.9, -0.7, 0.2])  # a tight helix rolling slowly


def _make(terrain, **kwargs):
    """The terrain's env: SnakeForward, or SnakePole (helix family) for the pole."""
    if terrain == "pole":
        return gym.make(POLE_ID, **kwargs)
    return gym.make(ID, terrain=terrain, **kwargs)


def _rollout(env, seed, n):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    action = GAIT if env.action_space.shape == GAIT.shape else COIL
    for _ in range(n):
        out.append(env.step(action)[0])
    return np.array(out)


@pytest.mark.parametrize("terrain", TERRAINS)
def test_every_terrain_passes_both_checkers(terrain):
    if terrain == "pole":
        assert_both_checkers_pass(POLE_ID, n_segments=8)
    else:
        assert_both_checkers_pass(ID, terrain=terrain, n_segments=4)


@pytest.mark.parametrize("terrain", TERRAINS)
def test_the_same_seed_gives_the_same_ground_and_rollout(terrain):
    a, b = _make(terrain), _make(terrain)
    try:
        np.testing.assert_array_equal(_rollout(a, 4, 5), _rollout(b, 4, 5))
    finally:
        a.close()
        b.close()


def test_flat_terrain_is_the_default_and_draws_nothing():
    a, b = gym.make(ID), gym.make(ID, terrain="flat")
    try:
        np.testing.assert_array_equal(_rollout(a, 2, 5), _rollout(b, 2, 5))
    finally:
        a.close()
        b.close()


@pytest.mark.parametrize("terrain", ["rough", "stairs", "pegs"])
def test_the_reset_rests_the_body_on_the_surface(terrain):
    kwargs = {"rough": {"amplitude": 0.05}, "stairs": {}, "pegs": {}}[terrain]
    env = gym.make(ID, terrain=terrain, terrain_kwargs=kwargs)
    try:
        env.reset(seed=0)
        base = env.unwrapped
        robot, ground = base.robot, base.terrain
        pts = robot.body_points()
        gap = pts[:, 2] - robot.spec.radius - ground.height(pts[:, :2])
        assert gap.min() > -0.005 and gap.min() < 0.03  # resting, not hovering or buried
        # no penetration after settling for a second of the gait
        for _ in range(10):
            env.step(GAIT)
        depth = [c[8] for c in base.client.getContactPoints(bodyA=robot.body_id)]
        assert min(depth, default=0.0) > -0.01
    finally:
        env.close()


def test_rough_heightfield_matches_its_analytic_surface():
    env = gym.make(ID, terrain="rough", terrain_kwargs={"amplitude": 0.04})
    try:
        env.reset(seed=1)
        base = env.unwrapped
        ground, c = base.terrain, base.client
        xy = np.random.default_rng(0).uniform([-7.5, -2.5], [1.5, 2.5], (20, 2))
        starts = [[x, y, 1.0] for x, y in xy]
        ends = [[x, y, -1.0] for x, y in xy]
        hits = c.rayTestBatch(starts, ends)
        z = np.array([h[3][2] for h in hits])
        assert all(h[0] == base.terrain_bodies[0] for h in hits)
        np.testing.assert_allclose(z, ground.height(xy), atol=0.004)  # 5 cm grid, smooth waves
        assert np.abs(ground.height(xy)).max() <= 0.04 + 1e-9
    finally:
        env.close()


def test_slope_tilts_gravity_so_a_resting_snake_slides_downhill():
    env = gym.make(ID, terrain="slope", terrain_kwargs={"angle": 20.0})
    try:
        env.reset(seed=0)
        g = np.array(env.unwrapped.client.getPhysicsEngineParameters()["gravityAccelerationX"])
        assert g == pytest.approx(9.81 * np.sin(np.radians(20.0)))
        x0 = env.unwrapped.robot.body_points()[:, 0].mean()
        straight = np.array([-1.0, 0.0, 0.0, 0.0])  # smallest amplitude, no frequency
        for _ in range(20):
            env.step(straight)
        # 20 deg with friction 0.03 along the body: the snake slides towards +x (downhill)
        assert env.unwrapped.robot.body_points()[:, 0].mean() > x0 + 0.05
    finally:
        env.close()


def test_pegs_keep_clear_of_the_body_and_stairs_rise_ahead():
    env = gym.make(ID, terrain="pegs")
    try:
        env.reset(seed=3)
        base = env.unwrapped
        pegs = base.terrain.centres
        assert len(pegs) > 400 and len(base.terrain_bodies) == len(pegs)
        pts = base.robot.body_points()[:, :2]
        d = np.min(np.linalg.norm(pegs[:, None] - pts[None], axis=-1))
        assert d > base.terrain.params["radius"] + 0.04
    finally:
        env.close()
    stairs = make_terrain("stairs", rise=0.03, run=0.25, steps=4)
    h = stairs.height(np.array([[0.0, 0.0], [-0.21, 0.0], [-0.46, 0.0], [-5.0, 0.0]]))
    np.testing.assert_allclose(h, [0.0, 0.03, 0.06, 0.12])


@pytest.mark.parametrize(
    ("terrain", "kwargs", "fragment"),
    [
        ("lava", {}, "unknown terrain 'lava'"),
        ("rough", {"amplitude": -1.0}, "amplitude"),
        ("rough", {"height": 1.0}, "takes"),
        ("slope", {"angle": 60.0}, "angle"),
        ("stairs", {"steps": 2.5}, "steps"),
        ("pegs", {"spacing": 0.05}, "spacing"),
        ("flat", {"amplitude": 0.1}, "no"),
        ("pole", {"radius": 0.5}, "radius"),
        ("pole", {"height": -1.0}, "height"),
        ("pole", {"skin_friction": -0.5}, "skin_friction"),
    ],
)
def test_bad_terrain_arguments_are_one_line_errors(terrain, kwargs, fragment):
    with pytest.raises(ValueError, match=fragment) as err:
        gym.make(ID, terrain=terrain, terrain_kwargs=kwargs)
    assert "\n" not in str(err.value)


def test_the_pole_stands_inside_the_coil_and_a_straight_body_is_refused():
    env = gym.make(POLE_ID)
    try:
        obs, _ = env.reset(seed=0)
        base = env.unwrapped
        pole, pts = base.terrain, base.robot.body_points()
        # through the coil's centre, clear of every joint by the body's radius and more
        gap = np.linalg.norm(pts[:, :2] - pole.centre, axis=1) - pole.params["radius"]
        assert gap.min() >= pole.CLEARANCE - 1e-9
        # the observation's task part is the pole's axis from the head, in the head frame
        state = base._state  # what the last observation was made from
        d = np.r_[pole.centre - state.head[:2], 0.0]
        np.testing.assert_allclose(base.task.observation(state), state.head_rotation.T @ d)
        _, reward, _, _, info = env.step(COIL)
        terms = {k: v for k, v in info.items() if k.startswith("reward_")}
        assert set(terms) == {"reward_climb", "reward_success", "reward_energy"}
        assert reward == pytest.approx(sum(terms.values()))
        assert isinstance(info["climbed"], float) and info["is_success"] is False
    finally:
        env.close()
    straight = gym.make(ID, terrain="pole")
    try:
        with pytest.raises(ValueError, match="not coiled round a vertical axis") as err:
            straight.reset(seed=0)
        assert "\n" not in str(err.value)
    finally:
        straight.close()


def test_a_pole_with_skin_friction_grips_isotropically_and_reports_the_squeeze():
    """``skin_friction``: the pole's contacts meet an isotropic Coulomb law of that coefficient
    (the ground keeps its anisotropic one), and ``info`` gives the squeeze; 0 is v6's pole."""
    plain = gym.make(POLE_ID)
    env = gym.make(POLE_ID, terrain_kwargs={"skin_friction": 0.8})
    try:
        plain.reset(seed=0)
        assert plain.unwrapped.robot.grip == {}
        assert "pole_normal_force" not in plain.step(COIL)[-1]
        env.reset(seed=0)
        robot, pole = env.unwrapped.robot, env.unwrapped.terrain_bodies[0]
        assert robot.grip == {pole: 0.8}
        ratios, forces = {"pole": [], "ground": []}, []
        tight = np.array([-1.0, -0.7, 0.0])  # the tightest coil, pressed onto the pole
        for _ in range(15):
            _, _, _, _, info = env.step(tight)
            forces.append(info["pole_normal_force"])
            assert 0.0 <= info["joint_torque_max"] <= robot.spec.max_torque + 1e-6
            cid = env.unwrapped.client._client
            q, dq, _ = robot.joint_state()
            states = [(a, b, None, 0.0) for a, b in zip(q, dq, strict=True)]
            got = robot.apply_friction(cid, states, list(q), [0.0] * len(q))
            if got is None:
                continue
            contacts, out = got
            for ct, f in zip(contacts, out, strict=True):
                ratios["pole" if ct[2] == pole else "ground"].append(np.linalg.norm(f) / ct[9])
        assert max(forces) > 10.0  # the coil presses on the pole
        # |f| <= mu N on each law (the ground's two axes add up to hypot(0.3, 0.03)); only the
        # pole's exceeds the ground's
        ground = np.hypot(robot.mu_lateral, robot.mu_lateral / robot.friction_ratio)
        assert max(ratios["ground"]) <= ground + 1e-9
        assert ground < max(ratios["pole"]) <= 0.8 + 1e-9
    finally:
        env.close()
        plain.close()
