r"""An independent, MuJoCo-free numpy reference for the beam swimming in water (paper Sec 3.2.5, Fig 10a).

Two models of the same prescribed, inextensible body-frame shape (:func:`beamloco.references.slither.body_shape` with
``poisson = 0``: the centre line; the travelling wave of :class:`beamloco.actuation.TravellingWave`,
``kappa = -2 T_max / d sin 2 pi (t/P - n s/L)``, travels tail -> head at ``c = L / (n P)`` along the arc length):

* :func:`lighthill_speed`: Lighthill's small-amplitude elongated-body theory (EBT), mean reactive thrust at the
  trailing edge balanced against the axial drag of the stretched-straight body;
* :func:`swim_reference`: a resistive-force model in the time domain: every element ``ds`` of the body feels, per unit
  length, the quasi-steady forces that MuJoCo's ``fluidshape="ellipsoid"`` model gives for one segment of the MuJoCo
  chain (semi-axes ``r_x = L / (2 N)`` along the beam, ``r_y`` lateral, ``r_z`` vertical), and the rigid-body motion
  of the whole body is integrated (RK4) over several periods until periodic, or solved quasi-statically.

All quantities SI (m, s, rad, kg, N).  ``rho`` is the fluid density, ``mu`` the fluid ``viscosity`` *as MuJoCo uses
it* (``f_V = -6 pi r_D mu v``, no density factor, so it acts as a dynamic viscosity, ~0.9e-3 Pa s for water).

Ellipsoid-model forces on one element (MuJoCo ``engine_passive.c``, ``mj_viscousForces`` / ``mj_addedMassForces``)
--------------------------------------------------------------------------------------------------------------------
In the element frame (x along the tangent ``t``, y along the left normal ``n``, z vertical) the element moves in the
plane with ``v = (v_x, v_y, 0)`` and spins with ``omega = (0, 0, w)``, ``w = Omega + d theta / dt``.  With
``A_proj(v) = pi sqrt(P_4 / P_2)``, ``P_4 = (r_y r_z)^4 v_x^2 + (r_z r_x)^4 v_y^2``,
``P_2 = (r_y r_z v_x)^2 + (r_z r_x v_y)^2`` (the area the ellipsoid projects normal to ``v``),
``A_max = pi r_max r_mid``, volume ``Vol = 4/3 pi r_x r_y r_z``, ``r_D = (r_x + r_y + r_z) / 3``, the segment force
``F`` and moment ``G`` (about the element centre) are the sums of

====================  ===================================================================================
``blunt``             ``F = -rho C_blunt A_proj |v| v``
``slender``           ``F = -rho C_slender (A_max - A_proj) |v| v``
``kutta``             ``F = Gamma (-v_y, v_x)``, ``Gamma = C_K rho A_proj cos_a v_x v_y r_z^2 (r_y^2 - r_x^2)``,
                      ``cos_a = P_2 / (|v| P_4)``
``magnus``            ``F = C_M rho Vol w (-v_y, v_x)``
``viscous``           ``F = -6 pi r_D mu v``, ``G = -8 pi r_D^3 mu w``
``angular``           ``G = -rho [C_ang I_z + C_slender (I_max - I_z)] |w| w``, ``I_z = 8/15 pi r_z max(r_x, r_y)^4``,
                      ``I_max = 8/15 pi r_mid r_max^4``
``added_mass``        MuJoCo (``added_mass="mujoco"``): only the velocity terms of Kirchhoff's equations (MuJoCo
                      disables the acceleration terms), ``F = rho w (m_y v_y, -m_x v_x)``,
                      ``G = rho (m_x - m_y) v_x v_y`` (Munk moment); ``m_i = Vol k_i / (2 - k_i)``,
                      ``k_i = int_0^inf r_x r_y r_z dl / sqrt((r_i^2 + l)^3 (r_j^2 + l)(r_k^2 + l))``,
                      ``I_A,z = Vol/5 (r_x^2 - r_y^2)^2 |k_y - k_x|``
                      ``/ |2 (r_x^2 - r_y^2) + (r_x^2 + r_y^2)(k_x - k_y)|``.
                      ``added_mass="full"``: the complete Kirchhoff force ``-d/dt (rho M_A v)`` of each element (an
                      element's fluid impulse ``rho (m_x v_x t + m_y v_y n)``, moment ``rho I_A,z w``), see below.
====================  ===================================================================================

(C_blunt, C_slender, C_ang, C_K, C_M) = ``fluidcoef``, MuJoCo's default (0.5, 0.25, 1.5, 1.0, 1.0).  These match
MuJoCo 4.0.1's ``qfrc_fluid`` of a free ellipsoid to 1e-6 (``tests/test_reference_swim.py``); the projection terms
are evaluated in scale-free form, as 4.0.1 does (exactly quadratic in v; the ``mjMINVAL`` clamps as written in
``engine_passive.c`` of the public repository would cut the Kutta term of a 0.1 m segment below a few 0.1 m/s).
In the plane the Kutta force is normal to ``v``; it vanishes for purely axial or purely lateral motion.  Per
unit length every term is divided by the segment length ``2 r_x``: ``f = F / (2 r_x)``, ``g = G / (2 r_x)``.  The
model evaluates these on ``n_s`` nodes of the continuous prescribed shape (trapezoidal quadrature), so it converges in
``n_s`` to the continuum limit of a chain whose segments have the given semi-axes; it does not resolve the chain's
polygonal shape (``N = 20`` segments of 0.1 m against a 1 m wavelength).

Axial drag per length (used by EBT): for ``v = (U, 0)``, ``A_proj = pi r_y r_z`` and

.. math::  f_x = -\frac{\rho}{2 r_x}\left[C_b \pi r_y r_z + C_s (A_{max} - \pi r_y r_z)\right] |U| U
                 - \frac{6 \pi r_D \mu}{2 r_x} U ;

in the slender limit ``r_x >> r_z > r_y`` (``A_max = pi r_x r_z``) the quadratic part is
``f_x = -C_s rho pi r_z / 2 |U| U = -C_s rho pi (h/4) |U| U``.  For the paper's chain (``r_x = r_z = 0.05``,
``r_y = 0.02``) the bracket is ``pi r_z r_x (0.4 C_b + 0.6 C_s)``: ``f_x = -0.35 rho pi r_z / 2 |U| U``.

Rigid-body dynamics (``swim_reference``)
----------------------------------------
The body frame (origin = centre of mass, x = mean tangent, from ``body_shape``) has world pose ``(X, Y, Phi)`` and
body-frame velocity ``u = (V_x, V_y, Omega)``; the point ``s`` moves at ``v = (V_x, V_y) + Omega z x r + dr/dt``.
With mass per length ``m_b = rho_b h d`` (``M = m_b L``) and rotary inertia per length ``j = m_b (l^2 + d^2) / 12``
(``l = 2 r_x``, as for a MuJoCo box segment), the body's linear momentum is ``M (V_x, V_y)`` and its angular momentum
about the centre of mass ``H = J(t) Omega + h(t)``, ``J = int (m_b |r|^2 + j) ds``, ``h = int (m_b r x dr/dt +
j d theta/dt) ds`` (the internal angular momentum of the deformation).  With the fluid impulse ``P_f`` (zero unless
``added_mass="full"``, then ``P_f = int rho (m_x v_x t + m_y v_y n) ds`` and its moment
``L_f = int (r x p_el + rho I_A,z w) ds``) the state is the world pose and the total impulse
``Pi = M V + P_f`` (world), ``Lambda = H + L_f``:

.. math::  \dot\Pi = F, \qquad \dot\Lambda = \tau - V \times P_f, \qquad \dot X = R(\Phi) V_b, \quad \dot\Phi = \Omega,

``F`` and ``tau`` (about the centre of mass) are the integrals of the other terms, ``tau = int (r x f + g) ds``.
``(V_b, Omega)`` follow from ``(Pi, Lambda)`` by a 3x3 linear solve (the impulses are affine in ``u``).  The shape is
tabulated at the half-steps of one period, integration is classical RK4 with ``n_steps`` steps per period over
``n_periods`` periods, started from the quasi-static velocity at ``t = 0``; the reported numbers are the means over the
last period.  ``inertia=False`` solves the quasi-static balance ``F(u) = 0, tau(u) = 0`` (no body mass, velocity-only
fluid forces) at each step by Newton's method and integrates the pose with the trapezoidal rule.

Lighthill (``lighthill_speed``)
------------------------------
Small-amplitude EBT: the mean thrust is the reactive momentum flux at the trailing edge, the end where the wave leaves
the body (the *head*, ``s = L``, for ``direction = +1``; the swimmer moves the other way, toward the tail),
``T = 1/2 m [<h_t^2> - U^2 <h_x^2>]``, ``m = pi rho h^2 / 4``, evaluated for ``h = A sin(omega t - k x)`` with the
trailing end's lateral amplitude A in the prescribed shape (``body_shape`` frame, half its peak-to-peak excursion
over a period).  The shapes are *not* small-amplitude: the tangent swings by +-0.64 / 1.27 / 1.91 rad at
``T_max`` = 0.1 / 0.2 / 0.3 (n = 2, d = 0.05 m) and the body's axial extent is 0.90 / 0.63 / 0.28 L, so EBT is an
order-of-magnitude check here, not a prediction.

Measured (L = 2, h = d = 0.05, n = 2, P = 4, rho = 998, mu = 0.9e-3, rho_b = 1100, N = 20, r_y = 0.02, r_z = 0.025)
-----------------------------------------------------------------------------------------------------------------
Body lengths per cycle ``V P / L`` (negative: toward the tail), defaults ``n_s = 201, n_steps = 200, n_periods = 6``:

===========  =========  ========  =========  ===========  =========  ==========
``T_max``    A / L      EBT       RFT        RFT q-static  RFT full   no Kutta
===========  =========  ========  =========  ===========  =========  ==========
0.1          0.048      -0.040    -0.183     -0.183       -0.183     -0.013
0.2          0.084      -0.070    -0.223     -0.223       -0.223     -0.033
0.3          0.099      -0.081    -0.111     -0.111       -0.111     -0.028
===========  =========  ========  =========  ===========  =========  ==========

(``V / c`` = 2 x these.)  The Kutta lift is the thrust (mean force along the motion at Tmax = 0.2: Kutta +0.696 N,
blunt drag -0.461 N, slender drag -0.236 N, Magnus +0.004 N, MuJoCo added mass -0.003 N, viscous -0.001 N); without
it the beam swims 7x slower (drag anisotropy of the flat ellipsoid alone).  The body inertia hardly matters (the
drag relaxation time M / (dF/dV) ~ 1 s is short against P): the dynamic and quasi-static speeds agree to 0.2 %.
Resolution: ``n_s`` 101 -> 401 changes V by 0.2 %, ``n_steps`` 100 -> 400 by 1e-9.

Note on the added mass: the full Kirchhoff force of an element is a total time derivative of its own fluid impulse,
so for a periodic motion it gives no *mean* force (only recoil); MuJoCo keeps only its velocity part
``(rho M_A v) x omega``, whose mean is minus that of the dropped acceleration part and is in general non-zero.
Neither is Lighthill's reactive thrust, which comes from the impulse advected along the body and shed at the
trailing edge: a chain of independent ellipsoids does not represent it.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from beamloco.actuation import TravellingWave
from beamloco.references._common import check_direction, check_int, check_nonnegative, check_positive, rotation_2d
from beamloco.references.slither import body_shape

__all__ = ["TERMS", "EllipsoidElement", "element", "element_forces", "lighthill_thrust", "lighthill_speed",
           "swim_reference"]

TERMS = ("blunt", "slender", "kutta", "magnus", "viscous", "angular", "added_mass")
"""The switchable ellipsoid-model terms (names used in ``terms=`` and in the per-term outputs)."""

DEFAULT_FLUIDCOEF = (0.5, 0.25, 1.5, 1.0, 1.0)


# ------------------------------------------------------------------------------------------------------- checks
def _check_amplitude(amplitude) -> None:
    if not (isinstance(amplitude, (int, float, np.integer, np.floating)) and math.isfinite(amplitude)
            and 0 < amplitude < 1):
        raise ValueError(f"amplitude={amplitude!r} must be a number in (0, 1) (peak face strain T_max)")


def _check_fluidcoef(fluidcoef) -> tuple[float, ...]:
    try:
        coef = tuple(float(c) for c in fluidcoef)
    except TypeError:
        raise ValueError(f"fluidcoef={fluidcoef!r} must be 5 numbers (C_blunt, C_slender, C_ang, C_K, C_M)") from None
    if len(coef) != 5 or not all(math.isfinite(c) and c >= 0 for c in coef):
        raise ValueError(f"fluidcoef={fluidcoef!r} must be 5 finite numbers >= 0 (C_blunt, C_slender, C_ang, C_K, C_M)")
    return coef


# ----------------------------------------------------------------------------------------- ellipsoid element
@functools.lru_cache(maxsize=4)
def _gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w


def _added_mass_kappa(a: float, b: float, c: float, n: int = 160) -> float:
    """``int_0^inf a b c / sqrt((a^2 + l)^3 (b^2 + l)(c^2 + l)) dl`` (Tuckerman), Gauss-Legendre after
    ``l = S x^3 / (1 - x)^2`` on (0, 1) (the substitution MuJoCo uses, with many more points)."""
    x, w = _gauss_legendre(n)
    scale = (a**3 * b * c) ** 0.4
    lam = scale * x**3 / (1.0 - x) ** 2
    dlam = scale * (3.0 * x**2 * (1.0 - x) + 2.0 * x**3) / (1.0 - x) ** 3
    f = a * b * c / np.sqrt((a * a + lam) ** 3 * (b * b + lam) * (c * c + lam))
    return float(np.sum(w * f * dlam))


@dataclasses.dataclass(frozen=True)
class EllipsoidElement:
    """Per-length constants of the ellipsoid-model forces for one chain segment (see the module docstring)."""

    rx: float
    ry: float
    rz: float
    rho: float
    mu: float
    coef: tuple[float, float, float, float, float]
    a_max: float
    volume: float
    r_d: float
    ang_drag: float
    """``C_ang I_z + C_slender (I_max - I_z)`` (m^5) of the segment."""
    virtual_mass: tuple[float, float]
    """``(m_x, m_y)`` (m^3, without rho) of the segment."""
    virtual_inertia_z: float
    """``I_A,z`` (m^5, without rho) of the segment."""

    @property
    def length(self) -> float:
        """Segment length ``2 r_x`` (m): per-length force = segment force / length."""
        return 2.0 * self.rx

    @property
    def axial_drag(self) -> tuple[float, float]:
        """Per-length axial drag ``f_x = -a |U| U - b U``: returns ``(a, b)`` (kg/m^2, kg/(m s))."""
        b_, s_ = self.coef[0], self.coef[1]
        a_x = math.pi * self.ry * self.rz
        a = self.rho * (b_ * a_x + s_ * (self.a_max - a_x)) / self.length
        b = 6.0 * math.pi * self.r_d * self.mu / self.length
        return a, b


def element(*, segment_length: float, lateral: float, vertical: float, fluid_density: float = 998.0,
            viscosity: float = 0.9e-3, fluidcoef=DEFAULT_FLUIDCOEF) -> EllipsoidElement:
    """The ellipsoid of semi-axes ``(segment_length / 2, lateral, vertical)`` in a fluid (MuJoCo's compile-time
    coefficients: volume, ``A_max``, angular-drag moment, virtual masses and inertia)."""
    for name, value in (("segment_length", segment_length), ("lateral", lateral), ("vertical", vertical),
                        ("fluid_density", fluid_density)):
        check_positive(name, value)
    check_nonnegative("viscosity", viscosity)
    coef = _check_fluidcoef(fluidcoef)
    rx, ry, rz = 0.5 * segment_length, float(lateral), float(vertical)
    dims = sorted((rx, ry, rz))
    d_min, d_mid, d_max = dims
    volume = 4.0 / 3.0 * math.pi * rx * ry * rz
    i_z = 8.0 / 15.0 * math.pi * rz * max(rx, ry) ** 4
    i_max = 8.0 / 15.0 * math.pi * d_mid * d_max**4
    kx = _added_mass_kappa(rx, ry, rz)
    ky = _added_mass_kappa(ry, rz, rx)
    izfac = (rx * rx - ry * ry) ** 2 * abs(ky - kx) / max(
        np.finfo(float).eps, abs(2 * (rx * rx - ry * ry) + (rx * rx + ry * ry) * (kx - ky)))
    return EllipsoidElement(
        rx=rx, ry=ry, rz=rz, rho=float(fluid_density), mu=float(viscosity), coef=coef,
        a_max=math.pi * d_max * d_mid, volume=volume, r_d=(rx + ry + rz) / 3.0,
        ang_drag=coef[2] * i_z + coef[1] * (i_max - i_z),
        virtual_mass=(volume * kx / (2.0 - kx), volume * ky / (2.0 - ky)),
        virtual_inertia_z=volume * izfac / 5.0,
    )


def element_forces(el: EllipsoidElement, vx, vy, w, terms=TERMS) -> dict[str, tuple[np.ndarray, np.ndarray,
                                                                                       np.ndarray]]:
    """Per-length force ``(f_x, f_y)`` (N/m, element frame) and moment ``g`` (N) of each term in ``terms`` for
    elements moving at ``(vx, vy)`` (m/s, element frame) and spinning at ``w`` (rad/s); ``added_mass`` is MuJoCo's
    velocity-only part.  Arrays broadcast together."""
    vx, vy, w = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (vx, vy, w)))
    c_b, c_s, _, c_k, c_m = el.coef
    rho, rx, ry, rz = el.rho, el.rx, el.ry, el.rz
    inv_l = 1.0 / el.length
    speed = np.sqrt(vx * vx + vy * vy)
    # The projection terms in scale-free form (semi-axes / r_max, unit velocity), so that no denominator underflows
    # for the small velocities of short segments (MuJoCo 4.0.1's force is exactly quadratic in v down to 1e-8 m/s).
    big = max(rx, ry, rz)
    sx, sy, sz = rx / big, ry / big, rz / big
    inv = 1.0 / np.where(speed > 0, speed, 1.0)
    ux, uy = vx * inv, vy * inv
    p4 = (sy * sz) ** 4 * ux * ux + (sz * sx) ** 4 * uy * uy
    p2 = (sy * sz * ux) ** 2 + (sz * sx * uy) ** 2
    p2 = np.where(speed > 0, p2, 1.0)
    p4 = np.where(speed > 0, p4, 1.0)
    a_proj = np.pi * big * big * np.sqrt(p4 / p2)
    zero = np.zeros_like(vx)
    out = {}
    for term in terms:
        if term == "blunt":
            k = -rho * c_b * a_proj * speed * inv_l
            out[term] = (k * vx, k * vy, zero)
        elif term == "slender":
            k = -rho * c_s * (el.a_max - a_proj) * speed * inv_l
            out[term] = (k * vx, k * vy, zero)
        elif term == "kutta":
            # Gamma = C_K rho A_proj cos_a v_x v_y r_z^2 (r_y^2 - r_x^2), cos_a = P_2 / (|v| P_4), scale-free
            gamma = (c_k * rho * a_proj * (p2 / p4) * speed * ux * uy * sz * sz * (sy * sy - sx * sx) * inv_l)
            out[term] = (-gamma * vy, gamma * vx, zero)
        elif term == "magnus":
            k = c_m * rho * el.volume * w * inv_l
            out[term] = (-k * vy, k * vx, zero)
        elif term == "viscous":
            k = -6.0 * np.pi * el.r_d * el.mu * inv_l
            out[term] = (k * vx, k * vy, -8.0 * np.pi * el.r_d**3 * el.mu * inv_l * w)
        elif term == "angular":
            out[term] = (zero, zero, -rho * el.ang_drag * np.abs(w) * w * inv_l)
        elif term == "added_mass":
            mx, my = el.virtual_mass
            out[term] = (rho * my * inv_l * w * vy, -rho * mx * inv_l * w * vx, rho * (mx - my) * inv_l * vx * vy)
        else:
            raise ValueError(f"terms: unknown term {term!r}, expected some of {TERMS}")
    return out


def _check_terms(terms) -> tuple[str, ...]:
    if isinstance(terms, str):
        raise ValueError(f"terms={terms!r} must be a sequence of term names from {TERMS}, not a string")
    try:
        terms = tuple(terms)
    except TypeError:
        raise ValueError(f"terms={terms!r} must be a sequence of term names from {TERMS}") from None
    bad = [t for t in terms if t not in TERMS]
    if bad:
        raise ValueError(f"terms={terms!r}: unknown term(s) {bad}, expected some of {TERMS}")
    return tuple(t for t in TERMS if t in terms)


def _element_from(length, n_segments, lateral_semi_axis, vertical_semi_axis, height, fluid_density, viscosity,
                  fluidcoef) -> EllipsoidElement:
    check_int("n_segments", n_segments, 2)
    seg = length / n_segments
    lat = 0.4 * 0.5 * seg if lateral_semi_axis is None else lateral_semi_axis
    ver = 0.5 * height if vertical_semi_axis is None else vertical_semi_axis
    if lateral_semi_axis is not None:
        check_positive("lateral_semi_axis", lateral_semi_axis)
    if vertical_semi_axis is not None:
        check_positive("vertical_semi_axis", vertical_semi_axis)
    return element(segment_length=seg, lateral=lat, vertical=ver, fluid_density=fluid_density,
                   viscosity=viscosity, fluidcoef=fluidcoef)


def _check_geometry(length, height, width, period, n_waves):
    for name, value in (("length", length), ("height", height), ("width", width), ("period", period),
                        ("n_waves", n_waves)):
        check_positive(name, value)


# --------------------------------------------------------------------------------------------------- Lighthill
def _lighthill_kinematics(amplitude, n_waves, length, height, width, period, direction, n_t, wavelength):
    """Trailing-end amplitude (m) of the prescribed shape, wavenumber k (1/m), wave speed c_w (m/s)."""
    _check_amplitude(amplitude)
    check_direction(direction)
    _check_geometry(length, height, width, period, n_waves)
    check_int("n_t", n_t, 8)
    if wavelength not in ("arc", "axis"):
        raise ValueError(f"wavelength={wavelength!r} must be 'arc' (lambda = L/n) or 'axis' (contracted)")
    wave = TravellingWave(amplitude=amplitude, n_waves=n_waves, plane="yaw", direction=direction)
    end = -1 if direction == 1 else 0  # the wave leaves the body at the head for direction +1: the trailing edge
    y_end, extent = [], []
    for tb in np.arange(n_t) / n_t:
        sh = body_shape(wave, tb, poisson=0.0, length=length, height=height, width=width, period=period, n_s=401)
        y_end.append(sh.r[1, end])
        extent.append(sh.weights @ np.cos(sh.theta))  # axial projection of the body, <cos theta> L
    y_end = np.asarray(y_end)
    amp = 0.5 * (y_end.max() - y_end.min())
    lam = length / n_waves
    contraction = float(np.mean(extent)) / length
    if wavelength == "axis":
        lam *= contraction
    k = 2.0 * np.pi / lam
    return amp, k, lam / period, contraction


def lighthill_thrust(speed, *, amplitude: float, n_waves: float = 2.0, length: float = 2.0, height: float = 0.05,
                     width: float = 0.05, period: float = 4.0, direction: int = 1, fluid_density: float = 998.0,
                     n_t: int = 200, wavelength: str = "arc") -> float:
    """Lighthill's mean reactive thrust (N) at swimming speed ``speed`` U >= 0 (m/s), small-amplitude EBT.

    ``T = 1/2 m [<h_t^2> - U^2 <h_x^2>]`` at the trailing edge, ``m = pi rho h^2 / 4`` (vertical extent h), with
    ``h = A sin(omega t - k x)`` the travelling wave whose amplitude A is the trailing end's lateral amplitude in the
    prescribed shape: ``T = m A^2 omega^2 (1 - (U/c_w)^2) / 4``.  ``wavelength="arc"``: ``k = 2 pi n / L``, so
    ``c_w = c = L / (n P)``; ``"axis"``: the wavelength projected on the mean axis, ``lambda <cos theta>``.
    """
    if not (isinstance(speed, (int, float, np.integer, np.floating)) and math.isfinite(speed) and speed >= 0):
        raise ValueError(f"speed={speed!r} must be a finite number >= 0 (m/s)")
    check_positive("fluid_density", fluid_density)
    amp, k, c_w, _ = _lighthill_kinematics(amplitude, n_waves, length, height, width, period, direction, n_t,
                                           wavelength)
    m = np.pi * fluid_density * height**2 / 4.0
    omega = 2.0 * np.pi / period
    return float(0.25 * m * amp**2 * omega**2 * (1.0 - (speed / c_w) ** 2))


def lighthill_speed(*, amplitude: float, n_waves: float = 2.0, length: float = 2.0, height: float = 0.05,
                    width: float = 0.05, period: float = 4.0, direction: int = 1, fluid_density: float = 998.0,
                    viscosity: float = 0.9e-3, n_segments: int = 20, lateral_semi_axis: float | None = None,
                    vertical_semi_axis: float | None = None, fluidcoef=DEFAULT_FLUIDCOEF, n_t: int = 200,
                    wavelength: str = "arc") -> dict:
    """Swimming speed from Lighthill's small-amplitude elongated-body theory (see :func:`lighthill_thrust`).

    Mean thrust balanced against the axial drag of the stretched-straight body with the ellipsoid element's
    coefficients (module docstring): ``T(U) = L (a U^2 + b U)``, i.e.
    ``(m A^2 k^2 / 4 + a L) U^2 + b L U - m A^2 omega^2 / 4 = 0``.  The swimmer moves against the wave: toward the
    tail for ``direction = +1`` (``V = -direction U``).  Returns ``V`` (m/s, + = toward the head), ``U`` (speed),
    ``c``, ``V_over_c``, ``body_lengths_per_cycle`` (``V P / L``), ``slip`` (``U / c_w``), ``c_w``,
    ``tail_amplitude`` (m) and ``tail_amplitude_over_L``, ``axial_contraction`` (``<cos theta>``), ``thrust`` (N),
    ``added_mass_per_length`` (kg/m), ``axial_drag_coefficients`` ``(a, b)``, ``omega`` (0: no heading drift in EBT),
    and ``thrust_terms`` (mean force along the motion, N: ``reactive`` > 0, drag terms < 0).
    """
    check_positive("fluid_density", fluid_density)
    el = _element_from(length, n_segments, lateral_semi_axis, vertical_semi_axis, height, fluid_density, viscosity,
                       fluidcoef)
    amp, k, c_w, contraction = _lighthill_kinematics(amplitude, n_waves, length, height, width, period, direction,
                                                     n_t, wavelength)
    m = np.pi * fluid_density * height**2 / 4.0
    omega = 2.0 * np.pi / period
    a, b = el.axial_drag
    qa = 0.25 * m * amp**2 * k**2 + a * length
    qb = b * length
    qc = -0.25 * m * amp**2 * omega**2
    u = (-qb + math.sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa)
    c = length / n_waves / period
    v = -direction * u
    thrust = 0.25 * m * amp**2 * omega**2 * (1.0 - (u / c_w) ** 2)
    quad = a * length * u * u
    lin = b * length * u
    # split the quadratic drag into its blunt and slender parts
    a_x = math.pi * el.ry * el.rz
    c_b, c_s = el.coef[0], el.coef[1]
    blunt_frac = c_b * a_x / (c_b * a_x + c_s * (el.a_max - a_x)) if (c_b * a_x + c_s * (el.a_max - a_x)) > 0 else 0.0
    return {
        "V": v, "U": u, "c": c, "c_w": c_w, "V_over_c": v / c, "slip": u / c_w,
        "body_lengths_per_cycle": v * period / length,
        "tail_amplitude": amp, "tail_amplitude_over_L": amp / length, "axial_contraction": contraction,
        "thrust": thrust, "added_mass_per_length": m, "axial_drag_coefficients": (a, b), "omega": 0.0,
        "thrust_terms": {"reactive": thrust, "blunt": -blunt_frac * quad, "slender": -(1 - blunt_frac) * quad,
                         "viscous": -lin},
    }


# ---------------------------------------------------------------------------------------- resistive-force model
@dataclasses.dataclass(frozen=True)
class _Frame:
    """One tabulated instant of the shape with the quantities the dynamics needs."""

    r: np.ndarray
    r_dot: np.ndarray
    tangent: np.ndarray
    normal: np.ndarray
    theta_dot: np.ndarray
    k_mat: np.ndarray
    """3x3: total impulse (body + fluid) = k_mat u + k_0."""
    k_0: np.ndarray
    kf_mat: np.ndarray
    """3x3: fluid impulse = kf_mat u + kf_0 (zero unless added_mass='full')."""
    kf_0: np.ndarray


class _Model:
    def __init__(self, *, wave, length, height, width, period, n_s, el, terms, added_mass, body_density):
        self.el, self.length, self.period = el, length, period
        self.terms = terms
        self.explicit_am = added_mass == "mujoco" and "added_mass" in terms
        self.full_am = added_mass == "full" and "added_mass" in terms
        self.force_terms = tuple(t for t in terms if t != "added_mass" or self.explicit_am)
        self.wave, self.n_s = wave, n_s
        self.geom = dict(poisson=0.0, length=length, height=height, width=width, period=period, n_s=n_s)
        self.m_b = body_density * height * width
        self.j_b = self.m_b * (el.length**2 + width**2) / 12.0
        self.mass = self.m_b * length

    def frame(self, t_bar: float) -> _Frame:
        sh = body_shape(self.wave, t_bar, **self.geom)
        quarter = body_shape(self.wave, t_bar + 0.25, **self.geom)
        theta_dot = (2.0 * np.pi / self.period) * quarter.theta  # theta is linear in kappa (sine wave)
        self.weights = sh.weights
        tangent = np.array([np.cos(sh.theta), np.sin(sh.theta)])
        normal = np.array([-tangent[1], tangent[0]])
        fr = _Frame(r=sh.r, r_dot=sh.p_dot, tangent=tangent, normal=normal, theta_dot=theta_dot,
                    k_mat=np.zeros((3, 3)), k_0=np.zeros(3), kf_mat=np.zeros((3, 3)), kf_0=np.zeros(3))
        w = sh.weights
        j_tot = self.m_b * (w @ (sh.r[0] ** 2 + sh.r[1] ** 2)) + self.j_b * w.sum()
        h_int = self.m_b * (w @ (sh.r[0] * sh.p_dot[1] - sh.r[1] * sh.p_dot[0])) + self.j_b * (w @ theta_dot)
        kb = np.diag([self.mass, self.mass, j_tot])
        kb0 = np.array([0.0, 0.0, h_int])
        if self.full_am:
            f0 = self._fluid_impulse(fr, np.zeros(3))
            kf = np.column_stack([self._fluid_impulse(fr, e) - f0 for e in np.eye(3)])
        else:
            f0, kf = np.zeros(3), np.zeros((3, 3))
        return dataclasses.replace(fr, k_mat=kb + kf, k_0=kb0 + f0, kf_mat=kf, kf_0=f0)

    def _velocities(self, fr: _Frame, u):
        vbx = u[0] - u[2] * fr.r[1] + fr.r_dot[0]
        vby = u[1] + u[2] * fr.r[0] + fr.r_dot[1]
        vx = fr.tangent[0] * vbx + fr.tangent[1] * vby
        vy = fr.normal[0] * vbx + fr.normal[1] * vby
        return vx, vy, u[2] + fr.theta_dot

    def _fluid_impulse(self, fr: _Frame, u) -> np.ndarray:
        """Body-frame fluid impulse ``(P_x, P_y, L_z)`` of the elements (added_mass='full')."""
        vx, vy, w = self._velocities(fr, u)
        rho, (mx, my), inv_l = self.el.rho, self.el.virtual_mass, 1.0 / self.el.length
        px = rho * inv_l * (mx * vx * fr.tangent[0] + my * vy * fr.normal[0])
        py = rho * inv_l * (mx * vx * fr.tangent[1] + my * vy * fr.normal[1])
        lz = fr.r[0] * py - fr.r[1] * px + rho * inv_l * self.el.virtual_inertia_z * w
        wq = self.weights
        return np.array([wq @ px, wq @ py, wq @ lz])

    def loads(self, fr: _Frame, u) -> np.ndarray:
        """Body-frame ``(F_x, F_y, tau)`` of each explicit term, shape ``(n_terms, 3)``."""
        vx, vy, w = self._velocities(fr, u)
        out = element_forces(self.el, vx, vy, w, self.force_terms)
        wq = self.weights
        res = np.empty((len(self.force_terms), 3))
        tx, ty = fr.tangent
        nx, ny = fr.normal
        for i, term in enumerate(self.force_terms):
            fx, fy, g = out[term]
            bx = fx * tx + fy * nx
            by = fx * ty + fy * ny
            res[i] = (wq @ bx, wq @ by, wq @ (fr.r[0] * by - fr.r[1] * bx + g))
        return res

    def quasi_static(self, fr: _Frame, u0, tol=1e-12, max_iter=50):
        """Newton on ``sum loads = 0`` with a finite-difference Jacobian (scaled residual)."""
        u = np.array(u0, dtype=float)
        scale = np.array([1.0, 1.0, 1.0 / self.length])
        ref = self.el.rho * self.el.rz * self.length * (self.length / self.period) ** 2  # force scale
        res = self.loads(fr, u).sum(0) * scale
        for _ in range(max_iter):
            if np.max(np.abs(res)) < tol * ref:
                return u
            jac = np.empty((3, 3))
            for i, du in enumerate((1e-7, 1e-7, 1e-7 / self.length)):
                e = np.zeros(3)
                e[i] = du
                jac[:, i] = (self.loads(fr, u + e).sum(0) * scale - res) / du
            step = -np.linalg.solve(jac, res)
            a = 1.0
            while True:
                u_try = u + a * step
                res_try = self.loads(fr, u_try).sum(0) * scale
                if np.linalg.norm(res_try) < (1 - 1e-4 * a) * np.linalg.norm(res) or a < 1e-6:
                    break
                a *= 0.5
            u, res = u_try, res_try
        if np.max(np.abs(res)) > 1e3 * tol * ref:
            raise RuntimeError(f"quasi-static swimming balance did not converge: residual {res}")
        return u


def swim_reference(
    *,
    amplitude: float,
    n_waves: float = 2.0,
    length: float = 2.0,
    height: float = 0.05,
    width: float = 0.05,
    period: float = 4.0,
    direction: int = 1,
    body_density: float = 1100.0,
    fluid_density: float = 998.0,
    viscosity: float = 0.9e-3,
    n_segments: int = 20,
    lateral_semi_axis: float | None = None,
    vertical_semi_axis: float | None = None,
    fluidcoef=DEFAULT_FLUIDCOEF,
    terms=TERMS,
    added_mass: str = "mujoco",
    inertia: bool = True,
    n_s: int = 201,
    n_steps: int = 200,
    n_periods: int = 6,
) -> dict:
    """Resistive-force (ellipsoid-model) swimming of the prescribed shape, see the module docstring.

    Parameters: ``amplitude`` T_max, ``n_waves`` n, ``length`` L, ``height`` h (vertical), ``width`` d (lateral) (m),
    ``period`` P (s), ``direction`` of the wave (+1 tail -> head), ``body_density`` (kg/m^3, mass per length
    ``rho_b h d``), ``fluid_density`` rho, ``viscosity`` mu (MuJoCo's, Pa s), ``n_segments`` N of the MuJoCo chain
    (segment semi-axis ``r_x = L / (2N)``), ``lateral_semi_axis`` r_y (default ``0.4 r_x``), ``vertical_semi_axis``
    r_z (default h/2), ``fluidcoef`` (C_blunt, C_slender, C_ang, C_K, C_M), ``terms`` the ellipsoid terms switched on
    (subset of :data:`TERMS`), ``added_mass`` "mujoco" (velocity terms only, as MuJoCo) or "full" (Kirchhoff with the
    acceleration terms), ``inertia`` (False: quasi-static, massless; needs ``added_mass="mujoco"``), ``n_s`` nodes
    along s, ``n_steps`` RK4 steps (or quasi-static instants) per period, ``n_periods`` periods integrated.

    Returns a dict (means over the last period) with

    * ``V``, ``V_lateral`` (m/s): velocity of the centre of mass along / across the initial body axis
      (+ = toward the head), ``c``, ``V_over_c``, ``body_lengths_per_cycle`` (``V P / L``),
    * ``speed`` (m/s, magnitude), ``heading`` (rad: mean heading relative to the initial axis), ``V_heading``,
      ``V_heading_lateral`` (along / across it), ``omega`` (rad/s, mean yaw rate), ``heading_change_per_cycle`` (rad),
    * ``thrust`` (dict term -> mean world force component along the motion, N; > 0 propulsive; with inertia also
      ``inertia`` = ``-M dV``/P, and for ``added_mass="full"`` ``added_mass`` = ``-dP_f``/P), ``force_mean``
      (term -> mean world force vector), ``periodicity`` (relative change of the mean velocity vector over the last
      two periods; 0 for the quasi-static model), ``t``, ``pose`` (world ``X, Y, Phi`` at the step instants of all
      periods), ``u`` (body-frame ``V_x, V_y, Omega``), ``tail_amplitude_over_L`` (prescribed shape).
    """
    _check_amplitude(amplitude)
    check_direction(direction)
    _check_geometry(length, height, width, period, n_waves)
    check_positive("body_density", body_density)
    check_positive("fluid_density", fluid_density)
    check_int("n_s", n_s, 16)
    check_int("n_steps", n_steps, 8)
    check_int("n_periods", n_periods, 2)
    if added_mass not in ("mujoco", "full"):
        raise ValueError(f"added_mass={added_mass!r} must be 'mujoco' or 'full'")
    if not isinstance(inertia, (bool, np.bool_)):
        raise ValueError(f"inertia={inertia!r} must be True or False")
    terms = _check_terms(terms)
    if not inertia and added_mass == "full" and "added_mass" in terms:
        raise ValueError("added_mass='full' needs inertia=True (the acceleration terms are inertial)")
    el = _element_from(length, n_segments, lateral_semi_axis, vertical_semi_axis, height, fluid_density, viscosity,
                       fluidcoef)
    wave = TravellingWave(amplitude=amplitude, n_waves=n_waves, plane="yaw", direction=direction)
    model = _Model(wave=wave, length=length, height=height, width=width, period=period, n_s=n_s, el=el, terms=terms,
                   added_mass=added_mass, body_density=body_density)
    names = model.force_terms
    dt = period / n_steps
    c = length / n_waves / period

    if not inertia:
        frames = [model.frame(k / n_steps) for k in range(n_steps)]
        u_hist = np.zeros((n_steps, 3))
        loads = np.zeros((n_steps, len(names), 3))
        u = np.zeros(3)
        for k, fr in enumerate(frames):
            u = model.quasi_static(fr, u)
            u_hist[k] = u
            loads[k] = model.loads(fr, u)
        uc = np.vstack([u_hist, u_hist[:1]])
        phi = np.concatenate([[0.0], np.cumsum(0.5 * dt * (uc[1:, 2] + uc[:-1, 2]))])
        vw = np.array([rotation_2d(p) @ q[:2] for p, q in zip(phi, uc)])
        xy = np.vstack([np.zeros(2), np.cumsum(0.5 * dt * (vw[1:] + vw[:-1]), axis=0)])
        pose = np.column_stack([xy, phi])
        world = np.einsum("kij,knj->kni", np.array([rotation_2d(p) for p in phi[:-1]]), loads[:, :, :2])
        force_mean = {t: world[:, i].mean(0) for i, t in enumerate(names)}
        last = slice(0, n_steps + 1)
        periodicity = 0.0
        t_out = np.arange(n_steps + 1) * dt
    else:
        n_tab = 2 * n_steps
        frames = [model.frame(j / n_tab) for j in range(n_tab)]
        u0 = model.quasi_static(frames[0], np.zeros(3)) if not model.full_am else None
        if u0 is None:  # the quasi-static start without the reactive terms
            qs = _Model(wave=wave, length=length, height=height, width=width, period=period, n_s=n_s, el=el,
                        terms=tuple(t for t in terms if t != "added_mass"), added_mass="mujoco",
                        body_density=body_density)
            qs.frame(0.0)
            u0 = qs.quasi_static(frames[0], np.zeros(3))
        y = np.zeros(6)  # X, Y, Phi, Pi_x, Pi_y, Lambda
        y[3:] = frames[0].k_mat @ u0 + frames[0].k_0

        def rhs(y, j):
            fr = frames[j % n_tab]
            rot = rotation_2d(y[2])
            pb = rot.T @ y[3:5]
            u = np.linalg.solve(fr.k_mat, np.array([pb[0], pb[1], y[5]]) - fr.k_0)
            ld = model.loads(fr, u)
            f = ld.sum(0)
            dy = np.empty(6)
            dy[:2] = rot @ u[:2]
            dy[2] = u[2]
            dy[3:5] = rot @ f[:2]
            dy[5] = f[2]
            if model.full_am:
                pf = fr.kf_mat @ u + fr.kf_0
                dy[5] -= u[0] * pf[1] - u[1] * pf[0]
            return dy, u, ld

        n_total = n_periods * n_steps
        pose = np.zeros((n_total + 1, 3))
        u_hist = np.zeros((n_total + 1, 3))
        pf_hist = np.zeros((n_total + 1, 2))
        loads = np.zeros((n_total + 1, len(names), 3))
        vel = np.zeros((n_total + 1, 2))
        for k in range(n_total + 1):
            j = 2 * (k % n_steps)
            k1, u, ld = rhs(y, j)
            pose[k], u_hist[k], loads[k], vel[k] = y[:3], u, ld, k1[:2]
            if model.full_am:
                fr = frames[j]
                pf_hist[k] = rotation_2d(y[2]) @ (fr.kf_mat @ u + fr.kf_0)[:2]
            if k == n_total:
                break
            k2 = rhs(y + 0.5 * dt * k1, j + 1)[0]
            k3 = rhs(y + 0.5 * dt * k2, j + 1)[0]
            k4 = rhs(y + dt * k3, j + 2)[0]
            y = y + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        last = slice(n_total - n_steps, n_total + 1)
        prev = slice(n_total - 2 * n_steps, n_total - n_steps + 1)
        phi = pose[:, 2]
        rots = np.array([rotation_2d(p) for p in phi[last][:-1]])
        world = np.einsum("kij,knj->kni", rots, loads[last][:-1, :, :2])
        force_mean = {t: world[:, i].mean(0) for i, t in enumerate(names)}
        force_mean["inertia"] = -model.mass * (vel[last][-1] - vel[last][0]) / period
        if model.full_am:
            force_mean["added_mass"] = -(pf_hist[last][-1] - pf_hist[last][0]) / period
        d_last = pose[last][-1, :2] - pose[last][0, :2]
        d_prev = pose[prev][-1, :2] - pose[prev][0, :2]
        periodicity = float(np.linalg.norm(d_last - d_prev) / max(np.linalg.norm(d_last), 1e-300))
        t_out = np.arange(n_total + 1) * dt

    seg = pose[last]
    disp = seg[-1, :2] - seg[0, :2]
    dphi = seg[-1, 2] - seg[0, 2]
    heading = float(np.mean(0.5 * (seg[1:, 2] + seg[:-1, 2])))
    ch, sh_ = math.cos(heading), math.sin(heading)
    norm = float(np.linalg.norm(disp))
    e_motion = disp / norm if norm > 0 else np.array([1.0, 0.0])
    v = disp[0] / period
    # tail amplitude of the prescribed shape (trailing end = where the wave leaves the body)
    end = -1 if direction == 1 else 0
    y_end = np.array([fr.r[1, end] for fr in frames])
    return {
        "V": v, "V_lateral": disp[1] / period, "c": c, "V_over_c": v / c,
        "body_lengths_per_cycle": v * period / length,
        "speed": norm / period, "heading": heading,
        "V_heading": (ch * disp[0] + sh_ * disp[1]) / period,
        "V_heading_lateral": (-sh_ * disp[0] + ch * disp[1]) / period,
        "omega": dphi / period, "heading_change_per_cycle": dphi,
        "thrust": {t: float(f @ e_motion) for t, f in force_mean.items()},
        "force_mean": force_mean,
        "periodicity": periodicity,
        "t": t_out, "pose": pose, "u": u_hist,
        "tail_amplitude_over_L": 0.5 * (y_end.max() - y_end.min()) / length,
        "element": el,
    }


def swim_speed_for(spec) -> float:
    """Swimming speed (m/s along +x) of the resistive-force reference with a swimming spec's fluid and geometry
    (the speed-error study's reference column; duck-typed over a mode spec)."""
    w = spec.water
    r = swim_reference(amplitude=spec.pattern.amplitude, n_waves=spec.pattern.n_waves, length=spec.length,
                       height=spec.height, width=spec.width, period=spec.period, body_density=spec.density,
                       fluid_density=w.fluid_density, viscosity=w.fluid_viscosity, n_segments=spec.n_segments,
                       fluidcoef=w.fluid_coef, lateral_semi_axis=w.fluid_slice * spec.segment_length / 2)
    return float(r["V"])
