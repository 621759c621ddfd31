"""Tests of the Andersson (2008) discretization: the paper's example, fast vs bisection, FK."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from snake_env.curves import BezierCurve, FunctionCurve, IntegratedCurve
from snake_env.discretization import (
    BatchFit,
    CurveTooShortError,
    Fit,
    discretize,
    discretize_batch,
    forward_kinematics,
    rotation,
)
from snake_env.shapes import FAMILIES, make_family

PAPER_CP = np.array(
    [(4, 4, 0), (4, -4, 0), (-4, -4, 0), (-4, 4, 0), (0, 0, 4), (4, -4, 6), (4, 4, 8)], float
)

PROPERTY = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def links(n_joints: int, odd: float) -> np.ndarray:
    """L_1..L_{N-1} with odd links ``odd`` and even links 0."""
    out = np.zeros(n_joints - 1)
    out[0::2] = odd
    return out


def distinct(a: np.ndarray) -> np.ndarray:
    """The M + 1 distinct entries of a per-joint array (joints 2m and 2m + 1 coincide)."""
    return np.concatenate([a[:1], a[1::2]])


def fk_error(fit: Fit, lengths: np.ndarray) -> float:
    pts = forward_kinematics(fit.base_angles, fit.joint_angles, lengths, fit.points[0])
    return float(np.max(np.abs(pts - fit.points)))


def link_error(fit: Fit, lengths: np.ndarray) -> float:
    return float(np.max(np.abs(np.linalg.norm(np.diff(fit.points, axis=0), axis=1) - lengths)))


def wrap(a) -> np.ndarray:
    """Angles wrapped into [-pi, pi)."""
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def assert_same_fit(a: Fit, b: Fit, span: float, angle_tol: float = 1e-6) -> None:
    """Same joints (to 1e-10 of the span) and the same angles modulo 2 pi.

    A pitch of exactly +-pi (a turn of more than 90 degrees in the plane of the previous block)
    can come out as either sign: the two are the same rotation.
    """
    np.testing.assert_allclose(a.t, b.t, rtol=0, atol=1e-10 * span)
    np.testing.assert_allclose(a.points, b.points, rtol=0, atol=1e-8)
    da = wrap(np.subtract(a.base_angles, b.base_angles))
    np.testing.assert_allclose(da, 0.0, rtol=0, atol=angle_tol)
    np.testing.assert_allclose(wrap(a.joint_angles - b.joint_angles), 0.0, rtol=0, atol=angle_tol)


def head_z(base_angles) -> np.ndarray:
    """World coordinates of the head frame's z axis (theta_1 = 0)."""
    tz, ty, tx = base_angles
    rot = rotation("z", tz) @ rotation("y", ty) @ rotation("x", tx)
    return rot[:, 2]


class FamilyDraw(NamedTuple):
    fam: object
    curve: object
    lengths: np.ndarray
    u: np.ndarray
    phase: float


def family_curve(data, name: str) -> FamilyDraw:
    """Draw a family, a snake for it and a curve from it."""
    n_seg = data.draw(st.integers(3, 16), label="n_segments")
    length = data.draw(st.floats(0.3, 3.0), label="length")
    kw = {}
    if name == "bezier":
        kw["degree"] = data.draw(st.integers(1, 6), label="degree")
    if name == "modes":
        kw["n_yaw"] = data.draw(st.integers(1, 4), label="n_yaw")
        kw["n_pitch"] = data.draw(st.integers(0, 3), label="n_pitch")
    fam = make_family(name, n_seg, length, **kw)
    u = np.array(data.draw(st.lists(st.floats(-1, 1), min_size=fam.dim, max_size=fam.dim)))
    phase = data.draw(st.floats(-10, 10), label="phase")
    curve = fam.curve(fam.from_normalized(u), phase)
    return FamilyDraw(fam, curve, links(2 * n_seg, length / n_seg), u, phase)


def random_bezier(data, batch: int | None = None):
    """A random Bezier curve (degree 2..7) with a straight tail and a chain that fits it."""
    degree = data.draw(st.integers(2, 7), label="degree")
    seed = data.draw(st.integers(0, 2**32 - 1), label="seed")
    rng = np.random.default_rng(seed)
    shape = (degree + 1, 3) if batch is None else (batch, degree + 1, 3)
    cp = rng.uniform(-3, 3, shape)
    t = np.linspace(0, 1, 2001)
    probe = BezierCurve(cp if batch is None else cp[0])
    arc = float(np.sum(np.linalg.norm(np.diff(probe(t), axis=0), axis=1)))
    assume(arc > 1.0)
    n_seg = data.draw(st.integers(2, 15), label="n_segments")
    frac = data.draw(st.floats(0.2, 0.9), label="fraction")
    odd = frac * arc / n_seg
    return BezierCurve(cp, extend=0.5 * arc), links(2 * n_seg, odd)


