r"""Independent, MuJoCo-free quasi-static models of the square-wave gaits of the paper (Zhao et al., Sec 3.2.4,
Fig 9): squirming (Fig 9c-d), creeping (Fig 9f-h) and turning over (Fig 9a-b), in numpy only.

It shares nothing with the MuJoCo environment but the actuation conventions: the pattern is
:class:`beamloco.actuation.SquareWave` and the face strains are turned into curvature / axial strain by
:func:`beamloco.actuation.surface_to_curvature`.  All quantities are SI (m, s, rad, N, Pa) unless stated;
displacements are also given per body length ``L``.  Signs: ``+`` = toward the head of the straight beam at the start
of the cycle = with the wave.

Common kinematics
-----------------
Material (rest) arc length ``s`` runs from the tail (0) to the head (``L``); mass, weight ``q = rho g h d`` (N/m) and
friction are uniform per material length.  In each period ``P`` a region of material length ``delta = region L``
enters at the tail and leaves at the head; with ``tau = t / P - floor(t / P)`` its front is at material
``s_f = (1 + region) tau L`` and its back at ``s_f - delta`` (both clipped to ``[0, L]``), i.e. it travels at
``v = (1 + region) L / P`` in material coordinates (:meth:`SquareWave.speed`).  ``profile="uniform"`` has value 1 on
the whole region; ``profile="extend-middle"`` has ``-1`` on the front quarter ``[s_f - delta/4, s_f)``, ``+1`` on
the middle half and ``-1`` on the back quarter (:meth:`SquareWave.profile_at`; :func:`square_pieces` gives these
intervals exactly, so integrals over the field are exact and do not depend on a grid).  Face strains ``T H`` give,
through :func:`surface_to_curvature`,

* ``surfaces="same"``: axial strain ``eps = T H``, no curvature (squirm);
* ``surfaces="opposite"``: curvature ``kappa_pitch = 2 T H / h`` (1/m, positive = top convex).  In the vertical
  plane (``x`` along the beam, ``z`` up) the tangent angle ``theta`` (from ``+x``, counter-clockwise) therefore obeys
  ``d theta / ds = -kappa_pitch``: a positive region is an arch.

Shapes are integrated exactly (:func:`square_shape`): on every interval where the field is constant the centre line
is a circular arc (or a straight stretched line), whose chord is ``(1 + eps) l sinc(dtheta / 2)`` in the direction of
the mean angle; the interval ends are the union of the sample nodes and the field's breakpoints.

Models
------
* :func:`squirm_closed_form`, :func:`squirm_quasi_static` (1D Coulomb, material-point tracking),
  :func:`beam_on_rigid_ground`, :func:`squirm_load_share`, :func:`squirm_share_threshold`;
* :func:`creep_bump`, :func:`creep_quasi_static` (rug-ruck kinematics);
* :func:`planar_quasi_static`, :func:`turnover_quasi_static` (rigid shape-changing body resting on its convex hull,
  rolling / tipping without slip).

Each function's docstring has its derivation.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from beamloco.actuation import SquareWave, surface_to_curvature

LENGTH = 1.0
"""Beam length L (m)."""
HEIGHT = 0.05
"""Section height h (m)."""
WIDTH = 0.05
"""Section width d (m)."""
DENSITY = 1100.0
"""Mass density rho (kg/m^3)."""
GRAVITY = 9.81
"""g (m/s^2)."""
FRICTION = 0.4
"""Coulomb friction mu on the ground (cancels in every displacement: quasi-static, uniform mu)."""


def weight_per_length(height: float = HEIGHT, width: float = WIDTH, density: float = DENSITY,
                      gravity: float = GRAVITY) -> float:
    """``q = rho g h d`` (N/m): 26.98 N/m for the defaults."""
    return density * gravity * height * width


# ------------------------------------------------------------------------------------------------ field and shape
def square_pieces(pattern: SquareWave, t_bar: float) -> list[tuple[float, float, float]]:
    """The square wave's field at ``t_bar`` as intervals ``(lo, hi, value)`` of ``s_bar`` (clipped to [0, 1], empty
    ones dropped): ``value`` is ``H`` (+1 / -1) of :meth:`SquareWave.profile_at` on ``[lo, hi)``."""
    tau = float(t_bar) - math.floor(float(t_bar))
    front, d = pattern.speed * tau, pattern.region
    if pattern.profile == "uniform":
        raw = [(front - d, front, 1.0)]
    else:
        raw = [(front - d / 4, front, -1.0), (front - 3 * d / 4, front - d / 4, 1.0), (front - d, front - 3 * d / 4, -1.0)]
    if pattern.direction == -1:
        raw = [(1.0 - hi, 1.0 - lo, v) for lo, hi, v in raw]
    out = []
    for lo, hi, v in raw:
        lo, hi = max(lo, 0.0), min(hi, 1.0)
        if hi > lo:
            out.append((lo, hi, v))
    return out


def field_integral(pieces, s_bar: np.ndarray, absolute: bool = False) -> np.ndarray:
    """``F(s_bar) = int_0^s_bar H ds'`` (exact, in units of L); ``absolute=True``: ``int |H|`` (the region's measure)."""
    s_bar = np.asarray(s_bar, dtype=float)
    out = np.zeros_like(s_bar)
    for lo, hi, v in pieces:
        out += (abs(v) if absolute else v) * np.clip(s_bar - lo, 0.0, hi - lo)
    return out


def unit_response(pattern: SquareWave, height: float = HEIGHT, width: float = WIDTH) -> tuple[float, float]:
    """``(kappa_pitch, eps_axial)`` per unit profile value ``H = 1`` from :func:`surface_to_curvature` (1/m, -)."""
    unit = SquareWave(amplitude=pattern.amplitude, region=pattern.region, surfaces=pattern.surfaces, plane=pattern.plane)
    # a point inside a uniform region: t_bar such that s_bar = 0.5 is the region's middle
    t_mid = (0.5 + unit.region / 2) / unit.speed
    strains = unit(np.array([0.5]), t_mid)
    kp, ky, eps = surface_to_curvature(strains, height, width)
    if pattern.plane != "pitch" and pattern.surfaces == "opposite":
        raise ValueError("the planar (x-z) models need plane='pitch' for bending patterns")
    return float(kp[0]), float(eps[0])


def square_shape(pattern: SquareWave, t_bar: float, s_bar: np.ndarray, *, length: float = LENGTH,
                 height: float = HEIGHT, width: float = WIDTH) -> tuple[np.ndarray, np.ndarray]:
    """Exact centre line at the material points ``s_bar`` (sorted, from 0): positions ``r`` (n, 2) in the tail frame
    (``r(0) = 0``, tail tangent along ``+x``, ``z`` up; m) and tangent angles ``theta`` (n,) (rad).

    On each interval of constant field the centre line turns at ``d theta / ds = -kappa_pitch`` per material length
    and stretches by ``1 + eps``; its chord is ``(1 + eps) l sinc(dtheta / 2)`` at the mean angle (exact arcs)."""
    s_bar = np.asarray(s_bar, dtype=float)
    if s_bar[0] != 0.0 or np.any(np.diff(s_bar) <= 0):
        raise ValueError("s_bar must start at 0 (the tail) and increase")
    kappa_unit, eps_unit = unit_response(pattern, height, width)
    pieces = square_pieces(pattern, t_bar)
    bounds = [s_bar]
    for lo, hi, _ in pieces:
        bounds.append(np.array([lo, hi]))
    grid = np.unique(np.concatenate(bounds))
    grid = grid[(grid >= s_bar[0]) & (grid <= s_bar[-1])]
    mid = 0.5 * (grid[:-1] + grid[1:])
    h_mid = np.zeros_like(mid)
    for lo, hi, v in pieces:
        h_mid += v * ((mid >= lo) & (mid < hi))
    ell = np.diff(grid) * length
    dtheta = -kappa_unit * h_mid * ell
    theta = np.concatenate([[0.0], np.cumsum(dtheta)])
    chord = (1.0 + eps_unit * h_mid) * ell * np.sinc(dtheta / (2 * np.pi))
    ang = theta[:-1] + dtheta / 2
    r = np.zeros((grid.size, 2))
    r[1:, 0] = np.cumsum(chord * np.cos(ang))
    r[1:, 1] = np.cumsum(chord * np.sin(ang))
    idx = np.searchsorted(grid, s_bar)
    return r[idx], theta[idx]


# ------------------------------------------------------------------------------------------------ planar contact
def _wrap(a: float) -> float:
    """Angle wrapped to [-pi, pi)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def convex_hull_ccw(p: np.ndarray, tol: float = 1e-12) -> list[int]:
    """Indices of the strict convex hull of the points ``p`` (n, 2), counter-clockwise (Andrew's monotone chain;
    points within ``tol`` (m^2, cross product) of an edge are dropped)."""
    order = np.lexsort((p[:, 1], p[:, 0]))
    pts = [tuple(p[i]) for i in range(len(p))]

    def cross(o, a, b):
        return (pts[a][0] - pts[o][0]) * (pts[b][1] - pts[o][1]) - (pts[a][1] - pts[o][1]) * (pts[b][0] - pts[o][0])

    lower: list[int] = []
    for i in order:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], i) <= tol:
            lower.pop()
        lower.append(int(i))
    upper: list[int] = []
    for i in order[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], i) <= tol:
            upper.pop()
        upper.append(int(i))
    return lower[:-1] + upper[:-1]


