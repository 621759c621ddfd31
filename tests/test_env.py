"""Gymnasium API, checkers, bad input, determinism and robustness of every env id x shape."""

import pickle
import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

import snake_env
from snake_env.curves import IntegratedCurve
from snake_env.env import RESET_CLEARANCE, SnakeEnv
from snake_env.metrics import episode_metrics
from snake_env.shapes import default_physics_hz

IDS = [f"snake_env:{i}" for i in snake_env.ENV_IDS]


#: The families each id runs by default (the others get ``shape_kwargs={}``: SnakeSlope's are
#: sidewinding's turn, which no other family takes).
DEFAULT_SHAPE = {"snake_env:SnakeSlope-v7": "sidewinding"}


def make(env_id="snake_env:SnakeForward-v7", **kw):
    if env_id in DEFAULT_SHAPE and kw.get("shape", DEFAULT_SHAPE[env_id]) != DEFAULT_SHAPE[env_id]:
        kw.setdefault("shape_kwargs", {})
    return gym.make(env_id, **kw)


def test_ids_and_shapes_are_exported():
    assert snake_env.ENV_IDS == (
        "SnakeForward-v7", "SnakeGoal-v7", "SnakePath-v7", "SnakePole-v7", "SnakeSlope-v7"
    )  # fmt: skip
    assert snake_env.SHAPES == (
        "serpenoid", "sidewinding", "rolling", "bezier", "modes", "helix", "joint"
    )  # fmt: skip
    for env_id in snake_env.ENV_IDS:
        assert gym.spec(env_id).max_episode_steps > 0


#: Every id with every action family, except SnakePole, whose pole needs a coiled body (helix).
ID_SHAPES = [
    (env_id, shape)
    for env_id in IDS
    for shape in snake_env.SHAPES
    if env_id != "snake_env:SnakePole-v7" or shape == "helix"
]


@pytest.mark.parametrize(("env_id", "shape"), ID_SHAPES)
def test_both_checkers_pass(env_id, shape):
    env = make(env_id, shape=shape)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        gym_check_env(env.unwrapped, skip_render_check=True)
        sb3_check_env(env.unwrapped, warn=True)
    env.close()


@pytest.mark.parametrize("shape", snake_env.SHAPES)
def test_spaces_info_and_reward_terms(shape):
    env = make(shape=shape)
    obs, _ = env.reset(seed=3)
    assert env.action_space.dtype == np.float32 and env.observation_space.dtype == np.float32
    assert np.all(env.action_space.low == -1) and np.all(env.action_space.high == 1)
    assert obs.dtype == np.float32 and env.observation_space.contains(obs)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert isinstance(reward, float)
    terms = {k: v for k, v in info.items() if k.startswith("reward_")}
    assert set(terms) == {"reward_forward", "reward_energy"}
    assert reward == pytest.approx(sum(terms.values()))
    for key in ("forward_velocity", "body_lengths_per_s", "power", "cost_of_transport"):
        assert isinstance(info[key], float)
    assert info["power"] >= 0
    assert info["body_lengths_per_s"] == pytest.approx(
        info["forward_velocity"] / env.unwrapped.body_length
    )
    # every family with a travelling wave reports its slip (rolling, helix and joint have none)
    assert ("slip_ratio" in info) == (shape not in ("rolling", "helix", "joint"))
    assert ("wave_speed" in info) == ("slip_ratio" in info)
    if "slip_ratio" in info:
        assert info["slip_ratio"] == pytest.approx(info["horizontal_speed"] / info["wave_speed"])
    assert info["horizontal_speed"] >= abs(info["forward_velocity"]) - 1e-12
    # each family's own physics rate (v6), 10 Hz control
    assert env.unwrapped.frame_skip == round(default_physics_hz(shape) / 10)
    assert env.unwrapped.metadata["render_fps"] == 10
    assert env.unwrapped.client is not None
    env.close()


