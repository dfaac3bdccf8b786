"""Tests of the differential (turning), opposed (spinning) and damaged variants of the quasi-static slithering
reference :mod:`beamloco.references.slither`, and of its optional Winkler load model (numpy only, fast)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from beamloco.actuation import TravellingWave
from beamloco.references.slither import body_shape, slither_reference, turn_summary, winkler_load

GEOM = dict(length=2.0, height=0.05, width=0.05, period=4.0)
COARSE = dict(n_s=201, n_t=100)
SPLIT = dict(edge_tie="split")  # exact discrete symmetries (see the module docstring)


@dataclasses.dataclass(frozen=True)
class SwappedFaces:
    """The given pattern with the left and right faces exchanged: the mirror image of the beam."""

    wave: TravellingWave

    def __call__(self, s_bar, t_bar):
        return self.wave(s_bar, t_bar)[[0, 1, 3, 2]]

    def rate(self, s_bar, t_bar):
        return self.wave.rate(s_bar, t_bar)[[0, 1, 3, 2]]


@dataclasses.dataclass(frozen=True)
class MirroredHead:
    """Head half = the tail half's field reflected about the middle: wave reversed, faces NOT swapped (the mirror
    image of the tail half, unlike ``TravellingWave(opposed=True)``, which turns it by 180 degrees)."""

    wave: TravellingWave

    @staticmethod
    def _src(s_bar):
        s_bar = np.asarray(s_bar, dtype=float)
        return np.where(s_bar >= 0.5, 1.0 - s_bar, s_bar)

    def __call__(self, s_bar, t_bar):
        return self.wave(self._src(s_bar), t_bar)

    def rate(self, s_bar, t_bar):
        return self.wave.rate(self._src(s_bar), t_bar)


def _shape(wave, t_bar=0.13, **kw):
    kw = {"poisson": -0.3, "n_s": 401, **GEOM, **kw}
    return body_shape(wave, t_bar, **kw)


# ---------------------------------------------------------------------------------------- alpha = 1: unchanged model
# Computed by the original (inextensible, quarter-period-rate) code before this extension.
ORIGINAL = [
    (dict(amplitude=0.2, poisson=-0.3),
     dict(V=0.041729132750411686, V_lateral=0.008357970175486291, omega=5.447135336104239e-06,
          heading=0.19795156967284172, V_heading=0.042557914039343336)),
    (dict(amplitude=0.2, poisson=0.3),
     dict(V=-0.005907187521962525, V_lateral=-0.0009263553760594105, omega=1.8684762137236624e-05,
          heading=0.15616253334971467, V_heading=-0.005979380014127942)),
    (dict(amplitude=0.2, poisson=0.0, flat_contact="edges"),
     dict(V=0.010196858608779542, V_lateral=0.0017412386783506042, omega=2.7772516274574e-17,
          heading=0.16913091863993077, V_heading=0.010344459271630664)),
    (dict(amplitude=0.1, n_waves=1.5, poisson=-0.3, n_s=201, n_t=80),
     dict(V=0.039971873075917215, V_lateral=3.747216888993083e-07, omega=3.501985037974737e-06,
          heading=1.7352358915496146e-05, V_heading=0.03997187307640167)),
]


@pytest.mark.parametrize("kw, expected", ORIGINAL)
def test_alpha_one_reproduces_the_original_model(kw, expected):
    r = slither_reference(**kw)
    for key, value in expected.items():
        # to round-off: the shape rate now comes from pattern.rate instead of the quarter-period identity (1 ulp)
        assert r[key] == pytest.approx(value, rel=1e-12, abs=1e-15), key
    assert r["max_axial_strain"] == 0.0
    assert r["load_range"] == (1.0, 1.0)
    assert r["turn_rate"] == r["omega"] * 4.0


def test_alpha_one_is_inextensible():
    wave = TravellingWave(amplitude=0.2, n_waves=2.0)
    for t_bar in (0.0, 0.13, 0.61):
        sh = _shape(wave, t_bar)
        assert np.all(sh.eps_axial == 0.0)
        assert sh.s.size == 401  # no jumps, no split points: the original quadrature
        assert np.all(sh.load == 1.0)


# ------------------------------------------------------------------------------------------- extensible kinematics
@pytest.mark.parametrize("kw, disabled", [(dict(alpha=0.5), None), (dict(alpha=1 / 3, opposed=True), None),
                                          (dict(alpha=0.5), ((0.2, 0.4),))])
def test_extensible_shape_and_exact_rates(kw, disabled):
    wave = TravellingWave(amplitude=0.4, n_waves=2.0, **kw)
    sh = _shape(wave, disabled=disabled)
    assert np.allclose(sh.r @ sh.weights, 0.0, atol=1e-13)  # centre of mass, uniform mass per material length
    assert abs(sh.theta @ sh.weights) < 1e-13
    assert sh.weights.sum() == pytest.approx(2.0, rel=1e-14)
    # axial strain (1 - alpha) T sin / 2, curvature -+(1 + alpha) T sin / d (+ on an opposed head half)
    alpha = kw["alpha"]
    assert np.allclose(2.0 * (1 + alpha) / 0.05 * np.abs(sh.eps_axial), (1 - alpha) * np.abs(sh.kappa), atol=1e-12)
    tail = sh.s < 1.0
    assert np.allclose(-2.0 * (1 + alpha) / 0.05 * sh.eps_axial[tail], (1 - alpha) * sh.kappa[tail], atol=1e-12)
    assert np.max(np.abs(sh.eps_axial)) == pytest.approx(0.5 * (1 - alpha) * 0.4, rel=1e-3)
    # extensible: a segment is (1 + eps) times its material length (trapezoid chord error ~ (kappa ds)^2 / 8)
    seg, ds = np.hypot(*np.diff(sh.r, axis=1)), np.diff(sh.s)
    body = ds > 0  # split points repeat a node
    stretch = 1.0 + 0.5 * (sh.eps_axial[1:] + sh.eps_axial[:-1])
    assert np.allclose(seg[body], (stretch * ds)[body], rtol=1e-3)
    assert not np.allclose(seg[body], ds[body], rtol=1e-2)  # ...which the inextensible rule would fail
    # the rates come from pattern.rate, exact: compare with central differences in time
    h = 1e-6
    sp, sm = _shape(wave, 0.13 + h, disabled=disabled), _shape(wave, 0.13 - h, disabled=disabled)
    same = (sp.edge == sh.edge) & (sm.edge == sh.edge)
    fd = (sp.p - sm.p) / (2 * h * 4.0)
    assert np.max(np.abs(fd - sh.p_dot)[:, same]) < 1e-8 * np.max(np.abs(sh.p_dot))


def test_contact_edge_is_the_more_protruding_one():
    sh = _shape(TravellingWave(amplitude=0.4, n_waves=2.0, alpha=0.25))
    left = 0.3 * (sh.eps_axial - sh.kappa * 0.025) * 0.025  # -nu eps_edge h / 2
    right = 0.3 * (sh.eps_axial + sh.kappa * 0.025) * 0.025
    assert np.allclose(sh.z_edge, np.maximum(left, right), atol=1e-15)
    bent = np.abs(sh.kappa) > 1.0
    assert np.all(sh.edge[bent] == np.where(left > right, 1.0, -1.0)[bent])
    assert np.max(np.abs(sh.eps_axial)) > 0.1  # the axial part is large, and common to both edges


def test_jumps_are_integrated_with_one_sided_limits():
    """An opposed wave's curvature jumps at the middle; the middle node is split, so odd and even n_s agree."""
    wave = TravellingWave(amplitude=0.3, n_waves=2.0, alpha=1 / 3, opposed=True)
    sh = _shape(wave, 0.1)
    assert sh.s.size == 402
    mid = np.flatnonzero(sh.s == sh.s[201])
    assert mid.size == 2 and sh.kappa[mid[0]] == pytest.approx(-sh.kappa[mid[1]])
    assert sh.weights[mid].sum() == pytest.approx(2.0 / 400)
    odd = slither_reference(amplitude=0.3, alpha=1 / 3, opposed=True, n_s=201, n_t=100)["turn_rate"]
    even = slither_reference(amplitude=0.3, alpha=1 / 3, opposed=True, n_s=200, n_t=100)["turn_rate"]
    assert odd == pytest.approx(even, rel=2e-3)