def self_crossing(r: np.ndarray) -> bool:
    """True if two non-adjacent segments of the polyline ``r`` (n, 2) cross (proper intersection, beyond round-off:
    orientations within ``1e-12 * size^2`` of zero count as collinear)."""
    a, b = r[:-1], r[1:]
    n = len(a)
    i, j = np.triu_indices(n, k=2)

    def orient(p, q, s):
        return (q[:, 0] - p[:, 0]) * (s[:, 1] - p[:, 1]) - (q[:, 1] - p[:, 1]) * (s[:, 0] - p[:, 0])

    tol = 1e-12 * float(np.max(np.ptp(r, axis=0))) ** 2

    def opposite(u, w):
        return ((u < -tol) & (w > tol)) | ((u > tol) & (w < -tol))

    d1 = orient(a[i], b[i], a[j])
    d2 = orient(a[i], b[i], b[j])
    d3 = orient(a[j], b[j], a[i])
    d4 = orient(a[j], b[j], b[i])
    return bool(np.any(opposite(d1, d2) & opposite(d3, d4)))


def _rot(psi: float) -> np.ndarray:
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[c, -s], [s, c]])


def planar_quasi_static(pattern: SquareWave, *, n_cycles: int = 4, n_segments: int = 120,
                        steps_per_cycle: int = 800, length: float = LENGTH, height: float = HEIGHT,
                        width: float = WIDTH, crossing_every: int = 8, contact_tol: float = 1e-9,
                        frames_every: int = 0) -> dict:
    r"""Quasi-static motion of an inextensible shape-changing body on flat rigid ground, in the vertical plane.

    The shape is prescribed (:func:`square_shape`, ``n_segments + 1`` material nodes, tail frame); the world pose is
    ``P = R(psi) r + p`` with ``psi`` the world angle of the tail tangent (continuous, not wrapped: its change is the
    body's rotation; positive = counter-clockwise seen with ``+x`` right and ``+z`` up, i.e. the head end going up).
    Gravity acts along ``-z`` on the centre of mass ``c`` (uniform mass per material length).  At every step:

    1. *Orientation.*  The previous contact nodes are fitted (2D Procrustes) by the new shape: reference angle
       ``psi_ref``.  The hull vertex that is lowest at ``psi_ref`` touches; the body turns about it toward the side
       of the centre of mass until the neighbouring hull vertex touches (rest on a hull edge, ``psi_e = -pi/2 -
       arg(n_e)`` for the edge's outward normal ``n_e``).  If the centre of mass is not over that edge the body
       *tips*: it turns about the edge's end on the side of the centre of mass onto the next hull edge, and again,
       until the centre of mass is over the supporting edge (the quasi-static limit of tipping: no inertia, no
       bounce).
    2. *Position.*  Supporting points do not slip.  Nodes in contact before and after the step: the one nearest (in
       ``x``) to the centre of mass keeps its ``x`` (for two contacts it is the one with the larger normal load,
       lever rule; other contacts whose distance to it changed slide, which is recorded as ``slip``).  With no
       common contact node (several tips in one step) the pivots of step 1 keep their places in turn, starting from
       the Procrustes placement.  Rolling on a curved part is pivoting about successive nodes (exact in the limit).

    Self-contact is ignored (the shape may fold over itself; ``crossed`` reports a self-crossing centre line, checked
    every ``crossing_every`` steps).  Returns a dict with ``t_bar`` (n_t,), ``com`` (n_t, 2) (m), ``psi`` (n_t,),
    ``tips`` (n_t,) (tipping rotations per step), ``slip`` (n_t,) (largest horizontal slide of a contact node in the
    step, m), ``n_contacts``, ``min_z`` (lowest node, m: >= -contact_tol), ``crossed`` (bool), ``cycle_com``,
    ``cycle_psi`` (values at the cycle ends), ``nodes`` (world nodes at the cycle ends, (n_cycles + 1, n + 1, 2)).
    """
    s_bar = np.linspace(0.0, 1.0, n_segments + 1)
    ds = length / n_segments
    n_t = n_cycles * steps_per_cycle
    t_grid = np.arange(n_t + 1) / steps_per_cycle
    r, _ = square_shape(pattern, 0.0, s_bar, length=length, height=height, width=width)
    psi = 0.0
    world = (_rot(psi) @ r.T).T
    world[:, 1] -= world[:, 1].min()
    contacts = np.flatnonzero(world[:, 1] < contact_tol)
    com_hist = np.zeros((n_t + 1, 2))
    psi_hist = np.zeros(n_t + 1)
    tips_hist = np.zeros(n_t + 1, dtype=int)
    slip_hist = np.zeros(n_t + 1)
    ncont_hist = np.zeros(n_t + 1, dtype=int)
    anchor_hist = np.full(n_t + 1, -1)
    share_hist = np.full(n_t + 1, np.nan)
    min_z = 0.0
    crossed = False
    cycle_nodes = [world.copy()]
    frames = [world.copy()] if frames_every else []

    def com_of(q):
        return 0.5 * (q[:-1] + q[1:]).sum(axis=0) * ds / length

    com_hist[0] = com_of(world)
    for k in range(1, n_t + 1):
        r, _ = square_shape(pattern, t_grid[k], s_bar, length=length, height=height, width=width)
        c = com_of(r)
        hull = convex_hull_ccw(r, tol=1e-14 * length**2)
        m = len(hull)
        edge_vec = r[np.roll(hull, -1)] - r[hull]
        psi_e = -0.5 * math.pi - np.arctan2(-edge_vec[:, 0], edge_vec[:, 1])  # outward normal (d_y, -d_x)
        # 1. reference orientation from the previous contacts (Procrustes)
        old = world[contacts]
        new = r[contacts]
        if len(contacts) >= 2 and np.ptp(old[:, 0]) > 1e-12:
            a0, b0 = new - new.mean(axis=0), old - old.mean(axis=0)
            psi_ref = math.atan2(np.sum(a0[:, 0] * b0[:, 1] - a0[:, 1] * b0[:, 0]), np.sum(a0 * b0))
            psi_ref = psi + _wrap(psi_ref - psi)
            offset = old.mean(axis=0) - (_rot(psi_ref) @ new.mean(axis=0))
        else:
            psi_ref = psi
            offset = old.mean(axis=0) - (_rot(psi_ref) @ new.mean(axis=0))
        z_ref = (_rot(psi_ref) @ r[hull].T)[1]
        pos = int(np.argmin(z_ref))
        pivot = hull[pos]
        pivot_x = float((_rot(psi_ref) @ r[pivot] + offset)[0])
        dx_c = float((_rot(psi_ref) @ (c - r[pivot]))[0])
        e = pos if dx_c >= 0 else (pos - 1) % m
        cur = psi + _wrap(psi_e[e] - psi)

        def place(angle, node, x_node):
            q = (_rot(angle) @ (r - r[node]).T).T
            q[:, 0] += x_node
            return q

        q = place(cur, pivot, pivot_x)
        tips = 0
        pivots = [pivot]
        for _ in range(m + 1):
            a_i, b_i = hull[e], hull[(e + 1) % m]
            xc = float((_rot(cur) @ (c - r[pivot]))[0]) + pivot_x
            if xc < q[a_i, 0] - 1e-12:
                pivot, pivot_x = a_i, float(q[a_i, 0])
                e = (e - 1) % m
            elif xc > q[b_i, 0] + 1e-12:
                pivot, pivot_x = b_i, float(q[b_i, 0])
                e = (e + 1) % m
            else:
                break
            cur = cur + _wrap(psi_e[e] - cur)
            q = place(cur, pivot, pivot_x)
            tips += 1
            pivots.append(pivot)
        else:
            raise RuntimeError(f"tipping did not settle at t_bar = {t_grid[k]:.4f}")
        q[:, 1] -= q[:, 1].min()  # round-off: the supporting edge at z = 0
        new_contacts = np.flatnonzero(q[:, 1] < contact_tol)
        common = np.intersect1d(contacts, new_contacts)
        xc = float(com_of(q)[0])
        if common.size:
            anchor = int(common[np.argmin(np.abs(q[common, 0] - xc))])
            anchor_hist[k] = anchor
            xs = q[new_contacts, 0]
            if np.ptp(xs) > 1e-9:  # lever-rule load on the anchor's side of the contact span
                lo, hi = xs.min(), xs.max()
                near_hi = abs(q[anchor, 0] - hi) < abs(q[anchor, 0] - lo)
                share_hist[k] = (xc - lo) / (hi - lo) if near_hi else (hi - xc) / (hi - lo)
            q[:, 0] += world[anchor, 0] - q[anchor, 0]
            slip_hist[k] = float(np.max(np.abs(q[common, 0] - world[common, 0])))
        else:
            slip_hist[k] = np.nan
        min_z = min(min_z, float(q[:, 1].min()))
        world, contacts, psi = q, new_contacts, cur
        com_hist[k] = com_of(world)
        psi_hist[k] = psi
        tips_hist[k] = tips
        ncont_hist[k] = len(contacts)
        if crossing_every and (k % crossing_every == 0) and not crossed:
            crossed = self_crossing(r)
        if k % steps_per_cycle == 0:
            cycle_nodes.append(world.copy())
        if frames_every and k % frames_every == 0:
            frames.append(world.copy())
    idx = np.arange(0, n_t + 1, steps_per_cycle)
    return {
        "t_bar": t_grid, "com": com_hist, "psi": psi_hist, "tips": tips_hist, "slip": slip_hist,
        "n_contacts": ncont_hist, "anchor": anchor_hist, "anchor_share": share_hist, "min_z": min_z, "crossed": crossed, "cycle_com": com_hist[idx],
        "cycle_psi": psi_hist[idx], "nodes": np.array(cycle_nodes), "steps_per_cycle": steps_per_cycle,
        "frames": np.array(frames),
    }


