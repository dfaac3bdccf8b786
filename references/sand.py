r"""An independent, MuJoCo-free granular resistive force theory (RFT) model of sand-swimming (paper Sec 3.2.5, Fig 10b),
in numpy only.

It is the sand counterpart of :mod:`beamloco.references.slither` (slithering on a floor): the same prescribed
kinematics (:func:`beamloco.references.slither.body_shape`, the travelling wave of
:class:`beamloco.actuation.TravellingWave`), the same body frame and the same quasi-static force / torque balance,
with Coulomb floor friction replaced by the horizontal granular RFT of Maladen, Ding, Li & Goldman (Science 325:314,
2009).  All quantities are SI.

The force law and its coefficients (what is documented, what is calibrated) are :mod:`beamloco.laws.rft`, the module
the environment's ``medium="rft"`` applies too: the law is published and checked on its own there, and this reference
checks everything the environment adds to it (MuJoCo's dampers and implicit integration, the segments' contact with
the bed's surface, the beam's dynamics) by integrating the same law quasi-statically with no MuJoCo.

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

import math

import numpy as np

from beamloco.actuation import TravellingWave
from beamloco.laws.rft import GranularRFT, element_forces
from beamloco.references._common import check_direction, check_int, check_positive, cumtrapz
from beamloco.references.slither import Shape, body_shape, period_motion

__all__ = [
    "sine_shape",
    "wave_geometry",
    "amplitude_over_wavelength",
    "solve_sand_velocity",
    "sand_swim_reference",
    "sandfish_reference",
]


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
    r = cumtrapz(tangent, ds)
    r -= (r @ weights)[:, None] / length
    r_dot = cumtrapz(theta_dot * normal, ds)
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
    sigma = cumtrapz(speed, x[1] - x[0])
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
    check_positive("amplitude_over_wavelength", amplitude_over_wavelength)
    check_positive("n_waves", n_waves)
    check_positive("length", length)
    check_positive("period", period)
    check_int("n_s", n_s, 16)
    check_direction(direction)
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
    check_positive("n_waves", n_waves)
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
    check_int("n_s", n_s, 16)
    check_int("n_phase", n_phase, 1)
    for name, value in (("length", length), ("height", height), ("width", width), ("n_waves", n_waves)):
        check_positive(name, value)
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
    out = element_forces(vt, vn, weight, model, eps, jacobian)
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
        check_positive(name, value)
    check_int("n_s", n_s, 16)
    check_int("n_t", n_t, 8)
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
        check_positive(name, value)
    check_int("n_s", n_s, 16)
    check_int("n_t", n_t, 8)
    model = GranularRFT.glass_beads_3mm() if model is None else model
    table = _sine_table(amplitude_over_wavelength)
    eps = eps_rel * length / period

    def shapes(k):
        return sine_shape(k / n_t, amplitude_over_wavelength=amplitude_over_wavelength, n_waves=n_waves,
                          length=length, period=period, n_s=n_s, direction=direction, _table=table)

    def weight(shape):
        return depth * height * shape.weights

    return _swim(shapes, weight, model, eps, period, n_t, length / n_waves, n_waves)
