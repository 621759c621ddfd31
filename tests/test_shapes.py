"""Tests of the shape families: parameter maps, fitting the snake, phases and wave speeds."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from snake_env.curves import BezierCurve, Curve, IntegratedCurve
from snake_env.discretization import discretize, discretize_batch
from snake_env.shapes import EXTENSION, FAMILIES, ShapeFamily, make_family

PROPERTY = settings(max_examples=40, deadline=None)
KWARGS = {
    "serpenoid": [{}],
    "sidewinding": [{}, {"turn": True}],
    "rolling": [{}],
    "helix": [{}],
    "bezier": [{}, {"degree": 1}, {"degree": 2}, {"degree": 6}, {"travelling": False}],
    "modes": [
        {},
        {"n_yaw": 1, "n_pitch": 0},
        {"n_yaw": 5, "n_pitch": 4},
        {"travelling": False},
    ],
}
CASES = [(name, kw) for name in sorted(FAMILIES) for kw in KWARGS[name]]


def case_id(case) -> str:
    name, kw = case
    return name + "".join(f"-{k}{v}" for k, v in kw.items())


def links(n_segments: int, length: float) -> np.ndarray:
    out = np.zeros(2 * n_segments - 1)
    out[0::2] = length / n_segments
    return out


def test_registry():
    assert set(FAMILIES) == {"serpenoid", "sidewinding", "rolling", "bezier", "modes", "helix"}
    for name, cls in FAMILIES.items():
        assert issubclass(cls, ShapeFamily) and cls.name == name
    with pytest.raises(ValueError, match=r"unknown shape .spiral."):
        make_family("spiral", 8, 1.0)
    with pytest.raises(ValueError, match="2 segments"):
        make_family("serpenoid", 1, 1.0)
    with pytest.raises(ValueError, match="positive"):
        make_family("serpenoid", 8, 0.0)
    with pytest.raises(ValueError, match="degree"):
        make_family("bezier", 8, 1.0, degree=0)
    with pytest.raises(ValueError, match="n_yaw"):
        make_family("modes", 8, 1.0, n_yaw=0)


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_dimensions_and_flags(case):
    name, kw = case
    fam = make_family(name, 8, 1.2, **kw)
    assert fam.dim == len(fam.params) > 0
    assert all(p.low < p.high for p in fam.params)
    assert len({p.name for p in fam.params}) == fam.dim
    travelling = kw.get("travelling", True)
    expected_dim = {
        "serpenoid": 4,
        "sidewinding": 5 + kw.get("turn", False),
        "rolling": 2,
        "helix": 3,
        "bezier": 3 * kw.get("degree", 4) + travelling,
        "modes": kw.get("n_yaw", 3) + kw.get("n_pitch", 2) + travelling,
    }[name]
    assert fam.dim == expected_dim
    # every family has a gait phase except the static forms
    assert fam.has_phase == travelling
    assert (fam.params[-1].name == "frequency") == travelling
    assert fam.phase_drives_roll == (name in ("rolling", "helix"))


def test_other_bounds_remap_the_action_box_onto_them():
    roll = make_family("rolling", 8, 1.0, bounds={"frequency": (-3.0, 3.0)})
    assert {p.name: (p.low, p.high) for p in roll.params} == {
        "bend": (0.5, 3.0),
        "frequency": (-3.0, 3.0),
    }
    np.testing.assert_allclose(roll.from_normalized(np.array([1.0, -1.0])), [3.0, -3.0])
    np.testing.assert_allclose(roll.to_normalized(np.array([0.5, 1.5])), [-1.0, 0.5])
    assert roll.phase_rate(np.array([1.0, 3.0]))[0] == pytest.approx(6.0 * np.pi)
    # the family's own options still pass through with bounds
    bez = make_family("bezier", 8, 1.0, degree=2, bounds={"p1y": [-0.1, 0.1]})
    assert bez.dim == 7 and (bez.params[1].low, bez.params[1].high) == (-0.1, 0.1)


@pytest.mark.parametrize(
    "bounds, match",
    [
        ({"speed": (0, 1)}, r"rolling has no parameter 'speed' \(it has bend, frequency\)"),
        ({"frequency": (2.0, 1.0)}, "low < high"),
        ({"frequency": (0.0, float("inf"))}, "finite"),
        ({"frequency": 3.0}, "two numbers"),
        ({"frequency": (1, 2, 3)}, "two numbers"),
        ([("frequency", (1, 2))], "map parameter names"),
    ],
)
def test_bad_bounds_are_one_line_errors(bounds, match):
    with pytest.raises(ValueError, match=match) as err:
        make_family("rolling", 8, 1.0, bounds=bounds)
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("case", CASES, ids=case_id)
@PROPERTY
@given(data=st.data())
def test_normalized_round_trip_and_clipping(case, data):
    name, kw = case
    fam = make_family(name, data.draw(st.integers(2, 16)), data.draw(st.floats(0.2, 3.0)), **kw)
    u = np.array(data.draw(st.lists(st.floats(-1, 1), min_size=fam.dim, max_size=fam.dim)))
    p = fam.from_normalized(u)
    assert np.all(p >= fam._low - 1e-12) and np.all(p <= fam._high + 1e-12)
    np.testing.assert_allclose(fam.to_normalized(p), u, atol=1e-9)
    # out-of-range actions are clipped onto the bounds
    big = u * 5.0 + np.sign(u) * 1.5
    np.testing.assert_allclose(fam.from_normalized(big), fam.from_normalized(np.clip(big, -1, 1)))
    np.testing.assert_allclose(fam.from_normalized(np.full(fam.dim, 7.0)), fam._high)
    np.testing.assert_allclose(fam.from_normalized(np.full(fam.dim, -7.0)), fam._low)
    np.testing.assert_allclose(fam.from_normalized(np.zeros(fam.dim)), (fam._low + fam._high) / 2)
    # batched
    pb = fam.from_normalized(np.stack([u, -u]))
    assert pb.shape == (2, fam.dim)
    np.testing.assert_allclose(pb[0], p)
    with pytest.raises(ValueError, match="parameters"):
        fam.from_normalized(np.zeros(fam.dim + 1))
    with pytest.raises(ValueError, match="parameters"):
        fam.curve(np.zeros(fam.dim + 1))


def test_bounds_are_documented_values():
    serp = make_family("serpenoid", 8, 1.0)
    bounds = {p.name: (p.low, p.high) for p in serp.params}
    assert bounds == {
        "amplitude": (0.1, 1.0),
        "waves": (0.5, 2.0),
        "turn": (-1.5, 1.5),
        "frequency": (-1.5, 1.5),
    }
    roll = make_family("rolling", 8, 1.0)
    assert {p.name: (p.low, p.high) for p in roll.params} == {
        "bend": (0.5, 3.0),
        "frequency": (-1.5, 1.5),
    }


@pytest.mark.parametrize("case", CASES, ids=case_id)
@PROPERTY
@given(data=st.data())
def test_every_curve_fits_its_snake(case, data):
    name, kw = case
    n_seg = data.draw(st.integers(2, 16), label="n_segments")
    length = data.draw(st.floats(0.2, 3.0), label="length")
    fam = make_family(name, n_seg, length, **kw)
    u = np.array(data.draw(st.lists(st.floats(-1, 1), min_size=fam.dim, max_size=fam.dim)))
    phase = data.draw(st.floats(-20, 20), label="phase")
    curve = fam.curve(fam.from_normalized(u), phase)
    assert isinstance(curve, Curve) and curve.batch_size == 1
    lengths = links(n_seg, length)
    fit = discretize(curve, lengths, theta_x0="upright")  # raises CurveTooShortError otherwise
    # the shape frame: head at the origin (and, for curvature-defined curves, body along +x)
    np.testing.assert_allclose(fit.points[0], 0.0, atol=1e-15)
    assert np.all(np.isfinite(fit.joint_angles))
    if isinstance(curve, IntegratedCurve):
        assert curve.t_span == (0.0, pytest.approx(EXTENSION * length))
        np.testing.assert_allclose(curve.derivative(np.array([0.0]))[0], [1, 0, 0], atol=1e-12)


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_extreme_parameters_fit(case):
    # every corner of the parameter box (capped at 64 corners) fits the snake
    name, kw = case
    for n_seg in (2, 3, 8, 16):
        fam = make_family(name, n_seg, 1.0, **kw)
        rng = np.random.default_rng(n_seg)
        corners = rng.choice([-1.0, 1.0], size=(64, fam.dim))
        curves = fam.curve(fam.from_normalized(corners), rng.uniform(-np.pi, np.pi, 64))
        bf = discretize_batch(curves, links(n_seg, 1.0), theta_x0="upright")
        assert np.all(np.isfinite(bf.joint_angles))


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_batched_curve_equals_single(case):
    name, kw = case
    fam = make_family(name, 6, 0.8, **kw)
    rng = np.random.default_rng(3)
    params = fam.from_normalized(rng.uniform(-1, 1, (4, fam.dim)))
    phases = rng.uniform(-3, 3, 4)
    batch = fam.curve(params, phases)
    assert batch.batch_size == 4
    t = np.linspace(*batch.t_span, 50)
    pts = batch(np.tile(t, (4, 1)))
    for b in range(4):
        single = fam.curve(params[b], phases[b])
        ts = t[t <= single.t_span[1]]
        np.testing.assert_allclose(single(ts), pts[b, : ts.size], atol=1e-12)
    # a scalar phase broadcasts over the batch
    same = fam.curve(params, 0.5)
    np.testing.assert_allclose(same[2](t[:10]), fam.curve(params[2], 0.5)(t[:10]), atol=1e-12)


def body_rates(curve: IntegratedCurve) -> np.ndarray:
    """Mean body-frame rates over each grid step: R_i^T R_(i+1) = exp(h [w]x), by the log map.

    For planar rates (or rates of fixed direction) this is exactly the mean of the rates over
    the step, up to the integrator's quadrature error.
    """
    h = curve.length / curve.n_steps
    frames = curve.frame(np.arange(curve.n_steps + 1) * h)[0]
    rel = np.swapaxes(frames[:-1], -1, -2) @ frames[1:]
    vee = np.stack(
        [rel[:, 2, 1] - rel[:, 1, 2], rel[:, 0, 2] - rel[:, 2, 0], rel[:, 1, 0] - rel[:, 0, 1]],
        axis=1,
    )
    sin = 0.5 * np.linalg.norm(vee, axis=1)
    cos = 0.5 * (np.trace(rel, axis1=1, axis2=2) - 1.0)
    angle = np.arctan2(sin, cos)
    scale = np.where(sin > 1e-15, angle / np.where(sin > 1e-15, 2 * sin, 1.0), 0.5)
    return vee * scale[:, None] / h


def heading_rate(curve: Curve, s: np.ndarray, h: float = 1e-4) -> np.ndarray:
    """Curvature in the x-y plane, d(heading)/ds, by central differences of the tangent angle."""
    t1 = curve.derivative(s - h)
    t2 = curve.derivative(s + h)
    a1, a2 = np.arctan2(t1[:, 1], t1[:, 0]), np.arctan2(t2[:, 1], t2[:, 0])
    return ((a2 - a1 + np.pi) % (2 * np.pi) - np.pi) / (2 * h)


@pytest.mark.parametrize("freq", [-1.2, -0.3, 0.4, 1.5])
def test_serpenoid_wave_travels_head_to_tail(freq):
    length = 1.0
    fam = make_family("serpenoid", 10, length)
    params = np.array([0.7, 1.5, 0.0, freq])
    rate = fam.phase_rate(params)[0]
    speed = fam.wave_speed(params)[0]
    assert np.sign(rate) == np.sign(freq) and np.sign(speed) == np.sign(freq)
    assert rate == pytest.approx(2 * np.pi * freq)
    assert speed == pytest.approx(freq * length / 1.5)
    # after dt the curvature pattern is the one at time 0 moved by speed * dt along the body;
    # dt is chosen so that this is exactly 4 grid steps
    now = fam.curve(params, 0.3)
    h = now.length / now.n_steps
    dt = 4 * h / abs(speed)
    later = fam.curve(params, 0.3 + rate * dt)
    k_now, k_later = body_rates(now)[:, 2], body_rates(later)[:, 2]
    if freq > 0:  # head to tail: the pattern moves to larger s
        np.testing.assert_allclose(k_later[4:], k_now[:-4], atol=1e-9)
    else:
        np.testing.assert_allclose(k_later[:-4], k_now[4:], atol=1e-9)
    # and it is the documented kappa = -A b sin(b s - phase): its mean over each grid step is
    # A (cos(b s_(i+1) - phase) - cos(b s_i - phase)) / h
    b = 2 * np.pi * 1.5 / length
    nodes = np.arange(now.n_steps + 1) * h
    mean = 0.7 * np.diff(np.cos(b * nodes - 0.3)) / h
    np.testing.assert_allclose(k_now, mean, atol=1e-6)


def test_serpenoid_heading_and_turn():
    fam = make_family("serpenoid", 8, 2.0)
    amp, waves, turn = 0.6, 1.0, 1.2
    curve = fam.curve(np.array([amp, waves, turn, 0.5]), 0.0)
    s = np.linspace(0, 2.0, 41)
    tan = curve.derivative(s)
    heading = np.unwrap(np.arctan2(tan[:, 1], tan[:, 0]))
    b = 2 * np.pi * waves / 2.0
    expected = amp * np.cos(b * s) - amp + turn * s / 2.0
    np.testing.assert_allclose(heading, expected, atol=1e-5)
    assert np.all(curve(s)[:, 2] == 0.0)


@pytest.mark.parametrize("freq", [-1.0, 0.8])
def test_sidewinding_waves_travel_together(freq):
    fam = make_family("sidewinding", 10, 1.0)
    params = np.array([0.5, 0.3, 1.2, 0.8, freq])
    rate, speed = fam.phase_rate(params)[0], fam.wave_speed(params)[0]
    assert rate == pytest.approx(2 * np.pi * freq) and speed == pytest.approx(freq / 1.2)
    assert np.sign(speed) == np.sign(freq)
    curve = fam.curve(params, 0.4)
    assert np.max(np.abs(curve(np.linspace(0, 1.5, 50))[:, 2])) > 1e-3  # out of the plane
    # pick dt so that the wave moves by exactly 4 grid steps; then the body-frame rates of both
    # waves are the ones of phase 0.4 shifted by 4 nodes towards the tail
    h = curve.length / curve.n_steps
    dt = 4 * h / abs(speed)
    later = fam.curve(params, 0.4 + rate * dt)
    w_now, w_later = body_rates(curve), body_rates(later)
    if speed > 0:
        np.testing.assert_allclose(w_later[4:, 1:], w_now[:-4, 1:], atol=1e-3)
    else:
        np.testing.assert_allclose(w_later[:-4, 1:], w_now[4:, 1:], atol=1e-3)
    assert np.max(np.abs(w_now[:, 1])) > 0.5 and np.max(np.abs(w_now[:, 2])) > 1.0
    # no twist beyond the O(h^2) one of a step rotation with non-commuting rates
    np.testing.assert_allclose(w_now[:, 0], 0.0, atol=1e-2)


def test_families_without_phase():
    for name in ("bezier", "modes"):
        fam = make_family(name, 8, 1.0, travelling=False)
        p = fam.from_normalized(np.zeros(fam.dim))
        assert not fam.has_phase
        np.testing.assert_array_equal(fam.phase_rate(p), [0.0])
        assert np.isnan(fam.wave_speed(p)[0])
        # the phase does not change the curve
        t = np.linspace(0, 1, 9)
        np.testing.assert_array_equal(fam.curve(p, 0.0)(t), fam.curve(p, 2.0)(t))
    roll = make_family("rolling", 8, 1.0)
    p = np.array([2.0, -0.5])
    assert roll.phase_rate(p)[0] == pytest.approx(-np.pi)
    assert np.isnan(roll.wave_speed(p)[0])
    t = np.linspace(0, 1.5, 9)
    np.testing.assert_array_equal(roll.curve(p, 0.0)(t), roll.curve(p, 1.0)(t))


def test_rolling_is_an_arc_with_the_given_bend():
    fam = make_family("rolling", 8, 1.0)
    curve = fam.curve(np.array([2.5, 0.0]))
    tan = curve.derivative(np.array([0.0, 1.0]))
    assert np.arctan2(tan[1, 1], tan[1, 0]) == pytest.approx(2.5, abs=1e-6)
    k = 2.5
    s = np.linspace(0, 1.5, 31)
    exact = np.stack([np.sin(k * s) / k, (1 - np.cos(k * s)) / k, 0 * s], 1)
    np.testing.assert_allclose(curve(s), exact, atol=1e-8)


def test_helix_is_a_coil_of_the_given_radius_and_rise():
    fam = make_family("helix", 8, 1.0)
    assert {p.name: (p.low, p.high) for p in fam.params} == {
        "radius": (0.55 * 1.0 / 8, 0.25),  # a segment (1/8 m) is a chord: at most the diameter
        "pitch": (0.0, 0.3),
        "frequency": (-1.0, 1.0),
    }
    radius, rise = 0.1, 0.2
    curve = fam.curve(np.array([radius, rise, 0.0]))
    s = np.linspace(0.0, 1.0, 201)
    p = curve(s)
    # by arc length: unit speed; every point at the radius from the vertical axis (0, R)
    np.testing.assert_allclose(np.linalg.norm(curve.derivative(s), axis=1), 1.0, atol=1e-9)
    np.testing.assert_allclose(np.hypot(p[:, 0], p[:, 1] - radius), radius, atol=1e-9)
    # it starts at the head heading along +x and rises `rise` per turn
    np.testing.assert_allclose(p[0], 0.0, atol=1e-12)
    turn = 2 * np.pi * np.hypot(radius, rise / (2 * np.pi))  # arc length of one turn
    assert curve(np.array([turn]))[0] == pytest.approx([0.0, 0.0, rise], abs=1e-9)


def test_bezier_family_control_points():
    fam = make_family("bezier", 8, 2.0, degree=3, travelling=False)
    u = np.zeros(9)
    curve = fam.curve(fam.from_normalized(u))
    assert isinstance(curve, BezierCurve)
    # the rest shape is a straight line along x of length 1.2 L, plus a tail of L
    np.testing.assert_allclose(curve.control_points[0, 0], 0.0)
    np.testing.assert_allclose(curve.control_points[0, -1], [2.4, 0, 0])
    end = curve(np.array([curve.t_span[1]]))[0]
    np.testing.assert_allclose(end, [4.4, 0, 0], atol=1e-12)
    # degenerate end tangent is nudged so the tail exists
    p = fam.from_normalized(u).reshape(3, 3)
    p[2] = p[1]
    curve = fam.curve(p.ravel())
    assert curve.t_span[1] > 1.0


def test_modes_curvature_is_the_modal_sum():
    fam = make_family("modes", 8, 1.0, n_yaw=3, n_pitch=2, travelling=False)
    a = np.array([2.0, -1.0, 0.5, 1.5, -0.7])
    curve = fam.curve(a)
    h = curve.length / curve.n_steps
    s = (np.arange(curve.n_steps) + 0.5) * h
    w = body_rates(curve)
    # yaw and pitch rates do not commute, so the step rotation is their mean only to O(h^2)
    # (h = 2 / 64 here)
    yaw = a[0] + a[1] * np.cos(np.pi * s) + a[2] * np.cos(2 * np.pi * s)
    pitch = a[3] + a[4] * np.cos(np.pi * s)
    np.testing.assert_allclose(w[:, 2], yaw, atol=5e-3)
    np.testing.assert_allclose(w[:, 1], pitch, atol=5e-3)
    np.testing.assert_allclose(w[:, 0], 0.0, atol=5e-3)
    # yaw only: exact step means of the modal sum
    planar = make_family("modes", 8, 1.0, n_yaw=3, n_pitch=0, travelling=False).curve(a[:3])
    nodes = np.arange(planar.n_steps + 1) * h
    integral = a[0] * nodes + a[1] * np.sin(np.pi * nodes) / np.pi
    integral = integral + a[2] * np.sin(2 * np.pi * nodes) / (2 * np.pi)
    np.testing.assert_allclose(body_rates(planar)[:, 2], np.diff(integral) / h, atol=1e-8)
    kmax = 1.2 * 8 / 1.0
    assert fam.params[0].high == pytest.approx(kmax / 3)
    assert fam.params[3].high == pytest.approx(kmax / 2)


def bending_rates(fam, params, phase, s):
    """The family's bending-rate function ``omega(s)`` for ``params`` at ``phase``."""
    captured = {}
    fam.integrated_curve = lambda omega, batch: captured.setdefault("omega", omega)
    try:
        fam.curve(params, phase)
    finally:
        del fam.integrated_curve
    return captured["omega"](np.asarray(s, dtype=float))