# ------------------------------------------------------------------------------------------------ 1D Coulomb
def weighted_median(values: np.ndarray, weights: np.ndarray) -> float:
    """Lower weighted median: the smallest ``values[k]`` with at least half of the total weight at or below it.
    It minimises ``sum_i weights_i |values_i - m|`` (the 1D Coulomb dissipation); ties (exactly half the weight on
    each side) are resolved toward the lower value."""
    order = np.argsort(values, kind="stable")
    cum = np.cumsum(weights[order])
    k = int(np.searchsorted(cum, 0.5 * cum[-1] * (1 - 1e-12)))
    return float(values[order][min(k, len(order) - 1)])


def coulomb_translation(dx: np.ndarray, loads: np.ndarray) -> float:
    r"""Rigid translation ``c`` of a 1D body on Coulomb ground whose points are displaced by the shape change ``dx``
    (m) under normal loads ``loads`` (N, >= 0): quasi-statically the net friction vanishes,
    ``sum_i mu N_i sgn(dx_i + c) = 0`` with the stuck points' forces anywhere in ``[-mu N_i, mu N_i]``, which is the
    optimality condition of ``min_c sum_i N_i |dx_i + c|``: ``c = -median_N(dx)``.  The group carrying more than half
    of the load sticks (``dx_i + c = 0`` there) and the rest slides; ``mu`` cancels."""
    return -weighted_median(np.asarray(dx, float), np.asarray(loads, float))