def fit_or_reject(curve, lengths, **kw) -> Fit:
    try:
        return discretize(curve, lengths, **kw)
    except CurveTooShortError:
        assume(False)
        raise


# ----------------------------------------------------------------------------------------------
# the paper's example (Fig. 2)
# ----------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def paper():
    curve = BezierCurve(PAPER_CP)
    lengths = links(30, 1.25)
    fast = discretize(curve, lengths, theta_x0=np.pi / 4)
    ref = discretize(curve, lengths, theta_x0=np.pi / 4, method="bisection")
    return curve, lengths, fast, ref


def test_paper_example_links_and_fk(paper):
    curve, lengths, fast, ref = paper
    for fit in (fast, ref):
        assert fit.t.shape == (30,) and fit.points.shape == (30, 3)
        assert fit.joint_angles.shape == (30,)
        assert link_error(fit, lengths) <= 1e-9
        assert fk_error(fit, lengths) <= 1e-9
        assert fit.joint_angles[0] == 0.0 and fit.joint_angles[-1] == 0.0
        assert fit.base_angles[2] == pytest.approx(np.pi / 4, abs=1e-15)
        np.testing.assert_allclose(fit.points, curve(fit.t), atol=1e-12)
        assert fit.t[0] == 0.0 and np.all(np.diff(fit.t) >= 0) and fit.t[-1] <= 1.0
        # even links are zero: joints 2m and 2m+1 coincide
        np.testing.assert_array_equal(fit.t[1:-1:2], fit.t[2:-1:2])


def test_paper_example_fast_equals_bisection(paper):
    _, _, fast, ref = paper
    assert not fast.fallback
    assert_same_fit(fast, ref, 1.0, angle_tol=1e-9)


def test_paper_example_base_frame(paper):
    _, _, fast, _ = paper
    d = fast.points[1] - fast.points[0]
    tz, ty, _ = fast.base_angles
    assert tz == pytest.approx(np.arctan2(d[1], d[0]))
    assert ty == pytest.approx(np.arctan2(-d[2], np.hypot(d[0], d[1])))
    rot = rotation("z", tz) @ rotation("y", ty)
    np.testing.assert_allclose(rot[:, 0], d / np.linalg.norm(d), atol=1e-12)


def test_paper_example_chord_is_first_crossing(paper):
    curve, lengths, fast, _ = paper
    t = distinct(fast.t)  # distinct joints
    for k in range(t.size - 1):
        s = np.linspace(t[k], t[k + 1], 400, endpoint=False)
        d = np.linalg.norm(curve(s) - curve(t[k : k + 1])[0], axis=1)
        assert np.all(d < 1.25 + 1e-12)


# ----------------------------------------------------------------------------------------------
# properties over shape families and random Bezier curves
# ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", sorted(FAMILIES))
@PROPERTY
@given(data=st.data())
def test_family_fast_equals_bisection(name, data):
    fam, curve, lengths, *_ = family_curve(data, name)
    theta = data.draw(st.floats(-np.pi, np.pi), label="theta_x0")
    fast = discretize(curve, lengths, theta_x0=theta)
    ref = discretize(curve, lengths, theta_x0=theta, method="bisection")
    span = curve.t_span[1] - curve.t_span[0]
    assert_same_fit(fast, ref, span)
    assert link_error(fast, lengths) <= 1e-9
    assert fk_error(fast, lengths) <= 1e-9
    assert fk_error(ref, lengths) <= 1e-9


@PROPERTY
@given(data=st.data())
def test_bezier_fast_equals_bisection(data):
    curve, lengths = random_bezier(data)
    theta = data.draw(st.floats(-np.pi, np.pi), label="theta_x0")
    try:
        ref = discretize(curve, lengths, theta_x0=theta, method="bisection")
    except CurveTooShortError:
        with pytest.raises(CurveTooShortError):
            discretize(curve, lengths, theta_x0=theta)
        assume(False)
    fast = discretize(curve, lengths, theta_x0=theta)
    assert_same_fit(fast, ref, curve.t_span[1] - curve.t_span[0])
    assert link_error(fast, lengths) <= 1e-9
    assert fk_error(fast, lengths) <= 1e-9
    assert fast.joint_angles[0] == 0.0 and fast.joint_angles[-1] == 0.0


