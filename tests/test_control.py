"""Action -> targets: the set-point interpolator and the controllers."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from snake_env.control import SHAPES, JointController, TargetInterpolator, make_controller
from snake_env.robot import SEA_SNAKE


@settings(max_examples=200, deadline=None)
@given(
    n=st.integers(1, 40),
    max_step=st.floats(1e-3, 0.3),
    seed=st.integers(0, 2**31 - 1),
)
def test_closed_form_plan_equals_the_rate_limited_loop(n, max_step, seed):
    rng = np.random.default_rng(seed)
    interp = TargetInterpolator(n, 1.0, max_step)
    start, target = rng.uniform(-1.5, 1.5, 6), rng.uniform(-1.5, 1.5, 6)
    interp.reset(start)
    plan, rates = interp.plan(target)
    path = start + interp.blend[:, None] * (target - start)
    cur, ref = start, []
    for row in path:
        cur = cur + np.clip(row - cur, -max_step, max_step)
        ref.append(cur)
    np.testing.assert_allclose(plan, np.array(ref), atol=1e-12)
    # never faster than the limit, and it ends where the follower ends
    steps = np.diff(np.vstack([start, plan]), axis=0)
    assert np.all(np.abs(steps) <= max_step + 1e-12)
    np.testing.assert_array_equal(interp.current, plan[-1])
    # the feed-forward rate is each substep's mean set-point velocity (substep_dt = 1 here)
    np.testing.assert_allclose(rates, steps, atol=1e-12)


def test_plan_is_smooth_and_reaches_reachable_targets():
    interp = TargetInterpolator(24, 1 / 240, SEA_SNAKE.max_speed)
    interp.reset(np.zeros(2))
    plan, rates = interp.plan(np.array([0.1, -0.1]))  # well within 2.2 rad/s x 0.1 s
    np.testing.assert_allclose(plan[-1], [0.1, -0.1])
    v = np.diff(plan[:, 0])
    assert v[0] < v[len(v) // 2] and v[-1] < v[len(v) // 2]  # smoothstep: slow, fast, slow
    np.testing.assert_allclose(rates[1:, 0], v * 240)  # rad/s
    assert np.abs(rates).max() <= SEA_SNAKE.max_speed + 1e-9


def test_joint_controller_scales_to_limits():
    lo, hi = np.full(4, -1.5), np.full(4, 1.5)
    ctrl = JointController((lo, hi))
    targets, info = ctrl.step(np.array([-1.0, 0.0, 1.0, 3.0]), 0.1)
    np.testing.assert_allclose(targets, [-1.5, 0.0, 1.5, 1.5])
    assert not info["fit_failed"]


@pytest.mark.parametrize("shape", SHAPES)
def test_every_controller_starts_inside_the_limits(shape):
    links = np.zeros(15)
    links[0::2] = SEA_SNAKE.length
    limits = (np.full(14, -SEA_SNAKE.joint_limit), np.full(14, SEA_SNAKE.joint_limit))
    ctrl = make_controller(shape, 8, 8 * SEA_SNAKE.length, links, limits)
    targets = ctrl.reset(0.3)
    assert targets.shape == (14,) and np.all(np.abs(targets) <= SEA_SNAKE.joint_limit)
    rng = np.random.default_rng(0)
    for _ in range(5):
        targets, info = ctrl.step(rng.uniform(-1, 1, ctrl.action_dim), 0.1)
        assert np.all(np.isfinite(targets)) and np.all(np.abs(targets) <= SEA_SNAKE.joint_limit)


def test_unknown_shape_and_stray_kwargs_are_errors():
    links, limits = np.array([0.1, 0, 0.1]), (np.full(2, -1.0), np.full(2, 1.0))
    with pytest.raises(ValueError, match="unknown shape"):
        make_controller("wiggle", 2, 0.2, links, limits)
    with pytest.raises(ValueError, match="no shape_kwargs"):
        make_controller("joint", 2, 0.2, links, limits, {"degree": 3})


def _serpenoid_controller():
    links = np.zeros(15)
    links[0::2] = SEA_SNAKE.length
    lo, hi = np.full(14, -SEA_SNAKE.joint_limit), np.full(14, SEA_SNAKE.joint_limit)
    return make_controller("serpenoid", 8, 8 * SEA_SNAKE.length, links, (lo, hi))


def test_gait_rate_is_the_joints_velocity_along_the_gait():
    ctrl = _serpenoid_controller()
    action = np.array([0.3, -0.2, 0.0, 0.6])
    ctrl.reset(1.0)
    h = 1e-3
    before, _ = ctrl.step(action, h)
    rate = ctrl.target_rate.copy()
    after, _ = ctrl.step(action, h)
    # the mean rate at both ends against the difference of the two fits ``h`` seconds apart
    mean = 0.5 * (rate + ctrl.target_rate)
    np.testing.assert_allclose(mean, (after - before) / h, atol=1e-3 * np.abs(rate).max())
    assert np.abs(rate).max() > 0.5  # a real gait velocity (rad/s), not zero


def test_continuous_set_points_without_rates_are_the_smoothstep():
    rng = np.random.default_rng(3)
    start, target = rng.uniform(-0.2, 0.2, 6), rng.uniform(-0.2, 0.2, 6)
    plans = []
    for mode in ("smoothstep", "continuous"):
        interp = TargetInterpolator(12, 1 / 120, SEA_SNAKE.max_speed, mode)
        interp.reset(start)
        plans.append(interp.plan(target)[0])
    np.testing.assert_allclose(plans[0], plans[1], atol=1e-12)


def test_continuous_set_points_follow_the_gait_without_stopping():
    ctrl = _serpenoid_controller()
    action = np.array([-0.3, -0.2, 0.0, 0.4])  # 0.6 Hz: the gait stays under the speed limit
    interp = TargetInterpolator(12, 1 / 120, SEA_SNAKE.max_speed, "continuous")
    interp.reset(ctrl.reset(0.0), ctrl.target_rate)
    rates = []
    for k in range(10):
        targets, _ = ctrl.step(action, 0.1)
        assert ctrl.target_rate is not None
        assert np.abs(ctrl.target_rate).max() < SEA_SNAKE.max_speed
        plan, rate = interp.plan(targets, ctrl.target_rate)
        if k > 2:  # once caught up from the neutral shape, every knot is reached
            np.testing.assert_allclose(plan[-1], targets, atol=1e-9)
        if k > 2:
            # the set point passes each knot at the gait's joint velocity (a smoothstep passes
            # it at rest): the last substep's mean rate is within a substep of the knot's
            scale = np.abs(ctrl.target_rate).max()
            np.testing.assert_allclose(rate[-1], ctrl.target_rate, atol=0.05 * scale)
        rates.append(rate)
    rate = np.vstack(rates)[36:]
    # and the velocity is continuous across knots (no jump larger than within a step)
    jumps = np.abs(np.diff(rate, axis=0)).max(axis=1)
    assert jumps[11::12].max() <= 1.5 * np.delete(jumps, np.s_[11::12]).max()


def test_gait_rate_is_skipped_when_the_set_points_do_not_use_it():
    links = np.zeros(15)
    links[0::2] = SEA_SNAKE.length
    lim = np.full(14, SEA_SNAKE.joint_limit)
    ctrl = make_controller(
        "serpenoid", 8, 8 * SEA_SNAKE.length, links, (-lim, lim), gait_rate=False
    )
    ctrl.reset(0.0)
    ctrl.step(np.array([0.3, -0.2, 0.0, 0.6]), 0.1)
    assert ctrl.target_rate is None