def test_each_family_has_its_own_default_rate_and_the_old_ids_keep_theirs():
    # v7: every family at 240 Hz on the spring ground but rolling (its direction of travel)
    rates = {s: 240.0 for s in snake_env.SHAPES} | {"rolling": 1920.0}
    assert {s: default_physics_hz(s) for s in snake_env.SHAPES} == rates
    for shape, hz in rates.items():
        env = make(shape=shape, n_segments=4)
        assert env.unwrapped.physics_hz == hz
        assert env.unwrapped.robot.spring_plane == env.unwrapped.ground
        env.close()
    env = make(shape="rolling", n_segments=4, physics_hz=480.0)  # an explicit rate wins
    assert env.unwrapped.physics_hz == 480.0 and env.unwrapped.frame_skip == 48
    env.close()
    # the earlier ids stay registered with their physics: PyBullet's rigid ground contact,
    # v6 each family at its v6 rate, v5 480 Hz for every family, v4 120 Hz
    for env_id, shape, hz, fv in (
        ("SnakeForward-v6", "rolling", 1920.0, "midpoint"),
        ("SnakeForward-v6", "serpenoid", 480.0, "midpoint"),
        ("SnakeSlope-v6", "sidewinding", 960.0, "midpoint"),
        ("SnakeForward-v5", "rolling", 480.0, "midpoint"),
        ("SnakePole-v4", "helix", 120.0, "predicted"),
    ):
        assert env_id in snake_env.LEGACY_IDS and env_id not in snake_env.ENV_IDS
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # gymnasium: "the environment is out of date"
            env = gym.make(f"snake_env:{env_id}", shape=shape)
        u = env.unwrapped
        assert (u.physics_hz, u.friction_velocity, u.ground_contact) == (hz, fv, "pybullet")
        assert u.robot.spring_plane is None
        env.close()


@pytest.mark.parametrize("shape", ["serpenoid", "sidewinding"])
def test_v7_with_v6s_physics_kwargs_is_v6_to_the_bit(shape):
    # the ground contact, the rates and the friction velocity are all v7 changed
    def rollout(env_id, **kw):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # gymnasium: "the environment is out of date"
            env = gym.make(f"snake_env:{env_id}", shape=shape, n_segments=4, **kw)
        obs, _ = env.reset(seed=5)
        a = np.full(env.action_space.shape, 0.4, dtype=np.float32)
        out = [obs] + [env.step(a)[0] for _ in range(3)]
        env.close()
        return np.array(out)

    v6 = rollout("SnakeForward-v6")
    assert np.array_equal(rollout("SnakeForward-v7", **snake_env.V6_PHYSICS), v6)
    assert not np.array_equal(rollout("SnakeForward-v7"), v6)


def test_the_ground_contact_kwarg_is_checked_and_the_spring_needs_the_envs_friction():
    env = make(n_segments=4, friction="pybullet")  # its default contact is then PyBullet's
    assert env.unwrapped.ground_contact == "pybullet" and env.unwrapped.robot.spring_plane is None
    env.close()
    with pytest.raises(ValueError, match="needs friction='coulomb'"):
        make(n_segments=4, friction="pybullet", ground_contact="spring")
    with pytest.raises(ValueError, match="unknown ground_contact 'soft'"):
        make(n_segments=4, ground_contact="soft")
    with pytest.raises(ValueError, match="needs a 'default' entry"):
        make(n_segments=4, physics_hz={"rolling": 480.0})


def test_features_keep_pybullets_contact_on_the_spring_ground():
    # the pole (and any terrain feature) is PyBullet's contact; the plane under it the spring's
    env = make("snake_env:SnakePole-v7")
    env.reset(seed=0)
    u = env.unwrapped
    assert u.robot.obstacles and u.robot.spring_plane == u.ground
    pole = u.terrain_bodies[0]
    touched = False
    for _ in range(20):
        env.step(np.full(env.action_space.shape, -0.5, np.float32))
        points = u.client.getContactPoints(bodyA=u.robot.body_id)
        assert all(ct[2] != u.ground for ct in points)  # the plane: never PyBullet's
        touched |= any(ct[2] == pole for ct in points)
    assert touched
    env.close()
    flat = make(n_segments=4)
    flat.reset(seed=0)
    assert not flat.unwrapped.robot.obstacles  # flat ground: no contact query at all
    flat.close()


@pytest.mark.parametrize("bad", ["480", True, [480.0]])
def test_a_physics_rate_that_is_not_a_number_is_refused(bad):
    with pytest.raises(ValueError, match="physics_hz must be a number"):
        SnakeEnv(physics_hz=bad)


def test_action_dims_do_not_depend_on_length_for_shapes_only():
    for shape in snake_env.SHAPES:
        a = make(shape=shape, n_segments=6).action_space.shape
        b = make(shape=shape, n_segments=12).action_space.shape
        assert (a == b) == (shape != "joint"), shape


def test_fixed_obs_segments_keeps_the_observation_size():
    small = make(n_segments=8)
    big = make(n_segments=14, fixed_obs_segments=8)
    assert small.observation_space.shape == big.observation_space.shape
    obs, _ = big.reset(seed=0)
    assert obs.shape == small.observation_space.shape
    with pytest.raises(ValueError, match="joint"):
        make(shape="joint", n_segments=14, fixed_obs_segments=8)


