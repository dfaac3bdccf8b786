"""Tests of the MuJoCo-free reference for the out-of-plane wave (:mod:`beamloco.references.wheel`): the wheel
(Fig 7b) in closed form and as a finite quasi-static chain, the Poisson offset, the ring (Fig 7c) and the climb between
two walls (Fig 7d).  Numpy only, a few seconds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from beamloco.actuation import TravellingWave
from beamloco.references.wheel import (
    _support_loads,
    _weighted_median,
    bessel_j0,
    chain_shape,
    ring_contact_analytic,
    ring_rolling,
    settle,
    wall_climb_no_slip,
    wheel_no_slip,
    wheel_poisson_sensitivity,
    wheel_quasi_static,
    wheel_speed_analytic,
)

T, N_WAVES, H, L = 0.2, 2.0, 0.05, 1.0
STEPS = 1000


@pytest.fixture(scope="module")
def closed():
    return wheel_no_slip(amplitude=T, n_waves=N_WAVES, height=H, length=L)


@pytest.fixture(scope="module")
def chains():
    """Finite beam and infinite chain at N = 20 and 40, Coulomb, mu = 0.4."""
    return {(N, per): wheel_quasi_static(n_segments=N, mu=0.4, n_steps=STEPS, periodic=per)
            for N in (20, 40) for per in (False, True)}


@pytest.fixture(scope="module")
def ring():
    return ring_rolling(n_segments=40, n_steps=400)


# ------------------------------------------------------------------------------------------ 1. closed form
def test_bessel_series():
    assert bessel_j0(0.0) == 1.0
    assert bessel_j0(2.404825557695773) == pytest.approx(0.0, abs=1e-12)  # first zero
    assert bessel_j0(1.0) == pytest.approx(0.7651976865579666, abs=1e-14)


def test_closed_form_is_bessel(closed):
    """theta = -A cos(phi) exactly, so <cos theta> = J_0(A) and D/L = (alpha T + 1 - J_0(A)) / n."""
    A = 2 * T * L / (2 * math.pi * N_WAVES * H)
    assert closed["theta_amplitude"] == pytest.approx(A, rel=1e-12)
    assert closed["mean_cos"] == pytest.approx(bessel_j0(A), abs=1e-12)
    assert closed["kappa_contact"] == pytest.approx(-2 * T / H)
    assert closed["surface_strain"] == pytest.approx(T, abs=1e-12)  # the bottom face's strain at the trough
    assert closed["speed"] == pytest.approx(closed["analytic"], abs=1e-12)
    assert closed["speed"] == pytest.approx(0.149392, abs=1e-6)
    assert closed["geometric"] == pytest.approx((1 - bessel_j0(A)) / 2, abs=1e-12)
    assert closed["surface"] == pytest.approx(T / 2, abs=1e-12)


@pytest.mark.parametrize("alpha", [1.0, 0.5, 0.0])
def test_closed_form_differential(alpha):
    """alpha < 1: the centre line stretches too; the contact surface strain is still the bottom face's, alpha T."""
    w = wheel_no_slip(amplitude=T, n_waves=N_WAVES, alpha=alpha)
    assert w["surface_strain"] == pytest.approx(alpha * T, abs=1e-10)
    assert w["eps_contact"] == pytest.approx(-(1 - alpha) * T / 2, abs=1e-12)
    assert w["speed"] == pytest.approx(wheel_speed_analytic(T, N_WAVES, alpha=alpha), abs=1e-10)


def test_small_amplitude_limit():
    """1 - J_0(A) -> A^2 / 4: the approximation converges as T -> 0 and overestimates by 0.85 % at T = 0.2."""
    for amp, tol in [(0.005, 1e-5), (0.02, 1e-4)]:
        w = wheel_no_slip(amplitude=amp)
        assert w["small_amplitude"] == pytest.approx(w["speed"], rel=tol)
    w = wheel_no_slip(amplitude=T)
    assert 0.007 < w["small_amplitude"] / w["speed"] - 1 < 0.010


