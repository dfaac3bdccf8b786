"""Tests of the independent quasi-static slithering model :mod:`beamloco.references.slither` (numpy only, fast)."""

from __future__ import annotations

import numpy as np
import pytest

from beamloco.actuation import TravellingWave
from beamloco.references.slither import _balance, body_shape, eq_speed, slither_reference, solve_rigid_velocity

GEOM = dict(length=2.0, height=0.05, width=0.05, period=4.0)


@pytest.fixture(scope="module")
def runs():
    """The three contact rules at Tmax = 0.2, n = 2, default resolution (computed once)."""
    return {nu: slither_reference(amplitude=0.2, n_waves=2.0, poisson=nu) for nu in (-0.3, 0.0, 0.3)}


def _shape(t_bar=0.13, poisson=-0.3, n_s=401, amplitude=0.2):
    wave = TravellingWave(amplitude=amplitude, n_waves=2.0, plane="yaw")
    return body_shape(wave, t_bar, poisson=poisson, n_s=n_s, **GEOM)


# ----------------------------------------------------------------------------------------------- kinematics, contact
def test_body_frame_is_com_and_mean_tangent():
    sh = _shape()
    assert np.allclose(sh.r @ sh.weights, 0.0, atol=1e-12)
    assert abs(sh.theta @ sh.weights) < 1e-12
    # inextensible: node spacing = arc-length spacing, up to the trapezoid chord error (kappa ds)^2 / 8 = 2e-4
    seg = np.hypot(*np.diff(sh.r, axis=1))
    assert np.allclose(seg, sh.s[1] - sh.s[0], rtol=3e-4)
    # curvature amplitude: kappa0 = 2 Tmax / d = 8 1/m
    assert np.max(np.abs(sh.kappa)) == pytest.approx(8.0, rel=1e-3)


def test_deformation_velocity_matches_finite_difference():
    dt_bar = 1e-5
    sh, sp, sm = _shape(0.13), _shape(0.13 + dt_bar), _shape(0.13 - dt_bar)
    same = (sp.edge == sh.edge) & (sm.edge == sh.edge)  # away from the instants where a node switches edge
    fd = (sp.p - sm.p) / (2.0 * dt_bar * GEOM["period"])
    scale = np.max(np.abs(sh.p_dot))
    assert scale > 0.01
    assert np.max(np.abs(fd - sh.p_dot)[:, same]) < 1e-6 * scale


@pytest.mark.parametrize("poisson, side", [(-0.3, "outer"), (0.3, "inner")])
def test_poisson_contact_rule(poisson, side):
    sh = _shape(poisson=poisson)
    bent = np.abs(sh.kappa) > 1.0
    normal = np.array([-np.sin(sh.theta), np.cos(sh.theta)])
    # the centre of curvature lies on +n for kappa > 0: the inner edge is at sign(kappa) * n
    towards_centre = np.sign(sh.kappa) * np.sum((sh.p - sh.r) * normal, axis=0)
    expected = -0.025 if side == "outer" else 0.025
    assert np.allclose(towards_centre[bent], expected)
    centre = _shape(poisson=0.0)
    assert np.allclose(centre.p, centre.r)


# ------------------------------------------------------------------------------------------------------------ solver
def test_force_and_torque_balance_at_solution():
    """mu w is a common factor of every friction force, so balance is all that matters: check it independently."""
    sh = _shape()
    eps = 1e-4 * GEOM["length"] / GEOM["period"]
    u, res, _ = solve_rigid_velocity(sh, eps)
    assert np.max(np.abs(res)) < 1e-9

    def net(u):
        v = u[:2, None] + u[2] * np.array([-sh.p[1], sh.p[0]]) + sh.p_dot
        f = -v / np.sqrt(np.sum(v * v, axis=0) + eps**2)  # friction per (mu w) and length
        force = f @ sh.weights
        torque = (sh.p[0] * f[1] - sh.p[1] * f[0]) @ sh.weights
        return np.array([force[0] / 2.0, force[1] / 2.0, torque / 4.0])

    assert np.max(np.abs(net(u))) < 1e-9
    assert np.max(np.abs(net(u + np.array([0.01, 0.0, 0.0])))) > 1e-3  # the check can fail
    assert np.max(np.abs(net(np.zeros(3)))) > 1e-2


def test_jacobian_matches_finite_difference():
    sh = _shape()
    u = np.array([0.03, -0.01, 0.2])
    _, _, jac = _balance(u, sh, 1e-3)
    h = 1e-7
    fd = np.column_stack([(_balance(u + h * e, sh, 1e-3)[1] - _balance(u - h * e, sh, 1e-3)[1]) / (2 * h)
                          for e in np.eye(3)])
    assert np.allclose(jac, fd, rtol=1e-5, atol=1e-6 * np.abs(jac).max())
    assert np.allclose(jac, jac.T)


def test_solution_converged_over_the_period(runs):
    for r in runs.values():
        assert r["max_residual"] < 1e-9
        assert r["u"].shape == (200, 3)


# ------------------------------------------------------------------------------------------------------ the physics
def test_sign_and_ordering_of_speed(runs):
    assert runs[-0.3]["V"] > 0.0
    assert runs[0.3]["V"] < 0.0
    assert abs(runs[-0.3]["V"]) > abs(runs[0.3]["V"])
    for r in runs.values():
        assert r["c"] == pytest.approx(0.25)
        assert r["V_over_c"] == pytest.approx(r["V"] / r["c"])
        assert np.sign(r["V_heading"]) == np.sign(r["V"])