def _part_slices(env_id: str, **kw) -> dict[str, slice]:
    """Where each observation part sits in the full observation of ``env_id``."""
    out, start = {}, 0
    for part in make(env_id, **kw).unwrapped.observe:
        size = make(env_id, observe=[part], **kw).observation_space.shape[0]
        out[part], start = slice(start, start + size), start + size
    assert start == make(env_id, **kw).observation_space.shape[0]
    return out


@pytest.mark.parametrize(
    ("env_id", "kw", "parts"),
    [
        ("snake_env:SnakeGoal-v7", {"frame": "body"}, ["task", "previous_action"]),
        ("snake_env:SnakeForward-v7", {}, ["phase", "joint_angles", "com_velocity"]),
        ("snake_env:SnakeForward-v7", {"shape": "joint"}, ["gravity", "joint_velocities"]),
    ],
)
def test_observe_keeps_the_named_parts_of_the_same_rollout_in_their_order(env_id, kw, parts):
    """Given the same seed and actions, the chosen parts are the full observation's entries
    (in the full order, whatever order they are named in), their bounds included, and the
    dynamics do not change."""
    where = _part_slices(env_id, **kw)
    full, part = make(env_id, **kw), make(env_id, observe=parts, **kw)
    index = np.arange(full.observation_space.shape[0])
    keep = np.concatenate([index[where[p]] for p in sorted(parts, key=list(where).index)])
    np.testing.assert_array_equal(part.observation_space.high, full.observation_space.high[keep])
    of, _ = full.reset(seed=3)
    op, _ = part.reset(seed=3)
    rng = np.random.default_rng(0)
    for _ in range(5):
        np.testing.assert_array_equal(op, of[keep])
        u = rng.uniform(-1, 1, full.action_space.shape).astype(np.float32)
        of, rf, *_ = full.step(u)
        op, rp, *_ = part.step(u)
        assert rp == rf
    gym_check_env(make(env_id, observe=parts, **kw).unwrapped, skip_render_check=True)


@pytest.mark.parametrize(
    ("observe", "message"),
    [
        ("task", "non-empty list"),
        ([], "non-empty list"),
        (["task", "heading"], r"unknown observation parts \['heading'\]"),
        (["task", "task"], "twice"),
    ],
)
def test_a_bad_observe_is_a_one_line_error(observe, message):
    with pytest.raises(ValueError, match=message):
        make(observe=observe)


def test_observe_phase_needs_a_gait_phase():
    with pytest.raises(ValueError, match="no gait phase"):
        make(shape="joint", observe=["phase", "task"])


#: Every task id with its usual family, and the joint-space family.
BAD_INPUT_CASES = [
    *((env_id, "helix" if env_id == "snake_env:SnakePole-v7" else "serpenoid") for env_id in IDS),
    ("snake_env:SnakeForward-v7", "joint"),
]


def _bad_actions(k: int) -> list[tuple[object, str]]:
    nan, inf = np.zeros(k, np.float32), np.zeros(k, np.float32)
    nan[0], inf[-1] = np.nan, np.inf
    return [
        (nan, "non-finite"),
        (inf, "non-finite"),
        (np.zeros(k - 1, np.float32), "shape"),
        (np.zeros((1, k), np.float32), "shape"),
        ("fast", "numeric"),
    ]


def _twins(env_id, shape, seed=5):
    """Two envs of ``env_id`` reset on the same seed and stepped once with the same action."""
    env, twin = make(env_id, shape=shape, n_segments=6), make(env_id, shape=shape, n_segments=6)
    env.reset(seed=seed)
    twin.reset(seed=seed)
    a = np.full(env.action_space.shape, 0.3, np.float32)
    env.step(a)
    twin.step(a)
    return env, twin, a


def _assert_same_step(env, twin, a):
    """The next step of ``env`` is ``twin``'s: observation, reward, flags and info."""
    np.testing.assert_equal(env.step(a), twin.step(a))


@pytest.mark.parametrize(("env_id", "shape"), BAD_INPUT_CASES)
def test_bad_actions_raise_and_leave_the_state_untouched(env_id, shape):
    env, twin, a = _twins(env_id, shape)
    try:
        for bad, match in _bad_actions(env.action_space.shape[0]):
            with pytest.raises(ValueError, match=match):
                env.step(bad)
        _assert_same_step(env, twin, a)
    finally:
        env.close()
        twin.close()


