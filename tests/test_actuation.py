"""The actuation patterns against the paper's formulas (pure numpy, no MuJoCo)."""

import math
import sys

import numpy as np
import pytest

from beamloco.actuation import BendPattern, TravellingWave, crawl_bend, surface_to_curvature, triangle

H = D = 0.05


def test_actuation_imports_no_mujoco():
    import importlib

    for name in [m for m in sys.modules if m.startswith("beamloco.actuation")]:
        mod = importlib.import_module(name)
        assert "mujoco" not in vars(mod), name
    src = open(sys.modules["beamloco.actuation.patterns"].__file__).read()
    assert "import mujoco" not in src


def test_triangle_profile_is_fig1b():
    t = np.linspace(0, 1, 101)
    expected = np.where(t < 0.5, 2 * t, 2 * (1 - t))
    np.testing.assert_allclose(triangle(t), expected, atol=1e-12)
    np.testing.assert_allclose(triangle(t + 3.0), expected, atol=1e-12)  # periodic


def test_quick_release_profile():
    t = np.array([0.25, 0.5, 0.55, 0.6, 0.9])
    np.testing.assert_allclose(triangle(t, rise=0.5, fall=0.1), [0.5, 1.0, 1.0, 1.0, 1.0])
    assert triangle(0.95, rise=0.5, fall=0.1) == pytest.approx(0.5)


def test_crawl_arc_angle_at_half_period_is_theta_max():
    """Fig 1: T1 = Tmax 2 t_bar; the beam is an arc of central angle 2 L T1 / h; at t_bar = 0.5 that is theta_max."""
    L, theta_max = 1.0, math.pi
    pat = crawl_bend(theta_max, height=H, length=L)
    s = np.linspace(0, 1, 201)
    for t_bar in (0.1, 0.25, 0.5, 0.8):
        strains = pat(s, t_bar)
        t1 = strains[0]
        np.testing.assert_allclose(strains[1], -t1)  # T2 = -T1
        tmax = theta_max * H / (2 * L)
        np.testing.assert_allclose(t1, tmax * triangle(t_bar))
        kp, ky, ea = surface_to_curvature(strains, H, D)
        np.testing.assert_allclose(ky, 0.0)
        np.testing.assert_allclose(ea, 0.0, atol=1e-15)
        theta = np.trapezoid(kp, s * L)  # central angle = integral of curvature
        assert theta == pytest.approx(2 * L * t1[0] / H, rel=1e-9)
    assert np.trapezoid(surface_to_curvature(pat(s, 0.5), H, D)[0], s * L) == pytest.approx(theta_max, rel=1e-9)


def test_two_half_bend_angles():
    pat = BendPattern(theta_tail=7 * math.pi / 6, theta_head=5 * math.pi / 6, height=H, length=1.0)
    s = (np.arange(1000) + 0.5) / 1000
    kp = surface_to_curvature(pat(s, 0.5), H, D)[0]
    ds = 1.0 / 1000
    assert kp[s < 0.5].sum() * ds == pytest.approx(7 * math.pi / 6, rel=1e-9)
    assert kp[s >= 0.5].sum() * ds == pytest.approx(5 * math.pi / 6, rel=1e-9)


def test_wave_curvature_matches_paper():
    """Fig 2: kappa = -kappa_max sin 2 pi (t - s) with kappa_max = 2 Tmax / h."""
    tmax = 0.2
    wave = TravellingWave(amplitude=tmax, n_waves=1.0)
    s = np.linspace(0, 1, 57)
    for t in (0.0, 0.13, 0.5):
        strains = wave(s, t)
        np.testing.assert_allclose(strains[2], tmax * np.sin(2 * np.pi * (t - s)))  # left face
        np.testing.assert_allclose(strains[3], -tmax * np.sin(2 * np.pi * (t - s)))  # right face
        kp, ky, ea = surface_to_curvature(strains, H, D)
        np.testing.assert_allclose(ky, -(2 * tmax / D) * np.sin(2 * np.pi * (t - s)), atol=1e-12)
        np.testing.assert_allclose(kp, 0.0)
        np.testing.assert_allclose(ea, 0.0, atol=1e-15)