def test_symmetric_wave_moves_along_mean_heading(runs):
    """Integer n: the shape half a period later is the mirror image, so no net turn and no drift across the heading."""
    for r in runs.values():
        assert abs(r["omega"] * 4.0) < 1e-3  # rad per period
        assert abs(r["V_heading_lateral"]) < 1e-3 * abs(r["V_heading"])
    assert abs(runs[-0.3]["heading"]) > 0.05  # ...which is not the initial body axis


def test_direction_reverses_and_amplitude_sign_mirrors(runs):
    base = runs[-0.3]
    rev = slither_reference(amplitude=0.2, poisson=-0.3, direction=-1)
    assert rev["V"] == pytest.approx(-base["V"], rel=5e-3)
    assert rev["V_heading"] == pytest.approx(-base["V_heading"], rel=5e-3)
    # -Tmax is the same wave half a period later = the mirror image: same forward speed, lateral drift flips
    flip = slither_reference(amplitude=-0.2, poisson=-0.3)
    assert flip["V"] == pytest.approx(base["V"], rel=1e-6)
    assert flip["V_lateral"] == pytest.approx(-base["V_lateral"], rel=1e-6)


def test_rate_and_scale_independence(runs):
    """Quasi-static Coulomb friction is rate independent and the model has no length scale besides the beam's."""
    base = runs[-0.3]["V_over_c"]
    assert slither_reference(amplitude=0.2, poisson=-0.3, period=1.0)["V_over_c"] == pytest.approx(base, rel=1e-6)
    big = slither_reference(amplitude=0.2, poisson=-0.3, length=4.0, height=0.1, width=0.1)
    assert big["V_over_c"] == pytest.approx(base, rel=1e-6)
    assert slither_reference(amplitude=0.2, poisson=-0.7)["V_over_c"] == pytest.approx(base, rel=1e-9)


def test_prototype_order_of_magnitude(runs):
    assert 0.10 < runs[-0.3]["V_heading_over_c"] < 0.25
    assert -0.06 < runs[0.3]["V_heading_over_c"] < 0.0


# ------------------------------------------------------------------------------------------------------ convergence
@pytest.mark.parametrize("poisson", [-0.3, 0.3])
def test_converges_in_n_s_and_n_t(poisson, runs):
    base = runs[poisson]["V"]
    fine = slither_reference(amplitude=0.2, poisson=poisson, n_s=801, n_t=400)["V"]
    coarse = slither_reference(amplitude=0.2, poisson=poisson, n_s=201, n_t=100)["V"]
    assert base == pytest.approx(fine, rel=0.02)
    assert coarse == pytest.approx(fine, rel=0.02)


def test_converges_as_eps_to_zero():
    v = [slither_reference(amplitude=0.2, poisson=-0.3, eps_rel=e, n_s=201, n_t=80)["V"] for e in (1e-2, 1e-3, 1e-4)]
    d1, d2 = abs(v[1] - v[0]), abs(v[2] - v[1])
    assert d2 < 0.2 * d1
    assert d2 < 1e-3 * abs(v[2])


# ----------------------------------------------------------------------------------------------------- the formula
def test_eq_speed_hand_values():
    # Tmax = 0.2, h = 0.05: kappa0 = 8 1/m; lam = 1 m; (8 / 4 pi)^2 = 0.405285; kappa0 h / 2 = 0.2; c = lam / P
    c = 2.0 / (2 * 4.0)
    kw = dict(amplitude=0.2, n_waves=2.0, length=2.0, height=0.05, period=4.0)
    assert eq_speed(poisson=-0.3, **kw) == pytest.approx(0.605285 * c, rel=1e-5)
    assert eq_speed(poisson=0.3, **kw) == pytest.approx(0.205285 * c, rel=1e-5)
    assert eq_speed(poisson=0.0, **kw) == 0.0
    # Tmax = 0.05: kappa0 = 2; (2 / 4 pi)^2 = 0.0253303; Eq (2) is negative at small amplitude
    kw["amplitude"] = 0.05
    assert eq_speed(poisson=-0.3, **kw) == pytest.approx(0.0753303 * c, rel=1e-5)
    assert eq_speed(poisson=0.3, **kw) == pytest.approx(-0.0246697 * c, rel=1e-5)


# ------------------------------------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("func", [slither_reference, eq_speed])
@pytest.mark.parametrize("name, value", [("poisson", -1.0), ("poisson", 0.5), ("poisson", 0.7), ("length", -2.0),
                                         ("length", 0.0), ("height", -0.05), ("period", 0.0)])
def test_bad_input_raises(func, name, value):
    kw = dict(amplitude=0.2, n_waves=2.0, poisson=-0.3, length=2.0, height=0.05, period=4.0)
    kw[name] = value
    with pytest.raises(ValueError, match=name):
        func(**kw)


def test_bad_resolution_raises():
    with pytest.raises(ValueError, match="n_s"):
        slither_reference(amplitude=0.2, n_s=4)
    with pytest.raises(ValueError, match="amplitude"):
        slither_reference(amplitude=2.0)
