"""One definition of every metric and one episode runner (snake_env.metrics)."""

import math

import gymnasium as gym
import numpy as np
import pytest

import snake_env  # noqa: F401  (registers the ids)
from snake_env.metrics import (
    GRAVITY,
    cost_of_transport,
    episode_metrics,
    net_travel,
    ratio,
    rollout,
    slip_ratio,
)


def test_ratio_convention_standing_still_is_infinite():
    assert ratio(3.0, 2.0) == 1.5
    assert ratio(1.0, 0.0) == math.inf
    assert ratio(0.0, 0.0) == 0.0
    assert cost_of_transport(3.0, 2.0, -0.25) == pytest.approx(3.0 / (2.0 * GRAVITY * 0.25))
    assert cost_of_transport(3.0, 2.0, 0.0) == math.inf
    assert slip_ratio(0.3, -0.6) == pytest.approx(0.5)
    assert slip_ratio(0.1, 0.0) == math.inf


def test_net_travel_speed_and_signed_angle_from_the_heading():
    ahead = net_travel([3.0, 4.0], 2.0, [1.0, 0.0])
    assert ahead["net_speed"] == pytest.approx(2.5)
    assert ahead["travel_angle_deg"] == pytest.approx(math.degrees(math.atan2(4.0, 3.0)))
    # the heading's length does not matter; clockwise of it is negative
    right = net_travel([3.0, 4.0, 9.0], 2.0, [0.0, 5.0])
    assert right["net_speed"] == pytest.approx(2.5)  # z is ignored: horizontal travel
    assert right["travel_angle_deg"] == pytest.approx(-math.degrees(math.atan2(3.0, 4.0)))
    assert net_travel([-1.0, 0.0], 1.0, [1.0, 0.0])["travel_angle_deg"] == pytest.approx(180.0)
    assert net_travel([0.0, 0.0], 1.0, [1.0, 0.0]) == {"net_speed": 0.0, "travel_angle_deg": 0.0}
    assert net_travel([0.1, 0.0], 0.0, [1.0, 0.0])["net_speed"] == math.inf


def test_episode_slip_and_cost_of_transport_are_ratios_of_episode_means():
    # a wave that nearly stopped for one step makes the per-step slip mean huge
    steps = {
        "slip_ratio": [0.5, 500.0],
        "horizontal_speed": [0.3, 0.3],
        "wave_speed": [0.6, 0.6],
        "power": [2.0, 4.0],
        "forward_velocity": [-0.25, -0.25],
        "cost_of_transport": [1.0, 197.0],
        "fit_failed": [0.0, 1.0],
        "distance_to_goal": [float("nan"), 0.4],
    }
    m = episode_metrics(steps, mass=2.0)
    assert m["slip_ratio"] == pytest.approx(0.5)
    assert m["cost_of_transport"] == pytest.approx(3.0 / (2.0 * GRAVITY * 0.25))
    assert m["fit_failed"] == 0.5  # booleans are fractions of steps
    assert m["distance_to_goal"] == 0.4  # NaN steps are ignored
    still = episode_metrics({"power": [1.0], "forward_velocity": [0.0]}, mass=2.0)
    assert still["cost_of_transport"] == math.inf


def test_episode_net_travel_comes_from_the_mean_forward_and_lateral_velocities():
    # 2 steps: 0.3 m/s ahead then 0.4 m/s to the left -> displacement (0.3, 0.4) dt over 2 dt
    steps = {"forward_velocity": [0.3, 0.0], "lateral_velocity": [0.0, 0.4]}
    m = episode_metrics(steps, mass=None, body_length=0.5)
    assert m["net_speed"] == pytest.approx(0.25)
    assert m["net_body_lengths_per_s"] == pytest.approx(0.5)
    assert m["travel_angle_deg"] == pytest.approx(math.degrees(math.atan2(0.4, 0.3)))
    right = episode_metrics({"forward_velocity": [0.0], "lateral_velocity": [-1.0]}, mass=None)
    assert right["travel_angle_deg"] == pytest.approx(-90.0)
    assert "net_body_lengths_per_s" not in right  # no body length given
    assert "net_speed" not in episode_metrics({"forward_velocity": [1.0]}, mass=None)


def test_rollout_is_the_step_means_of_info_and_calls_its_hooks():
    env = gym.make("snake_env:SnakeForward-v7", n_segments=4, max_episode_steps=12)
    action = np.full(env.action_space.shape, 0.3, dtype=np.float32)
    seen = []
    rec = rollout(
        env,
        lambda _obs: action,
        5,
        on_reset=lambda e: seen.append("reset"),
        on_step=lambda e, i, info: seen.append(i),
    )
    assert seen == ["reset", *range(12)]
    env.reset(seed=5)
    infos, total = [], 0.0
    for _ in range(12):
        _, reward, _, _, info = env.step(action)
        infos.append(info)
        total += reward
    assert rec["length"] == 12 and rec["return"] == pytest.approx(total)
    fwd = np.mean([i["forward_velocity"] for i in infos])
    assert rec["metrics"]["forward_velocity"] == pytest.approx(fwd)
    assert rec["metrics"]["limit_clipped"] == pytest.approx(
        np.mean([i["limit_clipped"] for i in infos])
    )
    power = np.mean([i["power"] for i in infos])
    mass = env.unwrapped.robot.mass
    assert rec["metrics"]["cost_of_transport"] == pytest.approx(power / (mass * GRAVITY * abs(fwd)))
    # the env's per-step value is the same definition
    last = infos[-1]
    assert last["cost_of_transport"] == pytest.approx(
        cost_of_transport(last["power"], mass, last["forward_velocity"])
    )
    assert rec["is_success"] is None  # the forward task reports no success


def test_a_summary_of_standing_episodes_has_no_spread_for_an_infinite_cost(recwarn):
    """A snake that does not move has cost of transport inf; its spread over episodes is NaN
    (undefined), said without numpy's inf - inf RuntimeWarning; finite metrics keep theirs."""
    from agents.episodes import summarize

    def record(seed: int, cot: float) -> dict:
        metrics = {"forward_velocity": 0.1 * seed, "cost_of_transport": cot}
        return {"seed": seed, "return": 1.0, "length": 5, "is_success": None, "metrics": metrics}

    out = summarize([record(1, math.inf), record(2, 2.0)], "snake_env:SnakeForward-v7", {})
    assert out["metrics"]["cost_of_transport"] == math.inf
    assert math.isnan(out["metrics_std"]["cost_of_transport"])
    assert out["metrics_std"]["forward_velocity"] == pytest.approx(0.05)
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]