# ----------------------------------------------------------------------------------------- differential: turning
@pytest.fixture(scope="module")
def turn():
    return slither_reference(amplitude=0.4, alpha=0.5, **COARSE, **SPLIT)


def test_differential_wave_turns_and_its_mirror_turns_back(turn):
    assert turn["turn_rate"] < -0.3  # clockwise seen from above: toward the weak (right) face
    assert turn["max_axial_strain"] == pytest.approx(0.1, rel=1e-3)
    mirror = slither_reference(pattern=SwappedFaces(TravellingWave(amplitude=0.4, n_waves=2.0, alpha=0.5)),
                               **COARSE, **SPLIT)
    assert mirror["turn_rate"] == pytest.approx(-turn["turn_rate"], rel=1e-9)
    assert mirror["V_heading"] == pytest.approx(turn["V_heading"], rel=1e-9)
    # -T_max is the same wave half a period later: the same turn, not the mirror
    shifted = slither_reference(amplitude=-0.4, alpha=0.5, **COARSE, **SPLIT)
    assert shifted["turn_rate"] == pytest.approx(turn["turn_rate"], rel=1e-9)
    # quasi-static Coulomb friction is rate independent: the reversed wave retraces the motion backwards
    back = slither_reference(amplitude=0.4, alpha=0.5, direction=-1, **COARSE, **SPLIT)
    assert back["V_heading"] == pytest.approx(-turn["V_heading"], rel=5e-3)
    assert back["turn_rate"] == pytest.approx(-turn["turn_rate"], rel=5e-3)


