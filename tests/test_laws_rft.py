"""Tests of the granular RFT law :mod:`beamloco.laws.rft` on its own, against the published numbers (numpy only,
fast); the reference that integrates it is tested in ``test_reference_sand.py``."""

from __future__ import annotations

import math

import numpy as np
import pytest

from beamloco.laws.rft import GranularRFT, element_forces, rft_damping, rft_forces

BEADS = GranularRFT.glass_beads_3mm()


# ------------------------------------------------------------------------------------------------------- force law
def _random_pairs(n, dim, seed=0):
    rng = np.random.default_rng(seed)
    return rng.normal(size=(n, dim)), rng.normal(size=(n, dim))


def test_force_is_zero_at_zero_velocity_and_continuous():
    tangent, _ = _random_pairs(20, 2)
    zero = rft_forces(tangent, np.zeros((20, 2)), 0.1, 1e-3, BEADS, v_eps=1e-4)
    assert np.all(zero == 0.0)
    # |f| <= z A sigma_max |v| / v_eps: the force fades linearly to 0, no jump at v = 0
    rng = np.random.default_rng(1)
    for speed in (1e-9, 1e-7, 1e-6):
        v = rng.normal(size=(20, 2))
        v *= speed / np.linalg.norm(v, axis=1, keepdims=True)
        f = rft_forces(tangent, v, 0.1, 1e-3, BEADS, v_eps=1e-4)
        bound = 0.1 * 1e-3 * math.hypot(BEADS.c_s, BEADS.c_f + abs(BEADS.c_l)) * speed / 1e-4
        assert np.all(np.linalg.norm(f, axis=1) <= bound * (1 + 1e-9))
        assert np.all(np.linalg.norm(f, axis=1) > 0.1 * bound)


@pytest.mark.parametrize("dim", [2, 3])
def test_force_opposes_motion(dim):
    tangent, velocity = _random_pairs(500, dim, seed=dim)
    f = rft_forces(tangent, velocity, np.linspace(0.01, 0.3, 500), 2e-3, BEADS)
    horizontal = velocity[:, :2]
    assert np.all(np.sum(f[:, :2] * horizontal, axis=1) < 0)
    if dim == 3:
        assert np.all(f[:, 2] == 0.0)
    # also for the coefficients allowed at the edge of validity (C_L < 0)
    edge = GranularRFT(c_s=1.0, c_f=1.0, c_l=-0.9, gamma0=0.3)
    f = rft_forces(tangent, velocity, 0.1, 1.0, edge)
    assert np.all(np.sum(f[:, :2] * horizontal, axis=1) < 0)


@pytest.mark.parametrize("packing", ["close", "loose"])
def test_perpendicular_resistance_exceeds_parallel(packing):
    model = GranularRFT.glass_beads_3mm(packing)
    perp_90, _ = model.stresses(0.5 * math.pi)
    _, par_0 = model.stresses(0.0)
    assert perp_90 > 2.0 * par_0
    # the force law implements the stresses: element along x, moving along y (psi = 90) or x (psi = 0)
    t = np.array([[1.0, 0.0], [1.0, 0.0]])
    v = np.array([[0.0, 0.3], [0.3, 0.0]])
    f = rft_forces(t, v, 0.1, 2e-3, model, v_eps=1e-9)
    assert f[0] == pytest.approx([0.0, -0.1 * 2e-3 * perp_90], rel=1e-9, abs=1e-12)
    assert f[1] == pytest.approx([-0.1 * 2e-3 * par_0, 0.0], rel=1e-9, abs=1e-12)
    # documented magnitude: sigma_perp(90) = 0.370 x zeta (Li et al. 2013), zeta_CP = 0.214 N/cm^3
    expect = 0.370 * 0.214e6 * (1.0 if packing == "close" else 0.52)
    assert perp_90 == pytest.approx(expect, rel=1e-12)


def test_force_scales_with_depth_and_area_and_vanishes_out_of_sand():
    tangent, velocity = _random_pairs(6, 3, seed=4)
    depth = np.array([0.05, 0.1, 0.2, 0.0, -0.1, 0.1])
    area = np.array([1e-3, 1e-3, 1e-3, 1e-3, 1e-3, 3e-3])
    f = rft_forces(tangent, velocity, depth, area, BEADS)
    unit = rft_forces(tangent, velocity, 1.0, 1.0, BEADS)
    assert f[:3] == pytest.approx(unit[:3] * (depth[:3] * area[:3])[:, None], rel=1e-12)
    assert np.all(f[3:5] == 0.0)
    assert f[5] == pytest.approx(unit[5] * 0.1 * 3e-3, rel=1e-12)


def test_vertical_element_resists_as_perpendicular():
    f = rft_forces(np.array([[0.0, 0.0, 1.0]]), np.array([[0.2, 0.0, 0.0]]), 0.1, 1.0, BEADS, v_eps=1e-12)
    perp_90, _ = BEADS.stresses(0.5 * math.pi)
    assert f[0] == pytest.approx([-0.1 * perp_90, 0.0, 0.0], rel=1e-9)