def _region_measure(pattern: SquareWave, t_bar: float) -> float:
    """Length of the region on the beam at ``t_bar``, in units of L."""
    return float(sum(hi - lo for lo, hi, _ in square_pieces(pattern, t_bar)))


def region_share_pressure(ell: float, load_share: float, region: float) -> float:
    """Load share of a region of length ``ell`` (units of L) in the *pressure* model: the pressure ratio
    ``r = p_region / p_outside`` is that of the whole region, ``r = w (1 - delta) / ((1 - w) delta)`` for the share
    ``w`` of the whole region ``delta``, so that ``share(ell) = r ell / (r ell + 1 - ell)`` (``w = 1``: 1 for any
    ``ell > 0``; ``w = 0``: 0)."""
    if ell <= 0.0:
        return 0.0
    if ell >= 1.0:
        return 1.0
    if load_share >= 1.0:
        return 1.0
    if load_share <= 0.0:
        return 0.0
    if region >= 1.0:
        return load_share
    ratio = load_share * (1.0 - region) / ((1.0 - load_share) * region)
    return ratio * ell / (ratio * ell + 1.0 - ell)


def squirm_closed_form(amplitude: float = 0.24, region: float = 1.0 / 3.0, load_share: float = 1.0,
                       share_model: str = "pressure") -> dict:
    r"""Displacement per cycle / L of the squirming beam (``surfaces="same"``: a travelling region of pure axial
    strain ``T``), quasi-static 1D Coulomb model, in closed form.

    Kinematics (units of L, ``v = 1 + delta`` per period).  The region occupies material ``[a, b)`` with
    ``b = min(1, v tau)``, ``a = max(0, v tau - delta)``, ``ell = b - a``; it is stretched by ``1 + T``, the parts
    behind (``[0, a)``) and ahead (``[b, 1]``) are unstrained and rigid, and material inside the region is rigid too
    (its strain is constant while it is inside).  With ``x_0`` the tail's position,
    ``x(s) = x_0 + s`` behind, ``x_0 + a + (1 + T)(s - a)`` inside, ``x_0 + s + T ell`` ahead, so

    * behind: ``x_0'``;  ahead: ``x_0' + T ell'``;  inside: ``x_0' - T a'``.

    While the region is wholly on the beam (``a' = b' = v``, ``ell' = 0``) the parts behind and ahead move together
    and the region's material moves at ``v_out - T v`` (``v`` material speed of the region).  Entering (``a = 0``,
    ``ell' = v``) the region contains the tail and the head part moves at ``v_region + T v``; leaving (``b = 1``,
    ``a' = v``) the tail part moves at ``v_region + T v``.  In every phase the outside moves at ``v_region + T v``.

    Friction.  Quasi-statically the net friction is zero (:func:`coulomb_translation`): the part with the larger
    capacity ``mu N`` sticks, the other slides.  Tail velocity: phase 1 (entering, ``tau < delta / v``): 0 if the
    region sticks, ``-T v`` if the outside sticks; phases 2, 3 (tail outside): ``+T v`` if the region sticks, 0 if
    the outside sticks.  Integrating:

    * **region always sticks** (share > 1/2 in every phase): ``D / L = T (1 - delta) + T delta = T``, with the
      wave (each point moves ``T s`` before the region reaches it and ``T (L - s)`` after it has passed);
    * **outside always sticks** (share < 1/2): ``D / L = -T delta``, against the wave (each point moves back by
      ``T delta`` while the region passes over it).

    ``share_model="constant"``: the region's share is ``load_share`` whenever it is on the beam, so one of the two
    cases above holds all cycle (``load_share > 1/2``: ``T``, else ``-T delta``).  ``share_model="pressure"``
    (default): the pressure ratio is fixed (:func:`region_share_pressure`), so a partial region carries less and the
    region sticks only while ``ell > ell* = (1 - w) delta / ((1 - w) delta + w (1 - delta))`` (``w > 1/2``): the
    outside sticks while ``ell < ell*`` on entering (tail moves ``-T ell*``) and leaving (0), hence

    .. math::  D / L = T (1 - 2 \ell^*) \ (w > 1/2), \qquad D / L = -T \delta \ (w \le 1/2),

    from ``T`` (``w = 1``) down to ``T (1 - 2 delta)`` at ``w -> 1/2+`` (``+T / 3`` for delta = 1/3), then a jump to
    ``-T delta``.  An exact tie (share = 1/2) is taken as the outside sticking.

    Returns ``displacement`` (D / L per cycle), ``region_sticks`` (= T), ``outside_sticks`` (= -T delta),
    ``ell_star`` (units of L; ``delta`` if the region never sticks), ``share_model``.
    """
    if share_model not in ("pressure", "constant"):
        raise ValueError(f"share_model={share_model!r} must be 'pressure' or 'constant'")
    if not 0.0 <= load_share <= 1.0:
        raise ValueError(f"load_share={load_share!r} must be in [0, 1]")
    t, d, w = float(amplitude), float(region), float(load_share)
    if w <= 0.5:
        ell_star = d
    elif share_model == "constant" or w >= 1.0:
        ell_star = 0.0
    else:
        ell_star = (1 - w) * d / ((1 - w) * d + w * (1 - d))
    disp = t * (1 - 2 * ell_star) if w > 0.5 else -t * d
    return {"displacement": disp, "region_sticks": t, "outside_sticks": -t * d, "ell_star": ell_star,
            "share_model": share_model}


