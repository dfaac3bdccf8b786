"""Tests of the granular RFT sand-swimming reference :mod:`beamloco.references.sand` (numpy only, fast); the force
law it integrates is tested on its own in ``test_laws_rft.py``."""

from __future__ import annotations

import math

import numpy as np
import pytest

from beamloco.laws.rft import GranularRFT, rft_forces
from beamloco.references.sand import (
    amplitude_over_wavelength,
    sand_swim_reference,
    sandfish_reference,
    sine_shape,
    solve_sand_velocity,
    wave_geometry,
)

BEADS = GranularRFT.glass_beads_3mm()


@pytest.fixture(scope="module")
def beam():
    """The paper's beam at Tmax = 0.2, n = 2, L = 2 m, h = d = 0.05 m, depth 0.1 m, default resolution."""
    return sand_swim_reference(amplitude=0.2)


# ------------------------------------------------------------------------------------------------------ kinematics
def test_sine_shape_is_the_sine_in_the_body_frame():
    sh = sine_shape(0.3, amplitude_over_wavelength=0.2, n_waves=1.0, length=1.0, period=1.0, n_s=801)
    assert np.allclose(sh.r @ sh.weights, 0.0, atol=1e-12)
    assert abs(sh.theta @ sh.weights) < 1e-12
    seg = np.hypot(*np.diff(sh.r, axis=1))
    assert np.allclose(seg, sh.s[1] - sh.s[0], rtol=1e-3)
    geo = wave_geometry(sh, 1.0)
    assert geo["A_over_lambda"] == pytest.approx(0.2, rel=1e-2)
    # deformation velocity at fixed s = time derivative of the body-frame shape
    dt = 1e-5
    sp = sine_shape(0.3 + dt, amplitude_over_wavelength=0.2, n_s=801)
    sm = sine_shape(0.3 - dt, amplitude_over_wavelength=0.2, n_s=801)
    assert np.allclose((sp.r - sm.r) / (2 * dt), sh.p_dot, atol=2e-3 * np.abs(sh.p_dot).max())


def test_amplitude_over_wavelength_of_the_beam():
    # small amplitude: serpenoid -> sine with A = kappa0 lambda^2 / (4 pi^2), kappa0 = 2 Tmax / d, lambda = L / n
    small = amplitude_over_wavelength(amplitude=0.005)
    assert small == pytest.approx(2 * 0.005 / 0.05 * 1.0 / (4 * math.pi**2), rel=1e-2)
    values = [amplitude_over_wavelength(amplitude=t) for t in (0.1, 0.2, 0.3)]
    assert values[0] < values[1] < values[2]
    assert values[1] == pytest.approx(0.266, abs=2e-3)


# ------------------------------------------------------------------------------------------------------ swimming
def test_swims_against_the_wave(beam):
    back = sand_swim_reference(amplitude=0.2, direction=-1)
    assert beam["V"] < 0 < back["V"]
    assert back["V"] == pytest.approx(-beam["V"], rel=1e-8)
    assert back["V_heading"] == pytest.approx(-beam["V_heading"], rel=1e-8)
    assert abs(beam["V_heading_lateral"]) < 1e-9 * abs(beam["V_heading"])  # symmetric wave: along the mean heading
    assert beam["max_residual"] < 1e-8


def test_speed_is_rate_scale_and_depth_independent(beam):
    runs = [
        sand_swim_reference(amplitude=0.2, period=0.5),                       # rate independence
        sand_swim_reference(amplitude=0.2, model=BEADS.scaled(7.0)),          # overall coefficient scale
        sand_swim_reference(amplitude=0.2, depth=0.35),                       # uniform depth
        sand_swim_reference(amplitude=0.2, model=GranularRFT.glass_beads_3mm("loose")),
    ]
    for run in runs:
        assert run["V_over_c"] == pytest.approx(beam["V_over_c"], rel=1e-8)
    # ... but not of the shape of the force law
    other = GranularRFT.from_shape(perp_90=1.0, anisotropy=3.5, cl_over_cf=0.2, gamma0=0.4)
    assert abs(sand_swim_reference(amplitude=0.2, model=other)["V_over_c"]) > 1.05 * abs(beam["V_over_c"])