def test_turn_radius_is_the_circle_through_the_once_per_period_positions(turn):
    x, y, phi = turn["pose"][-1]
    rot = np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])
    points = [np.zeros(2)]
    for _ in range(5):  # every period is the first one rotated by phi and shifted
        points.append(points[-1] + np.linalg.matrix_power(rot, len(points) - 1) @ np.array([x, y]))
    points = np.array(points)
    # circle through three of them
    a, b, c = points[0], points[2], points[4]
    ax, ay, bx, by, cx, cy = *a, *b, *c
    d = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by))
    centre = np.array([((ax**2 + ay**2) * (by - cy) + (bx**2 + by**2) * (cy - ay) + (cx**2 + cy**2) * (ay - by)) / d,
                       ((ax**2 + ay**2) * (cx - bx) + (bx**2 + by**2) * (ax - cx) + (cx**2 + cy**2) * (bx - ax)) / d])
    assert np.allclose(np.hypot(*(points - centre).T), turn["turn_radius"], rtol=1e-9)
    assert turn["turn_radius"] == pytest.approx(turn["path_speed"] / abs(turn["omega"]), rel=1e-12)
    assert turn["drift_per_cycle_over_L"] == pytest.approx(math.hypot(x, y) / 2.0, rel=1e-12)
    assert 0.1 < turn["turn_radius"] < 0.5  # a tight circle: ~0.25 m for a 2 m beam


def test_turn_summary_without_turning():
    pose = np.array([[0.0, 0.0, 0.0], [0.5, 0.1, 0.2], [1.0, 0.0, 0.0]])
    out = turn_summary(pose, 2.0, 4.0)
    assert out["turn_radius"] == math.inf and out["turn_rate"] == 0.0
    assert out["path_speed"] == 0.5 and out["drift_per_cycle_over_L"] == 0.25


def test_edge_tie_rule_only_matters_at_round_off_zero_crossings():
    """The default rule keeps the original numbers; at T_max = 0.4 its random edges on zero crossings show as a
    spurious turn of the symmetric wave, which "split" removes."""
    sign = slither_reference(amplitude=0.4, alpha=1.0)
    split = slither_reference(amplitude=0.4, alpha=1.0, **SPLIT)
    assert abs(sign["turn_rate"]) > 1e-3
    assert abs(split["turn_rate"]) < 1e-9
    assert split["V_heading"] == pytest.approx(sign["V_heading"], rel=1e-2)


# --------------------------------------------------------------------------------------------- opposed: spinning
@pytest.fixture(scope="module")
def spin():
    return {alpha: slither_reference(amplitude=0.3, alpha=alpha, opposed=True, **COARSE, **SPLIT)
            for alpha in (0.0, 1 / 3, 2 / 3, 1.0)}


def test_opposed_wave_spins_in_place(spin):
    r = spin[1 / 3]
    assert r["turn_rate"] < -0.2
    assert r["drift_per_cycle_over_L"] < 1e-12  # point symmetry about the middle: thrusts cancel
    assert np.max(np.abs(r["u"][:, :2])) < 1e-12  # ...at every instant
    sign = slither_reference(amplitude=0.3, alpha=1 / 3, opposed=True, **COARSE)
    assert sign["drift_per_cycle_over_L"] < 1e-4
    assert sign["turn_rate"] == pytest.approx(r["turn_rate"], rel=1e-2)
    # the mirror image (head wave reversed, faces kept) cancels the moments too
    mirror = slither_reference(pattern=MirroredHead(TravellingWave(amplitude=0.3, n_waves=2.0, alpha=1 / 3)),
                               **COARSE, **SPLIT)
    assert abs(mirror["turn_rate"]) < 1e-9
    assert np.max(np.abs(mirror["u"][:, 2])) < 1e-9