def test_travelling_modes_shift_the_static_pattern_towards_the_tail():
    static = make_family("modes", 8, 1.0, travelling=False)
    moving = make_family("modes", 8, 1.0)
    a = np.array([2.0, -1.0, 0.5, 1.5, -0.7])
    s = np.linspace(0.3, 1.9, 40)
    for phase in (0.0, 1.0, np.pi):
        shift = phase / np.pi  # 2 L per cycle, L = 1
        w_moving = bending_rates(moving, np.append(a, 0.5), phase, s)
        w_static = bending_rates(static, a, 0.0, s - shift)
        np.testing.assert_allclose(w_moving, w_static, atol=1e-9)
    p = moving.from_normalized(np.full(moving.dim, 0.5))
    assert moving.wave_speed(p)[0] == pytest.approx(p[-1] * 2.0)
    assert moving.phase_rate(p)[0] == pytest.approx(2 * np.pi * p[-1])


def test_travelling_bezier_starts_as_the_bezier_and_repeats_its_bend():
    fam = make_family("bezier", 8, 1.0)
    rng = np.random.default_rng(2)
    for _ in range(3):
        p = fam.from_normalized(rng.uniform(-0.7, 0.7, fam.dim))
        p[1] = p[2] = 0.0  # P_1 on the x axis: the Bezier starts along +x like the rebuilt curve
        bez = fam._bezier(p[None])
        t = np.linspace(0.0, 1.0, 60)
        pts = np.asarray(bez(t)).reshape(-1, 3)
        arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
        rebuilt = np.asarray(fam.curve(p, 0.0)(arc)).reshape(-1, 3)
        # at phase 0 the travelling curve is the Bezier (to its sampling), in 3-D
        np.testing.assert_allclose(rebuilt, pts, atol=2e-3)
        period = fam.period(p)[0]
        assert period == pytest.approx(arc[-1], rel=1e-3)
        # a full cycle of phase shifts the pattern by one period: the same curve again
        t2 = np.linspace(0.0, 1.5, 40)
        np.testing.assert_allclose(fam.curve(p, 2 * np.pi)(t2), fam.curve(p, 0.0)(t2), atol=1e-9)
        assert fam.wave_speed(p)[0] == pytest.approx(p[-1] * period)