@pytest.mark.parametrize("name", sorted(FAMILIES))
@PROPERTY
@given(data=st.data())
def test_family_batch_equals_single(name, data):
    n_seg = data.draw(st.integers(3, 16), label="n_segments")
    fam = make_family(name, n_seg, 1.0)
    batch = data.draw(st.integers(1, 5), label="batch")
    seed = data.draw(st.integers(0, 2**32 - 1), label="seed")
    rng = np.random.default_rng(seed)
    params = fam.from_normalized(rng.uniform(-1, 1, (batch, fam.dim)))
    phases = rng.uniform(-np.pi, np.pi, batch)
    curves = fam.curve(params, phases)
    assert len(curves) == batch
    lengths = links(2 * n_seg, 1.0 / n_seg)
    for theta in (rng.uniform(-np.pi, np.pi, batch), "upright"):
        bf = discretize_batch(curves, lengths, theta_x0=theta)
        assert isinstance(bf, BatchFit) and len(bf) == batch
        for b in range(batch):
            single = fam.curve(params[b], phases[b])
            th = theta if isinstance(theta, str) else float(theta[b])
            fit = discretize(single, lengths, theta_x0=th)
            assert_same_fit(bf[b], fit, curves.t_span[1], angle_tol=1e-9)
            if name != "bezier":  # Bezier batches share the longest tail, so span and dt differ
                assert bf[b].fallback == fit.fallback


@PROPERTY
@given(data=st.data())
def test_bezier_batch_equals_single(data):
    batch = data.draw(st.integers(2, 6), label="batch")
    curve, lengths = random_bezier(data, batch=batch)
    # a batch shares the longest tail: compare with each curve fitted over that common span
    span = curve.t_span
    singles = []
    for b in range(batch):
        try:
            singles.append(discretize(curve[b], lengths, t_span=span))
        except CurveTooShortError:
            with pytest.raises(CurveTooShortError) as err:
                discretize_batch(curve, lengths)
            assert err.value.index is not None
            assume(False)
    bf = discretize_batch(curve, lengths)
    for b in range(batch):
        assert_same_fit(bf[b], singles[b], span[1], angle_tol=1e-9)
    # a list of curves gives the same as the stacked batch
    bl = discretize_batch([curve[b] for b in range(batch)], lengths)
    np.testing.assert_allclose(bl.joint_angles, bf.joint_angles, atol=1e-12)


@pytest.mark.parametrize("name", ["sidewinding", "modes", "bezier"])
@PROPERTY
@given(data=st.data())
def test_roll_changes_angles_not_points(name, data):
    fam, curve, lengths, *_ = family_curve(data, name)
    a, b = data.draw(st.floats(-np.pi, np.pi)), data.draw(st.floats(-np.pi, np.pi))
    fa = discretize(curve, lengths, theta_x0=a)
    fb = discretize(curve, lengths, theta_x0=b)
    np.testing.assert_array_equal(fa.t, fb.t)
    np.testing.assert_array_equal(fa.points, fb.points)
    assert fa.base_angles[:2] == fb.base_angles[:2]
    assert fa.base_angles[2] == pytest.approx(a) and fb.base_angles[2] == pytest.approx(b)
    assert fk_error(fa, lengths) <= 1e-9 and fk_error(fb, lengths) <= 1e-9
    # pitch and yaw of the first universal joint change with the roll unless the chain is flat
    bend = np.linalg.norm(fa.joint_angles[1:3])
    assume(bend > 1e-3 and abs(np.sin(a - b)) > 0.1)
    assert not np.allclose(fa.joint_angles, fb.joint_angles, atol=1e-6)


def assert_flat(fit: Fit) -> None:
    """All bending of a chain in the x-y plane (theta_x0 = 0 or pi) is on the yaw joints.

    The pitch joints are 0, except after a turn of more than 90 degrees between two links,
    which the convention cos(yaw) >= 0 writes as pitch +-pi followed by a yaw.
    """
    e = np.diff(distinct(fit.points), axis=0)
    dots = np.einsum("ki,ki->k", e[1:], e[:-1])
    pitch = fit.joint_angles[1:-1:2]
    np.testing.assert_allclose(pitch[dots > 1e-9], 0.0, atol=1e-12)
    np.testing.assert_allclose(np.abs(pitch[dots < -1e-9]), np.pi, atol=1e-9)
    assert fit.base_angles[1] == 0.0


@pytest.mark.parametrize("name", ["serpenoid", "rolling"])
@PROPERTY
@given(data=st.data())
def test_planar_curve_bends_only_yaw(name, data):
    _, curve, lengths, *_ = family_curve(data, name)
    t = np.linspace(*curve.t_span, 200)
    assert np.max(np.abs(curve(t)[:, 2])) == 0.0
    for method in ("fast", "bisection"):
        fit = discretize(curve, lengths, theta_x0=0.0, method=method)
        assert_flat(fit)
        # rolled over by pi, the chain is the same and every yaw joint flips sign
        flip = discretize(curve, lengths, theta_x0=np.pi)
        assert_flat(flip)
        np.testing.assert_allclose(flip.joint_angles[2:-1:2], -fit.joint_angles[2:-1:2], atol=1e-9)
        np.testing.assert_allclose(
            np.abs(flip.joint_angles[1:-1:2]), np.abs(fit.joint_angles[1:-1:2]), atol=1e-9
        )