def squirm_tail_closed_form(t_bar: np.ndarray, amplitude: float = 0.24, region: float = 1.0 / 3.0,
                            load_share: float = 1.0, share_model: str = "pressure") -> np.ndarray:
    """Closed-form tail displacement / L at times ``t_bar`` (periods, from rest at 0; may exceed 1): phase by phase
    as in :func:`squirm_closed_form` (entering: ``-T min(v tau, ell*)``; wholly on: ``+T v`` while the region
    sticks; leaving: ``+T v`` while ``ell > ell*``)."""
    cf = squirm_closed_form(amplitude, region, load_share, share_model)
    t, d, es = float(amplitude), float(region), cf["ell_star"]
    v = 1.0 + d
    t_bar = np.asarray(t_bar, dtype=float)
    n = np.floor(t_bar)
    tau = t_bar - n
    x_in = v * tau
    sticks = load_share > 0.5
    # phase 1: ell = v tau, outside sticks while ell <= ell*
    p1 = -t * np.minimum(np.minimum(x_in, d), es)
    # phase 2: from v tau = d to 1, +T v if the region sticks
    p2 = t * np.clip(x_in - d, 0.0, 1.0 - d) if sticks else 0.0 * x_in
    # phase 3: ell = v (1 - tau) from d down to 0; +T v while ell > ell*
    ell3 = np.clip(1.0 + d - x_in, 0.0, d)
    p3 = t * np.clip(d - np.maximum(ell3, es), 0.0, None) * (x_in > 1.0) if sticks else 0.0 * x_in
    return n * cf["displacement"] + p1 + p2 + p3