@pytest.mark.parametrize("case", CASES, ids=case_id)
def test_starting_gait_is_an_action_and_a_wave_where_the_centre_is_frozen(case):
    name, kw = case
    fam = make_family(name, 8, 1.0, **kw)
    u = fam.starting_gait()
    assert u.shape == (fam.dim,) and np.all(np.abs(u) <= 1.0)
    centre_is_frozen = name in ("bezier", "modes")
    if not (centre_is_frozen and kw.get("travelling", True)):
        np.testing.assert_array_equal(u, np.zeros(fam.dim))  # the base class's centre
        return
    if kw.get("degree", 4) < 3 or kw.get("n_yaw", 3) < 2:
        return  # a line, one arc or one constant-curvature mode: no wave to start from
    p = fam.from_normalized(u)
    assert fam.wave_speed(p)[0] > 0  # travels head to tail
    s = np.linspace(0.0, 1.0, 50)
    pts = np.asarray(fam.curve(p, 0.0)(s)).reshape(-1, 3)
    assert np.ptp(pts[:, 1]) > 0.05  # a bent body, not the straight centre
    # the wave moves: a quarter cycle later the body has another shape
    later = np.asarray(fam.curve(p, np.pi / 2)(s)).reshape(-1, 3)
    assert np.max(np.abs(later - pts)) > 0.01