def test_planar_bezier_bends_only_yaw():
    cp = PAPER_CP.copy()
    cp[:, 2] = 0.0
    curve = BezierCurve(cp)
    lengths = links(20, 1.0)
    fit = discretize(curve, lengths, theta_x0=0.0)
    assert_flat(fit)
    assert np.max(np.abs(fit.joint_angles[2:-1:2])) > 0.3
    # rolled by pi/2 all bending moves to the pitch joints (the turn beyond 90 degrees stays a
    # yaw-pitch-yaw combination, so compare only the joints after turns below 90 degrees)
    side = discretize(curve, lengths, theta_x0=np.pi / 2)
    e = np.diff(distinct(fit.points), axis=0)
    gentle = np.einsum("ki,ki->k", e[1:], e[:-1]) > 0
    first_sharp = np.flatnonzero(~gentle)[0] if not gentle.all() else gentle.size
    yaw_side = side.joint_angles[2:-1:2][:first_sharp]
    np.testing.assert_allclose(yaw_side, 0.0, atol=1e-9)
    np.testing.assert_allclose(
        np.abs(side.joint_angles[1:-1:2][:first_sharp]),
        np.abs(fit.joint_angles[2:-1:2][:first_sharp]),
        atol=1e-9,
    )
    assert first_sharp >= 3
    assert fk_error(side, lengths) <= 1e-9


# ----------------------------------------------------------------------------------------------
# curves that are too short
# ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("method", ["fast", "bisection"])
def test_curve_too_short(method):
    curve = BezierCurve(PAPER_CP)
    with pytest.raises(CurveTooShortError, match="of 40 joints") as err:
        discretize(curve, links(40, 1.25), method=method)
    assert err.value.n_joints == 40
    assert err.value.n_fit == 33  # the paper's 30-joint chain plus one more link fits
    assert err.value.index is None
    assert isinstance(err.value, ValueError)


@pytest.mark.parametrize("method", ["fast", "bisection"])
def test_curve_too_short_straight(method):
    line = FunctionCurve(lambda t: np.outer(t, [1.0, 0.0, 0.0]), (0.0, 1.0))
    with pytest.raises(CurveTooShortError, match="only 1 of 2 joints") as err:
        discretize(line, links(2, 1.5), method=method)
    assert err.value.n_fit == 1
    # two links of 0.4 fit (joints 1..5, joints 4 and 5 coincide), the third does not
    with pytest.raises(CurveTooShortError, match="only 5 of 6 joints") as err:
        discretize(line, links(6, 0.4), method=method)
    assert err.value.n_fit == 5


@pytest.mark.parametrize("method", ["fast", "bisection"])
def test_curve_too_short_batch_index(method):
    cps = np.stack([PAPER_CP, PAPER_CP * 0.5, PAPER_CP])
    with pytest.raises(CurveTooShortError, match="curve 1 of the batch") as err:
        discretize_batch(BezierCurve(cps), links(30, 1.25), method=method)
    assert err.value.index == 1 and err.value.n_joints == 30


@pytest.mark.parametrize("n_seg", [3, 8, 16])
def test_integrated_curve_too_short(n_seg):
    rolling = make_family("rolling", n_seg, 1.0)
    curve = rolling.curve(rolling.from_normalized([1.0, 0.0]))
    discretize(curve, links(2 * n_seg, 1.0 / n_seg))  # fits
    with pytest.raises(CurveTooShortError, match=f"of {4 * n_seg} joints"):
        discretize(curve, links(4 * n_seg, 1.0 / n_seg))


# ----------------------------------------------------------------------------------------------
# degenerate geometry
# ----------------------------------------------------------------------------------------------
def polyline(vertices) -> FunctionCurve:
    """Unit-speed polyline through ``vertices`` (t = arc length)."""
    v = np.asarray(vertices, float)
    seg = np.linalg.norm(np.diff(v, axis=0), axis=1)
    knots = np.concatenate([[0.0], np.cumsum(seg)])

    def fn(t):
        return np.stack([np.interp(t, knots, v[:, i]) for i in range(3)], axis=1)

    return FunctionCurve(fn, (0.0, float(knots[-1])))


