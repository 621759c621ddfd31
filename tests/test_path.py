"""SnakePath: seeded planar paths, their projection, and the path-following task in the env."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gaits import committed_gait

from snake_env.metrics import rollout
from snake_env.paths import PlanarPath, random_path

ID = "snake_env:SnakePath-v7"
#: The make-train scripted serpenoid as committed (amplitude 0.41 rad, 1.09 waves, 1.23 Hz,
#: turn -0.004 rad), read from its JSON.
GAIT = committed_gait()


def test_random_paths_are_seeded_smooth_and_as_long_as_asked():
    a = random_path(np.random.default_rng(3), np.array([1.0, 2.0]), 0.5, 3.0, 1.0)
    b = random_path(np.random.default_rng(3), np.array([1.0, 2.0]), 0.5, 3.0, 1.0)
    c = random_path(np.random.default_rng(4), np.array([1.0, 2.0]), 0.5, 3.0, 1.0)
    np.testing.assert_array_equal(a.points, b.points)
    assert not np.array_equal(a.points, c.points)
    assert a.length == pytest.approx(3.0)
    np.testing.assert_allclose(a.points[0], [1.0, 2.0])
    seg = np.diff(a.points, axis=0)
    np.testing.assert_allclose(np.linalg.norm(seg, axis=1), np.diff(a.s), rtol=1e-6)
    first = seg[0] / np.linalg.norm(seg[0])
    assert np.arctan2(first[1], first[0]) == pytest.approx(0.5, abs=0.05)
    # no turn tighter than the documented radius of one body length (unit 1 m)
    heading = np.unwrap(np.arctan2(seg[:, 1], seg[:, 0]))
    assert np.max(np.abs(np.diff(heading) / np.diff(a.s)[1:])) <= 1.0 + 1e-6


def test_projection_finds_arc_length_and_distance_within_its_window():
    # an L sampled every 0.1 m: 1 m along x, then 1 m along y
    t = np.linspace(0.0, 1.0, 11)
    pts = np.vstack([np.column_stack([t, 0 * t]), np.column_stack([1 + 0 * t[1:], t[1:]])])
    path = PlanarPath(pts, np.linspace(0.0, 2.0, 21))
    s, d = path.project(np.array([0.4, 0.1]), near=0.0, window=0.5)
    assert (s, d) == pytest.approx((0.4, 0.1))
    s, d = path.project(np.array([1.2, 0.7]), near=1.5, window=0.5)
    assert (s, d) == pytest.approx((1.7, 0.2))
    # the window keeps the projection from jumping to a far stretch of the path
    s, _ = path.project(np.array([1.0, 0.9]), near=0.0, window=0.5)
    assert s <= 1.0 + 1e-9
    np.testing.assert_allclose(path.point_at([-1.0, 1.5, 9.0]), [[0, 0], [1, 0.5], [1, 1]])


def test_reset_starts_the_path_at_the_com_along_the_body_axis():
    env = gym.make(ID)
    try:
        obs, info = env.reset(seed=5)
        task, base = env.unwrapped.task, env.unwrapped
        state = base._state
        assert info == {"is_success": False}
        np.testing.assert_allclose(task.path.points[0], state.com[:2])
        lo, hi = task.path_length
        assert lo * base.body_length <= task.path.length <= hi * base.body_length
        d = task.path.points[1] - task.path.points[0]
        np.testing.assert_allclose(d / np.linalg.norm(d), task.heading[:2], atol=1e-6)
        assert obs.shape == (base.observation_space.shape[0],)
        # the observation's path points are the path's, seen from the head
        pts = obs[-3 * task.lookahead :].reshape(-1, 3)
        world = (state.head_rotation @ pts.T).T + state.head
        ahead = task.path.point_at(task.spacing * base.body_length * np.arange(1, 9))
        np.testing.assert_allclose(world[:, :2], ahead, atol=1e-4)  # float32 observation
    finally:
        env.close()


def test_the_scripted_gait_follows_a_path_that_starts_straight_and_reports_its_metrics():
    env = gym.make(ID, max_episode_steps=60)
    try:
        rec = rollout(env, lambda obs: GAIT, seed=0)
        m = rec["metrics"]
        assert {"lateral_error", "lateral_error_max", "path_progress", "completion_time"} <= set(m)
        assert m["lateral_error_max"] >= m["lateral_error"] >= 0.0
        assert rec["final_info"]["path_progress"] > 0.3  # it goes along the path
        if rec["is_success"]:
            assert m["completion_time"] == pytest.approx(rec["length"] * env.unwrapped.dt)
        else:
            assert np.isnan(m["completion_time"])
    finally:
        env.close()


def _walk_short_path(**kwargs):
    """The gait on a 0.3 body-length path (seed 1) until the episode ends: its last step."""
    env = gym.make(ID, path_length=(0.3, 0.3), success_tolerance=0.05, **kwargs)
    try:
        env.reset(seed=1)
        for _ in range(100):
            _, reward, terminated, truncated, info = env.step(GAIT)
            if terminated or truncated:
                break
        return reward, terminated, info, env.unwrapped.body_length
    finally:
        env.close()


def test_reaching_the_end_pays_the_bonus_and_ends_the_episode():
    reward, terminated, info, _ = _walk_short_path()
    assert terminated and info["is_success"]
    assert info["reward_success"] == 10.0 and reward > 9.0
    assert info["path_progress"] >= 1.0 - 0.05 / 0.3


def test_arriving_outside_the_corridor_ends_the_episode_without_success():
    # the same short path and gait as above, with a corridor narrower than the COM's sway: the
    # snake arrives, the episode ends, and it is not a success (nor paid the bonus)
    _, terminated, info, unit = _walk_short_path(corridor=1e-4)
    assert terminated and not info["is_success"] and not info["in_corridor"]
    assert info["reward_success"] == 0.0
    assert info["path_progress"] >= 1.0 - 0.05 / 0.3
    assert info["max_lateral_error"] > 1e-4 * unit >= 0.0
    assert info["max_lateral_error"] >= info["lateral_error"]
    # end_off_corridor: the same walk ends at the first step out of the corridor, short of the end
    _, terminated, info, _ = _walk_short_path(corridor=1e-4, end_off_corridor=True)
    assert terminated and not info["is_success"] and not info["in_corridor"]
    assert info["path_progress"] < 0.5
    # the v4 and v5 ids keep the old rule: arriving is success (results made on them re-run)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # gymnasium: "the environment is out of date"
        old = gym.make("snake_env:SnakePath-v5")
    assert old.unwrapped.task.corridor == float("inf")
    old.close()


def test_body_frame_observation_sees_the_path_from_the_com_along_the_body_axis():
    """``frame="body"``: the points from the COM, x along the body axis, z up; the same path."""
    env = gym.make(ID, frame="body")
    head = gym.make(ID)
    try:
        obs, _ = env.reset(seed=5)
        head.reset(seed=5)
        task, state = env.unwrapped.task, env.unwrapped._state
        np.testing.assert_array_equal(task.path.points, head.unwrapped.task.path.points)
        pts = obs[-3 * task.lookahead :].reshape(-1, 3).astype(float)
        axis = (state.head - state.com)[:2] / np.linalg.norm((state.head - state.com)[:2])
        left = np.array([-axis[1], axis[0]])
        world = state.com[:2] + pts[:, :1] * axis + pts[:, 1:2] * left
        ahead = task.path.point_at(task.spacing * env.unwrapped.body_length * np.arange(1, 9))
        np.testing.assert_allclose(world, ahead, atol=1e-4)
        np.testing.assert_allclose(pts[:, 2], -state.com[2], atol=1e-6)
        # the path starts along the body axis, so its first points lie ahead, on the x axis
        assert pts[0, 0] > 0 and abs(pts[0, 1]) < 0.02
    finally:
        env.close()
        head.close()


def test_tracking_gate_scales_the_progress_term_by_the_lateral_error():
    """``tracking_scale``: progress pays exp(-(e / (scale * L))^2) of itself, the rest unchanged."""
    plain = gym.make(ID, max_episode_steps=40)
    gated = gym.make(ID, max_episode_steps=40, tracking_scale=0.05)
    try:
        infos: dict[str, list] = {"plain": [], "gated": []}
        for name, env in (("plain", plain), ("gated", gated)):
            rollout(
                env,
                lambda obs: GAIT,
                seed=2,
                on_step=lambda e, i, info, n=name: infos[n].append(dict(info)),
            )
        unit = plain.unwrapped.body_length
        checked = 0
        for x, y in zip(infos["plain"], infos["gated"], strict=True):
            assert y["lateral_error"] == x["lateral_error"]  # the same dynamics
            gate = np.exp(-((x["lateral_error"] / (0.05 * unit)) ** 2))
            assert y["reward_progress"] == pytest.approx(gate * x["reward_progress"], abs=1e-12)
            assert y["reward_lateral"] == x["reward_lateral"]
            checked += gate < 0.99 and abs(x["reward_progress"]) > 1e-3
        assert checked > 0  # the gate did bite on some steps
    finally:
        plain.close()
        gated.close()


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        ({"path_length": (3.0, 2.0)}, "path_length"),
        ({"lookahead": 0}, "lookahead"),
        ({"spacing": -1.0}, "spacing"),
        ({"success_tolerance": float("nan")}, "success_tolerance"),
        ({"corridor": 0.0}, "corridor"),
        ({"corridor": float("nan")}, "corridor"),
        ({"corridor": "wide"}, "corridor"),
        ({"frame": "world"}, "frame"),
        ({"end_off_corridor": "yes"}, "end_off_corridor"),
        ({"tracking_scale": 0.0}, "tracking_scale"),
    ],
)
def test_bad_path_arguments_are_clear_errors(kwargs, fragment):
    with pytest.raises(ValueError, match=fragment):
        gym.make(ID, **kwargs)


def test_snake_evaluate_tables_show_the_path_metrics():
    from agents.episodes import summarize
    from agents.formatting import format_table

    env = gym.make(ID, path_length=(0.3, 0.3), success_tolerance=0.05)
    try:
        records = [rollout(env, lambda obs: GAIT, seed) for seed in (0, 1)]
    finally:
        env.close()
    for r in records:
        r.pop("final_info")
    result = summarize(records, ID, {})
    table = format_table(result, "path")
    rows = {line.split()[0] for line in table.splitlines() if line.strip()}
    assert {"lateral_error", "lateral_error_max", "completion_time", "success_rate"} <= rows
    assert result["success_rate"] == 1.0
    assert result["metrics"]["completion_time"] > 0