def test_thin_line_is_rug_kinematics():
    """h -> 0 at fixed A (T / h fixed): only the arc-over-chord term (1 - J_0(A)) / n remains."""
    A = 2 * T * L / (2 * math.pi * N_WAVES * H)
    w = wheel_no_slip(amplitude=T / 1000, height=H / 1000)
    assert w["speed"] == pytest.approx((1 - bessel_j0(A)) / N_WAVES, abs=2e-4)
    assert w["geometric"] == pytest.approx((1 - bessel_j0(A)) / N_WAVES, abs=1e-12)


def test_sign_follows_the_wave(closed):
    assert closed["speed"] > 0  # toward the head, with the wave
    back = wheel_no_slip(direction=-1)
    assert back["speed"] == pytest.approx(-closed["speed"], abs=1e-12)
    assert wheel_quasi_static(direction=-1, n_steps=200, n_cycles=1)["speed"] < -0.14


# ------------------------------------------------------------------------------------------ 2. finite beam
def test_finite_beam_against_closed_form(closed, chains):
    """Corners: +0.63 % (N = 20), +0.15 % (N = 40), ~1/N^2; ends: < 1e-5 relative at n = 2."""
    d0 = closed["speed"]
    err = {}
    for N in (20, 40):
        fin, per = chains[(N, False)]["speed"], chains[(N, True)]["speed"]
        err[N] = per / d0 - 1
        assert abs(fin / per - 1) < 1e-5  # the ends
        assert abs(fin / d0 - 1) < 0.01  # stated tolerance: 1 % at N >= 20
        assert chains[(N, False)]["speeds"][0] == pytest.approx(fin, abs=1e-9)  # periodic from the first cycle
    assert err[20] == pytest.approx(0.0063, abs=0.0005)
    assert err[40] == pytest.approx(0.0015, abs=0.0003)
    assert 3.0 < err[20] / err[40] < 5.0


def test_periodic_chain_converges_to_closed_form(closed):
    fine = wheel_quasi_static(n_segments=100, n_steps=1500, n_cycles=1, periodic=True)
    assert fine["speed"] == pytest.approx(closed["speed"], rel=4e-4)


def test_finite_beam_slip_report(chains):
    """The troughs carry the beam all the time; the ends touch ~5 % (N = 20) and, lightly loaded, slip."""
    fin = chains[(20, False)]
    assert fin["support_fraction"]["interior"] == 1.0
    for end in ("tail", "head"):
        assert 0.03 < fin["support_fraction"][end] < 0.07
        assert fin["slip_fraction"][end] > 0.01
        assert 1e-4 < fin["slip_per_cycle"][end] < 1e-3
    assert fin["slip_per_cycle"]["interior"] < 1e-4  # only time-step artefacts at corner switches


def test_coulomb_does_not_depend_on_mu():
    runs = [wheel_quasi_static(n_segments=20, mu=mu, n_steps=300, n_cycles=1) for mu in (0.1, 0.4, 0.8)]
    assert runs[0]["speed"] == runs[1]["speed"] == runs[2]["speed"]
    assert runs[2]["dissipation"] == pytest.approx(8 * runs[0]["dissipation"], rel=1e-9)


def test_no_slip_mode_consistent_on_troughs():
    r = wheel_quasi_static(n_segments=20, n_steps=500, n_cycles=1, friction="no_slip")
    assert r["consistent_fraction"] > 0.85  # inconsistent only while an end touches
    assert r["mismatch"] < 1e-3


def test_ends_matter_for_a_single_wave():
    fin = wheel_quasi_static(n_waves=1.0, n_segments=20, n_steps=300, n_cycles=2)
    per = wheel_quasi_static(n_waves=1.0, n_segments=20, n_steps=300, n_cycles=2, periodic=True)
    assert -0.05 < fin["speed"] / per["speed"] - 1 < -0.02


def test_settle_and_loads():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1.0]])
    phi, sup = settle(square, np.array([0.5, 0.5]), 0.3)
    assert phi == pytest.approx(0.0, abs=1e-12) and sorted(sup) == [0, 1]
    # COM beyond the base: tips about (1, 0) onto (1.5, 1)
    body = np.array([[0, 0], [1, 0], [1.5, 1.0]])
    phi, sup = settle(body, np.array([1.2, 0.3]), 0.0)
    assert phi == pytest.approx(-math.atan2(1.0, 0.5), abs=1e-12) and sorted(sup) == [1, 2]
    assert _support_loads(np.array([-0.25, 0.75])) == pytest.approx([0.75, 0.25])  # lever rule
    assert _support_loads(np.array([-1.0, 0.0, 1.0])) == pytest.approx([1 / 3] * 3)
    assert _weighted_median(np.array([0.0, 1.0, 5.0]), np.array([0.2, 0.5, 0.3])) == 1.0


