r"""An independent, MuJoCo-free quasi-static model of slithering (paper Sec 2.2, Fig 2) and of its differential,
opposed and damaged variants (Fig 6: turning, spinning; partly unexcited beams), in numpy only.

It is a check on the MuJoCo environment that shares nothing with it but the actuation conventions (the surface-strain
patterns of :mod:`beamloco.actuation`, e.g. :class:`~beamloco.actuation.TravellingWave`, and
:func:`~beamloco.actuation.surface_to_curvature`).  All quantities are SI (m, s, rad) unless stated.

Kinematics (prescribed shape)
-----------------------------
The material coordinate ``s`` runs from the tail (0) to the head (L); mass, weight and friction are uniform per
*material* length.  A pattern gives the face strains at ``s_bar = s / L`` and ``t_bar = t / P``;
:func:`~beamloco.actuation.surface_to_curvature` turns them into the in-plane curvature ``kappa(s, t)`` (1/m,
positive = counter-clockwise seen from above, per material length) and the axial strain ``eps(s, t)`` of the centre
line.  For the travelling wave (left face ``T sin``, right face ``-alpha T sin``, ``sin = sin 2 pi (t/P - n s/L)``)

.. math::  \kappa = -(1 + \alpha)\,T_{max} \sin(\dots) / d, \qquad \epsilon = (1 - \alpha)\,T_{max} \sin(\dots) / 2,

so ``alpha = 1`` is the inextensible centre line of Fig 2 (``eps`` identically 0) and ``alpha < 1`` (Fig 6a) extends
the beam where it bends one way and shortens it where it bends the other.  As in the MuJoCo model (a hinge turns
``kappa ds`` and a slide adds ``eps ds`` per segment of material length ``ds``), in a *body frame* whose origin is the
centre of mass and whose x axis is the mean tangent direction,

.. math::  \theta(s,t) = \theta_0(t) + \int_0^s \kappa\,ds', \qquad
           r(s,t) = r_0(t) + \int_0^s (1 + \epsilon)\,(\cos\theta, \sin\theta)\,ds',

with ``theta_0, r_0`` fixed by ``<theta> = 0`` and ``<r> = 0`` (``<.>`` = mean over the material coordinate: the
centre of mass, with uniform mass per material length).  ``t = (cos, sin) theta`` is the tangent (pointing to the head)
and ``n = (-sin, cos) theta`` the left normal.  The shape rate at fixed ``s`` is exact, from the pattern's ``rate``
(``d strains / d t_bar``; no finite differences): ``theta_dot = int kappa_dot ds' - <.>`` and

.. math::  \dot r = \int_0^s \left(\dot\epsilon\, t + (1 + \epsilon)\,\dot\theta\, n\right) ds' - \langle\cdot\rangle .

Any pattern object with ``__call__(s_bar, t_bar)`` and ``rate(s_bar, t_bar)`` (face strains and their exact time rate,
shape ``(4, n)``) can be used, e.g. ``TravellingWave(..., opposed=True)`` (Fig 6d: the head half carries the tail
half's field turned by 180 degrees about the middle).  The model is planar: a pattern's out-of-plane curvature
``kappa_pitch`` is ignored (the floor keeps the beam flat).

Damaged stretches (``disabled``): ranges ``(s0, s1)`` of fractions of L (:func:`~beamloco.actuation.disabled_ranges`)
where the prescribed strains are zero (:func:`~beamloco.actuation.excitation_mask`).  Those parts are passive; the
model takes them *straight* in their local frame (``kappa = eps = 0``), i.e. it assumes that quasi-statically the
bending stiffness dominates the friction loads, so the passive stretch does not deflect (a rigid straight link
between the active parts).

Strain fields that jump (at the ends of a damaged stretch, or in the middle of an opposed wave) are integrated with
their one-sided limits: a node where the field jumps is probed at ``s_bar -+ 1e-10`` and enters the trapezoidal
integrals of ``theta`` and ``r`` with its left value on the segment to its left and its right value on the segment to
its right, and appears twice (left and right limits, half of its quadrature weight each) among the contact points.
Smooth fields are evaluated at the nodes only, as before.

Contact (Poisson rule)
----------------------
Each point of the centre line touches the ground at one lateral point.  The fibre strain at the lateral edges
``y = +-d/2`` is ``eps_left = eps - kappa d/2`` and ``eps_right = eps + kappa d/2``; the bottom of an edge protrudes
downward by ``-nu eps_edge h / 2``, and the edge that protrudes more carries the weight.  The axial part ``eps`` is
common to both edges, so it does not change which edge is lower, and the chosen edge is still

.. math::  p(s,t) = r + e\,\tfrac{d}{2}\,n, \qquad e = \operatorname{sign}(\nu\,\kappa) \in \{+1, -1, 0\}

(``nu < 0``: outer edge of the bend, ``nu > 0``: inner edge, ``nu = 0``: the centre line).  Only the sign of ``nu``
matters on a rigid floor (``load="uniform"``).  The Poisson effect acts through the rotation of the edge offset,
``e d/2 partial_t n`` below (the paper's "rotational velocity field at the maximum curvature"): dropping that term
makes nu = -0.3 move like nu = 0.

Where ``kappa = 0`` neither edge protrudes.  ``edge_tie="sign"`` (default, the rule of the original model, kept so
that its numbers are reproduced to round-off) applies ``sign(nu kappa)`` literally: ``e = 0`` (the centre line) where
``kappa`` is exactly 0, e.g. along a straight damaged stretch, but a node that falls exactly on a zero crossing of a
travelling wave carries a round-off ``kappa ~ 1e-14`` whose sign picks an edge at random.  That happens at every
instant when the grids line up (``n_s - 1`` a multiple of ``n n_t / 2``, as for the defaults with n = 2) and breaks
the mirror and point symmetries of the discrete problem at O(ds): the symmetric wave at T_max = 0.4 then shows a
spurious turn of -0.004 rad per period and the opposed (spinning) wave a drift of 3e-5 L per period.
``edge_tie="split"`` puts half the point's weight on each edge where ``|kappa| <= 1e-9 max |kappa|``: the trapezoidal
limit of the contact edge that jumps across the zero crossing, and a flat face on both edges along a straight stretch
(as ``flat_contact="edges"`` for nu = 0).  It makes those symmetries exact and agrees with a grid that does not line
up (n_t = 199) to 1.6e-4 relative in V/c, against 1.5e-3 for "sign" (T_max = 0.4, alpha = 1/2); it changes V at
T_max = 0.2 by 3e-4 relative.

Load
----
``load="uniform"`` (default): the weight per material length ``w`` is uniform (a rigid floor on which every contact
edge touches).  ``load="winkler"`` (a modelling question about the MuJoCo model, which carries each segment on a soft
vertical foot spring of static sink ``foot_sink`` under its own weight and lowers the segment's contact edge by
``z_edge = -nu eps_edge h / 2``): the weight per length is

.. math::  w(s) = \bar w\, \max\!\left(0,\; \delta_0 + z_{edge}(s) - (a + b\,p_x + c\,p_y)\right) / \delta_0,
           \qquad \delta_0 = \text{foot\_sink},

with the rigid-body vertical displacement ``a + b p_x + c p_y`` of the beam (rigid out of plane: it has no pitch
joints) fitted so that the total vertical force equals the weight and the two tilting moments about the centre of
mass vanish, ``int w (1, p_x, p_y) ds = (W, 0, 0)``.  The fit minimises the convex potential
``int max(0, delta)^2 / 2 ds + delta_0 L a`` by Newton's method (an active-set iteration where ``w`` clips at 0).
Then ``nu``'s magnitude and ``h`` matter.  With the MuJoCo values (``foot_sink = 3 mm``, nu = -0.3, h = 0.05 m) the
bending part of ``z_edge`` (up to ``|nu| T_max h / 2 = 1.5 mm`` at T_max = 0.2) already moves the weight toward the
outer edges at the crests (``w / w_bar`` from 0.65 to 1.21) and raises V/c at T_max = 0.2 from 0.170 to 0.242; at
T_max = 0.4, alpha = 1/2 the turn rate drops from -0.454 to -0.386 rad per period (the axial part alone, up to
0.75 mm: -0.437).

Friction and balance
--------------------
Friction is isotropic Coulomb with coefficient ``mu``.  With the body frame moving rigidly at ``u = (V_x, V_y,
Omega)`` (expressed in the body frame), the contact point of material point ``s`` moves at

.. math::  v(s) = (V_x, V_y) + \Omega\,\hat z \times p + \partial_t p|_s, \qquad
           \partial_t p = \partial_t r + e\,\tfrac{d}{2}\,\partial_t n, \quad \partial_t n = -\dot\theta\, t,

and feels the force per material length ``f = -mu w v / |v|_eps`` with the regularised norm
``|v|_eps = sqrt(|v|^2 + eps^2)``.  Quasi-statically (no inertia) the net force and the net torque about the origin
vanish:

.. math::  R(u) = \int_0^L C^T \frac{w}{\bar w} \frac{v}{|v|_\epsilon}\,ds = 0, \qquad
           C = \begin{pmatrix} 1 & 0 & -p_y \\ 0 & 1 & p_x \end{pmatrix} = \partial v / \partial u .

``mu w_bar`` is a common factor and cancels: the speed depends only on the kinematics, the contact rule and the load
distribution, not on the friction coefficient or the weight (quasi-static, isotropic Coulomb).  ``R`` is the gradient
of the convex dissipation potential ``Phi(u) = int (w / w_bar) |v|_eps ds``, and the Jacobian
``J = int (w / w_bar) C^T (|v|_eps^2 I - v v^T) / |v|_eps^3 C ds`` is symmetric positive definite, so the balance has
a unique solution, found by Newton's method with an analytic Jacobian and a backtracking line search on ``Phi``
(warm-started from the previous instant).

``eps = eps_rel * L / P`` (m/s), default ``eps_rel = 1e-4``.  It only smooths the Coulomb cone near ``v = 0``; the
speed converges linearly as ``eps -> 0`` (at Tmax = 0.2, n = 2: V/c changes by ~1e-3 relative from eps_rel = 1e-2
to 1e-3 and by ~1e-5 from 1e-3 to 1e-4; tested in ``tests/test_reference_slither.py``).

Time integration
----------------
``u`` is solved at ``n_t`` instants over one period and the world pose ``(X, Y, Phi)`` of the body frame is integrated
with the trapezoidal rule, ``dPhi/dt = Omega``, ``d(X, Y)/dt = R(Phi) (V_x, V_y)``.  Because the velocity depends on the
shape only (no memory, isotropic friction on a uniform floor), one period gives the steady state exactly: every
period repeats the first one rotated by ``Delta Phi`` and translated, so the positions of the centre of mass once per
period lie on a circle of radius ``turn_radius = |D| / (2 |sin(Delta Phi / 2)|)`` (``D`` the displacement per period).
At ``t = 0`` the body frame is the world frame, so ``X`` is the initial body axis (+ = toward the head = with the wave
for ``direction = +1``).

The heading of the body frame oscillates during a period, so the displacement per period is in general *not* along
the initial body axis (at Tmax = 0.2, n = 2 it is ~11 deg off): the components along the initial axis depend on the
phase of the wave at ``t = 0``.  The phase-independent numbers are the displacement along and across the *mean*
heading (time average of ``Phi`` over the period); for the symmetric wave (integer n, the mirror image of the shape
half a period later) the motion is exactly along the mean heading, ``V_heading_lateral = 0``, and there is no net turn.

Discretisation: ``n_s`` equally spaced material nodes, cumulative trapezoidal integration for ``theta`` and ``r``,
trapezoidal quadrature for ``R``.

Results (n = 2, L = 2 m, h = d = 0.05 m, nu = -0.3, defaults)
------------------------------------------------------------
* Differential wave, T_max = 0.4: alpha = 1/4, 1/2, 3/4 turn by -0.368, -0.454, -0.492 rad per period (clockwise,
  toward the weak right face) on circles of radius 0.43, 0.25, 0.11 m at V/c = 0.158, 0.113, 0.051 along the mean
  heading; alpha = 1 does not turn.
* Opposed wave, T_max = 0.3: alpha = 0, 1/3, 2/3, 1 spin at -0.232, -0.250, -0.189, 0 rad per period in place; at
  alpha = 1/3, d = 0.025, 0.05, 0.1 m spin at -1.08, -0.250, -0.106 rad per period with T_max fixed (a wider beam bends
  less) and at -0.116, -0.250, -0.507 with T_max proportional to d (the curvature fixed).
* Damaged stretch (straight, passive), T_max = 0.2: 0.1, 0.2, 0.3 L at the tail or the head keep 0.91, 0.68, 0.33 of
  the intact speed; in the middle the beam goes backward (-0.59, -0.58, -0.03): the missing bend (up to
  ``kappa_0 x 0.1 L ~ 1.5`` rad) kinks the two active halves against each other.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from beamloco.actuation import TravellingWave, disabled_ranges, excitation_mask, surface_to_curvature
from beamloco.references._common import check_positive

__all__ = ["Shape", "body_shape", "integrate_pose", "period_motion", "solve_rigid_velocity", "slither_reference",
           "spec_reference",
           "turn_summary", "winkler_load", "eq_speed"]

LOADS = ("uniform", "winkler")
_PROBE = 1e-10
"""Offset in s_bar of the one-sided probes that detect a jump of the strain field at a node."""
_JUMP_TOL = 1e-6
"""A node's field jumps when its one-sided probes differ by more than this fraction of the field's peak."""
_TIE_TOL = 1e-9
"""``edge_tie="split"``: a point is on a zero crossing of the bend when ``|kappa|`` is below this fraction of the
peak."""
EDGE_TIES = ("sign", "split")


def _check_poisson(poisson: float) -> None:
    if not (isinstance(poisson, (int, float, np.integer, np.floating)) and -1.0 < poisson < 0.5):
        raise ValueError(f"poisson={poisson!r} is outside the allowed range (-1, 0.5)")


def _check_pattern(wave, name: str = "wave") -> None:
    if not (callable(wave) and callable(getattr(wave, "rate", None))):
        raise ValueError(f"{name}={wave!r} must be a strain pattern with __call__(s_bar, t_bar) and rate(s_bar, t_bar)")


def _cumtrapz2(y_left: np.ndarray, y_right: np.ndarray, ds: float) -> np.ndarray:
    """:func:`~beamloco.references._common.cumtrapz` of a field with one-sided node values: segment ``[i, i+1]`` uses
    ``y_right[i]`` (the limit from above at node i) and ``y_left[i+1]`` (the limit from below at node i + 1).  Equal
    to ``cumtrapz(y, ds)`` when ``y_left == y_right == y``."""
    out = np.zeros_like(y_left)
    out[..., 1:] = np.cumsum(0.5 * ds * (y_left[..., 1:] + y_right[..., :-1]), axis=-1)
    return out


def _doubled(index: np.ndarray, flag: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``index`` with every flagged entry repeated once, and the flag of the repeats (the second copies)."""
    count = 1 + flag.astype(int)
    out = np.repeat(index, count)
    second = np.zeros(out.size, dtype=bool)
    second[(np.cumsum(count) - 1)[flag]] = True
    return out, second