@pytest.mark.parametrize("method", ["fast", "bisection"])
def test_straight_line_is_all_zero(method):
    direction = np.array([1.0, -2.0, 0.5]) / np.linalg.norm([1.0, -2.0, 0.5])
    line = FunctionCurve(lambda t: np.outer(t, direction), (0.0, 10.0))
    lengths = links(12, 0.7)
    for theta in (0.0, 1.0, "upright"):
        fit = discretize(line, lengths, theta_x0=theta, method=method)
        assert np.all(np.isfinite(fit.joint_angles))
        np.testing.assert_allclose(fit.joint_angles, 0.0, atol=1e-7)
        assert fk_error(fit, lengths) <= 1e-9
        np.testing.assert_allclose(distinct(fit.t), 0.7 * np.arange(7), atol=1e-10)


@pytest.mark.parametrize("method", ["fast", "bisection"])
@pytest.mark.parametrize("theta", [0.0, 0.3, "upright"])
def test_link_along_pitch_axis(method, theta):
    # a right-angle turn about the local z axis: the second link lies along the first block's y
    # axis, so its pitch angle is undefined; then the curve turns up and along x again
    curve = polyline([(0, 0, 0), (1, 0, 0), (1, 1, 0), (1, 1, 1), (2, 1, 1), (2, 1, 3)])
    lengths = links(10, 1.0)
    fit = discretize(curve, lengths, theta_x0=theta, method=method)
    assert np.all(np.isfinite(fit.joint_angles)) and np.all(np.isfinite(fit.base_angles))
    assert fk_error(fit, lengths) <= 1e-9
    # at a corner the chord is stationary (|p - p0| = 1 + O(dt^2)), so a joint there is defined
    # only to ~sqrt(machine eps) and the error grows like a square root from corner to corner
    expected = np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0)], float)
    np.testing.assert_allclose(distinct(fit.points)[:3], expected, atol=1e-3)
    if theta == 0.0:
        assert abs(fit.joint_angles[2]) == pytest.approx(np.pi / 2, abs=1e-3)


def test_exact_pitch_axis_link_keeps_previous_pitch():
    # exact vertices: the link along y is hit exactly, pitch stays at the previous value (0)
    curve = polyline([(0, 0, 0), (1, 0, 0), (1, 1, 0), (1, 1, 2)])
    lengths = links(6, 1.0)
    for method in ("fast", "bisection"):
        fit = discretize(curve, lengths, theta_x0=0.0, method=method)
        assert np.all(np.isfinite(fit.joint_angles))
        assert fk_error(fit, lengths) <= 1e-9


def test_hairpin_reversal_finite():
    # a link that turns back by almost pi (yaw near +-pi/2 then pitch flips)
    curve = polyline([(0, 0, 0), (1, 0, 0), (1, 1e-9, 0), (0, 1e-9, 0), (0, 1e-9, 2)])
    lengths = links(6, 1.0)
    for method in ("fast", "bisection"):
        fit = discretize(curve, lengths, theta_x0=0.2, method=method)
        assert np.all(np.isfinite(fit.joint_angles))
        assert fk_error(fit, lengths) <= 1e-9


# ----------------------------------------------------------------------------------------------
# non-monotone chord distance: the first crossing must win
# ----------------------------------------------------------------------------------------------
def helix(radius: float, pitch: float, turns: float) -> FunctionCurve:
    def fn(t):
        return np.stack([radius * np.cos(t), radius * np.sin(t), pitch * t], axis=1)

    def dfn(t):
        return np.stack([-radius * np.sin(t), radius * np.cos(t), np.full_like(t, pitch)], axis=1)

    return FunctionCurve(fn, (0.0, 2 * np.pi * turns), derivative=dfn)


@pytest.mark.parametrize("link", [1.9, 2.0, 2.003, 2.01])
def test_tight_helix_first_crossing(link):
    # the chord rises to ~2r at half a turn, dips to the pitch at a full turn, then rises again
    curve = helix(1.0, 0.05, 12.0)
    lengths = links(8, link)
    fast = discretize(curve, lengths)
    ref = discretize(curve, lengths, method="bisection")
    assert_same_fit(fast, ref, curve.t_span[1])
    # the chord peaks at 2.006 after half a turn: shorter links end in the first half turn,
    # longer ones only after one and a half turns (where the chord reaches 2.055)
    turns = np.diff(distinct(fast.t)) / (2 * np.pi)
    if link < 2.006:
        assert np.all(turns < 0.5 + 0.03)
    else:
        assert np.all((turns > 1.0) & (turns < 1.5))


def test_warm_start_on_later_root_is_rejected():
    # a warm start sitting on the *later* roots (one full turn further) converges there under
    # Newton; the first-crossing check must catch it and redo the links
    curve = helix(1.0, 0.05, 12.0)
    lengths = links(8, 1.9)
    ref = discretize(curve, lengths, method="bisection")
    q = distinct(ref.t)
    later = q.copy()
    later[1] += 2 * np.pi  # the same chord one turn further from joint 1
    for k in range(2, q.size):
        later[k] = later[k - 1] + (q[k] - q[k - 1])
    warm = np.repeat(later, 2)[1:-1]
    fast = discretize(curve, lengths, warm_start=warm)
    assert fast.fallback
    assert_same_fit(fast, ref, curve.t_span[1])