def test_converged_in_n_s_and_n_t(beam):
    fine = sand_swim_reference(amplitude=0.2, n_s=801, n_t=400)
    assert beam["V_heading_over_c"] == pytest.approx(fine["V_heading_over_c"], rel=1e-2)
    coarse = sand_swim_reference(amplitude=0.2, n_s=201, n_t=100)
    assert coarse["V_heading_over_c"] == pytest.approx(fine["V_heading_over_c"], rel=1e-2)


def test_public_force_law_balances_at_the_solution(beam):
    """rft_forces on the solved velocity gives zero net force and torque (the balance uses the same law)."""
    from beamloco.actuation import TravellingWave
    from beamloco.references.slither import body_shape

    wave = TravellingWave(amplitude=0.2, n_waves=2.0, plane="yaw")
    sh = body_shape(wave, 0.0, poisson=0.0, length=2.0, height=0.05, width=0.05, period=4.0, n_s=401)
    u = beam["u"][0]
    v = np.stack([u[0] - u[2] * sh.r[1] + sh.p_dot[0], u[1] + u[2] * sh.r[0] + sh.p_dot[1]], axis=1)
    t = np.stack([np.cos(sh.theta), np.sin(sh.theta)], axis=1)
    f = rft_forces(t, v, 0.1, 0.05 * sh.weights, BEADS, v_eps=beam["eps"])
    scale = BEADS.c_s * 0.1 * 0.05 * 2.0
    assert np.abs(f.sum(axis=0)).max() < 1e-8 * scale
    assert abs(np.sum(sh.r[0] * f[:, 1] - sh.r[1] * f[:, 0])) < 1e-8 * scale * 2.0


def test_solver_recovers_from_a_poor_start():
    wave_shape = sine_shape(0.1, amplitude_over_wavelength=0.2, n_s=201)
    weight = 0.05 * 0.02 * wave_shape.weights
    u_good, res_good, _ = solve_sand_velocity(wave_shape, weight, BEADS, 1e-4)
    u_bad, res_bad, _ = solve_sand_velocity(wave_shape, weight, BEADS, 1e-4, u0=[5.0, -3.0, 20.0])
    assert np.allclose(u_bad, u_good, atol=1e-8)
    assert np.max(np.abs(res_bad)) < 1e-9


def test_sandfish_wave_efficiency():
    """Maladen et al. (Science 2009; J R Soc Interface 2011): the RFT predicts eta ~ 0.5 for the sandfish's
    single-period sine at A/lambda ~ 0.2, close to the animal's ~0.5, and at fixed A the speed is largest near
    A/lambda ~ 0.2.  The band 0.5 +- 0.1 is the precision of that "~0.5" (and of our calibration of the unretrieved
    coefficient shape on it); the robot's 0.34 +- 0.02 (Maladen et al. IJRR 2011) is a different, segmented body with
    body-particle friction and lies outside it."""
    r = sandfish_reference(amplitude_over_wavelength=0.2, n_waves=1.0)
    assert 0.4 <= r["eta_x"] <= 0.6
    assert r["V"] < 0  # direction = +1: the wave runs tail -> head (+s), the body swims toward s = 0
    assert r["A_over_lambda"] == pytest.approx(0.2, rel=1e-2)
    speed_per_amplitude = {a: sandfish_reference(amplitude_over_wavelength=a, n_s=201, n_t=60)["eta_x"] / a
                           for a in (0.1, 0.2, 0.3)}
    assert speed_per_amplitude[0.2] > speed_per_amplitude[0.1]
    assert speed_per_amplitude[0.2] > speed_per_amplitude[0.3]


# ------------------------------------------------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    "build, name",
    [
        (lambda: sand_swim_reference(amplitude=0.2, n_s=8), "n_s"),
        (lambda: sand_swim_reference(amplitude=0.2, n_t=4), "n_t"),
        (lambda: sand_swim_reference(amplitude=0.2, depth=-0.1), "depth"),
        (lambda: sand_swim_reference(amplitude=0.2, period=0.0), "period"),
        (lambda: sand_swim_reference(amplitude=0.2, model="sand"), "model"),
        (lambda: sandfish_reference(amplitude_over_wavelength=-0.2), "amplitude_over_wavelength"),
    ],
)
def test_bad_inputs_raise_naming_the_value(build, name):
    with pytest.raises(ValueError, match=name):
        build()