@dataclasses.dataclass(frozen=True)
class Shape:
    """The body-frame shape at one instant, on its contact points (all arrays of length m or ``(2, m)``).

    The points are the ``n_s`` material nodes, except that a node where the strain field jumps appears twice (its
    left and right limits, with half its weight each) and ``flat_contact="edges"`` doubles every point (both edges).
    """

    s: np.ndarray
    """Material coordinate of the points (m), tail 0 -> head L (the arc length when ``eps = 0``)."""
    weights: np.ndarray
    """Quadrature weights (m) times the load ``w / w_bar``, summing to L."""
    kappa: np.ndarray
    """In-plane curvature per material length (1/m), positive = counter-clockwise."""
    theta: np.ndarray
    """Tangent angle (rad) in the body frame, material mean 0."""
    r: np.ndarray
    """Centre-line position (m), shape (2, m), centre of mass at 0."""
    edge: np.ndarray
    """Contact side e in {+1 (left), -1 (right), 0 (centre)}."""
    p: np.ndarray
    """Contact point ``r + e d/2 n`` (m), shape (2, m)."""
    p_dot: np.ndarray
    """Deformation velocity of the contact point at fixed s and e (m/s), shape (2, m)."""
    eps_axial: np.ndarray | None = None
    """Axial strain of the centre line (dimensionless); None where the shape was built elsewhere."""
    z_edge: np.ndarray | None = None
    """Protrusion of the contact edge below the centre line, ``-nu eps_edge h / 2`` (m)."""
    load: np.ndarray | None = None
    """Weight per length over its mean, ``w / w_bar`` (1 for ``load="uniform"``); ``weights`` include it."""