def test_element_jacobian_matches_finite_differences():
    rng = np.random.default_rng(7)
    vt, vn, w = rng.normal(size=40), rng.normal(size=40), rng.uniform(0.1, 1.0, 40)
    _, _, jac = element_forces(vt, vn, w, BEADS, 1e-3, jacobian=True)
    h = 1e-6
    for col, (dt, dn) in enumerate(((h, 0.0), (0.0, h))):
        fp = element_forces(vt + dt, vn + dn, w, BEADS, 1e-3)
        fm = element_forces(vt - dt, vn - dn, w, BEADS, 1e-3)
        for row in range(2):
            numeric = (fp[row] - fm[row]) / (2 * h)
            assert np.allclose(jac[2 * row + col], numeric, rtol=1e-5, atol=1e-6 * BEADS.c_s)


def test_material_estimate_follows_the_documented_scaling():
    """from_material: sigma_perp(90) = 5.21 rho_grain phi g K_p(mu) / K_p(0.3), the 3 mm glass value (Li et al. 2013's
    7.92e4 N/m^3) at the glass beads' lithostatic gradient and the reference friction 0.3."""
    glass = GranularRFT.from_material(grain_density=2500.0, packing=0.62, friction=0.3)
    assert glass.stresses(0.5 * math.pi)[0] == pytest.approx(7.92e4, rel=1e-3)
    paper = GranularRFT.from_material()  # the paper's DEM sand: packing 0.6 assumed
    perp_90 = paper.stresses(0.5 * math.pi)[0]
    assert perp_90 / (2500.0 * 0.6 * 9.81) == pytest.approx(5.21, abs=5e-3)
    # a rougher sand pushes back harder, by the ratio of the Rankine passive coefficients
    rough = GranularRFT.from_material(friction=0.6).stresses(0.5 * math.pi)[0]
    k_p = [(1 + math.sin(math.atan(mu))) / (1 - math.sin(math.atan(mu))) for mu in (0.3, 0.6)]
    assert rough / perp_90 == pytest.approx(k_p[1] / k_p[0], rel=1e-12)
    # the shape (anisotropy, C_L / C_F, gamma0) is that of the glass beads whatever the material
    assert paper.anisotropy == pytest.approx(BEADS.anisotropy, rel=1e-12)
    assert paper.c_l / paper.c_f == pytest.approx(BEADS.c_l / BEADS.c_f, rel=1e-12)
    assert paper.gamma0 == BEADS.gamma0


# ------------------------------------------------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    "build, name",
    [
        (lambda: GranularRFT(c_s=-1.0, c_f=1.0, c_l=0.0, gamma0=0.3), "c_s"),
        (lambda: GranularRFT(c_s=1.0, c_f=0.0, c_l=0.0, gamma0=0.3), "c_f"),
        (lambda: GranularRFT(c_s=1.0, c_f=1.0, c_l=-1.5, gamma0=0.3), "c_l"),
        (lambda: GranularRFT(c_s=1.0, c_f=1.0, c_l=0.0, gamma0=0.0), "gamma0"),
        (lambda: BEADS.scaled(-2.0), "factor"),
        (lambda: GranularRFT.glass_beads_3mm("medium"), "packing"),
        (lambda: GranularRFT.from_material(packing=1.5), "packing"),
        (lambda: GranularRFT.from_material(friction=-0.3), "friction"),
        (lambda: BEADS.stresses(2.0), "psi"),
        (lambda: rft_forces(np.ones((3, 2)), np.ones((3, 2)), 0.1, 1.0, BEADS, v_eps=0.0), "v_eps"),
        (lambda: rft_forces(np.ones((3, 3)), np.ones((3, 2)), 0.1, 1.0, BEADS), "tangent"),
        (lambda: rft_forces(np.ones((3, 2)), np.ones((3, 2)), 0.1, -1.0, BEADS), "area"),
    ],
)
def test_bad_inputs_raise_naming_the_value(build, name):
    with pytest.raises(ValueError, match=name):
        build()


def test_damping_form_reproduces_the_force_law():
    """rft_damping (the form the rft medium feeds MuJoCo's dampers) gives back rft_forces, and stays finite at 0."""
    rng = np.random.default_rng(1)
    model = GranularRFT.glass_beads_3mm()
    tangent = rng.normal(size=(50, 3))
    tangent[:, 2] = 0.0
    velocity = rng.normal(scale=0.2, size=(50, 3))
    velocity[:5, :2] = 0.0  # at rest
    depth, area = rng.uniform(0.01, 0.2, 50), 0.005
    c_t, c_n = rft_damping(tangent, velocity, depth, area, model, v_eps=1e-3)
    assert np.all(np.isfinite(c_t)) and np.all(np.isfinite(c_n)) and np.all(c_t > 0) and np.all(c_n > 0)
    t = tangent[:, :2] / np.linalg.norm(tangent[:, :2], axis=1, keepdims=True)
    nrm = np.stack([-t[:, 1], t[:, 0]], axis=1)
    vt = np.sum(velocity[:, :2] * t, axis=1)
    vn = np.sum(velocity[:, :2] * nrm, axis=1)
    f = -(c_t * vt)[:, None] * t - (c_n * vn)[:, None] * nrm
    np.testing.assert_allclose(f, rft_forces(tangent, velocity, depth, area, model, v_eps=1e-3)[:, :2],
                               rtol=1e-9, atol=1e-9)