def test_spin_rate_against_alpha(spin):
    """Paper: the smaller alpha, the faster the spin.  The model agrees from alpha = 1 (no spin) down to 1/3 but
    peaks there: at alpha = 0 the curvature (1 + alpha) T / d is smaller and the spin slows (pinned)."""
    rate = {a: abs(r["turn_rate"]) for a, r in spin.items()}
    assert rate[1.0] < 1e-9
    assert rate[2 / 3] > 0.15
    assert rate[1 / 3] > 1.2 * rate[2 / 3]
    assert rate[1 / 3] > rate[0.0] > rate[2 / 3]  # disagreement with the paper at alpha = 0


def test_spin_rate_against_width(spin):
    """Paper: a wider beam spins faster.  The model agrees at a fixed curvature amplitude (T_max proportional to d)
    and disagrees at a fixed strain T_max (a wider beam then bends less)."""
    kw = dict(alpha=1 / 3, opposed=True, **COARSE, **SPLIT)
    base = abs(spin[1 / 3]["turn_rate"])
    fixed_strain = {d: abs(slither_reference(amplitude=0.3, width=d, **kw)["turn_rate"]) for d in (0.025, 0.1)}
    assert fixed_strain[0.025] > 2 * base > 4 * fixed_strain[0.1]
    fixed_curvature = {d: abs(slither_reference(amplitude=0.3 * d / 0.05, width=d, **kw)["turn_rate"])
                       for d in (0.025, 0.1)}
    assert fixed_curvature[0.025] < 0.6 * base < 0.4 * fixed_curvature[0.1]


# --------------------------------------------------------------------------------------------- damaged stretches
def test_damaged_stretch_of_no_length_is_intact():
    intact = slither_reference(amplitude=0.2, **COARSE)
    for disabled in ((), [], (0.1001, 0.1002)):  # the last one holds no node (spacing 0.005)
        r = slither_reference(amplitude=0.2, disabled=disabled, **COARSE)
        assert np.array_equal(r["u"], intact["u"])


def test_damaged_stretch_is_passive_and_straight():
    wave = TravellingWave(amplitude=0.2, n_waves=2.0)
    sh = _shape(wave, 0.3, disabled=(0.2, 0.4))
    inside = (sh.s > 0.4) & (sh.s < 0.8)
    assert np.all(sh.kappa[inside] == 0.0) and np.all(sh.eps_axial[inside] == 0.0)
    assert np.ptp(sh.theta[inside]) < 1e-14  # straight
    assert sh.s.size == 403  # both ends of the stretch: one-sided limits
    assert np.max(np.abs(sh.kappa[~inside])) > 7.0


def test_damaged_stretch_slows_the_beam():
    intact = slither_reference(amplitude=0.2, **COARSE, **SPLIT)["V_heading"]
    tail = slither_reference(amplitude=0.2, disabled=(0.0, 0.2), **COARSE, **SPLIT)
    head = slither_reference(amplitude=0.2, disabled=(0.8, 1.0), **COARSE, **SPLIT)
    assert 0.5 < tail["V_heading"] / intact < 0.85
    # time reversal (rate-independent friction) + relabelling s -> L - s: a damaged head = a damaged tail
    assert head["V_heading"] == pytest.approx(tail["V_heading"], rel=1e-3)
    assert abs(tail["turn_rate"]) < 1e-9  # the damage keeps the half-period mirror symmetry
    longer = slither_reference(amplitude=0.2, disabled=(0.0, 0.3), **COARSE, **SPLIT)["V_heading"]
    assert 0.0 < longer < tail["V_heading"]


# -------------------------------------------------------------------------------------------------- convergence
def test_turn_rate_converges_in_n_s_and_n_t():
    kw = dict(amplitude=0.4, alpha=0.5)
    base = slither_reference(**kw)["turn_rate"]
    finer_s = slither_reference(n_s=801, **kw)["turn_rate"]
    finer_t = slither_reference(n_t=400, **kw)["turn_rate"]
    assert abs(finer_s / base - 1) < 0.01
    assert abs(finer_t / base - 1) < 0.01
    assert base < -0.4


