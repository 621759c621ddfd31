"""The steering law and the env's ``residual`` actions on it (``snake_env.steering``)."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import snake_env  # noqa: F401
from snake_env.steering import ResidualSteering, bearing, steered, turning_distance

GAIT = [1.0, -0.0666667, 0.0, 0.2666667]  # the slope's serpenoid (configs/slope_ppo_residual)
SLOPE = "snake_env:SnakeSlope-v7"
SERPENOID = {"shape": "serpenoid", "shape_kwargs": {}}


def test_bearing_is_counter_clockwise_from_the_axis_and_ignores_height():
    origin = np.array([1.0, 2.0, 0.3])
    axis = np.array([0.0, 1.0, 0.0])
    assert bearing(axis, origin, origin + np.array([0.0, 5.0, 9.0])) == pytest.approx(0.0)
    assert bearing(axis, origin, origin + np.array([-1.0, 0.0, 0.0])) == pytest.approx(math.pi / 2)
    assert bearing(axis, origin, origin + np.array([1.0, 1.0, 0.0])) == pytest.approx(-math.pi / 4)
    assert abs(bearing(axis, origin, origin + np.array([0.0, -1.0, 0.0]))) == pytest.approx(math.pi)


def test_turning_distance_is_an_arc_then_the_tangent_on_the_shorter_side():
    origin, axis, r = np.array([1.0, 2.0, 0.4]), np.array([0.0, 1.0, 0.0]), 0.5
    at = lambda ahead, left: origin + np.array([-left, ahead, 7.0])  # noqa: E731 (x left of +y)
    assert turning_distance(axis, origin, at(3.0, 0.0), r) == pytest.approx(3.0)
    assert turning_distance(axis, origin, at(r, r), r) == pytest.approx(math.pi * r / 2)
    assert turning_distance(axis, origin, at(0.0, 2 * r), r) == pytest.approx(math.pi * r)
    assert turning_distance(axis, origin, at(0.0, -2 * r), r) == pytest.approx(math.pi * r)
    # abeam, outside the circle: a quarter turn, then the tangent's sqrt(d^2 - r^2) from the
    # circle's centre (0, r) to the target, with the arc to its tangent point
    d = np.hypot(1.0, 2.0 - r)
    arc = math.atan2(2.0 - r, 1.0) - math.acos(r / d) + math.pi / 2
    expected = r * arc + math.sqrt(d**2 - r**2)
    assert turning_distance(axis, origin, at(1.0, 2.0), r) == pytest.approx(expected)
    # inside the left circle: round the right one, longer than any straight line to it
    inside = turning_distance(axis, origin, at(0.1, 0.3), r)
    assert inside > math.pi * r
    # behind: longer than the straight line, and the same either side of the axis
    assert turning_distance(axis, origin, at(-1.0, 0.0), r) > 1.0 + r
    assert turning_distance(axis, origin, at(-1.0, 0.2), r) == pytest.approx(
        turning_distance(axis, origin, at(-1.0, -0.2), r)
    )
    assert turning_distance(axis, origin, at(3.0, 4.0), 0.0) == pytest.approx(5.0)


def test_turning_distance_with_reach_ends_within_reach_of_the_target():
    origin, axis, r, reach = np.zeros(3), np.array([1.0, 0.0, 0.0]), 0.5, 0.15
    at = lambda ahead, left: np.array([ahead, left, 0.0])  # noqa: E731
    # straight ahead and abeam outside the circle: the straight part is reach shorter
    assert turning_distance(axis, origin, at(3.0, 0.0), r, reach) == pytest.approx(3.0 - reach)
    far = at(1.0, 2.0)
    assert turning_distance(axis, origin, far, r, reach) == pytest.approx(
        turning_distance(axis, origin, far, r) - reach
    )
    # on the circle, a quarter turn ahead: reached on the arc, not after it
    assert turning_distance(axis, origin, at(r, r), r, reach) == pytest.approx(math.pi * r / 2)
    # 0.1 m inside the left circle at a quarter turn: without reach it is round the right
    # circle, with reach on the left arc at its nearest point (a quarter turn)
    near = at(r - 0.1, r)
    assert turning_distance(axis, origin, near, r) > math.pi * r
    assert turning_distance(axis, origin, near, r, reach) == pytest.approx(math.pi * r / 2)
    # deeper inside than reach: still round the other circle
    deep = at(0.1, r)
    assert turning_distance(axis, origin, deep, r, reach) > math.pi * r
    # already within reach, and the straight-line case
    assert turning_distance(axis, origin, at(0.1, 0.05), r, reach) == 0.0
    assert turning_distance(axis, origin, at(3.0, 4.0), 0.0, reach) == pytest.approx(5.0 - reach)
    # reach 0 is the path to the point itself
    for target in (far, near, deep, at(-1.0, 0.2)):
        assert turning_distance(axis, origin, target, r, 0.0) == turning_distance(
            axis, origin, target, r
        )


def test_the_goal_tasks_turn_reach_shortens_the_progress_path_by_the_success_radius():
    kw = {"frame": "body", "turn_radius": 0.6}
    env = gym.make("snake_env:SnakeGoal-v7", turn_reach=True, **kw).unwrapped
    ref = gym.make("snake_env:SnakeGoal-v7", **kw).unwrapped
    env.reset(seed=10001), ref.reset(seed=10001)  # a goal ahead: the tangent is reach shorter
    assert env.task.progress_distance(env._state) == pytest.approx(
        ref.task.progress_distance(ref._state) - env.task.success_radius
    )
    with pytest.raises(ValueError, match="turn_reach needs turn_radius"):
        gym.make("snake_env:SnakeGoal-v7", turn_reach=True)
    with pytest.raises(ValueError, match="turn_reach must be True or False"):
        gym.make("snake_env:SnakeGoal-v7", turn_radius=0.6, turn_reach="yes")
    env.close(), ref.close()


def test_steered_turns_against_the_bearing_and_clips():
    gait = np.array([0.5, 0.1, 0.2, -0.3])
    out = steered(gait, 2, 2.0, 0.25)
    assert out.tolist() == pytest.approx([0.5, 0.1, -0.3, -0.3])
    assert steered(gait, 2, 2.0, -3.0)[2] == 1.0
    assert gait[2] == 0.2  # the gait itself is left alone


def test_residual_adds_the_scaled_action_and_clips():
    law = ResidualSteering.from_kwarg(
        {"gait": GAIT, "gain": 1.0, "scale": 0.5}, ["amplitude", "waves", "turn", "frequency"]
    )
    out = law.apply(np.array([1.0, 0.5, 0.0, -1.0]), 0.1)
    assert out.tolist() == pytest.approx([1.0, -0.0666667 + 0.25, -0.1, 0.2666667 - 0.5])


def test_a_zero_residual_is_the_scripted_yardstick():
    # the slope's scripted climb (benchmarks/gaits/slope_climb.py) and the env running it
    from benchmarks.gaits.path_steering import bearing_policy, task_target

    residual = gym.make(SLOPE, **SERPENOID, residual={"gait": GAIT, "gain": 1.0})
    plain = gym.make(SLOPE, **SERPENOID)
    try:
        policy = bearing_policy(plain, np.array(GAIT), 1.0, task_target)
        obs, _ = plain.reset(seed=10003)
        residual.reset(seed=10003)
        for _ in range(8):
            expected = policy(obs)
            obs, r_plain, *_, info_plain = plain.step(expected)
            _, r_res, *_, info_res = residual.step(np.zeros(4, np.float32))
            np.testing.assert_allclose(info_res["applied_action"], expected, atol=1e-7)
            assert r_res == pytest.approx(r_plain, abs=1e-6)
        assert info_res["forward_velocity"] == pytest.approx(
            info_plain["forward_velocity"], abs=1e-6
        )
        assert "applied_action" not in info_plain
    finally:
        residual.close()
        plain.close()


@pytest.mark.parametrize("env_id", ["snake_env:SnakeGoal-v7", "snake_env:SnakePath-v7"])
def test_goal_and_path_steer_at_their_own_targets(env_id):
    env = gym.make(env_id)
    try:
        env.reset(seed=10001)
        base = env.unwrapped
        target = base.task.steering_target(base._state)
        if env_id.endswith("Goal-v7"):
            assert target.tolist() == pytest.approx(base.task.goal[:2].tolist())
        else:  # on the path, 0.75 body lengths beyond the COM's projection
            s = base.task._progress + 0.75 * base.body_length
            assert target.tolist() == pytest.approx(base.task.path.point_at(s).tolist())
    finally:
        env.close()


def test_the_residual_env_passes_the_checkers():
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    env = gym.make(SLOPE, **SERPENOID, residual={"gait": GAIT})
    try:
        check_env(env.unwrapped, skip_render_check=True)
        sb3_check_env(env.unwrapped)
    finally:
        env.close()


@pytest.mark.parametrize(
    ("residual", "message"),
    [
        ([1, 2], "residual must be a mapping"),
        ({"gain": 1.0}, "'gait' (the normalized action steered) is required"),
        ({"gait": [0.0, 0.0]}, "gait needs 4 values (amplitude, waves, turn, frequency)"),
        ({"gait": [0.0, 0.0, 2.0, 0.0]}, "gait values must be in [-1, 1]"),
        ({"gait": ["a", 0, 0, 0]}, "gait must be numbers"),
        ({"gait": GAIT, "scale": 0}, "scale must be a number in (0, 2]"),
        ({"gait": GAIT, "gain": float("nan")}, "gain must be a finite number"),
        ({"gait": GAIT, "turn": 1}, "unknown key(s) ['turn']"),
    ],
)
def test_bad_residuals_are_one_line_errors(residual, message):
    with pytest.raises(ValueError) as err:
        gym.make(SLOPE, **SERPENOID, residual=residual)
    text = str(err.value)
    assert message in text and "\n" not in text


def test_a_family_without_a_turn_cannot_be_steered():
    with pytest.raises(ValueError, match="needs a family with a steering parameter"):
        gym.make("snake_env:SnakeForward-v7", shape="rolling", residual={"gait": [0.0, 0.0]})


def test_each_family_names_its_steering_parameter():
    from snake_env.shapes import make_family

    expected = {"serpenoid": "turn", "modes": "yaw0", "rolling": None, "bezier": None}
    for name, steering in expected.items():
        assert make_family(name, 8, 1.0).steering == steering
    assert make_family("sidewinding", 8, 1.0).steering is None
    assert make_family("sidewinding", 8, 1.0, turn=True).steering == "turn"


def test_modes_steer_with_their_constant_yaw_mode():
    # a positive yaw0 turns clockwise like the serpenoid's turn: the law steers toward the goal
    gait = [0.0, 0.0, 0.8, 0.0, 0.0, 0.5]
    env = gym.make("snake_env:SnakeGoal-v7", shape="modes", residual={"gait": gait, "gain": 2.0})
    try:
        env.reset(seed=10003)
        base = env.unwrapped
        state = base._state
        from snake_env.tasks import body_axis

        angle = bearing(body_axis(state), state.com, base.task.goal)
        info = env.step(np.zeros(6, np.float32))[4]
        assert info["applied_action"][0] == pytest.approx(float(np.clip(-2.0 * angle, -1, 1)))
        assert info["applied_action"][1:].tolist() == pytest.approx(gait[1:])
    finally:
        env.close()