def _strain_fields(wave, s_bar: np.ndarray, t_bar: float, ranges: tuple) -> tuple[np.ndarray, ...]:
    """Face strains and their rates (per period) at the nodes, as (left limit, right limit) pairs, and the flag of the
    nodes where they jump (see the module docstring)."""

    def sample(sb):
        f = np.asarray(wave(sb, t_bar), dtype=float)
        g = np.asarray(wave.rate(sb, t_bar), dtype=float)
        if f.shape != (4, sb.size) or g.shape != (4, sb.size):
            raise ValueError(f"wave={wave!r} must return face strains and rates of shape (4, {sb.size}), "
                             f"got {f.shape} and {g.shape}")
        if ranges:
            keep = excitation_mask(sb, ranges)
            f, g = f * keep, g * keep
        return f, g

    n = s_bar.size
    f0, g0 = sample(s_bar)
    below, above = s_bar - _PROBE, s_bar + _PROBE
    below[0], above[-1] = s_bar[0] + _PROBE, s_bar[-1] - _PROBE  # the ends are probed inward only
    f_probe, g_probe = sample(np.concatenate([below, above]))
    fb, fa, gb, ga = f_probe[:, :n], f_probe[:, n:], g_probe[:, :n], g_probe[:, n:]
    f_tol = _JUMP_TOL * max(float(np.max(np.abs(f0))), float(np.max(np.abs(f_probe))))
    g_tol = _JUMP_TOL * max(float(np.max(np.abs(g0))), float(np.max(np.abs(g_probe))))

    def differ(f_1, f_2, g_1, g_2):
        return (np.max(np.abs(f_1 - f_2), axis=0) > f_tol) | (np.max(np.abs(g_1 - g_2), axis=0) > g_tol)

    jump = differ(fb, fa, gb, ga)
    # an end node takes its inward limit when that differs from the node value
    jump[0] = differ(fa[:, :1], f0[:, :1], ga[:, :1], g0[:, :1])[0]
    jump[-1] = differ(fb[:, -1:], f0[:, -1:], gb[:, -1:], g0[:, -1:])[0]
    if not jump.any():
        return f0, f0, g0, g0, jump
    f_left, f_right = np.where(jump, fb, f0), np.where(jump, fa, f0)
    g_left, g_right = np.where(jump, gb, g0), np.where(jump, ga, g0)
    for end, value_f, value_g in ((0, fa, ga), (-1, fb, gb)):
        if jump[end]:
            f_left[:, end] = f_right[:, end] = value_f[:, end]
            g_left[:, end] = g_right[:, end] = value_g[:, end]
    jump[[0, -1]] = False  # the ends are not split: they have one side only
    return f_left, f_right, g_left, g_right, jump