def hairpin_curve(gap: float) -> IntegratedCurve:
    """Straight, a tight U-turn of diameter ``gap``, straight back, another U-turn, out."""

    def omega(s):
        kz = np.where((s > 1.0) & (s < 1.0 + np.pi * gap / 2), 2.0 / gap, 0.0)
        kz = kz + np.where((s > 1.6) & (s < 1.6 + np.pi * gap / 2), -2.0 / gap, 0.0)
        out = np.zeros((1, s.size, 3))
        out[0, :, 2] = kz
        return out

    return IntegratedCurve(omega, 6.0, n_steps=512)


@pytest.mark.parametrize("link", [1.05, 1.1, 1.2, 1.5])
def test_hairpin_first_crossing(link):
    # chord from the start reaches L on the way out, dips while the curve comes back, re-crosses
    curve = hairpin_curve(0.2)
    lengths = links(4, link)
    fast = discretize(curve, lengths)
    ref = discretize(curve, lengths, method="bisection")
    assert_same_fit(fast, ref, 6.0)


@settings(max_examples=30, deadline=None)
@given(
    radius=st.floats(0.2, 2.0),
    pitch=st.floats(0.0, 0.3),
    frac=st.floats(0.3, 1.2),
    n_seg=st.integers(2, 8),
)
def test_random_helix_fast_equals_bisection(radius, pitch, frac, n_seg):
    curve = helix(radius, pitch, 10.0)
    lengths = links(2 * n_seg, frac * 2 * radius)
    # a chord that only grazes L (at its first local maximum, after about half a turn) is
    # ambiguous at the bracketing resolution dt
    assume(abs(frac * 2 * radius - 2 * np.hypot(radius, pitch * np.pi / 2)) > 1e-3)
    ref = fit_or_reject(curve, lengths, method="bisection")
    fast = discretize(curve, lengths)
    assert_same_fit(fast, ref, curve.t_span[1])


# ----------------------------------------------------------------------------------------------
# warm start, limits, secondary objectives
# ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["serpenoid", "sidewinding", "modes", "bezier"])
@PROPERTY
@given(data=st.data())
def test_warm_start_equals_cold_start(name, data):
    fam, curve, lengths, *_ = family_curve(data, name)
    u = fam.to_normalized(
        fam.from_normalized(
            np.array(data.draw(st.lists(st.floats(-1, 1), min_size=fam.dim, max_size=fam.dim)))
        )
    )
    other = fam.curve(fam.from_normalized(u), data.draw(st.floats(-3, 3)))
    prev = discretize(other, lengths, theta_x0="upright")
    cold = discretize(curve, lengths, theta_x0="upright")
    warm = discretize(curve, lengths, theta_x0="upright", warm_start=prev)
    warm_t = discretize(curve, lengths, theta_x0="upright", warm_start=prev.t)
    span = curve.t_span[1] - curve.t_span[0]
    assert_same_fit(warm, cold, span, angle_tol=1e-8)
    assert_same_fit(warm_t, cold, span, angle_tol=1e-8)


def test_warm_start_of_wrong_size_is_ignored():
    curve = BezierCurve(PAPER_CP)
    lengths = links(30, 1.25)
    cold = discretize(curve, lengths)
    warm = discretize(curve, lengths, warm_start=np.linspace(0, 1, 7))
    assert_same_fit(warm, cold, 1.0, angle_tol=1e-9)


def test_joint_limits_report_and_clip():
    curve = BezierCurve(PAPER_CP)
    lengths = links(30, 1.25)
    free = discretize(curve, lengths, theta_x0=0.3)
    limit = 0.5
    lim = discretize(curve, lengths, theta_x0=0.3, joint_limits=(-limit, limit))
    expected = np.abs(free.joint_angles) > limit
    assert expected.any() and not expected.all()
    np.testing.assert_array_equal(lim.limit_violations, expected)
    assert not lim.within_limits
    np.testing.assert_array_equal(lim.joint_angles, free.joint_angles)  # not clipped
    clipped = discretize(curve, lengths, theta_x0=0.3, joint_limits=(-limit, limit), clip=True)
    np.testing.assert_array_equal(clipped.limit_violations, expected)  # before clipping
    np.testing.assert_array_equal(clipped.joint_angles, np.clip(free.joint_angles, -0.5, 0.5))
    np.testing.assert_array_equal(clipped.points, free.points)
    # generous limits: nothing violated; no limits: nothing reported
    wide = discretize(curve, lengths, theta_x0=0.3, joint_limits=(-np.pi, np.pi))
    assert wide.within_limits and wide.limit_violations.shape == (30,)
    assert free.within_limits
    # per-joint arrays
    lo = np.full(30, -2.0)
    hi = np.full(30, 2.0)
    hi[5] = free.joint_angles[5] - 0.01
    lo[5] = min(lo[5], hi[5])
    per = discretize(curve, lengths, theta_x0=0.3, joint_limits=(lo, hi))
    assert per.limit_violations[5] and per.limit_violations.sum() == 1


