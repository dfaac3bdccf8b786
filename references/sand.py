r"""An independent, MuJoCo-free granular resistive force theory (RFT) model of sand-swimming (paper Sec 3.2.5, Fig 10b),
in numpy only.

It is the sand counterpart of :mod:`beamloco.references.slither` (slithering on a floor): the same prescribed kinematics
(:func:`beamloco.references.slither.body_shape`, the travelling wave of :class:`beamloco.actuation.TravellingWave`), the
same body frame and the same quasi-static force / torque balance, with Coulomb floor friction replaced by the
horizontal granular RFT of Maladen, Ding, Li & Goldman (Science 325:314, 2009).  All quantities are SI.

Force law (horizontal plane, rate independent)
----------------------------------------------
An element of the buried body, with unit tangent ``t`` (horizontal), in-plane normal ``n = z x t``, projected side
area ``A`` (m^2) at depth ``z > 0`` below the free surface, moving horizontally at ``v`` with
``v_t = v . t = |v| cos psi``, ``v_n = v . n = |v| sin psi``, feels the resistive force

.. math::  f = -z A \left[ \sigma_\parallel(\psi)\, \mathrm{sgn}(v_t)\, t + \sigma_\perp(\psi)\, \mathrm{sgn}(v_n)\, n
           \right] g_\epsilon(|v|), \qquad
           \sigma_\perp = C_S \sin\beta, \quad \tan\beta = \cot\gamma_0 \sin\psi, \qquad
           \sigma_\parallel = C_F \cos\psi + C_L (1 - \sin\psi),

with ``psi in [0, pi/2]`` the angle between the velocity and the body axis.  These are the empirical forms that
Maladen et al. (2009) fitted to the drag on a rod in 3 mm glass beads; written here per unit area and per unit depth
(``C_S, C_F, C_L`` in N/m^3), because granular drag in the frictional ("quasi-static") regime is proportional to the
lithostatic pressure ``~ rho g z`` and to the intruder's area, and does not depend on speed (Maladen 2009; Li, Zhang &
Goldman, Science 339:1408, 2013).  With the signs written out (``c = v_t / |v|``, ``s = v_n / |v|`` signed,
``k = cot gamma0``, ``|v|_eps = sqrt(|v|^2 + eps^2)``) the law is smooth away from ``v = 0``:

.. math::  f_t = -z A\, \frac{C_F v_t + C_L\,\mathrm{sgn}(v_t)(|v| - |v_n|)}{|v|_\epsilon}, \qquad
           f_n = -z A\, C_S\, \frac{k\, v_n}{|v|_\epsilon}\, \frac{|v|}{\sqrt{|v|^2 + k^2 v_n^2}} .

The only regularisation is ``g_eps = |v| / |v|_eps`` (the force goes continuously to 0 at ``v = 0``, like the
regularised Coulomb cone of the slithering reference); ``sgn(v_t) sigma_par`` and ``sgn(v_n) sigma_perp`` are already
continuous (``sigma_par(90 deg) = 0``, ``sigma_perp(0) = 0``).  ``f . v < 0`` for ``v != 0`` whenever
``C_S > 0``, ``C_F > 0`` and ``C_F + min(C_L, 0) > 0`` (checked by :class:`GranularRFT`).  Vertical (lift) forces are
not modelled (``f_z = 0``): the horizontal-plane RFT has no documented vertical part, and the reference is planar.

Coefficients (what is documented, what is estimated)
----------------------------------------------------
* **Form**: Maladen et al. 2009 (above); the same form is used by Maladen et al. 2011 (J R Soc Interface 8:1332),
  Ding et al. 2012 (PLoS Comput Biol 8:e1002810), Hatton et al. 2013 (PRL 110:078101), Peng, Pak & Elfring
  (arXiv:1511.01925).
* **Magnitude** (documented): Li, Zhang & Goldman 2013 give the granular stress per unit depth on a plate as
  ``zeta x alpha_generic(beta, gamma)`` with the generic Fourier fit ``C11 = -0.124, C01 = 0.253, C-11 = 0.007,
  D10 = 0.088`` (x part) and ``zeta = 0.214 N/cm^3`` for closely packed 3 mm glass spheres.  A vertical plate moving
  horizontally normal to itself (``beta = pi/2, gamma = 0``; the side face of the buried beam) gets
  ``alpha_x = -C11 + C01 - C-11 = 0.370``, i.e. ``sigma_perp(90 deg) = 0.370 x 0.214 N/cm^3 = 7.92e4 N/m^3``.
  This fixes ``C_S cos gamma0`` (``= sigma_perp(90 deg)``).  Loosely packed beads: Li et al. list ``zeta`` for loose /
  close packing of 0.3 mm glass (0.194 / 0.371) and poppy seeds (0.248 / 0.488), a ratio 0.52 and 0.51; 3 mm loose
  packing is not listed, and ``zeta_LP = 0.52 zeta_CP`` is used (estimate).
* **Shape** (NOT retrieved, calibrated): the numerical values of Maladen's fits (``C_S, C_F, C_L, gamma0`` for
  loosely / closely packed beads, their Fig 3 / supplement) could not be found in the sources available to this
  project.  Only three shape numbers matter for the speed (a common factor cancels): ``gamma0``, ``C_L / C_F`` and the
  drag anisotropy ``sigma_perp(90 deg) / sigma_par(0)``.  :meth:`GranularRFT.glass_beads_3mm` uses anisotropy 2.5
  (granular drag is more anisotropic than the slender-body viscous value 2; Maladen 2009, Zhang & Goldman 2014),
  ``C_L / C_F = 0.2`` and ``gamma0 = 0.4 rad`` (``sigma_perp`` at 83 % of its plateau by ``psi = 30 deg``: the steep
  rise of the measured curve), chosen so that this RFT reproduces the two published *RFT results* of Maladen et al.
  2009 / 2011 for a sandfish-like single-period sine (:func:`sandfish_reference`): wave efficiency ``eta ~ 0.5`` at
  ``A / lambda = 0.2`` (0.49 here) and, at fixed amplitude, the largest speed near ``A / lambda ~ 0.2`` (a broad
  maximum at 0.175-0.2 here).  The speed does not depend on the magnitude (``zeta``, packing, depth), so the
  packing-independence of the sandfish's ``eta`` that Maladen observed is built in.  Sensitivity (sandfish ``eta`` at
  A / lambda = 0.2, the other two fixed): anisotropy 2 -> 0.38, 3 -> 0.58; ``gamma0`` 0.2 -> 0.64, 0.6 -> 0.41;
  ``C_L / C_F`` 0 -> 0.47, 0.5 -> 0.51.
* **The paper's DEM sand** (grains of radius 2 cm, contact friction 0.3; density not stated, 2500 kg/m^3 glass-like
  and packing 0.6 assumed): :meth:`GranularRFT.from_material` scales the magnitude by the lithostatic gradient
  ``rho_grain phi g`` and by the Rankine passive-pressure factor ``K_p(mu) = (1 + sin atan mu) / (1 - sin atan mu)``
  relative to a reference friction ``mu_ref = 0.3`` at which it reproduces the 3 mm glass value, i.e.
  ``sigma_perp(90 deg) = 5.21 rho_grain phi g K_p(mu) / K_p(0.3)`` (5.21 = 7.92e4 / (2500 x 0.62 x 9.81)).  This is an
  order-of-magnitude estimate (factor ~2); grains of 2 cm on a 5 cm beam are far outside the continuum limit where
  RFT is validated, so the magnitude is for scaling MuJoCo forces, not a prediction of the DEM.

Kinematics and balance
----------------------
The body-frame shape ``r(s, t)`` (centre of mass at 0, mean tangent along x) and its deformation velocity
``r_dot`` come from :func:`~beamloco.references.slither.body_shape` with ``poisson = 0`` and ``flat_contact = "centre"``
(the whole buried side of the beam resists, not an edge).  The element at ``s`` moves at
``v = (V_x, V_y) + Omega z x r + r_dot`` for the rigid body-frame velocity ``u = (V_x, V_y, Omega)``; its area is
``A = h ds`` (side face of height h; ``width`` only enters the curvature ``kappa = 2 T_max / d``), its depth ``z``.
Quasi-statically (granular drag is rate independent, so inertia is negligible when the body is slow compared with
``sqrt(g z)``; Maladen 2009 and Zhang & Goldman 2014 show the sandfish is in this "frictional fluid" regime):

.. math::  R(u) = \sum_i C_i^T f_i(v_i) = 0, \qquad C = \begin{pmatrix} 1 & 0 & -r_y \\ 0 & 1 & r_x \end{pmatrix} .

The Maladen law is *not* the gradient of a dissipation function (its velocity Jacobian is not symmetric), so the
balance is not the minimum of a convex potential as for Coulomb friction.  It is solved by Newton's method with the
analytic Jacobian ``J = sum C^T (df/dv) C`` and a backtracking line search on ``|R|^2`` (a Levenberg-Marquardt step
when Newton's direction fails), warm-started from the previous instant (and restarted from ``u = 0`` if a start
drifts off: far from the root, e.g. at a huge spin, the rate-independent residual is nearly flat); the dimensionless
residual
``(F_x, F_y) / (C_S sum z A), M_z / (C_S L sum z A)`` is reported.  A common factor on ``C_S, C_F, C_L`` (packing,
``zeta``) or a uniform depth cancels: the speed depends only on the kinematics and the *shape* of the force law.

The regularisation is ``eps = eps_rel L / P`` (m/s), so all velocities scale with 1/P and ``V / c`` is independent of
the period (rate independence).  Time integration over one period and the heading-based (phase-independent) values
are as in :func:`~beamloco.references.slither.slither_reference`.

Wave speed and efficiency
-------------------------
``c = L / (n P)`` is the wave speed along the body (arc length), as in the slithering reference, and ``V / c`` is
reported with sign (``direction = +1``: wave tail -> head, the body swims toward the tail, ``V < 0``).
``eta_w = |V_heading| / c``.  Maladen's wave efficiency uses the wavelength projected on the direction of motion,
``lambda_x`` (shorter than the arc wavelength ``L / n``): ``eta_x = |V_heading| P / lambda_x`` is also returned and is
what is compared with the sandfish numbers (RFT ~0.5 at A/lambda ~0.2, Maladen 2009 / 2011; robot 0.34 +- 0.02,
Maladen et al. IJRR 30:793, 2011).

Measured (default resolution n_s = 401, n_t = 200, glass-bead shape; any depth, packing or period)
-------------------------------------------------------------------------------------------------
Paper's beam (n = 2, L = 2 m, h = d = 0.05 m): T_max = 0.1 / 0.2 / 0.3 gives ``V / c = -0.272 / -0.438 / -0.216``,
0.136 / 0.219 / 0.108 body lengths per cycle, at ``A / lambda_x = 0.107 / 0.266 / 0.715`` (``eta_x`` 0.30 / 0.69 /
0.78; at 0.3 the serpenoid's tangent turns past 90 deg, so lambda_x is short and the folds sweep the same sand, which
RFT ignores).  Sandfish sine at A / lambda = 0.2: ``eta_x = 0.494``.  Converged to ~1e-4 relative in n_s and n_t and to
~1e-6 in ``eps_rel``; one reference solve takes ~0.25 s.  The paper's burial ("at about its height h", centre ~1.5 h)
changes none of these numbers (uniform depth cancels).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from beamloco.actuation import TravellingWave
from beamloco.references.slither import Shape, body_shape, period_motion

__all__ = [
    "GranularRFT",
    "rft_forces",
    "sine_shape",
    "wave_geometry",
    "amplitude_over_wavelength",
    "solve_sand_velocity",
    "sand_swim_reference",
    "sandfish_reference",
]

G = 9.81
"""Gravitational acceleration (m/s^2)."""
ZETA_GLASS_3MM_CP = 0.214e6
"""Li, Zhang & Goldman 2013 RFT scale factor for closely packed 3 mm glass spheres, 0.214 N/cm^3, in N/m^3."""
ALPHA_X_SIDE = 0.370
"""Li et al. 2013 generic ``alpha_x(beta = pi/2, gamma = 0) = -C11 + C01 - C-11``: a vertical plate moving sideways."""
LOOSE_OVER_CLOSE = 0.52
"""``zeta_LP / zeta_CP`` of 0.3 mm glass spheres in Li et al. 2013 (0.194 / 0.371); used for 3 mm beads (estimate)."""
GLASS_LITHOSTATIC = 2500.0 * 0.62 * G
"""``rho_grain phi g`` (N/m^3) of closely packed glass beads (2500 kg/m^3, phi = 0.62)."""


def _number(value) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


def _check_positive(name: str, value: float) -> None:
    if not (_number(value) and math.isfinite(value) and value > 0):
        raise ValueError(f"{name}={value!r} must be a finite positive number")


def _check_int(name: str, value: int, lo: int) -> None:
    if not (isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)) and value >= lo):
        raise ValueError(f"{name}={value!r} must be an integer >= {lo}")


def _cumtrapz(y: np.ndarray, ds: float) -> np.ndarray:
    """Cumulative trapezoidal integral along the last axis, starting at 0."""
    out = np.zeros_like(y)
    out[..., 1:] = np.cumsum(0.5 * ds * (y[..., 1:] + y[..., :-1]), axis=-1)
    return out


def _rankine(friction: float) -> float:
    """Rankine passive earth-pressure coefficient ``(1 + sin phi) / (1 - sin phi)``, ``phi = atan(friction)``."""
    sin_phi = math.sin(math.atan(friction))
    return (1.0 + sin_phi) / (1.0 - sin_phi)


@dataclasses.dataclass(frozen=True)
class GranularRFT:
    """Horizontal granular RFT coefficients (Maladen et al. 2009 form), per unit projected area and unit depth.

    The stress on an element at depth z is ``z * sigma(psi)`` (Pa) with ``sigma_perp = c_s sin beta``,
    ``tan beta = cot(gamma0) sin psi`` and ``sigma_par = c_f cos psi + c_l (1 - sin psi)`` (N/m^3).
    """

    c_s: float
    """C_S (N/m^3): perpendicular stress per depth; ``sigma_perp(90 deg) = c_s cos gamma0``."""
    c_f: float
    """C_F (N/m^3): parallel stress per depth, cos psi part; ``sigma_par(0) = c_f + c_l``."""
    c_l: float
    """C_L (N/m^3): parallel stress per depth, (1 - sin psi) part (may be negative down to -c_f)."""
    gamma0: float
    """gamma_0 (rad) in (0, pi/2): small gamma0 = perpendicular stress saturating at small psi."""

    def __post_init__(self) -> None:
        _check_positive("c_s", self.c_s)
        _check_positive("c_f", self.c_f)
        if not (_number(self.c_l) and math.isfinite(self.c_l)):
            raise ValueError(f"c_l={self.c_l!r} must be a finite number")
        if not self.c_f + min(self.c_l, 0.0) > 0:
            raise ValueError(f"c_l={self.c_l!r} must be > -c_f = {-self.c_f!r} (else the drag can push the body)")
        if not (_number(self.gamma0) and 0.0 < self.gamma0 < 0.5 * math.pi):
            raise ValueError(f"gamma0={self.gamma0!r} must be in (0, pi/2) rad")

    @property
    def k(self) -> float:
        """``cot gamma0`` (dimensionless)."""
        return 1.0 / math.tan(self.gamma0)

    @property
    def anisotropy(self) -> float:
        """``sigma_perp(90 deg) / sigma_par(0 deg)``."""
        return self.c_s * math.cos(self.gamma0) / (self.c_f + self.c_l)

    def stresses(self, psi) -> tuple[np.ndarray, np.ndarray]:
        """``(sigma_perp, sigma_par)`` (N/m^3, i.e. Pa per m of depth) at angle(s) ``psi`` in [0, pi/2] (rad)."""
        psi = np.asarray(psi, dtype=float)
        if np.any(~np.isfinite(psi)) or np.any(psi < 0) or np.any(psi > 0.5 * math.pi + 1e-12):
            raise ValueError(f"psi={psi!r} must lie in [0, pi/2] rad")
        sp = np.sin(psi)
        perp = self.c_s * self.k * sp / np.sqrt(1.0 + (self.k * sp) ** 2)  # sin(atan(x)) = x / sqrt(1 + x^2)
        par = self.c_f * np.cos(psi) + self.c_l * (1.0 - sp)
        return perp, par

    def scaled(self, factor: float) -> "GranularRFT":
        """The same force law with every stress coefficient multiplied by ``factor`` (> 0)."""
        _check_positive("factor", factor)
        return dataclasses.replace(self, c_s=self.c_s * factor, c_f=self.c_f * factor, c_l=self.c_l * factor)

    @classmethod
    def from_shape(cls, *, perp_90: float, anisotropy: float, cl_over_cf: float, gamma0: float) -> "GranularRFT":
        """Coefficients from ``sigma_perp(90 deg) = perp_90`` (N/m^3), ``anisotropy = sigma_perp(90) / sigma_par(0)``,
        ``c_l / c_f`` and ``gamma0`` (rad)."""
        _check_positive("perp_90", perp_90)
        _check_positive("anisotropy", anisotropy)
        if not (_number(cl_over_cf) and math.isfinite(cl_over_cf) and cl_over_cf > -1.0):
            raise ValueError(f"cl_over_cf={cl_over_cf!r} must be a finite number > -1")
        if not (_number(gamma0) and 0.0 < gamma0 < 0.5 * math.pi):
            raise ValueError(f"gamma0={gamma0!r} must be in (0, pi/2) rad")
        par_0 = perp_90 / anisotropy
        c_f = par_0 / (1.0 + cl_over_cf)
        return cls(c_s=perp_90 / math.cos(gamma0), c_f=c_f, c_l=cl_over_cf * c_f, gamma0=gamma0)

    @classmethod
    def glass_beads_3mm(cls, packing: str = "close") -> "GranularRFT":
        """3 mm glass beads, ``packing = "close"`` (phi ~ 0.62) or ``"loose"`` (phi ~ 0.58).

        Magnitude from Li et al. 2013 (``sigma_perp(90) = 0.370 zeta``, ``zeta_CP = 0.214 N/cm^3``, loose = 0.52 x
        close); shape (anisotropy 2.5, ``c_l / c_f = 0.2``, ``gamma0 = 0.4``) calibrated on Maladen's RFT results, see
        the module docstring.
        """
        if packing not in ("close", "loose"):
            raise ValueError(f"packing={packing!r} must be 'close' or 'loose'")
        scale = 1.0 if packing == "close" else LOOSE_OVER_CLOSE
        return cls.from_shape(perp_90=ALPHA_X_SIDE * ZETA_GLASS_3MM_CP * scale, anisotropy=2.5, cl_over_cf=0.2,
                              gamma0=0.4)

    @classmethod
    def from_material(cls, *, grain_density: float = 2500.0, packing: float = 0.6, friction: float = 0.3,
                      g: float = G) -> "GranularRFT":
        """Estimate for another dry granular medium (default: the paper's DEM sand, contact friction 0.3, assumed
        glass-like density 2500 kg/m^3 and packing 0.6): the 3 mm glass shape, magnitude scaled by the lithostatic
        gradient ``grain_density packing g`` and by ``K_p(friction) / K_p(0.3)`` (Rankine passive coefficient).
        An order-of-magnitude estimate (module docstring)."""
        _check_positive("grain_density", grain_density)
        _check_positive("g", g)
        if not (_number(packing) and 0.0 < packing < 1.0):
            raise ValueError(f"packing={packing!r} must be in (0, 1)")
        _check_positive("friction", friction)
        ref = cls.glass_beads_3mm("close")
        factor = grain_density * packing * g / GLASS_LITHOSTATIC * _rankine(friction) / _rankine(0.3)
        return ref.scaled(factor)


def _element_forces(vt, vn, weight, model: GranularRFT, eps: float, jacobian: bool = False):
    """Tangential / normal force components (N) for tangential / normal velocities ``vt, vn`` (m/s) and weights
    ``weight = z A`` (m^3, 0 out of the sand); with ``jacobian``, also ``d(ft, fn) / d(vt, vn)`` (4 arrays)."""
    k = model.k
    rho2 = vt * vt + vn * vn
    rho = np.sqrt(rho2)
    q = np.sqrt(rho2 + eps * eps)
    dd = np.sqrt(rho2 + (k * vn) ** 2)
    dsafe = np.where(dd > 0, dd, 1.0)
    sgn_t = np.sign(vt)
    abs_n = np.abs(vn)
    num_t = model.c_f * vt + model.c_l * sgn_t * (rho - abs_n)
    h = vn * rho / dsafe  # sgn(vn) |v| sin(beta) / (k ...) scaled: f_n = -w c_s k h / q
    ft = -weight * num_t / q
    fn = -weight * (model.c_s * k) * h / q
    if not jacobian:
        return ft, fn
    rsafe = np.where(rho > 0, rho, 1.0)
    q3 = q * q * q
    dnt_dt = model.c_f + model.c_l * np.abs(vt) / rsafe
    dnt_dn = model.c_l * sgn_t * (vn / rsafe - np.sign(vn))
    d3 = dsafe ** 3
    dh_dt = k * k * vt * vn ** 3 / (rsafe * d3)
    dh_dn = rho / dsafe - k * k * vn * vn * vt * vt / (rsafe * d3)
    jtt = -weight * (dnt_dt / q - num_t * vt / q3)
    jtn = -weight * (dnt_dn / q - num_t * vn / q3)
    cs_k = model.c_s * k
    jnt = -weight * cs_k * (dh_dt / q - h * vt / q3)
    jnn = -weight * cs_k * (dh_dn / q - h * vn / q3)
    return ft, fn, (jtt, jtn, jnt, jnn)


def rft_forces(tangent, velocity, depth, area, model: GranularRFT, v_eps: float = 1e-6) -> np.ndarray:
    """Granular RFT force (N) on each of n elements; vectorised, no Python loop over elements.

    ``tangent`` and ``velocity``: arrays ``(n, 2)`` or ``(n, 3)`` (m/s) in the same frame; with 3 components only the
    horizontal (x, y) parts are used and the returned vertical force is 0.  The tangent need not be normalised (its
    horizontal projection is; a vertical tangent is treated as an element that resists every horizontal motion as
    ``psi = 90 deg``).  ``depth`` ``(n,)`` or scalar (m below the free surface, ``<= 0``: out of the sand, no force);
    ``area`` ``(n,)`` or scalar (m^2, projected side area of the element); ``v_eps`` (m/s, > 0) the speed below which
    the force fades smoothly to 0 (``f ~ |v| / sqrt(|v|^2 + v_eps^2)``).  Returns an array shaped like ``velocity``.
    """
    _check_positive("v_eps", v_eps)
    vel = np.asarray(velocity, dtype=float)
    tan = np.asarray(tangent, dtype=float)
    if vel.ndim != 2 or vel.shape[1] not in (2, 3):
        raise ValueError(f"velocity must have shape (n, 2) or (n, 3), got {vel.shape}")
    if tan.shape != vel.shape:
        raise ValueError(f"tangent shape {tan.shape} must equal velocity shape {vel.shape}")
    n = vel.shape[0]
    depth = np.broadcast_to(np.asarray(depth, dtype=float), (n,))
    area = np.broadcast_to(np.asarray(area, dtype=float), (n,))
    if np.any(~np.isfinite(depth)):
        raise ValueError("depth must be finite")
    if np.any(~np.isfinite(area)) or np.any(area < 0):
        raise ValueError("area must be finite and >= 0")
    vx, vy = vel[:, 0], vel[:, 1]
    tx, ty = tan[:, 0], tan[:, 1]
    tnorm = np.hypot(tx, ty)
    flat = tnorm > 1e-12 * (1.0 + np.abs(tan).max(axis=1))
    inv = np.where(flat, 1.0 / np.where(flat, tnorm, 1.0), 0.0)
    tx, ty = tx * inv, ty * inv
    if not np.all(flat):  # vertical element: take t normal to v, so that psi = 90 deg
        speed = np.hypot(vx, vy)
        sinv = np.where(speed > 0, 1.0 / np.where(speed > 0, speed, 1.0), 0.0)
        tx = np.where(flat, tx, -vy * sinv)
        ty = np.where(flat, ty, vx * sinv)
    vt = vx * tx + vy * ty
    vn = vy * tx - vx * ty  # n = z x t = (-ty, tx)
    weight = np.where(depth > 0, depth, 0.0) * area
    ft, fn = _element_forces(vt, vn, weight, model, v_eps)
    out = np.zeros_like(vel)
    out[:, 0] = ft * tx - fn * ty
    out[:, 1] = ft * ty + fn * tx
    return out


# ------------------------------------------------------------------------------------------------ kinematics
def _shape_from_angle(s, weights, theta, theta_dot, kappa) -> Shape:
    """Body-frame :class:`~beamloco.references.slither.Shape` (centre line, no edge offset) from the tangent angle
    ``theta(s)`` and its time rate at fixed s, made mean-free (``<theta> = 0``, ``<r> = 0``) as in ``body_shape``."""
    length = s[-1] - s[0]
    ds = s[1] - s[0]
    theta = theta - weights @ theta / length
    theta_dot = theta_dot - weights @ theta_dot / length
    tangent = np.array([np.cos(theta), np.sin(theta)])
    normal = np.array([-tangent[1], tangent[0]])
    r = _cumtrapz(tangent, ds)
    r -= (r @ weights)[:, None] / length
    r_dot = _cumtrapz(theta_dot * normal, ds)
    r_dot -= (r_dot @ weights)[:, None] / length
    zero = np.zeros_like(s)
    return Shape(s=s, weights=weights, kappa=kappa, theta=theta, r=r, edge=zero, p=r, p_dot=r_dot)


def _sine_table(a_over_lambda: float, n_table: int = 4096):
    """Tangent angle and curvature of ``y = A sin(2 pi x / lambda)`` (lambda = 1) against arc length (one period).

    Returns ``(sigma, theta, kappa, arc)``: arc length nodes on [0, arc] (with ``arc`` the arc length of one
    wavelength, in units of lambda), the tangent angle and curvature there (curvature in 1/lambda)."""
    x = np.linspace(0.0, 1.0, n_table + 1)
    ak = 2.0 * math.pi * a_over_lambda
    slope = ak * np.cos(2.0 * math.pi * x)
    speed = np.sqrt(1.0 + slope * slope)
    sigma = _cumtrapz(speed, x[1] - x[0])
    # Simpson-like refinement of the total is not needed at n_table = 4096 (relative error ~1e-8 for a smooth integrand)
    theta = np.arctan(slope)
    kappa = -ak * 2.0 * math.pi * np.sin(2.0 * math.pi * x) / speed**3
    return sigma, theta, kappa, sigma[-1]


def sine_shape(t_bar: float, *, amplitude_over_wavelength: float, n_waves: float = 1.0, length: float = 1.0,
               period: float = 1.0, n_s: int = 401, direction: int = 1, _table=None) -> Shape:
    """Body-frame shape of a sandfish-like body whose centre line is the sine ``y = A sin(2 pi x / lambda)`` of the
    given ``A / lambda``, with ``n_waves`` wavelengths (in arc length) on a body of ``length`` L, the wave travelling
    along the body (tail -> head for ``direction = +1``) at ``c = L / (n P)`` in arc length.

    The tangent angle is ``theta(s, t) = Theta(s - direction c t)`` with ``Theta`` the sine's tangent angle against
    its own arc length, so the body keeps the exact sine shape at every instant (Maladen et al. 2009 kinematics)."""
    _check_positive("amplitude_over_wavelength", amplitude_over_wavelength)
    _check_positive("n_waves", n_waves)
    _check_positive("length", length)
    _check_positive("period", period)
    _check_int("n_s", n_s, 16)
    if direction not in (1, -1):
        raise ValueError(f"direction={direction!r} must be +1 or -1")
    sigma, theta_tab, kappa_tab, arc = _sine_table(amplitude_over_wavelength) if _table is None else _table
    s = np.linspace(0.0, length, n_s)
    ds = s[1] - s[0]
    weights = np.full(n_s, ds)
    weights[[0, -1]] = 0.5 * ds
    lam_arc = length / n_waves  # arc wavelength on the body
    c = lam_arc / period
    # phase in units of the table's arc period
    phase = np.mod((s - direction * c * t_bar * period) / lam_arc, 1.0) * arc
    theta = np.interp(phase, sigma, theta_tab)
    kappa = np.interp(phase, sigma, kappa_tab) * arc / lam_arc  # curvature scales with 1 / (length unit)
    theta_dot = -direction * c * kappa
    return _shape_from_angle(s, weights, theta, theta_dot, kappa)


def wave_geometry(shape: Shape, n_waves: float) -> dict:
    """Lateral amplitude and wavelengths of one body-frame shape: ``A = (max y - min y) / 2`` (m), the wavelength
    projected on the body axis ``lambda_x = (x_head - x_tail) / n`` and along the body ``lambda_arc = L / n`` (m)."""
    _check_positive("n_waves", n_waves)
    x, y = shape.r
    amp = 0.5 * (y.max() - y.min())
    lam_x = (x[-1] - x[0]) / n_waves
    lam_arc = (shape.s[-1] - shape.s[0]) / n_waves
    return {"A": amp, "lambda_x": lam_x, "lambda_arc": lam_arc, "A_over_lambda": amp / lam_x,
            "A_over_lambda_arc": amp / lam_arc}


def _beam_wave(amplitude, n_waves, alpha=1.0, direction=1) -> TravellingWave:
    return TravellingWave(amplitude=amplitude, n_waves=n_waves, plane="yaw", alpha=alpha, direction=direction)


def amplitude_over_wavelength(*, amplitude: float, n_waves: float = 2.0, length: float = 2.0, height: float = 0.05,
                              width: float = 0.05, n_s: int = 2001, n_phase: int = 8, full: bool = False):
    """Peak lateral amplitude / projected wavelength ``A / lambda_x`` of the paper's beam under the travelling wave
    (``T_max = amplitude``), the mean over ``n_phase`` phases of one period (constant to ~1e-3 for integer n; see
    :func:`wave_geometry`).  ``full=True`` returns the dict of the phase-averaged geometry instead."""
    _check_int("n_s", n_s, 16)
    _check_int("n_phase", n_phase, 1)
    for name, value in (("length", length), ("height", height), ("width", width), ("n_waves", n_waves)):
        _check_positive(name, value)
    wave = _beam_wave(amplitude, n_waves)
    rows = [wave_geometry(body_shape(wave, k / n_phase, poisson=0.0, length=length, height=height, width=width,
                                     period=1.0, n_s=n_s, flat_contact="centre"), n_waves) for k in range(n_phase)]
    mean = {key: float(np.mean([row[key] for row in rows])) for key in rows[0]}
    return mean if full else mean["A_over_lambda"]


# ------------------------------------------------------------------------------------------------ balance
def _sand_balance(u, shape: Shape, weight, model: GranularRFT, eps: float, jacobian: bool = True):
    """Residual ``R = sum C^T f`` (N, N, N m) and Jacobian at body velocity ``u`` (element weights ``z A``)."""
    px, py = shape.p
    vx = u[0] - u[2] * py + shape.p_dot[0]
    vy = u[1] + u[2] * px + shape.p_dot[1]
    tx, ty = np.cos(shape.theta), np.sin(shape.theta)
    vt = vx * tx + vy * ty
    vn = vy * tx - vx * ty
    out = _element_forces(vt, vn, weight, model, eps, jacobian)
    ft, fn = out[0], out[1]
    fx = ft * tx - fn * ty
    fy = ft * ty + fn * tx
    res = np.array([fx.sum(), fy.sum(), (px * fy - py * fx).sum()])
    if not jacobian:
        return res, None
    jtt, jtn, jnt, jnn = out[2]
    # df/dv in (x, y) = Q M Q^T with Q = [t n], n = (-ty, tx)
    mxx = tx * (jtt * tx - jtn * ty) - ty * (jnt * tx - jnn * ty)
    mxy = tx * (jtt * ty + jtn * tx) - ty * (jnt * ty + jnn * tx)
    myx = ty * (jtt * tx - jtn * ty) + tx * (jnt * tx - jnn * ty)
    myy = ty * (jtt * ty + jtn * tx) + tx * (jnt * ty + jnn * tx)
    # dv/du = C = [[1, 0, -py], [0, 1, px]]; J = sum C^T M C
    c3x = -mxx * py + mxy * px  # (M C)[:, 2]
    c3y = -myx * py + myy * px
    j = np.empty((3, 3))
    j[0, 0], j[0, 1], j[0, 2] = mxx.sum(), mxy.sum(), c3x.sum()
    j[1, 0], j[1, 1], j[1, 2] = myx.sum(), myy.sum(), c3y.sum()
    j[2, 0] = (-py * mxx + px * myx).sum()
    j[2, 1] = (-py * mxy + px * myy).sum()
    j[2, 2] = (-py * c3x + px * c3y).sum()
    return res, j


def _newton(u, shape, weight, model, eps, scale, tol, max_iter):
    """Damped Newton / Levenberg-Marquardt on the scaled residual from ``u``; returns ``(u, scaled residual, its)``."""
    res, jac = _sand_balance(u, shape, weight, model, eps)
    merit = float(np.sum((res / scale) ** 2))
    for it in range(1, max_iter + 1):
        if math.sqrt(merit) < tol:
            return u, res / scale, it - 1
        js = jac / scale[:, None]
        rs = res / scale

        def trial(step):
            u_try = u + step
            res_try, jac_try = _sand_balance(u_try, shape, weight, model, eps)
            return u_try, res_try, jac_try, float(np.sum((res_try / scale) ** 2))

        best = None
        try:
            newton = -np.linalg.solve(js, rs)
        except np.linalg.LinAlgError:
            newton = None
        if newton is not None and np.all(np.isfinite(newton)):
            a = 1.0
            while a > 1e-4:  # backtracking on |R|^2 along the Newton direction
                cand = trial(a * newton)
                if cand[3] <= (1.0 - 1e-4 * a) * merit or cand[3] < (0.1 * tol) ** 2:
                    best = cand
                    break
                a *= 0.5
        if best is None:  # Levenberg-Marquardt, damping raised until |R|^2 decreases (gradient descent in the limit)
            jtj = js.T @ js
            grad = js.T @ rs
            mu = 1e-6 * (np.trace(jtj) / 3.0 + 1e-300)
            for _ in range(40):
                cand = trial(-np.linalg.solve(jtj + mu * np.eye(3), grad))
                if cand[3] < merit:
                    best = cand
                    break
                mu *= 10.0
        if best is None:
            break
        u, res, jac, merit = best
    return u, res / scale, max_iter


def solve_sand_velocity(shape: Shape, weight, model: GranularRFT, eps: float, u0=None, *, tol: float = 1e-10,
                        max_iter: int = 100) -> tuple[np.ndarray, np.ndarray, int]:
    """Solve ``R(u) = 0`` for the body-frame rigid velocity ``u = (V_x, V_y, Omega)`` of a buried shape.

    ``weight``: ``z A`` per node (m^3).  Damped Newton (analytic Jacobian, backtracking on ``|R|^2``; a
    Levenberg-Marquardt step with increasing damping where Newton's step does not decrease it), from ``u0`` and, if
    that fails, again from ``u = 0``.  Returns ``u``, the dimensionless residual (forces / ``c_s sum z A``, torque /
    ``c_s L sum z A``) and the iteration count; raises ``RuntimeError`` if it does not converge."""
    length = shape.s[-1] - shape.s[0]
    weight = np.asarray(weight, dtype=float)
    scale = model.c_s * float(np.sum(weight)) * np.array([1.0, 1.0, length])
    if not scale[0] > 0:
        raise ValueError("weight (depth x area) must be positive somewhere")
    starts = [np.zeros(3)] if u0 is None else [np.array(u0, dtype=float), np.zeros(3)]
    total = 0
    for start in starts:
        u, scaled, its = _newton(start, shape, weight, model, eps, scale, tol, max_iter)
        total += its
        if np.max(np.abs(scaled)) < tol:
            return u, scaled, total
    if not np.max(np.abs(scaled)) < 1e3 * tol:
        raise RuntimeError(f"granular force/torque balance did not converge: residual {scaled}")
    return u, scaled, total


def _swim(shapes, weight_fn, model, eps, period, n_t, wavelength_arc, n_waves):
    """Solve the balance at ``n_t`` instants (``shapes(k)`` the shape at ``t = k P / n_t``) and integrate the pose."""
    u_hist = np.zeros((n_t, 3))
    u = None
    max_res = 0.0
    iters = 0
    geometry = None
    for k in range(n_t):
        shape = shapes(k)
        if k == 0:
            geometry = wave_geometry(shape, n_waves)
        u, res, it = solve_sand_velocity(shape, weight_fn(shape), model, eps, u)
        u_hist[k] = u
        max_res = max(max_res, float(np.max(np.abs(res))))
        iters += it
    dt = period / n_t
    length = wavelength_arc * n_waves
    c = wavelength_arc / period
    motion, (x, y, phi) = period_motion(u_hist, period, c)
    v_head = motion["V_heading"]
    return {
        **motion,
        "eta_w": abs(v_head) / c,
        "eta_x": abs(v_head) * period / geometry["lambda_x"],
        "body_lengths_per_cycle": abs(v_head) * period / length,
        "A_over_lambda": geometry["A_over_lambda"],
        "lambda_x": geometry["lambda_x"],
        "t": np.arange(n_t) * dt,
        "u": u_hist,
        "pose": np.column_stack([x, y, phi]),
        "max_residual": max_res,
        "newton_iterations": iters,
        "eps": eps,
    }


def _check_depth(depth, n_s: int) -> np.ndarray:
    arr = np.asarray(depth, dtype=float)
    if arr.ndim == 0:
        if not (math.isfinite(float(arr)) and float(arr) > 0):
            raise ValueError(f"depth={depth!r} must be a finite positive number (m below the surface)")
        return np.full(n_s, float(arr))
    if arr.shape != (n_s,) or np.any(~np.isfinite(arr)) or np.any(arr < 0) or not np.any(arr > 0):
        raise ValueError(f"depth must be a positive scalar or an array of n_s={n_s} finite depths >= 0, not all 0")
    return arr


def sand_swim_reference(
    *,
    amplitude: float,
    n_waves: float = 2.0,
    length: float = 2.0,
    height: float = 0.05,
    width: float = 0.05,
    period: float = 4.0,
    depth=0.1,
    model: GranularRFT | None = None,
    alpha: float = 1.0,
    direction: int = 1,
    n_s: int = 401,
    n_t: int = 200,
    eps_rel: float = 1e-4,
) -> dict:
    """Quasi-static granular RFT sand-swimming speed of the paper's beam under the travelling wave (module docstring).

    Parameters: ``amplitude`` T_max, ``n_waves`` n, ``length`` L, ``height`` h, ``width`` d (m), ``period`` P (s),
    ``depth`` z (m; scalar, or one value >= 0 per node along s), ``model`` the :class:`GranularRFT` (default: closely
    packed 3 mm glass beads), ``alpha`` second-face ratio, ``direction`` of the wave (+1 tail -> head), ``n_s`` nodes,
    ``n_t`` instants per period, ``eps_rel`` the regularisation in units of L / P.

    Returns a dict with ``V`` (m/s, mean speed along the initial body axis, + = toward the head), ``V_lateral``,
    ``omega``, ``c = L / (n P)``, ``V_over_c``, ``heading``, ``V_heading``, ``V_heading_lateral``,
    ``V_heading_over_c`` (as in :func:`~beamloco.references.slither.slither_reference`), ``eta_w = |V_heading| / c``,
    ``eta_x = |V_heading| P / lambda_x`` (Maladen's definition), ``body_lengths_per_cycle = |V_heading| P / L``,
    ``A_over_lambda`` and ``lambda_x`` of the shape at t = 0, ``t``, ``u`` (n_t x 3), ``pose``, ``max_residual``
    (dimensionless), ``newton_iterations``, ``eps`` (m/s).
    """
    for name, value in (("length", length), ("height", height), ("width", width), ("period", period),
                        ("n_waves", n_waves), ("eps_rel", eps_rel)):
        _check_positive(name, value)
    _check_int("n_s", n_s, 16)
    _check_int("n_t", n_t, 8)
    model = GranularRFT.glass_beads_3mm() if model is None else model
    if not isinstance(model, GranularRFT):
        raise ValueError(f"model={model!r} must be a GranularRFT")
    z = _check_depth(depth, n_s)
    wave = _beam_wave(amplitude, n_waves, alpha, direction)
    eps = eps_rel * length / period

    def shapes(k):
        return body_shape(wave, k / n_t, poisson=0.0, length=length, height=height, width=width, period=period,
                          n_s=n_s, flat_contact="centre")

    def weight(shape):
        return z * height * shape.weights

    return _swim(shapes, weight, model, eps, period, n_t, length / n_waves, n_waves)


def sandfish_reference(
    *,
    amplitude_over_wavelength: float = 0.2,
    n_waves: float = 1.0,
    length: float = 1.0,
    period: float = 1.0,
    depth: float = 0.05,
    height: float = 0.02,
    model: GranularRFT | None = None,
    direction: int = 1,
    n_s: int = 401,
    n_t: int = 200,
    eps_rel: float = 1e-4,
) -> dict:
    """The same RFT balance for a sandfish-like body: a uniform body keeping the exact sine ``y = A sin(2 pi x /
    lambda)`` (``A / lambda`` given; ``n_waves`` arc wavelengths on the body, a single period for the sandfish),
    travelling along the body.  Returns the dict of :func:`sand_swim_reference`; ``eta_x`` is Maladen's wave
    efficiency (RFT ~0.5 at A / lambda ~0.2)."""
    for name, value in (("amplitude_over_wavelength", amplitude_over_wavelength), ("length", length),
                        ("height", height), ("period", period), ("n_waves", n_waves), ("eps_rel", eps_rel),
                        ("depth", depth)):
        _check_positive(name, value)
    _check_int("n_s", n_s, 16)
    _check_int("n_t", n_t, 8)
    model = GranularRFT.glass_beads_3mm() if model is None else model
    table = _sine_table(amplitude_over_wavelength)
    eps = eps_rel * length / period

    def shapes(k):
        return sine_shape(k / n_t, amplitude_over_wavelength=amplitude_over_wavelength, n_waves=n_waves,
                          length=length, period=period, n_s=n_s, direction=direction, _table=table)

    def weight(shape):
        return depth * height * shape.weights

    return _swim(shapes, weight, model, eps, period, n_t, length / n_waves, n_waves)


def rft_damping(tangent, velocity, depth, area, model: GranularRFT, v_eps: float = 1e-6) -> tuple[np.ndarray, np.ndarray]:
    """The RFT force of :func:`rft_forces` written as an anisotropic damping: ``(c_t, c_n)`` (N s/m, each ``(n,)``,
    >= 0) with ``f = -(c_t v_t t + c_n v_n n)``, ``v_t = v . t``, ``v_n = v . n``, ``n = z x t`` (horizontal parts).

    The secant of the rate-independent law at the current velocity, finite at ``v = 0``: from the smooth forms in
    the module docstring, ``c_t = z A [C_F + C_L |v_t| / (|v| + |v_n|)] / |v|_eps`` (since ``|v| - |v_n| =
    v_t^2 / (|v| + |v_n|)``) and ``c_n = z A C_S k |v| / (sqrt(|v|^2 + k^2 v_n^2) |v|_eps)`` (-> ``z A C_S k / (v_eps
    sqrt(1 + k^2 sin^2 psi))`` as ``v -> 0`` along psi; at exactly ``v = 0`` its psi = 0 limit, ``z A C_S k / v_eps``).
    A simulation that holds ``c`` over a time step and integrates the damping implicitly (MuJoCo ``damper``
    actuators) applies the RFT force without the chatter of a force held constant.  Tangents are taken horizontal and
    normalised (assumed not vertical)."""
    _check_positive("v_eps", v_eps)
    vel = np.asarray(velocity, dtype=float)
    tan = np.asarray(tangent, dtype=float)
    n = vel.shape[0]
    tx, ty = tan[:, 0], tan[:, 1]
    inv = 1.0 / np.maximum(np.hypot(tx, ty), 1e-12)
    tx, ty = tx * inv, ty * inv
    vt = vel[:, 0] * tx + vel[:, 1] * ty
    vn = vel[:, 1] * tx - vel[:, 0] * ty
    depth = np.broadcast_to(np.asarray(depth, dtype=float), (n,))
    weight = np.where(depth > 0, depth, 0.0) * np.broadcast_to(np.asarray(area, dtype=float), (n,))
    k = model.k
    speed = np.hypot(vt, vn)
    q = np.sqrt(speed * speed + v_eps * v_eps)
    abs_n = np.abs(vn)
    c_t = weight * (model.c_f + model.c_l * np.abs(vt) / np.maximum(speed + abs_n, 1e-300)) / q
    c_t = np.where(speed > 0, c_t, weight * (model.c_f + model.c_l) / q)
    dd = np.sqrt(speed * speed + (k * vn) ** 2)
    ratio = np.where(dd > 0, speed / np.where(dd > 0, dd, 1.0), 1.0)
    c_n = weight * model.c_s * k * ratio / q
    return c_t, c_n