def _node_weights_from_segments(seg: np.ndarray, ds: float) -> np.ndarray:
    """Per-node weights (trapezoid) from per-segment densities ``seg`` (n,) -> (n + 1,)."""
    w = np.zeros(seg.size + 1)
    w[:-1] += 0.5 * seg * ds
    w[1:] += 0.5 * seg * ds
    return w


def squirm_quasi_static(amplitude: float = 0.24, region: float = 1.0 / 3.0, load_share: float = 1.0,
                        share_model: str = "pressure", *, n_cycles: int = 1, n_segments: int = 600,
                        steps_per_cycle: int = 1200, loads: Callable[[float, np.ndarray], np.ndarray] | None = None,
                        length: float = LENGTH) -> dict:
    r"""Squirming by tracking material points: an independent check of :func:`squirm_closed_form`.

    Nodes ``s_i`` (``n_segments + 1``); the shape at ``t`` is ``x_i = s_i + T F(s_i)`` (``F`` = exact integral of
    the region's indicator, :func:`field_integral`) up to a rigid translation; each step displaces the nodes by the
    shape change ``dx_i`` plus the translation ``c`` of :func:`coulomb_translation` (weighted median over the nodes'
    normal loads at mid-step).  Loads: per segment, pressure ``p_region`` on its part inside the region and
    ``p_out`` outside, with the region's share from ``share_model`` (``"pressure"``:
    :func:`region_share_pressure`; ``"constant"``: ``load_share`` whenever the region is on the beam); or a callable
    ``loads(t_bar, s_bar) -> node loads`` (e.g. from :func:`beam_on_rigid_ground`).  Nothing here uses the phase
    analysis of the closed form.

    Returns ``displacement`` (mean node displacement per cycle / L), ``spread`` (max - min over the nodes after the
    last cycle / L: 0 when every point has moved alike), ``t_bar``, ``tail`` (tail displacement / L at each step),
    ``nodes`` (final node displacements / L).
    """
    pat = SquareWave(amplitude=amplitude, region=region, surfaces="same")
    _, eps_unit = unit_response(pat)
    s_bar = np.linspace(0.0, 1.0, n_segments + 1)
    ds = 1.0 / n_segments
    n_t = n_cycles * steps_per_cycle
    t_grid = np.arange(n_t + 1) / steps_per_cycle

    def shape(tb):
        return s_bar + eps_unit * field_integral(square_pieces(pat, tb), s_bar)

    def node_loads(tb):
        if loads is not None:
            return np.asarray(loads(tb, s_bar), dtype=float)
        pieces = square_pieces(pat, tb)
        inside = np.diff(field_integral(pieces, s_bar, absolute=True)) / ds  # fraction of each segment inside
        ell = _region_measure(pat, tb)
        if ell <= 0.0:
            return _node_weights_from_segments(np.ones(n_segments), ds)
        share = region_share_pressure(ell, load_share, region) if share_model == "pressure" else load_share
        p_in = share / ell
        p_out = (1.0 - share) / (1.0 - ell) if ell < 1.0 else 0.0
        return _node_weights_from_segments(p_out + (p_in - p_out) * inside, ds)

    x = shape(0.0).copy()
    x0 = x.copy()
    tail = np.zeros(n_t + 1)
    prev = shape(0.0)
    for k in range(1, n_t + 1):
        cur = shape(t_grid[k])
        dx = cur - prev
        c = coulomb_translation(dx, node_loads(0.5 * (t_grid[k - 1] + t_grid[k])))
        x += dx + c
        prev = cur
        tail[k] = x[0] - x0[0]
    disp = (x - x0) / length
    return {"displacement": float(disp.mean()) / n_cycles, "spread": float(np.ptp(disp)), "t_bar": t_grid,
            "tail": tail / length, "nodes": disp}