@pytest.mark.parametrize(
    ("options", "match"),
    [
        (
            {"phse": 1.0},
            r"unknown reset options \['phse'\]; SnakeEnv takes \['phase', 'joint_noise'\]",
        ),
        ({"phase": "1"}, "reset option 'phase' must be a number, got '1'"),
        ({"phase": float("nan")}, "reset option 'phase' must be finite"),
        ({"joint_noise": -0.1}, "reset option 'joint_noise' must be >= 0, got -0.1"),
        ({"joint_noise": True}, "must be a number, got True"),
        ([("phase", 1.0)], "reset options must be a dict, got list"),
    ],
)
def test_bad_reset_options_raise_and_leave_the_state_untouched(options, match):
    env, twin, a = _twins("snake_env:SnakeForward-v7", "serpenoid")
    try:
        with pytest.raises(ValueError, match=match):
            env.reset(seed=9, options=options)  # the seed is not taken either
        _assert_same_step(env, twin, a)
    finally:
        env.close()
        twin.close()


def test_step_before_reset_is_a_clear_error():
    env = make()
    try:
        with pytest.raises(gym.error.ResetNeeded, match=r"before calling env\.reset"):
            env.step(env.action_space.sample())  # through gym.make: Gymnasium's order check
        with pytest.raises(RuntimeError, match=r"call reset\(\) before step\(\)"):
            env.unwrapped.step(env.action_space.sample())  # the env itself
    finally:
        env.close()


def test_out_of_range_actions_are_clipped():
    env, twin = make(), make()
    env.reset(seed=1)
    twin.reset(seed=1)
    big = np.array([3.0, -7.0, 0.5, 2.0], np.float32)
    np.testing.assert_array_equal(env.step(big)[0], twin.step(np.clip(big, -1, 1))[0])
    # finite but huge (their sum overflows to inf): still clipped, not taken for non-finite
    huge = np.array([1e308, 1e308, -1e308, 0.0])
    np.testing.assert_array_equal(env.step(huge)[0], twin.step(np.clip(huge, -1, 1))[0])


def _rollout(env, seed, n=15):
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out = [obs]
    for _ in range(n):
        out.append(env.step(rng.uniform(-1, 1, env.action_space.shape).astype(np.float32))[0])
    return np.array(out)


@pytest.mark.parametrize("env_id", IDS)
def test_same_seed_same_rollout(env_id):
    a, b = make(env_id), make(env_id)
    np.testing.assert_array_equal(_rollout(a, 11), _rollout(b, 11))
    # and again on the same env after other episodes
    _rollout(a, 3)
    np.testing.assert_array_equal(_rollout(a, 11), _rollout(b, 11))
    assert not np.array_equal(_rollout(a, 12), _rollout(b, 11))


def test_four_envs_interleaved_equal_four_alone():
    alone = [_rollout(make(shape=s), seed=i, n=8) for i, s in enumerate(snake_env.SHAPES[:4])]
    envs = [make(shape=s) for s in snake_env.SHAPES[:4]]
    rngs = [np.random.default_rng(i) for i in range(4)]
    traj = [[env.reset(seed=i)[0]] for i, env in enumerate(envs)]
    for _ in range(8):
        for i, env in enumerate(envs):
            a = rngs[i].uniform(-1, 1, env.action_space.shape).astype(np.float32)
            traj[i].append(env.step(a)[0])
    for i in range(4):
        np.testing.assert_array_equal(np.array(traj[i]), alone[i])


def test_close_twice_and_pickle():
    env = make(shape="sidewinding", n_segments=5)
    clone = pickle.loads(pickle.dumps(env))
    assert clone.unwrapped.n_segments == 5 and clone.unwrapped.shape == "sidewinding"
    np.testing.assert_array_equal(_rollout(env, 2, 4), _rollout(clone, 2, 4))
    env.close()
    env.close()
    with pytest.raises(RuntimeError, match="closed"):
        env.unwrapped.step(np.zeros(5, np.float32))
    clone.close()


def test_physics_blowup_truncates():
    env = make()
    env.reset(seed=0)
    u = env.unwrapped
    u.client.resetBasePositionAndOrientation(u.robot.body_id, [0, 0, 3.0], [0, 0, 0, 1])
    _, reward, terminated, truncated, info = env.step(np.zeros(4, np.float32))
    assert truncated and not terminated and info["physics_blowup"] and reward == 0.0