def test_joint_limits_bad():
    curve = BezierCurve(PAPER_CP)
    with pytest.raises(ValueError, match="lower bound above"):
        discretize(curve, links(30, 1.25), joint_limits=(1.0, -1.0))
    with pytest.raises(ValueError, match="joint_limits"):
        discretize(curve, links(30, 1.25), theta_x0="joint_margin")


def brute_force_fits(curve, lengths, thetas):
    stacked = BezierCurve(np.repeat(curve.control_points, thetas.size, axis=0), curve.extend)
    return discretize_batch(stacked, lengths, theta_x0=thetas)


@PROPERTY
@given(data=st.data())
def test_upright_beats_brute_force(data):
    curve, lengths = random_bezier(data)
    fit = fit_or_reject(curve, lengths, theta_x0="upright")
    thetas = np.linspace(-np.pi, np.pi, 721)
    zs = np.array([head_z((*fit.base_angles[:2], th))[2] for th in thetas])
    assert head_z(fit.base_angles)[2] >= zs.max() - 1e-12
    ref = discretize(curve, lengths, theta_x0="upright", method="bisection")
    assert ref.base_angles[2] == pytest.approx(fit.base_angles[2], abs=1e-9)


def test_upright_on_families():
    for name in ("serpenoid", "sidewinding", "modes"):
        fam = make_family(name, 8, 1.0)
        curve = fam.curve(fam.from_normalized(np.full(fam.dim, 0.4)), 0.7)
        fit = discretize(curve, links(16, 1 / 8), theta_x0="upright")
        z = head_z(fit.base_angles)
        # the head frame's z-axis is the curve frame's z tilted only by the head's pitch
        assert z[2] == pytest.approx(np.cos(fit.base_angles[1]), abs=1e-12)
        assert fk_error(fit, links(16, 1 / 8)) <= 1e-9


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_joint_margin_beats_brute_force(data):
    curve, lengths = random_bezier(data)
    n = lengths.size + 1
    limit = data.draw(st.floats(0.3, 2.0), label="limit")
    limits = (-limit, limit)
    fit = fit_or_reject(curve, lengths, theta_x0="joint_margin", joint_limits=limits)
    thetas = np.linspace(-np.pi, np.pi, 721)
    bf = brute_force_fits(curve, lengths, thetas)
    inner = bf.joint_angles[:, 1:-1]
    margins = np.min(np.minimum(inner + limit, limit - inner), axis=1)
    got = np.min(np.minimum(fit.joint_angles[1:-1] + limit, limit - fit.joint_angles[1:-1]))
    assert got >= margins.max() - 1e-4
    assert fit.joint_angles.shape == (n,)
    assert fk_error(fit, lengths) <= 1e-9
    np.testing.assert_array_equal(fit.limit_violations, np.abs(fit.joint_angles) > limit + 1e-12)


# ----------------------------------------------------------------------------------------------
# API details
# ----------------------------------------------------------------------------------------------
def test_plain_callable_and_t_span():
    curve = BezierCurve(PAPER_CP)
    lengths = links(10, 1.25)
    a = discretize(curve, lengths)
    b = discretize(lambda t: curve(t), lengths)  # default span (0, 1)
    assert_same_fit(a, b, 1.0, angle_tol=1e-8)
    c = discretize(curve, lengths, t_span=(0.2, 1.0))
    assert c.t[0] == 0.2
    np.testing.assert_allclose(c.points[0], curve(np.array([0.2]))[0])


def test_bad_arguments():
    curve = BezierCurve(PAPER_CP)
    with pytest.raises(ValueError, match="odd length"):
        discretize(curve, np.ones(4))
    with pytest.raises(ValueError, match="even links"):
        discretize(curve, np.ones(5))
    with pytest.raises(ValueError, match="positive"):
        discretize(curve, np.array([1.0, 0.0, -1.0]))
    with pytest.raises(ValueError, match="method"):
        discretize(curve, links(4, 1.0), method="newton")
    with pytest.raises(ValueError, match="theta_x0"):
        discretize(curve, links(4, 1.0), theta_x0="sideways")
    with pytest.raises(ValueError, match="t_span"):
        discretize(curve, links(4, 1.0), t_span=(1.0, 0.0))
    with pytest.raises(ValueError, match="dt"):
        discretize(curve, links(4, 1.0), dt=0.0)
    with pytest.raises(ValueError, match="discretize_batch"):
        discretize(BezierCurve(np.stack([PAPER_CP, PAPER_CP])), links(4, 1.0))