# ------------------------------------------------------------------------------------------------ load share
def beam_on_rigid_ground(gap: np.ndarray, *, bending_stiffness: float, weight: float, length: float = LENGTH,
                         max_iter: int | None = None, active: np.ndarray | None = None) -> dict:
    r"""Heavy linear (Euler-Bernoulli) beam on rigid frictionless ground with a prescribed obstacle: unilateral
    contact by a quadratic program.

    Nodes ``x_i = i L / n`` (``n + 1 = len(gap)``), deflection ``w_i`` of the centre line (m, up), constraint
    ``w_i >= gap_i`` (the bottom face of the beam at node ``i`` must stay above the ground: ``gap_i`` is how far the
    bottom face sits below the centre line *in excess* of the unstrained ``h / 2``, e.g. ``-nu T h / 2`` over a
    region of axial strain ``T``).  Minimise the potential

    .. math::  \Pi(w) = \frac{EI}{2} \sum_{i=1}^{n-1} \left(\frac{w_{i-1} - 2 w_i + w_{i+1}}{\Delta x^2}\right)^2
               \Delta x + \sum_i q\, m_i\, w_i, \qquad w \ge g,

    (``m_i`` = trapezoid lengths; free ends: no other boundary terms), whose KKT conditions ``K w + f = lambda``,
    ``lambda >= 0``, ``lambda (w - g) = 0`` give the nodal ground reactions ``lambda`` (N); they sum to the weight
    ``q L`` exactly (``K`` annihilates constants).  Solved by a primal-dual active set (semismooth Newton) iteration,
    warm-started from ``active`` (default: all nodes in contact), with a one-change-at-a-time primal active set as
    the fallback should it cycle.  Returns ``w``, ``reactions``, ``active`` (bool,
    in contact), ``iterations``.
    """
    gap = np.asarray(gap, dtype=float)
    n = gap.size - 1
    dx = length / n
    d2 = np.zeros((n - 1, n + 1))
    idx = np.arange(n - 1)
    d2[idx, idx], d2[idx, idx + 1], d2[idx, idx + 2] = 1.0, -2.0, 1.0
    d2 /= dx**2
    k_mat = bending_stiffness * dx * (d2.T @ d2)
    mass = np.full(n + 1, dx)
    mass[[0, -1]] = 0.5 * dx
    f = weight * mass
    scale = 6.0 * bending_stiffness / dx**3

    def solve(act):
        w = gap.copy()
        free = ~act
        if free.any():
            rhs = -f[free] - k_mat[np.ix_(free, act)] @ gap[act]
            w[free] = np.linalg.solve(k_mat[np.ix_(free, free)], rhs)
        lam = k_mat @ w + f
        lam[free] = 0.0
        return w, lam

    act = np.ones(n + 1, dtype=bool) if active is None else np.asarray(active, bool).copy()
    if max_iter is None:
        max_iter = 4 * (n + 1)
    seen = set()
    lam_tol = 1e-9 * weight * dx
    w_tol = 1e-12 * max(float(np.abs(gap).max()), 1e-12 * length)
    for it in range(max_iter):
        if act.sum() < 2:
            act[[0, -1]] = True
        w, lam = solve(act)
        new = (lam + scale * (gap - w)) > lam_tol
        if np.array_equal(new, act) and lam.min() >= -lam_tol and (w - gap).min() >= -w_tol:
            return {"w": w, "reactions": lam, "active": act, "iterations": it + 1}
        key = new.tobytes()
        if key in seen:  # cycling: fall back
            break
        seen.add(key)
        act = new
    # fallback: primal active set, one change at a time (finite, monotone)
    for it in range(20 * (n + 1)):
        w, lam = solve(act)
        viol = gap - w
        viol[act] = -np.inf
        j_add = int(np.argmax(viol))
        if viol[j_add] > w_tol:
            act[j_add] = True
            continue
        lam_a = np.where(act, lam, np.inf)
        j_drop = int(np.argmin(lam_a))
        if lam_a[j_drop] < -lam_tol and act.sum() > 2:
            act[j_drop] = False
            continue
        return {"w": w, "reactions": lam, "active": act, "iterations": max_iter + it + 1}
    raise RuntimeError("beam_on_rigid_ground: active set did not converge")


def squirm_gap(s_bar: np.ndarray, t_bar: float, *, amplitude: float = 0.24, region: float = 1.0 / 3.0,
               poisson: float = -0.3, height: float = HEIGHT) -> np.ndarray:
    """Obstacle of :func:`beam_on_rigid_ground` for the squirm at ``t_bar`` (m): the extended region's thickness
    changes by ``-nu T h`` (lateral contraction ``-nu`` times the axial strain ``T``), half of it at the bottom, so its
    bottom face protrudes by ``g = -nu T h / 2`` (``nu < 0``: thickened, ``g > 0``; ``nu > 0``: thinned, ``g < 0``)
    at the nodes inside the region, 0 elsewhere."""
    pat = SquareWave(amplitude=amplitude, region=region, surfaces="same")
    s_bar = np.asarray(s_bar, dtype=float)
    h_node = np.zeros_like(s_bar)
    for lo, hi, v in square_pieces(pat, t_bar):
        h_node += abs(v) * ((s_bar >= lo) & (s_bar < hi))
    return -poisson * amplitude * height / 2.0 * h_node


