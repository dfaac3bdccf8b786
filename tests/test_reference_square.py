"""Tests of the square-wave quasi-static reference :mod:`beamloco.references.square` (numpy only, fast)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from beamloco.actuation import SquareWave
from beamloco.references.square import (
    CORNER_GAIN,
    beam_on_rigid_ground,
    coulomb_translation,
    creep_bump,
    creep_quasi_static,
    field_integral,
    ground_frame_shape,
    lift_span,
    planar_quasi_static,
    region_share_pressure,
    self_crossing,
    square_pieces,
    square_shape,
    squirm_beam_loads,
    squirm_closed_form,
    squirm_load_share,
    squirm_quasi_static,
    squirm_share_threshold,
    squirm_share_threshold_estimate,
    squirm_tail_closed_form,
    turnover_quasi_static,
    weight_per_length,
    weighted_median,
)

T_SQUIRM, DELTA = 0.24, 1.0 / 3.0


# ------------------------------------------------------------------------------------------------- field and shape
@pytest.mark.parametrize("profile", ["uniform", "extend-middle"])
@pytest.mark.parametrize("direction", [1, -1])
def test_pieces_match_the_pattern(profile, direction):
    pat = SquareWave(amplitude=0.2, profile=profile, direction=direction)
    rng = np.random.default_rng(1)
    s = rng.uniform(0, 1, 400)
    for t in rng.uniform(0, 3, 25):
        h = np.zeros_like(s)
        for lo, hi, v in square_pieces(pat, t):
            h += v * ((s >= lo) & (s < hi))
        np.testing.assert_array_equal(h, pat.profile_at(s, t))


def test_field_integral_is_the_region_measure():
    pat = SquareWave(amplitude=0.2)
    for t, ell in [(0.0, 0.0), (0.125, 1 / 6), (0.5, DELTA), (0.875, 1 / 6)]:
        assert field_integral(square_pieces(pat, t), np.array([1.0]))[0] == pytest.approx(ell, abs=1e-12)


def test_square_shape_is_an_exact_arc():
    """Uniform bending region in the middle: nodes on a circle of radius h / 2T, turning angle -2 T delta / h."""
    pat = SquareWave(amplitude=0.24)
    s = np.linspace(0, 1, 31)  # nodes 10..20 in the region [1/3, 2/3]
    r, th = square_shape(pat, 0.5, s)
    radius = 0.05 / (2 * 0.24)
    assert th[-1] == pytest.approx(-2 * 0.24 * DELTA / 0.05, abs=1e-12)
    centre = r[10] + radius * np.array([0.0, -1.0])  # clockwise turn: centre below the tangent +x
    np.testing.assert_allclose(np.hypot(*(r[10:21] - centre).T), radius, atol=1e-12)
    assert np.allclose(r[:11, 1], 0.0) and np.allclose(np.diff(r[:11, 0]), 1 / 30)
    straight, _ = square_shape(pat, 0.0, s)
    np.testing.assert_allclose(straight, np.c_[s, 0 * s], atol=1e-15)


def test_self_crossing():
    assert not self_crossing(np.c_[np.linspace(0, 1, 20), np.zeros(20)])
    assert self_crossing(np.array([[0, 0], [1, 0], [1, 1], [0.5, -1.0]]))


# ------------------------------------------------------------------------------------------------- 1D Coulomb
def test_weighted_median_and_coulomb_translation():
    assert weighted_median(np.array([3.0, 1.0, 2.0]), np.array([1.0, 1.0, 1.0])) == 2.0
    assert weighted_median(np.array([0.0, 5.0]), np.array([0.6, 0.4])) == 0.0
    # the heavier group sticks: translation cancels its displacement
    dx = np.r_[np.zeros(10), np.full(5, 0.3)]
    assert coulomb_translation(dx, np.r_[np.ones(10), np.full(5, 3.0)]) == pytest.approx(-0.3)
    assert coulomb_translation(dx, np.ones(15)) == pytest.approx(0.0)


def test_pressure_share():
    assert region_share_pressure(DELTA, 0.7, DELTA) == pytest.approx(0.7)
    assert region_share_pressure(0.0, 0.7, DELTA) == 0.0
    assert region_share_pressure(0.1, 1.0, DELTA) == 1.0
    assert region_share_pressure(0.1, DELTA, DELTA) == pytest.approx(0.1)  # equal pressures: the length fraction


def test_squirm_closed_form_limits():
    assert squirm_closed_form(T_SQUIRM, DELTA, 1.0)["displacement"] == pytest.approx(T_SQUIRM)
    assert squirm_closed_form(T_SQUIRM, DELTA, 0.0)["displacement"] == pytest.approx(-T_SQUIRM * DELTA)
    assert squirm_closed_form(T_SQUIRM, DELTA, 0.8, "constant")["displacement"] == pytest.approx(T_SQUIRM)
    for w in (0.3, 0.6, 0.9):
        assert squirm_closed_form(1e-9, DELTA, w)["displacement"] == pytest.approx(0.0, abs=1e-9)
        # linear in T
        assert squirm_closed_form(0.2, DELTA, w)["displacement"] == pytest.approx(
            2 * squirm_closed_form(0.1, DELTA, w)["displacement"])
    # the pressure model interpolates from T (w = 1) to T (1 - 2 delta) at w -> 1/2+, then jumps to -T delta
    assert squirm_closed_form(T_SQUIRM, DELTA, 0.5 + 1e-9)["displacement"] == pytest.approx(T_SQUIRM / 3, rel=1e-6)
    assert squirm_closed_form(T_SQUIRM, DELTA, 0.5)["displacement"] == pytest.approx(-T_SQUIRM * DELTA)


@pytest.mark.parametrize("share,model", [(1.0, "pressure"), (0.8, "pressure"), (0.6, "pressure"), (0.4, "pressure"),
                                         (0.0, "pressure"), (0.9, "constant"), (0.2, "constant")])
def test_squirm_tracking_equals_closed_form(share, model):
    """Material-point tracking (weighted median, no phase analysis) = the closed form, at every phase."""
    n, steps = 240, 480
    res = squirm_quasi_static(T_SQUIRM, DELTA, share, model, n_segments=n, steps_per_cycle=steps)
    closed = squirm_closed_form(T_SQUIRM, DELTA, share, model)["displacement"]
    tol = T_SQUIRM * 3 * (1 / n + (1 + DELTA) / steps)  # a switching instant is resolved to a step / a node
    assert res["displacement"] == pytest.approx(closed, abs=tol)
    tail = squirm_tail_closed_form(res["t_bar"], T_SQUIRM, DELTA, share, model)
    assert np.abs(res["tail"] - tail).max() < tol
    assert res["spread"] < 1e-12  # every material point moves alike over a cycle


def test_squirm_points_move_as_derived():
    """Region sticking: a point at s has moved T s when the region's front reaches it, and stays put while the
    region passes; outside sticking: it moves back by T delta while the region passes, and only then."""
    n, steps = 120, 640
    for share, before, during in [(1.0, lambda s: T_SQUIRM * s, 0.0), (0.0, lambda s: 0 * s, -T_SQUIRM * DELTA)]:
        res = squirm_quasi_static(T_SQUIRM, DELTA, share, "constant", n_segments=n, steps_per_cycle=steps)
        disp = res["x"] - res["x"][0]
        s = res["s_bar"]
        v = 1 + DELTA
        for i in (30, 60, 90):
            k_in = int(round(s[i] / v * steps))  # front reaches s_i
            k_out = int(round((s[i] + DELTA) / v * steps))  # back passes s_i
            assert disp[k_in, i] == pytest.approx(before(s[i]), abs=2e-3)
            assert disp[k_out, i] - disp[k_in, i] == pytest.approx(during, abs=2e-3)


def test_squirm_direction_flips_with_the_stuck_part():
    forward = squirm_quasi_static(T_SQUIRM, DELTA, 0.9, n_segments=120, steps_per_cycle=240)["displacement"]
    backward = squirm_quasi_static(T_SQUIRM, DELTA, 0.1, n_segments=120, steps_per_cycle=240)["displacement"]
    assert forward > 0.15 and backward == pytest.approx(-T_SQUIRM * DELTA, abs=2e-3)
    # a contraction wave reverses both
    assert squirm_quasi_static(-T_SQUIRM, DELTA, 0.9, n_segments=120, steps_per_cycle=240)["displacement"] < -0.15


# ------------------------------------------------------------------------------------------------- load share
def _flat_kkt(res, gap, weight, length):
    lam, w = res["reactions"], res["w"]
    assert lam.sum() == pytest.approx(weight * length, rel=1e-6)
    assert lam.min() >= -1e-9 * weight and (w - gap).min() >= -1e-12
    assert np.abs(lam * (w - gap)).max() < 1e-9 * weight


def test_beam_on_flat_ground_carries_its_weight_uniformly():
    q = weight_per_length()
    res = beam_on_rigid_ground(np.zeros(101), bending_stiffness=5.0, weight=q)
    _flat_kkt(res, np.zeros(101), q, 1.0)
    np.testing.assert_allclose(res["w"], 0.0, atol=1e-15)
    np.testing.assert_allclose(res["reactions"][1:-1], q / 100, rtol=1e-6)


def test_step_lift_off_matches_the_corner_solution():
    """A long step: lift-off span a on the low side, (sqrt 3 - 1) a on the high side, 0.634 q a moved across."""
    q, ei, step, n, length = weight_per_length(), 0.05, 0.0018, 800, 2.0
    x = np.linspace(0, length, n + 1)
    gap = np.where(x >= 1.0, step, 0.0)
    res = beam_on_rigid_ground(gap, bending_stiffness=ei, weight=q, length=length)
    _flat_kkt(res, gap, q, length)
    a = lift_span(ei, step, q)
    contact = res["active"]
    low = 1.0 - x[contact & (x < 0.999)].max()
    high = x[contact & (x > 1.001)].min() - 1.0
    assert low == pytest.approx(a, rel=0.03)
    assert high == pytest.approx((math.sqrt(3) - 1) * a, rel=0.05)
    moved = (res["reactions"][x >= 1.0].sum() - q * (length - 1.0 + 0.5 * length / n)) / (q * a)
    assert moved == pytest.approx(CORNER_GAIN, rel=0.03)


def test_load_share_limits_and_estimate():
    n = 120
    stiff = squirm_load_share(1e10, -0.3, n_elements=n)["share"]
    assert stiff > 0.999
    assert squirm_load_share(1e10, 0.3, n_elements=n)["share"] < 1e-9
    soft = squirm_load_share(1e2, -0.3, n_elements=n)
    assert soft["share"] == pytest.approx(DELTA, abs=0.04)
    shares = [squirm_load_share(e, -0.3, n_elements=n)["share"] for e in (1e4, 1e5, 1e6, 1e7, 1e8)]
    assert np.all(np.diff(shares) > 0)
    mid = squirm_load_share(1e5, -0.3, n_elements=n)
    assert mid["share"] == pytest.approx(mid["share_estimate"], abs=0.01)
    thin = squirm_load_share(1e5, 0.3, n_elements=n)
    assert thin["share"] == pytest.approx(thin["share_estimate"], abs=0.01)


def test_share_threshold_scales_with_one_over_nu():
    e3 = squirm_share_threshold(-0.3, n_elements=120, rel_tol=1e-3)
    e6 = squirm_share_threshold(-0.6, n_elements=120, rel_tol=1e-3)
    assert e6 == pytest.approx(e3 / 2, rel=2e-3)
    assert e3 == pytest.approx(squirm_share_threshold_estimate(-0.3), rel=0.3)  # 2.0e5 at N = 120, 1.8e5 at 300
    assert squirm_load_share(e3 * 1.05, -0.3, n_elements=120)["share"] > 0.5


def test_squirm_with_beam_loads():
    """Loads from the beam on rigid ground at every instant: thinned region -> -T delta exactly (the region never
    carries half), thickened at E = 1e7 -> with the wave, less than T (partial regions carry less than half)."""
    thin = squirm_quasi_static(T_SQUIRM, DELTA, n_segments=60, steps_per_cycle=121,
                               loads=squirm_beam_loads(1e7, 0.3))["displacement"]
    assert thin == pytest.approx(-T_SQUIRM * DELTA, abs=3e-3)
    thick = squirm_quasi_static(T_SQUIRM, DELTA, n_segments=60, steps_per_cycle=121,
                                loads=squirm_beam_loads(1e7, -0.3))["displacement"]
    assert 0.05 < thick < T_SQUIRM


# ------------------------------------------------------------------------------------------------- creep
def test_creep_bump_shape():
    b = creep_bump(0.16, DELTA)
    assert abs(b["net_angle"]) < 1e-12
    assert b["alpha"] == pytest.approx(0.16 * DELTA / (2 * 0.05))
    for key in ("height", "chord", "excess"):
        assert b[f"{key}_num"] == pytest.approx(b[key], rel=1e-9)
    assert b["height"] == pytest.approx(0.0434009, rel=1e-5)
    assert b["excess"] == pytest.approx(DELTA * (1 - math.sin(b["alpha"]) / b["alpha"]), rel=1e-12)
    assert b["min_z"] > -1e-12  # nothing below the flat parts
    small = creep_bump(0.01, DELTA)
    assert small["excess"] == pytest.approx(DELTA * small["alpha"] ** 2 / 6, rel=1e-3)


def test_creep_tracking_moves_by_the_excess_length():
    res = creep_quasi_static(0.16, DELTA, n_segments=150, steps_per_cycle=300)
    assert res["displacement"] == pytest.approx(res["excess"], rel=1e-3)
    assert res["displacement"] > 0  # with the wave
    assert res["spread"] < 1e-9 and res["max_slide"] < 1e-6  # no ground contact ever slides
    assert res["min_z"] > -1e-9


def test_creep_forming_bump_is_a_lifted_curl():
    """While the bump forms at the tail only the head part touches the ground; the tail end has moved forward by
    the full excess once the bump is complete, and the head end only moves while the bump dissolves."""
    pat = SquareWave(amplitude=0.16, profile="extend-middle")
    s = np.linspace(0, 1, 121)
    v = 1 + DELTA
    for t in np.linspace(0.02, 0.98, 9) * DELTA / v:
        q = ground_frame_shape(pat, t, s)
        ell = v * t
        inside = s < ell - 1e-9
        assert np.all(q[inside, 1] > 0) and np.allclose(q[~inside, 1], 0.0, atol=1e-12)
    res = creep_quasi_static(0.16, DELTA, n_segments=120, steps_per_cycle=240)
    disp = res["x"] - res["x"][0]
    k_formed = int(round(DELTA / v * 240))
    k_leave = int(round(1 / v * 240))
    assert disp[k_formed, 0] == pytest.approx(res["excess"], rel=1e-3)
    assert abs(disp[k_leave, -1]) < 1e-3 * res["excess"] and disp[-1, -1] == pytest.approx(res["excess"], rel=1e-3)


def test_planar_model_reproduces_the_creep():
    """The general planar contact model on the creep pattern: same displacement, no tipping, no slip."""
    res = planar_quasi_static(SquareWave(amplitude=0.16, profile="extend-middle"), n_cycles=1, n_segments=48,
                              steps_per_cycle=120)
    expected = creep_bump(0.16, DELTA)["excess"]
    assert res["cycle_com"][1, 0] - res["cycle_com"][0, 0] == pytest.approx(expected, rel=1e-6)
    assert res["tips"].sum() == 0 and np.nanmax(res["slip"]) < 1e-9
    assert abs(res["cycle_psi"][1]) < 1e-12 and abs(res["cycle_com"][1, 1]) < 1e-12


# ------------------------------------------------------------------------------------------------- turnover
@pytest.fixture(scope="module")
def turnover():
    return turnover_quasi_static(0.24, DELTA, n_cycles=3, n_segments=48, steps_per_cycle=240)


def test_turnover_flips_end_over_end(turnover):
    np.testing.assert_allclose(turnover["displacement"], -1.0, atol=1e-4)
    np.testing.assert_allclose(turnover["rotation"], math.pi, atol=1e-9)
    assert list(turnover["upright"]) == [True, False, True]
    np.testing.assert_allclose(turnover["relative_to_wave"], [-1, 1, -1], atol=1e-4)
    assert turnover["central_angle"] == pytest.approx(3.2)


def test_turnover_periodicity_and_geometry(turnover):
    assert turnover["period"] == 2
    assert turnover["cycle_difference"][2] < 1e-9 < 1e-3 < turnover["cycle_difference"][1]
    assert turnover["min_z"] >= -1e-9 and not turnover["crossed"]
    # the beam lies flat and straight at every cycle's end
    assert np.abs(turnover["nodes"][:, :, 1]).max() < 1e-9
    lengths = np.ptp(turnover["nodes"][:, :, 0], axis=1)
    np.testing.assert_allclose(lengths, 1.0, atol=1e-9)


def test_turnover_needs_more_than_a_half_turn():
    """Below a central angle of pi the hairpin stands on both ends and never turns over (the straight limit:
    nothing moves)."""
    below = turnover_quasi_static(0.2, DELTA, n_cycles=1, n_segments=40, steps_per_cycle=160)
    assert abs(below["rotation"][0]) < 1e-9 and below["displacement"][0] < 0
    still = turnover_quasi_static(0.0, DELTA, n_cycles=1, n_segments=20, steps_per_cycle=40)
    assert abs(still["displacement"][0]) < 1e-12 and abs(still["rotation"][0]) < 1e-12