def test_unfittable_curve_keeps_the_last_targets():
    env = make()
    env.reset(seed=0)
    ctrl = env.unwrapped.controller
    env.step(np.full(4, 0.2, np.float32))
    before = ctrl._targets.copy()
    good_curve = ctrl.family.curve

    def too_short(params, phase=0.0):
        c = good_curve(params, phase)
        return IntegratedCurve(lambda s: np.zeros((1, s.size, 3)), 0.3 * c.length)

    ctrl.family.curve = too_short
    _, reward, terminated, truncated, info = env.step(np.full(4, -0.5, np.float32))
    assert info["fit_failed"] and "joints fit" in info["fit_error"]
    assert not (terminated or truncated) and np.isfinite(reward)
    np.testing.assert_array_equal(ctrl._targets, before)
    ctrl.family.curve = good_curve
    assert not env.step(np.full(4, -0.5, np.float32))[4]["fit_failed"]


def test_goal_in_the_body_frame_is_seen_from_the_com_along_the_body_axis():
    env = make("snake_env:SnakeGoal-v7", frame="body")
    obs, _ = env.reset(seed=4)
    state, goal = env.unwrapped._state, env.unwrapped.task.goal
    axis = (state.head - state.com)[:2] / np.linalg.norm((state.head - state.com)[:2])
    rel = (goal - state.com)[:2]
    assert obs[-3:-1] == pytest.approx([rel @ axis, axis[0] * rel[1] - axis[1] * rel[0]], abs=1e-5)
    assert obs[-1] == pytest.approx(-state.com[2], abs=1e-6)
    with pytest.raises(ValueError, match="frame must be one of"):
        make("snake_env:SnakeGoal-v7", frame="world")


def test_goal_bearing_keeps_every_goal_within_its_angle_of_the_body_axis():
    def bearings(env):
        out = []
        for seed in range(12):
            env.reset(seed=seed)
            state, goal = env.unwrapped._state, env.unwrapped.task.goal
            axis, to = (state.head - state.com)[:2], (goal - state.head)[:2]
            assert 0.5 <= np.linalg.norm(to) <= 1.0
            out.append(np.arctan2(axis[0] * to[1] - axis[1] * to[0], axis @ to))
        return np.abs(out)

    assert bearings(make("snake_env:SnakeGoal-v7")).max() > np.pi / 2  # default: any bearing
    assert bearings(make("snake_env:SnakeGoal-v7", goal_bearing=np.pi / 4)).max() <= np.pi / 4
    with pytest.raises(ValueError, match=r"goal_bearing must be in \(0, pi\]"):
        make("snake_env:SnakeGoal-v7", goal_bearing=0.0)


def test_the_goal_bearing_term_is_the_closing_of_the_bearing_and_sums_to_its_change():
    # residual with a zero action: the seeker (serpenoid, turn steered), which turns the body
    # toward the goal, so |bearing| closes and the shaping term pays
    gait = [1.0, -0.0666667, 0.0, 0.2666667]
    env = make(
        "snake_env:SnakeGoal-v7",
        shape="serpenoid",
        shape_kwargs={},
        bearing_weight=2.0,
        residual={"gait": gait, "gain": 4.0, "scale": 1.0},
    )
    task = env.unwrapped.task
    for seed in range(10000, 10020):  # the first goal behind the body
        env.reset(seed=seed)
        b0 = abs(task.bearing(env.unwrapped._state))
        if b0 > np.pi / 2:
            break
    assert b0 > np.pi / 2
    total = 0.0
    for _ in range(15):
        _, reward, terminated, _, info = env.step(np.zeros(4, np.float32))
        total += info["reward_bearing"] * env.unwrapped.dt
        terms = sum(v for k, v in info.items() if k.startswith("reward_"))
        assert reward == pytest.approx(terms, abs=1e-9)
        if terminated:
            break
    b = abs(task.bearing(env.unwrapped._state))
    assert total == pytest.approx(2.0 * (b0 - b), abs=1e-9)  # a potential's difference
    assert b < b0 - 0.3
    with pytest.raises(ValueError, match="bearing_weight must be a finite number >= 0"):
        make("snake_env:SnakeGoal-v7", bearing_weight=-1.0)