def squirm_load_share(young: float = 1.0e7, poisson: float = -0.3, amplitude: float = 0.24,
                      region: float = 1.0 / 3.0, t_bar: float = 0.5, *, n_elements: int = 300,
                      length: float = LENGTH, height: float = HEIGHT, width: float = WIDTH,
                      density: float = DENSITY, gravity: float = GRAVITY, active: np.ndarray | None = None) -> dict:
    r"""Share of the weight carried by the squirm's extended region: a heavy elastic beam (``EI``, ``I = h^4 / 12``
    for the square section, ``q = rho g h d``) on rigid ground whose region's bottom face protrudes by
    ``g = -nu T h / 2`` (:func:`squirm_gap`), solved by :func:`beam_on_rigid_ground`; default ``t_bar = 0.5``, the
    region in the middle ``[L/3, 2L/3]``.

    Scaling: in linear beam theory the solution depends only on ``EI |g| / q`` against ``L`` and ``delta`` (``w = |g|
    w~`` removes ``|g|`` from the potential divided by ``q |g|``); its length is the lift-off length beside a step of
    height ``g`` (zero slope on the step, ``w = w' = w'' = 0`` at touchdown): ``l_lift = (72 EI |g| / q)^(1/4)``,
    carried 2/3 by the step's corner and 1/3 by the touchdown point.  Limits: ``l_lift << delta`` (soft): the beam
    conforms and the region carries its length fraction ``delta / L`` (+ O(l_lift / L)); ``l_lift >~ L`` (stiff): a
    thickened region carries everything (the beam rides on the region's corners), a thinned one nothing (the beam
    spans it).  Returns ``share``, ``gap`` (m), ``bending_stiffness`` (N m^2), ``weight`` (q, N/m),
    ``lift_length`` (m), ``contacts`` (number of nodes in contact), ``active`` (for warm starts), ``w`` (m).
    """
    inertia = height**4 / 12.0 if height == width else width * height**3 / 12.0
    ei = young * inertia
    q = weight_per_length(height, width, density, gravity)
    s_bar = np.linspace(0.0, 1.0, n_elements + 1)
    gap = squirm_gap(s_bar, t_bar, amplitude=amplitude, region=region, poisson=poisson, height=height)
    res = beam_on_rigid_ground(gap, bending_stiffness=ei, weight=q, length=length, active=active)
    in_region = squirm_gap(s_bar, t_bar, amplitude=1.0, region=region, poisson=-1.0, height=2.0) > 0
    dz = abs(poisson * amplitude * height / 2.0)
    return {"share": float(res["reactions"][in_region].sum() / (q * length)), "gap": float(gap.max() if poisson < 0
            else gap.min()), "bending_stiffness": ei, "weight": q, "lift_length": (72.0 * ei * dz / q) ** 0.25,
            "contacts": int(res["active"].sum()), "active": res["active"], "w": res["w"]}


def squirm_share_threshold(poisson: float = -0.3, amplitude: float = 0.24, region: float = 1.0 / 3.0,
                           t_bar: float = 0.5, *, share: float = 0.5, young_range: tuple[float, float] = (1e3, 1e10),
                           n_elements: int = 300, rel_tol: float = 1e-3, **beam) -> float:
    """Young's modulus (Pa) above which the thickened (``poisson < 0``) region carries more than ``share`` of the
    weight (bisection in ``log E`` on :func:`squirm_load_share`, which rises monotonically with ``E``).  It scales as
    ``1 / (|nu| T)`` (only ``E I |g| / q`` matters)."""
    if poisson >= 0:
        raise ValueError("only a thickened region (poisson < 0) can carry more than its length fraction")
    lo, hi = math.log(young_range[0]), math.log(young_range[1])
    act = None
    f_lo = squirm_load_share(math.exp(lo), poisson, amplitude, region, t_bar, n_elements=n_elements, **beam)["share"]
    f_hi = squirm_load_share(math.exp(hi), poisson, amplitude, region, t_bar, n_elements=n_elements, **beam)["share"]
    if not f_lo < share < f_hi:
        raise ValueError(f"share {share} not bracketed by E in {young_range}: {f_lo:.3f} .. {f_hi:.3f}")
    while hi - lo > rel_tol:
        mid = 0.5 * (lo + hi)
        r = squirm_load_share(math.exp(mid), poisson, amplitude, region, t_bar, n_elements=n_elements, active=act,
                              **beam)
        act = r["active"]
        if r["share"] > share:
            hi = mid
        else:
            lo = mid
    return math.exp(0.5 * (lo + hi))


def squirm_beam_loads(young: float = 1.0e7, poisson: float = -0.3, amplitude: float = 0.24,
                      region: float = 1.0 / 3.0, **beam) -> Callable[[float, np.ndarray], np.ndarray]:
    """``loads(t_bar, s_bar)`` for :func:`squirm_quasi_static`: the nodal ground reactions (N) of
    :func:`squirm_load_share`'s beam at every instant (warm-started from the previous instant), so that the
    friction capacities follow the region as it enters, travels and leaves."""
    state: dict = {"active": None}
    inertia_h = beam.pop("height", HEIGHT)
    width = beam.pop("width", WIDTH)
    inertia = inertia_h**4 / 12.0 if inertia_h == width else width * inertia_h**3 / 12.0
    q = weight_per_length(inertia_h, width, beam.pop("density", DENSITY), beam.pop("gravity", GRAVITY))
    length = beam.pop("length", LENGTH)
    if beam:
        raise TypeError(f"unexpected arguments {sorted(beam)}")

    def loads(t_bar: float, s_bar: np.ndarray) -> np.ndarray:
        gap = squirm_gap(s_bar, t_bar, amplitude=amplitude, region=region, poisson=poisson, height=inertia_h)
        act = state["active"]
        if act is not None and act.size != s_bar.size:
            act = None
        res = beam_on_rigid_ground(gap, bending_stiffness=young * inertia, weight=q, length=length, active=act)
        state["active"] = res["active"]
        return np.maximum(res["reactions"], 0.0)

    return loads
