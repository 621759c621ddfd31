"""Tests of the batched curves: integration accuracy, derivatives, tails, batch indexing."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from snake_env.curves import BezierCurve, FunctionCurve, IntegratedCurve, as_curve


def constant_rates(w, batch: int = 1):
    w = np.asarray(w, float)

    def omega(s):
        return np.broadcast_to(w, (batch, s.size, 3)).copy()

    return omega


def exact_constant(w, s: np.ndarray) -> np.ndarray:
    """Closed form of the curve with constant body-frame rates ``w`` (a circle or a helix).

    The frame is R(s) = exp(s [w]x), so the tangent R(s) e_x turns about n = w / |w| at rate |w|:
    p(s) = (e_x . n) n s + sin(|w| s) / |w| e_perp + (1 - cos(|w| s)) / |w| (n x e_perp).
    """
    w = np.asarray(w, float)
    mag = np.linalg.norm(w)
    n = w / mag
    e = np.array([1.0, 0.0, 0.0])
    par = e @ n
    perp = e - par * n
    return (
        par * n * s[:, None]
        + (np.sin(mag * s) / mag)[:, None] * perp
        + ((1 - np.cos(mag * s)) / mag)[:, None] * np.cross(n, perp)
    )


def wavy(s):
    out = np.zeros((1, s.size, 3))
    out[0, :, 0] = 3 * np.cos(2 * s)
    out[0, :, 1] = 5 * np.sin(3 * s + 1)
    out[0, :, 2] = 8 * np.cos(5 * s)
    return out


def max_error(curve, exact, length: float) -> float:
    s = np.linspace(0.0, length, 1201)
    return float(np.max(np.abs(curve(s) - exact(s)))) / length


# ----------------------------------------------------------------------------------------------
# IntegratedCurve
# ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("bend", [0.5, 3.0, 10.0, 20.0])
@pytest.mark.parametrize("length", [0.3, 1.0, 5.0])
def test_constant_curvature_is_circle_arc(bend, length):
    k = bend / length
    curve = IntegratedCurve(constant_rates([0, 0, k]), length)
    s = np.linspace(0, length, 1201)
    exact = np.stack([np.sin(k * s) / k, (1 - np.cos(k * s)) / k, 0 * s], axis=1)
    assert np.max(np.abs(curve(s) - exact)) <= 1e-6 * length
    # tangent is the unit heading (cos ks, sin ks, 0), curvature vector k (-sin ks, cos ks, 0)
    tan = curve.derivative(s)
    exact_tan = np.stack([np.cos(k * s), np.sin(k * s), 0 * s], 1)
    np.testing.assert_allclose(tan, exact_tan, atol=2e-5 * (bend / 20.0) ** 4 + 1e-10)
    acc = curve._eval_d2(s[None])[2][0]
    np.testing.assert_allclose(
        acc, k * np.stack([-np.sin(k * s), np.cos(k * s), 0 * s], 1), atol=1e-4 * k
    )
    nodes = np.linspace(0, length, curve.n_steps + 1)
    frames = curve.frame(nodes)[0]
    exact_nodes = np.stack([np.cos(k * nodes), np.sin(k * nodes), 0 * nodes], 1)
    np.testing.assert_allclose(frames[:, :, 0], exact_nodes, atol=1e-12)
    assert curve.arclength and curve.t_span == (0.0, length)


@pytest.mark.parametrize(
    "w",
    [(4.0, 0.0, 19.0), (-6.0, 0.0, 12.0), (10.0, 5.0, 14.0), (0.0, 15.0, 0.0), (8.0, -8.0, 8.0)],
)
def test_constant_rates_with_twist_is_helix(w):
    length = 1.0
    assert np.linalg.norm(w) * length <= 20.0
    curve = IntegratedCurve(constant_rates(w), length)
    err = max_error(curve, lambda s: exact_constant(w, s), length)
    assert err <= 1e-6
    # the frames turn about the fixed axis w: R(s) = exp(s [w]x), and the x axis is the tangent
    s = np.array([0.0, 0.25, 0.5, 1.0])
    frames = curve.frame(s)[0]
    np.testing.assert_allclose(frames[..., 0], curve.derivative(s), atol=1e-6)
    np.testing.assert_allclose(
        frames @ np.swapaxes(frames, -1, -2), np.broadcast_to(np.eye(3), frames.shape), atol=1e-12
    )
    np.testing.assert_allclose(frames[0], np.eye(3), atol=1e-15)


def test_pure_twist_is_straight_line():
    curve = IntegratedCurve(constant_rates([7.0, 0.0, 0.0]), 2.0)
    s = np.linspace(0, 2, 50)
    np.testing.assert_allclose(curve(s), np.stack([s, 0 * s, 0 * s], 1), atol=1e-14)
    # but the frame rolls about x
    frame = curve.frame(np.array([1.0]))[0, 0]
    np.testing.assert_allclose(frame[:, 1], [0, np.cos(7.0), np.sin(7.0)], atol=1e-9)


@pytest.mark.parametrize(
    "case",
    [
        ("circle", lambda s: exact_constant([0, 0, 20.0], s), constant_rates([0, 0, 20.0])),
        ("helix", lambda s: exact_constant([8.0, 4.0, 17.0], s), constant_rates([8.0, 4.0, 17.0])),
    ],
    ids=lambda c: c[0],
)
def test_error_falls_as_n_to_the_minus_4(case):
    _, exact, omega = case
    errs = [max_error(IntegratedCurve(omega, 1.0, n_steps=n), exact, 1.0) for n in (32, 64, 128)]
    for coarse, fine in itertools.pairwise(errs):
        assert 12.0 < coarse / fine < 20.0  # 2^4 = 16


def test_varying_rates_against_fine_integration():
    fine = IntegratedCurve(wavy, 2.0, n_steps=64 * 16)
    s = np.linspace(0, 2.0, 1201)
    ref = fine(s)
    errs = []
    for n in (32, 64, 128):
        errs.append(np.max(np.abs(IntegratedCurve(wavy, 2.0, n_steps=n)(s) - ref)) / 2.0)
    assert errs[1] <= 1e-6  # the default n_steps
    assert 12.0 < errs[0] / errs[1] < 20.0
    assert 12.0 < errs[1] / errs[2] < 20.0


def test_default_accuracy_is_the_documented_one():
    curve = IntegratedCurve(wavy, 2.0)
    assert curve.n_steps == 64


def test_integrated_derivative_matches_finite_differences():
    curve = IntegratedCurve(wavy, 2.0)
    s = np.linspace(0.01, 1.99, 97)
    h = 1e-6
    fd = (curve(s + h) - curve(s - h)) / (2 * h)
    np.testing.assert_allclose(curve.derivative(s), fd, atol=1e-6)
    # unit speed up to the interpolation error
    np.testing.assert_allclose(np.linalg.norm(curve.derivative(s), axis=1), 1.0, atol=3e-5)
    # second derivative too
    h2 = 1e-5
    fd2 = (curve(s + h2) - 2 * curve(s) + curve(s - h2)) / h2**2
    np.testing.assert_allclose(curve._eval_d2(s[None])[2][0], fd2, atol=1e-3)
    # exact unit speed at the grid nodes
    nodes = np.linspace(0, 2.0, curve.n_steps + 1)
    np.testing.assert_allclose(np.linalg.norm(curve.derivative(nodes), axis=1), 1.0, atol=1e-13)


def test_integrated_outside_span_continues_along_end_tangents():
    curve = IntegratedCurve(wavy, 2.0)
    end = curve(np.array([2.0]))[0]
    tan = curve.derivative(np.array([2.0]))[0]
    np.testing.assert_allclose(curve(np.array([2.5]))[0], end + 0.5 * tan, atol=1e-14)
    np.testing.assert_allclose(curve.derivative(np.array([2.5]))[0], tan, atol=1e-14)
    np.testing.assert_allclose(curve(np.array([-0.5]))[0], [-0.5, 0, 0], atol=1e-14)
    # continuous at the ends
    np.testing.assert_allclose(curve(np.array([2.0 + 1e-9]))[0], end, atol=1e-8)


def test_integrated_batch_and_indexing():
    k = np.array([1.0, -2.0, 5.0])

    def omega(s):
        out = np.zeros((3, s.size, 3))
        out[:, :, 2] = k[:, None] * np.cos(s)[None, :]
        out[:, :, 1] = 0.5 * k[:, None]
        return out

    curve = IntegratedCurve(omega, 1.5, batch_size=3)
    assert len(curve) == 3 and curve.batch_size == 3
    t = np.stack([np.linspace(0, 1.5, 7)] * 3)
    both = curve(t)
    assert both.shape == (3, 7, 3)
    for b in range(3):
        one = curve[b]
        assert one.batch_size == 1
        np.testing.assert_array_equal(one(t[b]), both[b])
        np.testing.assert_array_equal(one.derivative(t[b]), curve.derivative(t)[b])
        single = IntegratedCurve(lambda s, b=b: omega(s)[b : b + 1], 1.5)
        np.testing.assert_allclose(single(t[b]), both[b], atol=1e-14)
    np.testing.assert_array_equal(curve[-1](t[2]), both[2])
    with pytest.raises(IndexError):
        curve[3]
    with pytest.raises(ValueError, match=r"\(B, m\)"):
        curve(np.linspace(0, 1, 5))
    with pytest.raises(ValueError):
        curve(np.zeros((2, 5)))


def test_integrated_bad_arguments():
    with pytest.raises(ValueError, match="length"):
        IntegratedCurve(constant_rates([0, 0, 1.0]), 0.0)
    with pytest.raises(ValueError, match="n_steps"):
        IntegratedCurve(constant_rates([0, 0, 1.0]), 1.0, n_steps=1)
    with pytest.raises(ValueError, match="omega must return"):
        IntegratedCurve(constant_rates([0, 0, 1.0], batch=2), 1.0)
    with pytest.raises(ValueError, match="finite"):
        IntegratedCurve(constant_rates([0, 0, np.nan]), 1.0)


@settings(max_examples=30, deadline=None)
@given(
    kz=st.floats(-15, 15),
    ky=st.floats(-15, 15),
    kx=st.floats(-15, 15),
    length=st.floats(0.1, 3.0),
)
def test_planar_and_general_paths_agree(kz, ky, kx, length):
    # the curve does not depend on how the rates are given: a tiny out-of-plane rate gives a
    # nearly planar curve, and the planar one (if any fast path exists) agrees with it
    def omega_planar(s):
        out = np.zeros((1, s.size, 3))
        out[0, :, 2] = kz * np.cos(3 * s / length) + ky / length
        return out

    def omega_nearly(s):
        out = omega_planar(s)
        out[0, :, 0] = 1e-12 * kx
        return out

    a = IntegratedCurve(omega_planar, length)
    b = IntegratedCurve(omega_nearly, length)
    s = np.linspace(0, length, 301)
    np.testing.assert_allclose(a(s), b(s), atol=1e-10 * length)
    np.testing.assert_allclose(a.derivative(s), b.derivative(s), atol=1e-10)
    np.testing.assert_allclose(a.frame(s), b.frame(s), atol=1e-10)
    assert np.all(a(s)[:, 2] == 0.0)


# ----------------------------------------------------------------------------------------------
# BezierCurve
# ----------------------------------------------------------------------------------------------
@settings(max_examples=40, deadline=None)
@given(
    degree=st.integers(1, 8),
    seed=st.integers(0, 2**32 - 1),
    batch=st.integers(1, 4),
    extend=st.sampled_from([0.0, 0.7, 3.0]),
)
def test_bezier_derivative_matches_finite_differences(degree, seed, batch, extend):
    rng = np.random.default_rng(seed)
    cp = rng.uniform(-3, 3, (batch, degree + 1, 3))
    curve = BezierCurve(cp, extend=extend)
    t_b = curve.t_span[1]
    t = np.stack([np.sort(rng.uniform(1e-3, t_b - 1e-3, 40))] * batch)
    h = 1e-6
    fd = (curve(t + h) - curve(t - h)) / (2 * h)
    scale = np.max(np.abs(cp)) * degree
    # the tail joins with C1 continuity, so central differences across t = 1 are fine too
    np.testing.assert_allclose(curve.derivative(t), fd, atol=1e-6 * scale)


@pytest.mark.parametrize("degree", [1, 2, 3, 6, 9])
def test_bezier_matches_bernstein_form(degree):
    from math import comb

    rng = np.random.default_rng(degree)
    cp = rng.normal(size=(degree + 1, 3))
    t = np.linspace(0, 1, 33)
    bern = np.stack([comb(degree, k) * t**k * (1 - t) ** (degree - k) for k in range(degree + 1)])
    np.testing.assert_allclose(BezierCurve(cp)(t), bern.T @ cp, atol=1e-12)
    np.testing.assert_allclose(BezierCurve(cp)(np.array([0.0, 1.0])), cp[[0, -1]], atol=1e-13)


def test_bezier_extension_tail():
    cp = np.array([[0, 0, 0], [1, 2, 0], [3, 1, 1], [4, 0, 2]], float)
    extend = 2.5
    curve = BezierCurve(cp, extend=extend)
    end_tan = 3 * (cp[-1] - cp[-2])
    t_b = curve.t_span[1]
    assert t_b == pytest.approx(1 + extend / np.linalg.norm(end_tan))
    end = curve(np.array([t_b]))[0]
    assert np.linalg.norm(end - cp[-1]) == pytest.approx(extend)
    # the tail is straight along the end tangent and has the end tangent as derivative
    t = np.linspace(1.0, t_b, 9)
    np.testing.assert_allclose(curve(t), cp[-1] + (t - 1)[:, None] * end_tan, atol=1e-12)
    np.testing.assert_allclose(curve.derivative(t), np.broadcast_to(end_tan, (9, 3)), atol=1e-12)
    # the curve before t = 1 is unchanged
    plain = BezierCurve(cp)
    s = np.linspace(0, 1, 11)
    np.testing.assert_allclose(curve(s), plain(s), atol=1e-15)
    assert plain.t_span == (0.0, 1.0)


def test_bezier_batch_tail_uses_longest():
    a = np.array([[0, 0, 0], [1, 0, 0]], float)  # end speed 1
    b = np.array([[0, 0, 0], [4, 0, 0]], float)  # end speed 4
    curve = BezierCurve(np.stack([a, b]), extend=2.0)
    assert curve.t_span == (0.0, 3.0)
    ends = curve(np.array([[3.0], [3.0]]))[:, 0]
    np.testing.assert_allclose(ends, [[3.0, 0, 0], [12.0, 0, 0]])
    assert curve[1].t_span == (0.0, 1.5)  # alone, the curve gets its own tail
    np.testing.assert_allclose(curve[1](np.array([1.5]))[0], [6.0, 0, 0])


def test_bezier_batch_indexing_and_shapes():
    rng = np.random.default_rng(1)
    cp = rng.normal(size=(5, 4, 3))
    curve = BezierCurve(cp, extend=1.0)
    assert len(curve) == 5 and curve.degree == 3
    t = np.tile(np.linspace(0, 1.2, 6), (5, 1))
    out = curve(t)
    assert out.shape == (5, 6, 3) and curve.derivative(t).shape == (5, 6, 3)
    for b in range(5):
        np.testing.assert_array_equal(curve[b].control_points[0], cp[b])
        np.testing.assert_allclose(curve[b](t[b]), out[b], atol=1e-14)
    with pytest.raises(IndexError):
        curve[-6]
    single = BezierCurve(cp[0])
    assert single(np.linspace(0, 1, 4)).shape == (4, 3)


def test_bezier_bad_arguments():
    with pytest.raises(ValueError, match="control points"):
        BezierCurve(np.zeros((1, 3)))
    with pytest.raises(ValueError, match="control points"):
        BezierCurve(np.zeros((3, 2)))
    with pytest.raises(ValueError, match="finite"):
        BezierCurve(np.array([[0, 0, 0], [np.inf, 0, 0]]))
    with pytest.raises(ValueError, match="extend"):
        BezierCurve(np.array([[0, 0, 0], [1.0, 0, 0]]), extend=-1.0)
    with pytest.raises(ValueError, match="end tangent"):
        BezierCurve(np.array([[0, 0, 0], [1.0, 0, 0], [1.0, 0, 0]]), extend=1.0)


# ----------------------------------------------------------------------------------------------
# FunctionCurve and as_curve
# ----------------------------------------------------------------------------------------------
def test_function_curve_and_as_curve():
    def fn(t):
        return np.stack([np.cos(t), np.sin(t), t], axis=1)

    curve = as_curve(fn, (0.0, 2.0))
    assert isinstance(curve, FunctionCurve) and curve.t_span == (0.0, 2.0)
    t = np.linspace(0.1, 1.9, 7)
    np.testing.assert_allclose(curve(t), fn(t))
    exact = np.stack([-np.sin(t), np.cos(t), np.ones_like(t)], axis=1)
    np.testing.assert_allclose(curve.derivative(t), exact, atol=1e-7)
    assert curve[0] is curve
    assert as_curve(fn).t_span == (0.0, 1.0)
    bez = BezierCurve(np.eye(3))
    assert as_curve(bez) is bez
    assert as_curve(bez, (0.0, 1.0)) is bez
    wrapped = as_curve(bez, (0.2, 0.8))
    assert wrapped.t_span == (0.2, 0.8)
    np.testing.assert_allclose(wrapped.derivative(t / 2), bez.derivative(t / 2))
    with pytest.raises(TypeError):
        as_curve(3.0)
    with pytest.raises(ValueError, match="increasing"):
        FunctionCurve(fn, (1.0, 1.0))
    with pytest.raises(ValueError, match=r"\(m, 3\)"):
        FunctionCurve(lambda t: t, (0.0, 1.0))(np.zeros(3))


@settings(max_examples=20, deadline=None)
@given(degree=st.integers(2, 7), seed=st.integers(0, 2**32 - 1))
def test_bezier_second_derivative(degree, seed):
    rng = np.random.default_rng(seed)
    curve = BezierCurve(rng.uniform(-2, 2, (degree + 1, 3)), extend=1.0)
    t = np.sort(rng.uniform(0.01, 0.99, 25))
    h = 1e-4
    fd = (curve(t + h) - 2 * curve(t) + curve(t - h)) / h**2
    np.testing.assert_allclose(curve._eval_d2(t[None])[2][0], fd, atol=1e-4 * 4**degree)
    # straight tail: no curvature past t = 1, and none before t = 0 either side of the clamp
    tail = np.array([[1.2, 1.5]])
    np.testing.assert_array_equal(curve._eval_d2(tail)[2], 0.0)


@pytest.mark.parametrize("scale", [0.0, 1e-6, 3e-5, 0.3, 2.0])
def test_rodrigues_matches_scipy_rotation_including_the_small_angle_series(scale):
    from scipy.spatial.transform import Rotation

    from snake_env._kernels import _rodrigues

    rng = np.random.default_rng(7)
    for w in scale * rng.standard_normal((20, 3)):
        out = np.empty((3, 3))
        _rodrigues(w[0], w[1], w[2], out)
        np.testing.assert_allclose(out, Rotation.from_rotvec(w).as_matrix(), atol=1e-15)


def test_integrated_concatenate_and_subset():
    k = np.array([1.0, -2.0])

    def omega(s):
        out = np.zeros((2, s.size, 3))
        out[:, :, 2] = k[:, None]
        return out

    planar = IntegratedCurve(omega, 1.0, batch_size=2)
    helix = IntegratedCurve(constant_rates([1.0, 0.5, 2.0]), 1.0)
    assert planar.planar and not helix.planar
    both = IntegratedCurve.concatenate([planar, helix])
    assert both.batch_size == 3 and not both.planar
    t = np.tile(np.linspace(0, 1, 7), (3, 1))
    pts = both(t)
    np.testing.assert_array_equal(pts[:2], planar(t[:2]))
    np.testing.assert_array_equal(pts[2], helix(t[2]))
    np.testing.assert_allclose(both.frame(np.array([0.5]))[:2], planar.frame(np.array([0.5])))
    with pytest.raises(ValueError, match="same length"):
        IntegratedCurve.concatenate([planar, IntegratedCurve(omega, 2.0, batch_size=2)])