def test_the_goal_turn_radius_progress_pays_for_the_turn_toward_a_goal_behind():
    # the seeker (the make-train serpenoid, turn steered) on a goal 1.6-1.8 m behind the body,
    # outside its 0.6 m turning circle: the straight-line distance stays put on the way round,
    # the turning path's length shrinks, and the progress term sums to its change
    gait = [-0.38366565, -0.11616673, 0.0, 0.99932933]
    kwargs = {"goal_distance": (1.6, 1.8), "residual": {"gait": gait, "gain": 4.0, "scale": 1.0}}
    env = make("snake_env:SnakeGoal-v7", turn_radius=0.6, **kwargs)
    task = env.unwrapped.task
    for seed in range(10000, 10040):  # the first goal behind the body
        env.reset(seed=seed)
        if abs(task.bearing(env.unwrapped._state)) > 2.5:
            break
    p0, d0 = task.progress_distance(env.unwrapped._state), task.distance(env.unwrapped._state)
    assert p0 > d0 + 1.0
    total = 0.0
    for _ in range(30):
        _, reward, _, _, info = env.step(np.zeros(4, np.float32))
        total += info["reward_progress"] * env.unwrapped.dt
        assert reward == pytest.approx(sum(v for k, v in info.items() if k.startswith("reward_")))
    state = env.unwrapped._state
    assert total == pytest.approx(p0 - task.progress_distance(state), abs=1e-9)
    assert total > 0.5  # the turn round paid as progress ...
    assert abs(task.distance(state) - d0) < 0.1  # ... where the straight line did not close
    plain = make("snake_env:SnakeGoal-v7", **kwargs)
    plain.reset(seed=seed)
    assert plain.unwrapped.task.progress_distance(plain.unwrapped._state) == d0  # v6: the head's
    with pytest.raises(ValueError, match="turn_radius must be a finite number > 0 or None"):
        make("snake_env:SnakeGoal-v7", turn_radius=0.0)


def test_the_goal_time_cost_is_paid_every_step():
    env = make("snake_env:SnakeGoal-v7", time_cost=0.5)
    env.reset(seed=0)
    for _ in range(3):
        _, reward, _, _, info = env.step(np.zeros(4, np.float32))
        assert info["reward_time"] == -0.5
        assert reward == pytest.approx(sum(v for k, v in info.items() if k.startswith("reward_")))
    with pytest.raises(ValueError, match="time_cost must be a finite number >= 0"):
        make("snake_env:SnakeGoal-v7", time_cost=float("nan"))


def test_goal_task_terminates_on_success():
    env = make("snake_env:SnakeGoal-v7")
    obs, info = env.reset(seed=4)
    assert info == {"is_success": False}
    task = env.unwrapped.task
    d0 = np.linalg.norm(task.goal[:2] - env.unwrapped._state.head[:2])
    assert 0.5 <= d0 <= 1.0
    assert obs[-3:] == pytest.approx(
        env.unwrapped._state.head_rotation.T @ (task.goal - env.unwrapped._state.head), abs=1e-5
    )
    _, _, terminated, _, info = env.step(np.zeros(4, np.float32))
    assert not terminated and not info["is_success"]
    task.goal = env.unwrapped._state.head.copy()
    _, reward, terminated, _, info = env.step(np.zeros(4, np.float32))
    assert terminated and info["is_success"] and info["reward_success"] == 10.0
    assert set(k for k in info if k.startswith("reward_")) == {
        "reward_progress",
        "reward_bearing",
        "reward_success",
        "reward_time",
        "reward_energy",
    }
    assert info["reward_bearing"] == info["reward_time"] == 0.0  # off by default: v6's reward


def test_rgb_array_render():
    env = make(render_mode="rgb_array", n_segments=4)
    env.reset(seed=0)
    frame = env.render()
    assert frame.shape == (480, 640, 3) and frame.dtype == np.uint8
    assert frame.std() > 1  # not a blank image
    plain = make()
    plain.reset(seed=0)
    assert plain.render() is None


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"shape": "spiral"}, "unknown shape"),
        ({"task": "swim"}, "unknown task"),
        ({"n_segments": 1}, "n_segments"),
        ({"n_segments": 2.5}, r"n_segments must be an integer >= 2, got 2\.5$"),
        ({"n_segments": "8"}, "n_segments must be an integer >= 2, got '8'$"),
        ({"n_segments": True}, "n_segments must be an integer >= 2, got True$"),
        ({"fixed_obs_segments": 4.5}, r"fixed_obs_segments must be an integer >= 2, got 4\.5$"),
        ({"friction_ratio": 0.5}, "friction_ratio"),
        ({"control_hz": 7.0}, "whole number"),
        pytest.param(
            {"render_mode": "ascii"},
            "render_mode",
            marks=pytest.mark.filterwarnings("ignore:.*render_mode"),
        ),
        ({"energy_weight": -1.0}, "energy_weight"),
        ({"solver": "lemke"}, "unknown solver"),
        ({"solver_iterations": 0}, "solver_iterations"),
        ({"solver_iterations": 2.5}, "solver_iterations"),
        ({"setpoints": "linear"}, "unknown setpoints"),
        ({"friction_velocity": "end"}, "unknown friction_velocity"),
        ({"camera": "drone"}, "unknown camera"),
        ({"render_width": 8}, "render_width"),
        ({"render_height": 100.5}, "render_height"),
        ({"shape_kwargs": {"degree": 0}, "shape": "bezier"}, "degree"),
        ({"shape_kwargs": {"bounds": {"freq": (-2, 2)}}, "shape": "rolling"}, "no parameter"),
    ],
)
def test_bad_kwargs_are_clear_errors(kwargs, match):
    with pytest.raises(ValueError, match=match):
        make(**kwargs)