def test_sidewinding_turn_is_an_opt_in_yaw_bias():
    plain, steer = make_family("sidewinding", 8, 1.0), make_family("sidewinding", 8, 1.0, turn=True)
    assert [p.name for p in plain.params] == [
        "amplitude_h",
        "amplitude_v",
        "waves",
        "offset",
        "frequency",
    ]
    assert [p.name for p in steer.params][4:] == ["turn", "frequency"]
    gait = np.array([0.4, 0.3, 1.2, -2.5, 0.9])
    s = np.linspace(0.0, 1.0, 21)
    with_zero = steer.curve(np.insert(gait, 4, 0.0), 0.3)
    np.testing.assert_allclose(with_zero(s), plain.curve(gait, 0.3)(s), atol=1e-12)
    assert steer.phase_rate(np.insert(gait, 4, 0.7))[0] == pytest.approx(2 * np.pi * 0.9)
    # a turn adds turn / L of yaw rate along the whole body and leaves the pitch waves alone
    w0, w1 = body_rates(with_zero), body_rates(steer.curve(np.insert(gait, 4, 0.8), 0.3))
    np.testing.assert_allclose(w1[:, 2] - w0[:, 2], 0.8, atol=0.05)
    np.testing.assert_allclose(w1[:, 1], w0[:, 1], atol=0.05)
