"""SnakeSlope: the uphill task, the seeded start heading and the directional friction."""

import gymnasium as gym
import numpy as np
import pytest

from snake_env.tasks import body_axis, body_frame

ID = "snake_env:SnakeSlope-v7"
#: The scripted sidewinding gait (configs/slope_ppo.yaml's init_action: the scripted sweep's
#: gait with turn 0).
SIDEWIND = np.array(
    [-0.99884224, 0.07229721, -0.01288448, -0.83077389, 0.0, -0.82235759], np.float32
)


def _axis_angle(env):
    axis = body_axis(env.unwrapped._state)
    return float(np.arctan2(axis[1], axis[0]))


def test_start_heading_turns_the_body_at_reset_and_random_is_seeded():
    fixed = [gym.make("snake_env:SnakeForward-v7", start_heading=h) for h in (None, 0.7)]
    try:
        angles = []
        for env in fixed:
            env.reset(seed=1)
            angles.append(_axis_angle(env))
        turned = (angles[1] - angles[0] + np.pi) % (2 * np.pi) - np.pi
        assert turned == pytest.approx(0.7, abs=1e-6)
    finally:
        for env in fixed:
            env.close()
    env = gym.make(ID)
    try:
        seen = []
        for seed in (3, 3, 4):
            env.reset(seed=seed)
            seen.append(_axis_angle(env))
        assert seen[0] == seen[1] != seen[2]
    finally:
        env.close()
    for bad in ("north", float("nan"), True):
        with pytest.raises(ValueError, match="start_heading"):
            gym.make("snake_env:SnakeForward-v7", start_heading=bad)


def test_uphill_task_rewards_travel_up_the_slope_and_observes_where_up_is():
    env = gym.make(ID, start_heading=0.0, max_episode_steps=60)
    try:
        obs, _ = env.reset(seed=0)
        base = env.unwrapped
        up = np.array([-1.0, 0.0, 0.0])  # the slope rises towards -x
        np.testing.assert_allclose(base.task.heading, up)
        # the task's observation: uphill in the body-axis frame, ahead of a body started along -x
        frame = body_frame(base._state)
        np.testing.assert_allclose(obs[-3:], frame.T @ up, atol=1e-6)
        assert obs[-3] > 0.5
        x0, ups = base._state.com.copy(), []
        for _ in range(60):
            _, reward, _, _, info = env.step(SIDEWIND)
            ups.append(info["forward_velocity"])
            assert reward == pytest.approx(info["reward_uphill"] + info["reward_energy"])
        travelled = (base._state.com - x0) @ up  # the COM's displacement uphill
        assert np.mean(ups) == pytest.approx(travelled / (60 * base.dt), rel=1e-6)
        # backward_friction 0.3: the scripted sidewinding climbs the 5 deg slope
        assert np.mean(ups) > 0.1
    finally:
        env.close()
    flat = gym.make(ID, terrain="flat", terrain_kwargs={})
    try:
        with pytest.raises(ValueError, match="task 'uphill' needs a terrain that rises") as err:
            flat.reset(seed=0)
        assert "\n" not in str(err.value)
    finally:
        flat.close()