# ------------------------------------------------------------------------------------------ 3. Poisson
def test_poisson_offset_sign_and_spread():
    w = wheel_no_slip(poisson=0.3)
    assert w["offset_contact"] == pytest.approx(H / 2 - 0.3 * (2 * T / H) * H**2 / 8)  # nu > 0 thins the trough
    p = wheel_poisson_sensitivity()
    s = p["speeds"]
    assert s[-0.3] > s[0.0] > s[0.3]
    assert p["spread"] == pytest.approx(p["spread_analytic"], rel=1e-9)
    assert p["spread"] == pytest.approx(0.0402, abs=1e-4)
    assert p["spread"] < 0.05  # small: nu no longer decides the direction (it does for slithering)


# ------------------------------------------------------------------------------------------ 4. ring
def test_ring_closure():
    wave = TravellingWave(amplitude=T, alpha=0.5, n_waves=2, plane="pitch")
    kw = dict(n_segments=40, closed=True, rest_curvature=2 * math.pi / L, face="top")
    for t in (0.0, 0.37):
        s = chain_shape(wave, t, **kw)
        assert np.abs(s["gap_naive"]).max() < 1e-14  # integer n >= 2: closes exactly
        cur = chain_shape(wave, t, curvature_per="current", **kw)
        assert cur["gap_naive"][0] == pytest.approx((1 - 0.25) * T**2 * L / (4 * H), abs=1e-12)  # 0.15 rad
        assert np.abs(cur["gap_closed"]).max() < 1e-12
    one = chain_shape(TravellingWave(amplitude=T, alpha=0.5, n_waves=1, plane="pitch"), 0.3, **kw)
    assert np.hypot(*one["gap_naive"][1:]) > 0.1  # n = 1 translates the ring: a real gap, closed by least squares
    assert np.abs(one["gap_closed"]).max() < 1e-12


def test_ring_rolling(ring):
    a = ring_contact_analytic()
    assert a["kappa_contact"] == pytest.approx(2 * math.pi - 6.0)
    assert ring["contact"]["kappa"] == pytest.approx(a["kappa_contact"], abs=1e-3)
    assert ring["contact"]["eps"] == pytest.approx(-0.05, abs=1e-5)
    assert ring["estimate"] == pytest.approx(-a["distance"], abs=1e-4)  # -x: the way the wave runs at the contact
    assert ring["estimate"] == pytest.approx(-0.4785, abs=1e-4)
    assert ring["quasi_static"] == pytest.approx(ring["estimate"], abs=2e-4)
    assert abs(ring["shape_rotation"]) < 1e-6 and ring["shape_angle_range"] < 0.02  # shape frame translates
    assert ring["material_rotation"] == pytest.approx(math.pi, abs=1e-9)  # material: 2 pi / n per cycle, CCW


# ------------------------------------------------------------------------------------------ 5. walls
def test_wall_climb(closed):
    free = wall_climb_no_slip()
    assert free["consistent"] and free["speed"] == pytest.approx(closed["speed"], abs=1e-12)
    assert free["free_extent"] == pytest.approx(0.14683, abs=1e-5)
    speeds = [wall_climb_no_slip(gap=g)["speed"] for g in (0.14, 0.12, 0.10, 0.07)]
    assert all(a > b for a, b in zip([free["speed"]] + speeds, speeds))
    assert speeds[0] == pytest.approx(0.1346, abs=1e-4)
    assert wall_climb_no_slip(gap=0.0501)["speed"] < 1e-3
    assert wall_climb_no_slip(gap=0.2)["contact"] is False
    diff = wall_climb_no_slip(alpha=0.5)  # top face +T, bottom face +alpha T at the contacts: one wall must slip
    assert not diff["consistent"]
    assert diff["speed_top_wall"] - diff["speed_bottom_wall"] == pytest.approx(0.5 * T / N_WAVES, abs=1e-9)