@pytest.mark.parametrize("n", [1, 2, 3])
def test_wave_has_wavelength_L_over_n_and_travels_to_head_at_L_over_nP(n):
    L, P = 2.0, 4.0
    wave = TravellingWave(amplitude=0.2, n_waves=n)
    s = np.linspace(0, L, 6001)
    k0 = surface_to_curvature(wave(s / L, 0.0), H, D)[1]
    # spatial period: shifting by L/n reproduces the field
    shift = 6000 // n
    np.testing.assert_allclose(k0[shift:], k0[:-shift], atol=1e-9)
    # temporal: after dt the field is the old one shifted toward the head (+s) by (L / (n P)) dt
    dt = 0.1
    k1 = surface_to_curvature(wave(s / L, dt / P), H, D)[1]
    c = L / (n * P)
    shifted = np.interp(s - c * dt, s, k0, period=L / n)
    np.testing.assert_allclose(k1, shifted, atol=1e-3)


def test_wave_direction_and_alpha():
    s = np.linspace(0, 1, 11)
    fwd = TravellingWave(amplitude=0.2, n_waves=2)
    back = TravellingWave(amplitude=0.2, n_waves=2, direction=-1)
    np.testing.assert_allclose(back(s, 0.3)[2], 0.2 * np.sin(2 * np.pi * (0.3 + 2 * s)))
    half = TravellingWave(amplitude=0.4, n_waves=2, alpha=0.5)
    st = half(s, 0.2)
    np.testing.assert_allclose(st[3], -0.5 * st[2])
    # Fig 6a: alpha < 1 shifts the neutral plane -> a mean axial strain appears
    assert np.any(surface_to_curvature(st, H, D)[2] != 0)
    np.testing.assert_allclose(surface_to_curvature(fwd(s, 0.2), H, D)[2], 0.0, atol=1e-15)


def test_pitch_plane_wave_drives_top_and_bottom():
    st = TravellingWave(amplitude=0.1, n_waves=2, plane="pitch")(np.linspace(0, 1, 5), 0.1)
    assert np.all(st[2:] == 0) and np.any(st[0] != 0)
    np.testing.assert_allclose(st[1], -st[0])


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(amplitude=0.2, n_waves=-1), "n_waves"),
        (dict(amplitude=0.2, alpha=1.5), "alpha"),
        (dict(amplitude=float("nan")), "amplitude"),
        (dict(amplitude=0.2, plane="roll"), "plane"),
    ],
)
def test_bad_wave_parameters_named(kwargs, name):
    with pytest.raises(ValueError, match=name):
        TravellingWave(**kwargs)


def test_bad_bend_parameters_named():
    with pytest.raises(ValueError, match="height"):
        BendPattern(theta_tail=1.0, theta_head=1.0, height=-0.05, length=1.0)
    with pytest.raises(ValueError, match="rise"):
        BendPattern(theta_tail=1.0, theta_head=1.0, height=0.05, length=1.0, rise=0.7, fall=0.5)
    with pytest.raises(ValueError, match="shape"):
        surface_to_curvature(np.zeros((3, 4)), H, D)


def test_check_range_names_the_value_and_honours_open_ends():
    """The one range check (patterns and ModeSpec): open/closed ends, NaN and bools refused, +inf only where the
    interval is closed at infinity (an "off" value such as max_step_rotation = inf)."""
    from beamloco.actuation import check_range

    check_range("x", 0.5, 0.0, 1.0)
    check_range("x", 1.0, 0.0, 1.0)
    check_range("x", math.inf, 0.0, math.inf)
    for value, lo_open, hi_open, hi in [(0.0, True, False, 1.0), (1.0, False, True, 1.0), (math.inf, False, True,
                                        math.inf), (math.nan, False, False, 1.0), (True, False, False, 1.0)]:
        with pytest.raises(ValueError, match=r"^x="):
            check_range("x", value, 0.0, hi, lo_open=lo_open, hi_open=hi_open)
