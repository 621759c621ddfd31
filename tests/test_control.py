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
