r"""Granular resistive force theory (RFT) in the horizontal plane: the constitutive law of Maladen, Ding, Li &
Goldman (Science 325:314, 2009) with the magnitude of Li, Zhang & Goldman (Science 339:1408, 2013), in numpy only.

Who uses it, and why one module serves both
-------------------------------------------
The ``medium="rft"`` sand of the environment (:mod:`beamloco.envs.media.rft`) applies this law to every segment through
MuJoCo dampers (:func:`rft_damping`), and the independent sand-swimming reference (:mod:`beamloco.references.sand`)
integrates the same law (:func:`element_forces`) quasi-statically with no MuJoCo.  One physics module serves both
because the law is a published constitutive law, checked on its own against the published numbers in its tests
(``tests/test_laws_rft.py``: Li et al.'s magnitude, the form's limits and signs; the coefficients' shape is calibrated
on Maladen's sandfish result, which needs a swimmer and is checked through the reference in
``tests/test_reference_sand.py``), while the reference stays an independent check of everything the environment adds
to it: MuJoCo's dampers, implicit integration, the segments' contact with the bed's surface and the beam's dynamics.
This package is the bottom layer: it imports numpy and the standard library only, nothing of the environment or of
the references.  All quantities are SI.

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
regularised Coulomb cone of :mod:`beamloco.references.slither`); ``sgn(v_t) sigma_par`` and ``sgn(v_n) sigma_perp``
are already continuous (``sigma_par(90 deg) = 0``, ``sigma_perp(0) = 0``).  ``f . v < 0`` for ``v != 0`` whenever
``C_S > 0``, ``C_F > 0`` and ``C_F + min(C_L, 0) > 0`` (checked by :class:`GranularRFT`).  Vertical (lift) forces are
not modelled (``f_z = 0``): the horizontal-plane RFT has no documented vertical part, and both users are planar.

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
  2009 / 2011 for a sandfish-like single-period sine (:func:`beamloco.references.sand.sandfish_reference`): wave
  efficiency ``eta ~ 0.5`` at ``A / lambda = 0.2`` (0.49 here) and, at fixed amplitude, the largest speed near
  ``A / lambda ~ 0.2`` (a broad maximum at 0.175-0.2 here).  The speed does not depend on the magnitude (``zeta``,
  packing, depth), so the packing-independence of the sandfish's ``eta`` that Maladen observed is built in.
  Sensitivity (sandfish ``eta`` at A / lambda = 0.2, the other two fixed): anisotropy 2 -> 0.38, 3 -> 0.58;
  ``gamma0`` 0.2 -> 0.64, 0.6 -> 0.41; ``C_L / C_F`` 0 -> 0.47, 0.5 -> 0.51.
* **The paper's DEM sand** (grains of radius 2 cm, contact friction 0.3; density not stated, 2500 kg/m^3 glass-like
  and packing 0.6 assumed): :meth:`GranularRFT.from_material` scales the magnitude by the lithostatic gradient
  ``rho_grain phi g`` and by the Rankine passive-pressure factor ``K_p(mu) = (1 + sin atan mu) / (1 - sin atan mu)``
  relative to a reference friction ``mu_ref = 0.3`` at which it reproduces the 3 mm glass value, i.e.
  ``sigma_perp(90 deg) = 5.21 rho_grain phi g K_p(mu) / K_p(0.3)`` (5.21 = 7.92e4 / (2500 x 0.62 x 9.81)).  This is an
  order-of-magnitude estimate (factor ~2); grains of 2 cm on a 5 cm beam are far outside the continuum limit where
  RFT is validated, so the magnitude is for scaling MuJoCo forces, not a prediction of the DEM.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

__all__ = [
    "GranularRFT",
    "element_forces",
    "rft_forces",
    "rft_damping",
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


# The law checks its own inputs rather than importing beamloco.references._common: this layer sits below the
# references, and the environment that imports it must not load them.
def _number(value) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


def _check_positive(name: str, value: float) -> None:
    if not (_number(value) and math.isfinite(value) and value > 0):
        raise ValueError(f"{name}={value!r} must be a finite positive number")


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


def element_forces(vt, vn, weight, model: GranularRFT, eps: float, jacobian: bool = False):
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
    ft, fn = element_forces(vt, vn, weight, model, v_eps)
    out = np.zeros_like(vel)
    out[:, 0] = ft * tx - fn * ty
    out[:, 1] = ft * ty + fn * tx
    return out


def rft_damping(tangent, velocity, depth, area, model: GranularRFT, v_eps: float = 1e-6,
                xp: Any = np) -> tuple[np.ndarray, np.ndarray]:
    """The RFT force of :func:`rft_forces` written as an anisotropic damping: ``(c_t, c_n)`` (N s/m, each ``(n,)``,
    >= 0) with ``f = -(c_t v_t t + c_n v_n n)``, ``v_t = v . t``, ``v_n = v . n``, ``n = z x t`` (horizontal parts).

    The secant of the rate-independent law at the current velocity, finite at ``v = 0``: from the smooth forms in
    the module docstring, ``c_t = z A [C_F + C_L |v_t| / (|v| + |v_n|)] / |v|_eps`` (since ``|v| - |v_n| =
    v_t^2 / (|v| + |v_n|)``) and ``c_n = z A C_S k |v| / (sqrt(|v|^2 + k^2 v_n^2) |v|_eps)`` (-> ``z A C_S k / (v_eps
    sqrt(1 + k^2 sin^2 psi))`` as ``v -> 0`` along psi; at exactly ``v = 0`` its psi = 0 limit, ``z A C_S k / v_eps``).
    A simulation that holds ``c`` over a time step and integrates the damping implicitly (MuJoCo ``damper``
    actuators) applies the RFT force without the chatter of a force held constant.  Tangents are taken horizontal and
    normalised (assumed not vertical).

    ``xp``: the array namespace (numpy; or one with numpy's ``asarray``, ``maximum`` with a scalar, ``hypot``,
    ``broadcast_to``, ``where``, ``sqrt`` and ``abs`` over another library's arrays: the batched MuJoCo Warp backend
    evaluates this same law on its torch tensors, every world at once)."""
    _check_positive("v_eps", v_eps)
    vel = xp.asarray(velocity, dtype=float)
    tan = xp.asarray(tangent, dtype=float)
    n = vel.shape[0]
    tx, ty = tan[:, 0], tan[:, 1]
    inv = 1.0 / xp.maximum(xp.hypot(tx, ty), 1e-12)
    tx, ty = tx * inv, ty * inv
    vt = vel[:, 0] * tx + vel[:, 1] * ty
    vn = vel[:, 1] * tx - vel[:, 0] * ty
    depth = xp.broadcast_to(xp.asarray(depth, dtype=float), (n,))
    weight = xp.where(depth > 0, depth, 0.0) * xp.broadcast_to(xp.asarray(area, dtype=float), (n,))
    k = model.k
    speed = xp.hypot(vt, vn)
    q = xp.sqrt(speed * speed + v_eps * v_eps)
    abs_n = xp.abs(vn)
    c_t = weight * (model.c_f + model.c_l * xp.abs(vt) / xp.maximum(speed + abs_n, 1e-300)) / q
    c_t = xp.where(speed > 0, c_t, weight * (model.c_f + model.c_l) / q)
    dd = xp.sqrt(speed * speed + (k * vn) ** 2)
    ratio = xp.where(dd > 0, speed / xp.where(dd > 0, dd, 1.0), 1.0)
    c_n = weight * model.c_s * k * ratio / q
    return c_t, c_n