#: make train's starting gait (configs/forward_ppo.yaml ``init_action``), normalized
TUNED_SERPENOID = [-0.38366565, -0.116166726, -0.022827359, 0.9993293]


def test_start_of_step_friction_velocity_is_a_deterministic_working_gait():
    """``friction_velocity="start"`` (plain explicit friction) moves the default gait about as
    fast as the predicted velocity, keeps no twist history, and repeats per seed."""

    def run(friction_velocity):
        env = make(friction_velocity=friction_velocity)
        env.reset(seed=3)
        action = np.array(TUNED_SERPENOID, dtype=np.float32)
        v = [env.step(action)[4]["forward_velocity"] for _ in range(40)]
        history = env.unwrapped.robot.prev_twist is not None
        env.close()
        return np.array(v), history

    start, history = run("start")
    again, _ = run("start")
    predicted, predicted_history = run("predicted")
    assert not history and predicted_history
    np.testing.assert_array_equal(start, again)
    cruise, predicted_cruise = start[20:].mean(), predicted[20:].mean()  # after the start-up
    assert cruise > 0.4
    assert cruise == pytest.approx(predicted_cruise, rel=0.2)  # +11 % here at 120 Hz
    assert not np.array_equal(start, predicted)


def test_shape_kwargs_bounds_reach_the_family_and_keep_the_action_box():
    env = make(shape="rolling", shape_kwargs={"bounds": {"frequency": (-3.0, 3.0)}})
    family = env.unwrapped.controller.family
    assert (family.params[1].low, family.params[1].high) == (-3.0, 3.0)
    assert env.action_space.shape == (2,) and env.action_space.high.tolist() == [1.0, 1.0]
    env.reset(seed=0)
    env.step(np.ones(2, np.float32))
    assert family.phase_rate(family.from_normalized(np.ones(2)))[0] == pytest.approx(6 * np.pi)
    env.close()


def test_unknown_task_kwarg_is_a_type_error():
    with pytest.raises(TypeError, match="goal_distance"):
        make(goal_distance=(1, 2))


def test_subproc_vec_env_children_make_the_prefixed_id():
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv

    venv = make_vec_env(
        "snake_env:SnakeForward-v7",
        n_envs=2,
        seed=0,
        vec_env_cls=SubprocVecEnv,
        env_kwargs={"shape": "rolling", "n_segments": 4},
    )
    obs = venv.reset()
    obs, rewards, dones, infos = venv.step(np.zeros((2, 2), np.float32))
    assert obs.shape == (2, venv.observation_space.shape[0]) and "power" in infos[0]
    venv.close()


@pytest.mark.parametrize("shape", snake_env.SHAPES)
@pytest.mark.parametrize("n_segments", [8, 32])
def test_reset_rests_the_body_on_the_ground(shape, n_segments):
    # no part of the body starts inside the ground, which would launch it (before this test:
    # up to 6 m/s upwards at 8 segments, 77 m/s at 32): the lowest point sits at the
    # clearance and the first steps only let the body settle (fall), never throw it up
    env = gym.make("snake_env:SnakeForward-v7", shape=shape, n_segments=n_segments)
    for seed in range(3):
        env.reset(seed=seed)
        u = env.unwrapped
        assert u.robot.lowest_point() == pytest.approx(RESET_CLEARANCE, abs=1e-6)
        heading = -u.robot.head_pose()[1][:, 0]
        assert heading[0] < 0 and abs(heading[1]) < 1e-9  # facing world -x
        for _ in range(2):
            _, _, _, truncated, info = env.step(np.zeros(env.action_space.shape, np.float32))
            assert not info["physics_blowup"] and not truncated
            # a settle, not a launch (6-77 m/s before): at 120 Hz a 32-segment body that falls
            # at up to 1.1 m/s rebounds at most ~0.06 m/s; the 8-segment rolling arc's settle
            # reads 0.09 / 0.105 / 0.12 m/s at 480 / 1920 / 3840 Hz (reset seed 1, the
            # instantaneous velocity at the step's end)
            assert u._state.com_velocity[2] < 0.2
    env.close()