# ------------------------------------------------------------------------------------------------- Winkler load
def test_winkler_fit_balances_weight_and_tilt():
    sh = _shape(TravellingWave(amplitude=0.4, n_waves=2.0, alpha=0.5), load="winkler")
    assert sh.weights.sum() == pytest.approx(2.0, rel=1e-10)
    assert np.allclose(sh.p @ sh.weights, 0.0, atol=1e-11)  # no tilting moment about the centre of mass
    assert 0.3 < sh.load.min() < 0.9 < 1.1 < sh.load.max()  # extended, outer edges sink more and carry more
    # linear in z where nothing clips: load - 1 = (z_edge - plane) / sink with a plane in p
    basis = np.vstack([np.ones_like(sh.z_edge), sh.p])
    coef = np.linalg.lstsq(basis.T, sh.z_edge - 0.003 * (sh.load - 1.0), rcond=None)[0]
    assert np.allclose(basis.T @ coef, sh.z_edge - 0.003 * (sh.load - 1.0), atol=1e-13)


def test_winkler_clips_and_still_balances():
    sh = _shape(TravellingWave(amplitude=0.4, n_waves=2.0, alpha=0.5), load="winkler", foot_sink=2e-4)
    assert np.any(sh.load == 0.0)
    base = _shape(TravellingWave(amplitude=0.4, n_waves=2.0, alpha=0.5))
    quad = base.weights
    load = winkler_load(quad, base.z_edge, base.p, 2e-4)
    assert np.allclose(load, sh.load)
    assert (quad * load).sum() == pytest.approx(2.0, rel=1e-10)
    assert np.allclose(base.p @ (quad * load), 0.0, atol=1e-11)


def test_winkler_is_uniform_without_protrusion():
    kw = dict(amplitude=0.2, poisson=0.0, **COARSE)
    a, b = slither_reference(**kw), slither_reference(load="winkler", **kw)
    assert b["load_range"] == pytest.approx((1.0, 1.0), abs=1e-12)
    assert b["V"] == pytest.approx(a["V"], rel=1e-9)


def test_winkler_changes_the_turn_rate(turn):
    """The modelling question: soft foot springs and the Poisson drop of the contact edge redistribute the weight
    (toward the extended, strongly bent stretches).  Pinned: it slows the turn by ~15 % at alpha = 1/2."""
    soft = slither_reference(amplitude=0.4, alpha=0.5, load="winkler", **COARSE, **SPLIT)
    ratio = soft["turn_rate"] / turn["turn_rate"]
    assert 0.75 < ratio < 0.95
    assert soft["V_heading"] > 2 * turn["V_heading"]


# ---------------------------------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("kw, name", [
    (dict(alpha=1.5), "alpha"), (dict(alpha=-0.1), "alpha"), (dict(opposed="yes"), "opposed"),
    (dict(direction=0), "direction"), (dict(disabled=(0.5, 0.2)), "disabled"), (dict(disabled=(-0.1, 0.2)), "s0"),
    (dict(disabled=(0.1, 1.2)), "s1"), (dict(disabled=[(0.1, 0.2, 0.3)]), "disabled"), (dict(load="soft"), "load"),
    (dict(foot_sink=0.0), "foot_sink"), (dict(foot_sink=math.nan), "foot_sink"), (dict(edge_tie="random"), "edge_tie"),
    (dict(amplitude=None), "amplitude"), (dict(pattern=TravellingWave(amplitude=0.2)), "amplitude=0.2"),
    (dict(amplitude=None, pattern=lambda s, t: np.zeros((4, np.size(s)))), "pattern"),
])
def test_bad_input_names_the_value(kw, name):
    kw = {"amplitude": 0.2, **kw}
    with pytest.raises(ValueError, match=name):
        slither_reference(**kw)


def test_body_shape_checks_the_pattern():
    with pytest.raises(ValueError, match="wave"):
        _shape(lambda s, t: np.zeros((4, np.size(s))))

    class Wrong:
        def __call__(self, s, t):
            return np.zeros((3, np.size(s)))

        def rate(self, s, t):
            return np.zeros((3, np.size(s)))

    with pytest.raises(ValueError, match=r"shape \(4, 401\)"):
        _shape(Wrong())
    with pytest.raises(ValueError, match="load"):
        _shape(TravellingWave(amplitude=0.2), load="rigid")