def test_explicit_dt():
    curve = BezierCurve(PAPER_CP)
    lengths = links(30, 1.25)
    ref = discretize(curve, lengths, method="bisection", dt=1e-4)
    for dt in (1e-4, 1e-3):
        assert_same_fit(discretize(curve, lengths, dt=dt), ref, 1.0, angle_tol=1e-9)


def test_two_joint_chain():
    curve = BezierCurve(PAPER_CP)
    fit = discretize(curve, np.array([2.0]), theta_x0=0.5)
    assert fit.joint_angles.shape == (2,) and np.all(fit.joint_angles == 0)
    assert np.linalg.norm(fit.points[1] - fit.points[0]) == pytest.approx(2.0, abs=1e-12)
    assert fk_error(fit, np.array([2.0])) <= 1e-9


def test_paper_curve_100_joints_fast_equals_bisection():
    curve = BezierCurve(PAPER_CP)
    lengths = links(100, 0.35)
    fast = discretize(curve, lengths, theta_x0=np.pi / 4)
    ref = discretize(curve, lengths, theta_x0=np.pi / 4, method="bisection")
    assert_same_fit(fast, ref, 1.0, angle_tol=1e-9)
    assert fk_error(fast, lengths) <= 1e-9 and link_error(fast, lengths) <= 1e-9


def test_theta_x0_array_and_numpy_scalar():
    curve = BezierCurve(PAPER_CP)
    lengths = links(10, 1.25)
    a = discretize(curve, lengths, theta_x0=0.3)
    b = discretize(curve, lengths, theta_x0=np.float64(0.3))
    c = discretize(curve, lengths, theta_x0=np.array([0.3]))
    np.testing.assert_array_equal(a.joint_angles, b.joint_angles)
    np.testing.assert_allclose(a.joint_angles, c.joint_angles, atol=1e-12)
    with pytest.raises(ValueError, match="finite"):
        discretize(curve, lengths, theta_x0=np.nan)


def test_batch_warm_start_and_integrated_list():
    fam = make_family("sidewinding", 6, 1.0)
    rng = np.random.default_rng(7)
    params = fam.from_normalized(rng.uniform(-1, 1, (3, fam.dim)))
    lengths = links(12, 1 / 6)
    prev = discretize_batch(fam.curve(params, 0.0), lengths, theta_x0="upright")
    batch = fam.curve(params, 0.05)
    cold = discretize_batch(batch, lengths, theta_x0="upright")
    warm = discretize_batch(batch, lengths, theta_x0="upright", warm_start=prev)
    np.testing.assert_allclose(warm.t, cold.t, atol=1e-10 * batch.t_span[1])
    # a list of separately built integrated curves is stacked into one batch
    singles = [fam.curve(params[b], 0.05) for b in range(3)]
    listed = discretize_batch(singles, lengths, theta_x0="upright")
    np.testing.assert_allclose(listed.joint_angles, cold.joint_angles, atol=1e-12)


def test_fig2_command_writes_png(tmp_path):
    pytest.importorskip("matplotlib")
    from snake_env import figures

    out = tmp_path / "sub" / "fig2.png"
    assert figures.main(["fig2", "--out", str(out), "--dpi", "40"]) == 0
    data = out.read_bytes()
    assert len(data) > 1000 and data[:8] == b"\x89PNG\r\n\x1a\n"
    # the frames drawn are those of forward kinematics: block x axes lie along the links
    _, lengths, fit = figures.paper_example()
    frames = figures.block_frames(fit)
    joints = distinct(fit.points)
    e = np.diff(joints, axis=0) / 1.25
    np.testing.assert_allclose(frames[:, :, 0], e, atol=1e-9)


def test_shape_gallery_draws_every_family_with_chains_on_their_curves(tmp_path):
    pytest.importorskip("matplotlib")
    from snake_env import figures
    from snake_env.control import SHAPES

    for shape in (s for s in SHAPES if s != "joint"):
        family = figures._controller(shape).family
        for _, action in figures.gallery_settings(family.dim):
            _, chains = figures._chains(shape, action, [0.0, 2.0])
            for pts, joints in chains:
                # every joint of the fitted chain lies on the drawn curve (to its sampling)
                gap = np.linalg.norm(joints[:, None, :] - pts[None, :, :], axis=-1).min(axis=1)
                assert gap.max() < 0.01, (shape, gap.max())
                assert len(joints) == 9  # head tip + 8 segment ends
    out = tmp_path / "gallery.png"
    assert figures.main(["shapes", "--out", str(out), "--dpi", "30"]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