def test_rolling_starts_with_its_arc_flat_on_the_ground():
    # the rolling phase is the head's roll: the arc lies on the ground whatever the phase
    env = gym.make("snake_env:SnakeForward-v7", shape="rolling")
    heights = []
    for phase in (0.0, np.pi / 2, np.pi, 4.0):
        env.reset(seed=0, options={"phase": phase, "joint_noise": 0.0})
        pts = env.unwrapped.robot.body_points()
        heights.append(np.ptp(pts[:, 2]))
    assert max(heights) < 1e-6
    env.close()


#: Cases known to miss issue 29's tolerance at the defaults (strict: one that passes fails).
KNOWN_MISSES = {
    # the v7 modes policy (families_tuned seed 0) heads -7.6 deg off 1920 Hz's at 240 Hz
    # (2026-12-24); its speeds and power are within
    "modes/learned": "direction -7.6 deg at 240 Hz",
}


def _convergence_cases():
    from benchmarks.physics.convergence import cases

    return [
        pytest.param(c, marks=pytest.mark.xfail(reason=KNOWN_MISSES[c], strict=True))
        if c in KNOWN_MISSES
        else c
        for c in sorted(cases())
    ]


@pytest.mark.slow
@pytest.mark.convergence
@pytest.mark.parametrize("case", _convergence_cases())
def test_default_physics_is_converged_against_8x_the_rate(case):
    # issue 29's tolerance at the defaults, every case (each family's scripted gait, fastest
    # learned policy and a second gait; the rolling arc at bend 1.75; the helix on the pole)
    # against the committed reference at 8x the family's rate
    from benchmarks.physics.convergence import (
        cases,
        compare,
        load_reference,
        reference_setting,
        run_case,
    )

    ref = load_reference()
    spec = cases()[case]
    assert ref[case]["setting"] == reference_setting(spec)  # 8x the family's default rate
    result = compare(run_case(spec), ref[case], spec.get("metrics"))
    assert result["within"], (case, result["errors"], result["ok"])


@pytest.mark.parametrize("shape", ["bezier", "modes"])
def test_a_frozen_centre_family_moves_from_its_starting_gait(shape):
    # the centre of the box is a straight body: the starting gait is where a search begins
    env = gym.make("snake_env:SnakeForward-v7", shape=shape)
    gait = env.unwrapped.controller.family.starting_gait().astype(np.float32)
    travelled = {}
    for label, action in (("centre", np.zeros_like(gait)), ("gait", gait)):
        env.reset(seed=0)
        speeds = [env.step(action)[4]["forward_velocity"] for _ in range(60)]
        travelled[label] = float(np.mean(speeds[20:]))
    env.close()
    assert abs(travelled["centre"]) < 0.01
    assert travelled["gait"] > 0.1


@pytest.mark.parametrize("shape", ["serpenoid", "rolling"])
def test_speeds_are_the_distance_travelled_per_second(shape):
    # v4: an episode's mean forward velocity is its displacement along the heading over its
    # duration (v3's end-of-step velocity sample read +14 % for rolling)
    env = gym.make("snake_env:SnakeForward-v7", shape=shape)
    snake = env.unwrapped
    env.reset(seed=3)
    robot = snake.robot
    start = robot.com_state()[0]
    action = np.full(env.action_space.shape, 0.5, np.float32)
    infos = [env.step(action)[4] for _ in range(30)]
    moved = robot.com_state()[0] - start
    duration = 30 * snake.dt
    forward = sum(i["forward_velocity"] for i in infos) * snake.dt
    assert forward == pytest.approx(float(moved @ snake.task.heading), abs=1e-9)
    assert abs(forward) > 0.02  # it moved, so the identity is not 0 = 0
    # each step's horizontal speed bounds its forward velocity and adds up to the path length
    assert all(i["horizontal_speed"] >= abs(i["forward_velocity"]) - 1e-12 for i in infos)
    assert sum(i["horizontal_speed"] for i in infos) * snake.dt >= np.hypot(*moved[:2]) - 1e-9
    assert duration == pytest.approx(3.0)
    # the lateral velocity is the rest of the displacement: the episode's net travel
    h = snake.task.heading
    lateral = sum(i["lateral_velocity"] for i in infos) * snake.dt
    assert lateral == pytest.approx(float(moved[1] * h[0] - moved[0] * h[1]), abs=1e-9)
    steps = {k: [i[k] for i in infos] for k in ("forward_velocity", "lateral_velocity")}
    net = episode_metrics(steps, mass=None)
    assert net["net_speed"] == pytest.approx(np.hypot(*moved[:2]) / duration, abs=1e-9)
    env.close()