def body_shape(
    wave, t_bar: float, *, poisson: float, length: float, height: float, width: float, period: float,
    n_s: int, flat_contact: str = "centre", disabled=None, load: str = "uniform", foot_sink: float = 0.003,
    edge_tie: str = "sign",
) -> Shape:
    """Shape, contact points and their deformation velocity in the body frame at time ``t = t_bar * period``.

    ``wave`` is any strain pattern with ``wave(s_bar, t_bar)`` and ``wave.rate(s_bar, t_bar)`` (face strains and
    their exact rate per period, ``(4, n)``), e.g. :class:`~beamloco.actuation.TravellingWave`; ``height`` h and
    ``width`` d (m) enter through :func:`~beamloco.actuation.surface_to_curvature` (``kappa_yaw = (eps_right -
    eps_left) / d``, ``eps_axial``).  ``disabled``: damaged ranges ``(s0, s1)`` (fractions of L), passive and straight.
    ``load``: ``"uniform"`` or ``"winkler"`` (foot springs of static sink ``foot_sink``, m); ``edge_tie``: the contact
    where ``kappa = 0`` (``"sign"``: today's rule; ``"split"``: both edges); see the module docstring.
    """
    _check_pattern(wave)
    ranges = disabled_ranges(disabled)
    if load not in LOADS:
        raise ValueError(f"load={load!r} must be one of {LOADS}")
    check_positive("foot_sink", foot_sink)
    if edge_tie not in EDGE_TIES:
        raise ValueError(f"edge_tie={edge_tie!r} must be one of {EDGE_TIES}")
    s = np.linspace(0.0, length, n_s)
    ds = s[1] - s[0]
    weights = np.full(n_s, ds)
    weights[[0, -1]] = 0.5 * ds
    s_bar = s / length

    f_left, f_right, g_left, g_right, jump = _strain_fields(wave, s_bar, t_bar, ranges)

    def curvature(strains, scale=1.0):
        _, kappa_yaw, eps_axial = surface_to_curvature(strains, height, width)
        return kappa_yaw / scale, eps_axial / scale

    k_left, e_left = curvature(f_left)
    kd_left, ed_left = curvature(g_left, period)  # d/dt = (d/dt_bar) / P
    if jump.any():
        k_right, e_right = curvature(f_right)
        kd_right, ed_right = curvature(g_right, period)
    else:
        k_right, e_right, kd_right, ed_right = k_left, e_left, kd_left, ed_left

    theta = _cumtrapz2(k_left, k_right, ds)
    theta -= weights @ theta / length
    theta_dot = _cumtrapz2(kd_left, kd_right, ds)
    theta_dot -= weights @ theta_dot / length

    tangent = np.array([np.cos(theta), np.sin(theta)])
    normal = np.array([-tangent[1], tangent[0]])
    stretch_left, stretch_right = 1.0 + e_left, 1.0 + e_right
    r = _cumtrapz2(stretch_left * tangent, stretch_right * tangent, ds)
    r -= (r @ weights)[:, None] / length
    # d/dt [(1 + eps) (cos, sin) theta] = eps_dot t + (1 + eps) theta_dot n
    r_dot = _cumtrapz2(ed_left * tangent + stretch_left * theta_dot * normal,
                       ed_right * tangent + stretch_right * theta_dot * normal, ds)
    r_dot -= (r_dot @ weights)[:, None] / length

    # contact points: one per node, two (left and right limits, half weight each) where the field jumps
    idx, second = _doubled(np.arange(n_s), jump)
    quad = np.where(jump[idx], 0.5 * ds, weights[idx])
    kappa = np.where(second, k_right[idx], k_left[idx])
    eps = np.where(second, e_right[idx], e_left[idx])
    s, theta, theta_dot, r, r_dot = s[idx], theta[idx], theta_dot[idx], r[:, idx], r_dot[:, idx]
    tangent, normal = tangent[:, idx], normal[:, idx]

    edge = np.sign(poisson * kappa)
    if edge_tie == "split" and poisson != 0:
        # no edge protrudes where kappa = 0 (up to round-off): both edges carry half the weight there
        tie = np.abs(kappa) <= _TIE_TOL * float(np.max(np.abs(kappa)))
        if tie.any():
            idx, second = _doubled(np.arange(kappa.size), tie)
            quad = np.where(tie[idx], 0.5, 1.0) * quad[idx]
            edge = np.where(tie[idx], np.where(second, -1.0, 1.0), edge[idx])
            s, kappa, eps, theta, theta_dot = s[idx], kappa[idx], eps[idx], theta[idx], theta_dot[idx]
            r, r_dot, tangent, normal = r[:, idx], r_dot[:, idx], tangent[:, idx], normal[:, idx]
    if poisson == 0 and flat_contact == "edges":
        # nu = 0: no edge protrudes, the flat bottom face rests on both lateral edges, each carrying half the weight
        two = lambda a: np.concatenate([a, a], axis=-1)  # noqa: E731
        s, kappa, eps, theta, r, r_dot, tangent, normal = map(two, (s, kappa, eps, theta, r, r_dot, tangent, normal))
        theta_dot = two(theta_dot)
        quad = 0.5 * two(quad)
        edge = np.concatenate([np.ones(s.size // 2), -np.ones(s.size // 2)])
    half = 0.5 * width
    p = r + edge * half * normal
    p_dot = r_dot - edge * half * theta_dot * tangent  # d/dt n = -theta_dot t
    # the contact edge's strain eps -+ kappa d/2 (left / right) and the protrusion of its bottom below the centre line
    z_edge = -poisson * (eps - edge * kappa * half) * (0.5 * height)
    if load == "winkler":
        factor = winkler_load(quad, z_edge, p, foot_sink)
        quad = quad * factor
    else:
        factor = np.ones(quad.size)
    return Shape(s=s, weights=quad, kappa=kappa, theta=theta, r=r, edge=edge, p=p, p_dot=p_dot, eps_axial=eps,
                 z_edge=z_edge, load=factor)


def winkler_load(weights: np.ndarray, z_edge: np.ndarray, p: np.ndarray, foot_sink: float, *, tol: float = 1e-12,
                 max_iter: int = 100) -> np.ndarray:
    """Weight per length over its mean, ``w / w_bar``, of a beam that is rigid out of plane resting on tensionless
    foot springs of static sink ``foot_sink`` (m) under its own weight, whose contact points (horizontal positions
    ``p`` (2, m), body frame, centre of mass at 0) protrude ``z_edge`` (m) below the centre line.

    ``w / w_bar = max(0, foot_sink + z_edge - (a + b p_x + c p_y)) / foot_sink`` with the rigid vertical
    displacement ``(a, b, c)`` such that ``sum weights w / w_bar (1, p_x, p_y) = (L, 0, 0)`` (``L = sum weights``):
    vertical force balance and no tilting moment about the centre of mass.  Newton's method with backtracking on the
    convex potential ``sum weights max(0, delta)^2 / 2 + foot_sink L a`` (active set where ``w`` clips at 0).
    """
    weights = np.asarray(weights, dtype=float)
    length = float(weights.sum())
    scale = max(float(np.max(np.abs(p))), 1e-300)
    basis = np.vstack([np.ones_like(z_edge), p[0] / scale, p[1] / scale])  # (3, m), tilt in units of the body size
    load_total = foot_sink * length
    target = np.array([load_total, 0.0, 0.0])

    def evaluate(x):
        delta = foot_sink + z_edge - x @ basis
        dp = np.maximum(delta, 0.0)
        energy = 0.5 * weights @ (dp * dp) + load_total * x[0]
        grad = target - basis @ (weights * dp)
        return energy, grad, delta > 0.0

    x = np.zeros(3)
    energy, grad, active = evaluate(x)
    for _ in range(max_iter):
        if np.max(np.abs(grad)) < tol * load_total:
            return np.maximum(foot_sink + z_edge - x @ basis, 0.0) / foot_sink
        hess = (basis * (weights * active)) @ basis.T
        step = -np.linalg.lstsq(hess, grad, rcond=None)[0]
        slope = grad @ step
        a = 1.0
        while True:
            x_try = x + a * step
            e_try, g_try, act_try = evaluate(x_try)
            if e_try <= energy + 1e-4 * a * slope + 1e-14 * abs(energy) or a < 1e-10:
                break
            a *= 0.5
        x, energy, grad, active = x_try, e_try, g_try, act_try
    raise RuntimeError(f"Winkler load fit did not converge: residual {grad / load_total}")


def _balance(u: np.ndarray, shape: Shape, eps: float, jacobian: bool = True):
    """Potential ``Phi``, residual ``R = grad Phi`` and (optionally) Jacobian ``J`` at body velocity ``u``."""
    px, py = shape.p
    vx = u[0] - u[2] * py + shape.p_dot[0]
    vy = u[1] + u[2] * px + shape.p_dot[1]
    norm = np.sqrt(vx * vx + vy * vy + eps * eps)
    wq = shape.weights
    gx, gy = vx / norm, vy / norm
    phi = wq @ norm
    res = np.array([wq @ gx, wq @ gy, wq @ (px * gy - py * gx)])
    if not jacobian:
        return phi, res, None
    # A = (|v|^2_eps I - v v^T) / |v|^3_eps ; J = sum w C^T A C with C = [[1, 0, -py], [0, 1, px]].
    inv3 = wq / norm**3
    axx = (vy * vy + eps * eps) * inv3
    ayy = (vx * vx + eps * eps) * inv3
    axy = -vx * vy * inv3
    # Columns of A C: first (axx, axy), second (axy, ayy), third (-axx py + axy px, -axy py + ayy px).
    c3x = -axx * py + axy * px
    c3y = -axy * py + ayy * px
    j = np.empty((3, 3))
    j[0, 0], j[0, 1], j[1, 1] = axx.sum(), axy.sum(), ayy.sum()
    j[0, 2], j[1, 2] = c3x.sum(), c3y.sum()
    j[2, 2] = (-py * c3x + px * c3y).sum()
    j[1, 0], j[2, 0], j[2, 1] = j[0, 1], j[0, 2], j[1, 2]
    return phi, res, j


def _scaled(res: np.ndarray, length: float) -> np.ndarray:
    """Residual made dimensionless: forces / (mu w L), torque / (mu w L^2)."""
    return res / np.array([length, length, length * length])


def solve_rigid_velocity(
    shape: Shape, eps: float, u0: np.ndarray | None = None, *, tol: float = 1e-10, max_iter: int = 60,
) -> tuple[np.ndarray, np.ndarray, int]:
    """Solve force and torque balance for the body-frame rigid velocity ``u = (V_x, V_y, Omega)`` (m/s, m/s, rad/s).

    Damped Newton on the convex potential ``Phi(u) = int |v|_eps ds`` (Armijo backtracking).  Returns ``u``, the
    dimensionless residual ``(F_x, F_y) / (mu w L), M_z / (mu w L^2)`` at ``u`` and the number of Newton iterations.
    """
    length = shape.s[-1]
    u = np.zeros(3) if u0 is None else np.array(u0, dtype=float)
    phi, res, jac = _balance(u, shape, eps)
    for it in range(1, max_iter + 1):
        if np.max(np.abs(_scaled(res, length))) < tol:
            return u, _scaled(res, length), it - 1
        step = -np.linalg.solve(jac, res)
        slope = res @ step  # < 0: J is positive definite
        a = 1.0
        while True:
            u_try = u + a * step
            phi_try, res_try, jac_try = _balance(u_try, shape, eps)
            # Armijo, with an allowance for round-off in Phi so that the last (tiny) Newton steps are taken in full.
            if phi_try <= phi + 1e-4 * a * slope + 1e-13 * phi or a < 1e-8:
                break
            a *= 0.5
        u, phi, res, jac = u_try, phi_try, res_try, jac_try
    scaled = _scaled(res, length)
    if np.max(np.abs(scaled)) > 1e3 * tol:
        raise RuntimeError(f"force/torque balance did not converge: residual {scaled}")
    return u, scaled, max_iter


def integrate_pose(u_hist: np.ndarray, period: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World pose ``x, y, phi`` (each ``n_t + 1``, from 0 at t = 0) of the body frame over one period, from its
    body-frame velocities ``u_hist`` ``(n_t, 3)`` at ``n_t`` equally spaced instants (trapezoidal rule; ``u`` is
    periodic, so ``u(P) = u(0)``)."""
    dt = period / len(u_hist)
    uc = np.vstack([u_hist, u_hist[:1]])
    phi = np.concatenate([[0.0], np.cumsum(0.5 * dt * (uc[1:, 2] + uc[:-1, 2]))])
    vx_w = np.cos(phi) * uc[:, 0] - np.sin(phi) * uc[:, 1]
    vy_w = np.sin(phi) * uc[:, 0] + np.cos(phi) * uc[:, 1]
    x = np.concatenate([[0.0], np.cumsum(0.5 * dt * (vx_w[1:] + vx_w[:-1]))])
    y = np.concatenate([[0.0], np.cumsum(0.5 * dt * (vy_w[1:] + vy_w[:-1]))])
    return x, y, phi


def period_motion(u_hist: np.ndarray, period: float, c: float) -> tuple[dict, tuple[np.ndarray, ...]]:
    """Mean motion over one period from the body-frame velocities ``u_hist`` (:func:`integrate_pose`) and the wave
    speed ``c`` (m/s): ``V``, ``V_lateral`` (m/s, along / across the initial body axis), ``omega`` (rad/s), ``c``,
    ``V_over_c``, ``heading`` (rad, time-mean heading of the body frame), ``V_heading``, ``V_heading_lateral`` (m/s,
    along / across it), ``V_heading_over_c``; and the pose ``(x, y, phi)``."""
    x, y, phi = integrate_pose(u_hist, period)
    v_mean = x[-1] / period
    heading = float(np.mean(0.5 * (phi[1:] + phi[:-1])))
    v_head = (np.cos(heading) * x[-1] + np.sin(heading) * y[-1]) / period
    v_head_lat = (-np.sin(heading) * x[-1] + np.cos(heading) * y[-1]) / period
    motion = {
        "V": v_mean,
        "V_lateral": y[-1] / period,
        "omega": phi[-1] / period,
        "c": c,
        "V_over_c": v_mean / c,
        "heading": heading,
        "V_heading": v_head,
        "V_heading_lateral": v_head_lat,
        "V_heading_over_c": v_head / c,
    }
    return motion, (x, y, phi)


def turn_summary(pose: np.ndarray, period: float, length: float) -> dict:
    """Turning of the steady motion from the world pose ``(X, Y, Phi)`` of the body frame over one period
    (``(n_t + 1) x 3``, from 0; :func:`integrate_pose`).

    Every period repeats the first one rotated by ``Delta Phi = Phi(P)`` and shifted, so the centre of mass (the
    body-frame origin) visits, once per period, points of a circle of radius ``|D| / (2 |sin(Delta Phi / 2)|)``
    (``D = (X, Y)(P)``).  Returns ``turn_rate`` (rad per period, ``Delta Phi``; + = counter-clockwise seen from above),
    ``turn_radius`` (m; that circle's radius, inf when ``Delta Phi = 0``), ``path_speed`` (m/s; the mean speed of the
    centre of mass along that circle, ``turn_radius |Delta Phi| / P``, = ``|D| / P`` without turning; so
    ``turn_radius = path_speed / |omega|``), ``displacement`` (m, ``D``) and ``drift_per_cycle_over_L``
    (``|D| / L``)."""
    dphi = float(pose[-1, 2])
    disp = np.array(pose[-1, :2], dtype=float)
    chord = float(np.hypot(*disp))
    half_sin = abs(math.sin(0.5 * dphi))
    if dphi == 0.0:
        radius, arc = math.inf, chord
    elif half_sin > 0.0:
        radius = chord / (2.0 * half_sin)
        arc = radius * abs(dphi)
    else:  # a whole number of full turns per period: the once-per-period points coincide unless D != 0
        radius = 0.0 if chord == 0.0 else math.inf
        arc = 0.0 if chord == 0.0 else math.inf
    return {
        "turn_rate": dphi,
        "turn_radius": radius,
        "path_speed": arc / period,
        "displacement": disp,
        "drift_per_cycle_over_L": chord / length,
    }


def slither_reference(
    *,
    amplitude: float | None = None,
    n_waves: float = 2.0,
    poisson: float = -0.3,
    length: float = 2.0,
    height: float = 0.05,
    width: float = 0.05,
    alpha: float = 1.0,
    period: float = 4.0,
    direction: int = 1,
    opposed: bool = False,
    disabled=None,
    load: str = "uniform",
    foot_sink: float = 0.003,
    pattern=None,
    edge_tie: str = "sign",
    n_s: int = 401,
    n_t: int = 200,
    eps_rel: float = 1e-4,
    flat_contact: str = "centre",
) -> dict:
    """Quasi-static motion of the paper's beam on a floor under the travelling wave (see the module docstring).

    Parameters: ``amplitude`` T_max (peak face strain), ``n_waves`` n, ``poisson`` nu in (-1, 0.5) (only its sign
    matters for ``load="uniform"``), ``length`` L, ``height`` h, ``width`` d (m), ``alpha`` second-face ratio in [0, 1]
    (alpha < 1: differential excitation, the beam turns), ``period`` P (s), ``direction`` of the wave (+1 tail ->
    head), ``opposed`` (True: the head half carries the tail half's field turned by 180 degrees about the middle,
    spinning), ``disabled`` damaged ranges ``(s0, s1)`` (fractions of L; passive and straight), ``load``
    (``"uniform"`` or ``"winkler"``, with ``foot_sink`` the foot springs' static sink, m), ``pattern`` (any strain
    pattern with ``__call__`` and ``rate``, instead of the travelling wave built from ``amplitude, n_waves, alpha,
    direction, opposed``, which must then be left at their defaults; ``n_waves`` still sets ``c``), ``edge_tie``
    (``"sign"`` or ``"split"``: the contact where ``kappa = 0``, see the module docstring), ``n_s`` nodes
    along s, ``n_t`` instants per period, ``eps_rel`` the friction regularisation in units of L / P,
    ``flat_contact`` the contact for ``poisson == 0``: ``"edges"`` (both lateral bottom edges carry half the weight
    each, a flat face on a flat floor, as the MuJoCo model does) or ``"centre"`` (the centre line).

    Returns a dict with

    * ``V`` (m/s): mean speed of the centre of mass over one period along the initial body axis (+ = toward the head),
    * ``V_lateral`` (m/s): the same along the initial left normal, ``omega`` (rad/s): mean yaw rate,
    * ``c`` (m/s): wave speed ``L / (n P)``, ``V_over_c``,
    * ``heading`` (rad): time-mean heading of the body frame relative to the initial body axis, ``V_heading`` and
      ``V_heading_lateral`` (m/s): mean velocity along and across it (phase independent), ``V_heading_over_c``,
    * ``turn_rate`` (rad per period, ``omega P``, + = counter-clockwise seen from above), ``turn_radius`` (m, inf
      when ``omega = 0``), ``path_speed`` (m/s, ``turn_radius |omega|``), ``displacement`` (m, of the centre of mass
      over one period, world frame), ``drift_per_cycle_over_L`` (its length over L); see :func:`turn_summary`,
    * ``t`` (s, ``n_t``), ``u`` (``n_t x 3``: body-frame ``V_x, V_y, Omega``), ``pose`` (``(n_t + 1) x 3``: world
      ``X, Y, Phi`` of the body frame), ``max_residual`` (dimensionless force/torque residual), ``newton_iterations``
      (total), ``eps`` (m/s), ``max_axial_strain`` (peak ``|eps_axial|`` over the period), ``load_range`` (min, max
      of ``w / w_bar`` over the period).
    """
    _check_poisson(poisson)
    for name, value in (("length", length), ("height", height), ("width", width), ("period", period),
                        ("n_waves", n_waves), ("eps_rel", eps_rel), ("foot_sink", foot_sink)):
        check_positive(name, value)
    if not (isinstance(n_s, (int, np.integer)) and n_s >= 16):
        raise ValueError(f"n_s={n_s!r} must be an integer >= 16")
    if flat_contact not in ("edges", "centre"):
        raise ValueError(f"flat_contact={flat_contact!r} must be 'edges' or 'centre'")
    if not (isinstance(n_t, (int, np.integer)) and n_t >= 8):
        raise ValueError(f"n_t={n_t!r} must be an integer >= 8")
    if load not in LOADS:
        raise ValueError(f"load={load!r} must be one of {LOADS}")
    if edge_tie not in EDGE_TIES:
        raise ValueError(f"edge_tie={edge_tie!r} must be one of {EDGE_TIES}")
    ranges = disabled_ranges(disabled)
    if pattern is None:
        if amplitude is None:
            raise ValueError("amplitude=None: give the peak face strain T_max (or a pattern)")
        wave = TravellingWave(amplitude=amplitude, n_waves=n_waves, plane="yaw", alpha=alpha, direction=direction,
                              opposed=opposed)
    else:
        _check_pattern(pattern, "pattern")
        defaults = {"amplitude": None, "alpha": 1.0, "direction": 1, "opposed": False}
        given = {"amplitude": amplitude, "alpha": alpha, "direction": direction, "opposed": opposed}
        clash = [f"{k}={v!r}" for k, v in given.items() if v != defaults[k]]
        if clash:
            raise ValueError(f"pattern={pattern!r} is given: leave {', '.join(clash)} at the default "
                             "(the pattern sets them)")
        wave = pattern

    eps = eps_rel * length / period
    t_bar = np.arange(n_t) / n_t
    u_hist = np.zeros((n_t, 3))
    u = None
    max_res = 0.0
    iters = 0
    max_axial = 0.0
    load_lo, load_hi = math.inf, -math.inf
    for k, tb in enumerate(t_bar):
        shape = body_shape(wave, tb, poisson=poisson, length=length, height=height, width=width, period=period,
                           n_s=n_s, flat_contact=flat_contact, disabled=ranges, load=load, foot_sink=foot_sink,
                           edge_tie=edge_tie)
        u, res, it = solve_rigid_velocity(shape, eps, u)
        u_hist[k] = u
        max_res = max(max_res, float(np.max(np.abs(res))))
        iters += it
        max_axial = max(max_axial, float(np.max(np.abs(shape.eps_axial))))
        load_lo, load_hi = min(load_lo, float(shape.load.min())), max(load_hi, float(shape.load.max()))

    motion, (x, y, phi) = period_motion(u_hist, period, length / n_waves / period)
    pose = np.column_stack([x, y, phi])
    return {
        **motion,
        **turn_summary(pose, period, length),
        "t": t_bar * period,
        "u": u_hist,
        "pose": pose,
        "max_residual": max_res,
        "newton_iterations": iters,
        "eps": eps,
        "max_axial_strain": max_axial,
        "load_range": (load_lo, load_hi),
    }


def spec_reference(spec, **kwargs) -> dict:
    """:func:`slither_reference` of an environment's mode spec (any object with the :class:`~beamloco.envs.modes.
    ModeSpec` fields it reads: ``pattern`` (a travelling wave), ``poisson``, ``length``, ``height``, ``width``,
    ``period``, ``disabled``, ``feet.foot_sink``); ``kwargs`` are passed on (``load``, ``n_s``, ...).  Duck-typed, so this
    module imports nothing of the environment."""
    p = spec.pattern
    return slither_reference(amplitude=p.amplitude, n_waves=p.n_waves, poisson=spec.poisson, length=spec.length,
                             height=spec.height, width=spec.width, alpha=p.alpha, period=spec.period,
                             direction=p.direction, opposed=p.opposed, disabled=spec.disabled or None,
                             **{"foot_sink": spec.feet.foot_sink, **kwargs})


def eq_speed(*, amplitude: float, n_waves: float, poisson: float, length: float, height: float, period: float) -> float:
    """The paper's steady slithering speed (m/s), Eq (1) for nu < 0 and Eq (2) for nu > 0, 0 for nu = 0.

    Read with the wavelength ``lam = L / n`` in place of L and ``kappa0 = 2 T_max / h`` (square section):

    * nu < 0: ``V = (lam / P) [(kappa0 lam / 4 pi)^2 + kappa0 h / 2]``
    * nu > 0: ``V = -(lam / P) [kappa0 h / 2 - (kappa0 lam / 4 pi)^2]``
    """
    _check_poisson(poisson)
    for name, value in (("length", length), ("height", height), ("period", period), ("n_waves", n_waves)):
        check_positive(name, value)
    if poisson == 0:
        return 0.0
    lam = length / n_waves
    kappa0 = 2.0 * abs(amplitude) / height
    geometric = (kappa0 * lam / (4.0 * np.pi)) ** 2
    poisson_term = kappa0 * height / 2.0
    if poisson < 0:
        return float(lam / period * (geometric + poisson_term))
    return float(-lam / period * (poisson_term - geometric))


# --------------------------------------------------------------------------- a mode spec's reference values
# For the speed-error study's reference column (``BenchMode.formula`` names these): duck-typed over a mode spec.
def eq_speed_for(spec) -> float:
    """The paper's Eq (1)/(2) speed (m/s) of a slithering spec (:func:`eq_speed`)."""
    p = spec.pattern
    return eq_speed(amplitude=p.amplitude, n_waves=p.n_waves, poisson=spec.poisson, length=spec.length,
                    height=spec.height, period=spec.period)


def turn_rate_for(spec) -> float:
    """The quasi-static reference's steady turn rate (rad per cycle) of a spec (:func:`spec_reference`)."""
    return float(spec_reference(spec)["turn_rate"])


def speed_kept_for(spec) -> float:
    """The quasi-static reference's speed kept (damaged / intact, along the heading) of a damaged spec."""
    damaged = float(spec_reference(spec)["V_heading"])
    return damaged / float(spec_reference(dataclasses.replace(spec, disabled=()))["V_heading"])
