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
* Squirm: :func:`squirm_closed_form` / :func:`squirm_tail_closed_form` (1D Coulomb, closed form at every phase),
  :func:`squirm_quasi_static` (material-point tracking, :func:`track_1d`), and the load share from a heavy beam on
  rigid ground: :func:`beam_on_rigid_ground` (unilateral-contact QP), :func:`squirm_load_share`,
  :func:`squirm_share_threshold` (+ ``_estimate``, closed form), :func:`squirm_beam_loads` (loads at every instant);
* Creep: :func:`creep_bump` (exact shape), :func:`creep_quasi_static` (rug-ruck kinematics, material tracking);
* TurnOver: :func:`planar_quasi_static` (rigid shape-changing body on its convex hull: rolling / tipping about
  supports that do not slip), :func:`turnover_quasi_static`.

Each function's docstring has its derivation.  The friction coefficient cancels everywhere (quasi-static, uniform
``mu``).

Results for the defaults (L = 1 m, h = d = 0.05 m, rho = 1100 kg/m^3, q = 26.98 N/m, delta = L / 3)
-----------------------------------------------------------------------------------------------------
* Squirm, T = 0.24: ``D / L = +T = +0.24`` per cycle when the region sticks (with the wave), ``-T delta / L =
  -0.08`` when the outside sticks (against it).  Load share of the region in the middle, |nu| = 0.3 (bottom face
  moved by 1.8 mm), I = h^4 / 12: thickened (nu < 0) 0.755 at E = 1e7 Pa and 0.957 at 1e8 Pa; thinned (nu > 0) 0 at
  both (the beam spans it).  The thickened region carries more than half from E = 1.66e5 Pa (corner model, exact in
  its range; the QP converges to it), so the sign of nu decides.  With the beam's loads at every instant (partial
  regions at the ends carry less: 0.56 for the region [0, L/3]) the squirm moves +0.111 (1e7 Pa) / +0.151 (1e8 Pa)
  for nu = -0.3 and -0.080 (both) for nu = +0.3.
* Creep, T = 0.16: quarter angle ``alpha = T delta / 2h = 0.533 rad``, arcs of radius 0.156 m, bump height 43.4 mm,
  chord 0.3178 m, excess length 15.58 mm: ``D / L = +0.0156`` per cycle (with the wave); no ground contact slides.
* TurnOver, T = 0.24 (central angle 3.2 rad): ``D / L = -1`` per cycle (toward the original tail), rotation
  ``+pi`` per cycle (a half turn, always in the same sense), period two cycles (upright / upside down alternate);
  below a central angle of pi the beam does not turn over.

Sign conventions of the planar model: ``x`` is the initial head direction, ``z`` up, angles counter-clockwise in
that view, i.e. right-handed about ``-y`` (``+pi`` here is ``-pi`` as a right-handed rotation about ``+y``).
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from beamloco.actuation import SquareWave, surface_to_curvature
from beamloco.references._common import convex_hull_ccw, rotation_2d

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
        raw = [(front - d / 4, front, -1.0), (front - 3 * d / 4, front - d / 4, 1.0),
               (front - d, front - 3 * d / 4, -1.0)]
    if pattern.direction == -1:
        raw = [(1.0 - hi, 1.0 - lo, v) for lo, hi, v in raw]
    out = []
    for lo, hi, v in raw:
        lo, hi = max(lo, 0.0), min(hi, 1.0)
        if hi > lo:
            out.append((lo, hi, v))
    return out


def field_integral(pieces, s_bar: np.ndarray, absolute: bool = False) -> np.ndarray:
    """``F(s_bar) = int_0^s_bar H ds'`` (exact, in units of L); ``absolute=True``: ``int |H|`` (the region's
    measure)."""
    s_bar = np.asarray(s_bar, dtype=float)
    out = np.zeros_like(s_bar)
    for lo, hi, v in pieces:
        out += (abs(v) if absolute else v) * np.clip(s_bar - lo, 0.0, hi - lo)
    return out


def unit_response(pattern: SquareWave, height: float = HEIGHT, width: float = WIDTH) -> tuple[float, float]:
    """``(kappa_pitch, eps_axial)`` per unit profile value ``H = 1`` from :func:`surface_to_curvature` (1/m, -)."""
    if pattern.plane != "pitch" and pattern.surfaces == "opposite":
        raise ValueError("the vertical-plane models need plane='pitch' for bending patterns")
    unit = SquareWave(amplitude=pattern.amplitude, region=pattern.region, surfaces=pattern.surfaces,
                      plane=pattern.plane)
    t_mid = (0.5 + unit.region / 2) / unit.speed  # s_bar = 0.5 is then the middle of a uniform region
    kappa_pitch, _, eps = surface_to_curvature(unit(np.array([0.5]), t_mid), height, width)
    return float(kappa_pitch[0]), float(eps[0])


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
def bump_rise(pattern: SquareWave, *, length: float = LENGTH, height: float = HEIGHT, width: float = WIDTH,
              n_points: int = 801, n_instants: int = 97) -> float:
    """Highest rise (m) of the centre line over the line of the flat parts, while the region lies wholly inside the
    beam (``t_bar`` in [1/4, 3/4] of a period, where both ends are flat and in line: a bump of zero net turning, as
    Creep's): how high a creeping beam's bump reaches, the geometry a crevice's clearance must clear (add ``h / 2``
    for the top face; the tilted section's corners reach a little higher)."""
    s = np.linspace(0.0, 1.0, n_points)
    rise = 0.0
    for t_bar in np.linspace(0.26, 0.74, n_instants):
        r, _ = square_shape(pattern, float(t_bar), s, length=length, height=height, width=width)
        rise = max(rise, float(r[:, 1].max()))
    return rise


def _wrap(a: float) -> float:
    """Angle wrapped to [-pi, pi)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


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
    step, m; NaN where the step had no common contact), ``n_contacts``, ``anchor`` (the node that kept its place),
    ``anchor_share`` (its lever-rule share of the weight between the outermost contacts), ``min_z`` (lowest node, m:
    >= -contact_tol), ``crossed`` (bool), ``cycle_com``, ``cycle_psi`` (values at the cycle ends), ``nodes`` (world
    nodes at the cycle ends, (n_cycles + 1, n + 1, 2)), ``frames`` (world nodes every ``frames_every`` steps).
    """
    s_bar = np.linspace(0.0, 1.0, n_segments + 1)
    ds = length / n_segments
    n_t = n_cycles * steps_per_cycle
    t_grid = np.arange(n_t + 1) / steps_per_cycle
    r, _ = square_shape(pattern, 0.0, s_bar, length=length, height=height, width=width)
    psi = 0.0
    world = (rotation_2d(psi) @ r.T).T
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
        psi_ref = psi
        if len(contacts) >= 2 and np.ptp(old[:, 0]) > 1e-12:
            a0, b0 = new - new.mean(axis=0), old - old.mean(axis=0)
            fit = math.atan2(np.sum(a0[:, 0] * b0[:, 1] - a0[:, 1] * b0[:, 0]), np.sum(a0 * b0))
            psi_ref = psi + _wrap(fit - psi)
        offset = old.mean(axis=0) - (rotation_2d(psi_ref) @ new.mean(axis=0))
        z_ref = (rotation_2d(psi_ref) @ r[hull].T)[1]
        pos = int(np.argmin(z_ref))
        pivot = hull[pos]
        pivot_x = float((rotation_2d(psi_ref) @ r[pivot] + offset)[0])
        dx_c = float((rotation_2d(psi_ref) @ (c - r[pivot]))[0])
        e = pos if dx_c >= 0 else (pos - 1) % m
        cur = psi + _wrap(psi_e[e] - psi)

        def place(angle, node, x_node):
            q = (rotation_2d(angle) @ (r - r[node]).T).T
            q[:, 0] += x_node
            return q

        q = place(cur, pivot, pivot_x)
        tips = 0
        for _ in range(m + 1):
            a_i, b_i = hull[e], hull[(e + 1) % m]
            xc = float((rotation_2d(cur) @ (c - r[pivot]))[0]) + pivot_x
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
        "n_contacts": ncont_hist, "anchor": anchor_hist, "anchor_share": share_hist, "min_z": min_z,
        "crossed": crossed, "cycle_com": com_hist[idx], "cycle_psi": psi_hist[idx], "nodes": np.array(cycle_nodes),
        "steps_per_cycle": steps_per_cycle, "frames": np.array(frames),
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
    ``-T delta``.  An exact tie (share = 1/2) is taken as the outside sticking.  The same argument holds for any
    share that rises with ``ell`` and exceeds 1/2 once the whole region is on: ``D / L = T (1 - 2 ell*)`` with
    ``ell*`` where the share of a partial region crosses 1/2; the beam-on-rigid-ground loads
    (:func:`squirm_beam_loads`) give +0.111 at E = 1e7 Pa and +0.151 at 1e8 Pa for nu = -0.3, i.e. ``ell* = 0.27 L``
    and ``0.19 L`` (the pressure model with the beam's middle share 0.755 would give ``ell* = 0.14 L``, +0.173).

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


def track_1d(shape: Callable[[float], np.ndarray], loads: Callable[[float], np.ndarray], t_grid: np.ndarray,
             rate_dt: float = 1e-7) -> dict:
    r"""Material-point tracking on 1D Coulomb ground.

    Node ``i`` is at ``x_i(t) = X_i(t) + c(t)``: ``X = shape(t)`` is the prescribed shape (m, any rigid offset) and
    ``c`` the rigid translation.  Each step the nodes' shape velocities ``u_i = (X_i(t) - X_i(t - rate_dt)) /
    rate_dt`` at mid-step (backward difference: a node exactly on a strain boundary belongs to the side that the
    field's half-open intervals ``[lo, hi)`` give it, as the loads do) and the loads ``N_i`` at mid-step give
    ``dc = dt c_dot`` with ``c_dot = -median_N(u)`` (:func:`coulomb_translation`: the group with more than half of the
    load sticks).  Using instantaneous velocities keeps a concentrated load (a support corner at a moving strain
    boundary) on one group.  Returns ``x`` (n_t, n) (m) and ``c`` (n_t,) (m)."""
    x = np.zeros((t_grid.size, shape(t_grid[0]).size))
    c = np.zeros(t_grid.size)
    x[0] = shape(t_grid[0])
    for k in range(1, t_grid.size):
        dt = t_grid[k] - t_grid[k - 1]
        tm = 0.5 * (t_grid[k] + t_grid[k - 1])
        u = (shape(tm) - shape(tm - rate_dt)) / rate_dt
        c[k] = c[k - 1] + dt * coulomb_translation(u, loads(tm))
        x[k] = shape(t_grid[k]) + c[k]
    return {"x": x, "c": c}


def squirm_quasi_static(amplitude: float = 0.24, region: float = 1.0 / 3.0, load_share: float = 1.0,
                        share_model: str = "pressure", *, n_cycles: int = 1, n_segments: int = 600,
                        steps_per_cycle: int = 1200, loads: Callable[[float, np.ndarray], np.ndarray] | None = None,
                        length: float = LENGTH) -> dict:
    r"""Squirming by tracking material points (:func:`track_1d`): an independent check of
    :func:`squirm_closed_form`.

    Nodes ``s_i`` (``n_segments + 1``); the shape is ``X_i = (s_i + T F(s_i)) L`` (``F`` = exact integral of the
    region's indicator, :func:`field_integral`).  Loads: per segment, pressure ``p_region`` on its part inside the
    region and ``p_out`` outside, with the region's share from ``share_model`` (``"pressure"``:
    :func:`region_share_pressure`; ``"constant"``: ``load_share`` whenever the region is on the beam); or a callable
    ``loads(t_bar, s_bar) -> node loads`` (e.g. :func:`squirm_beam_loads`).  Nothing here uses the phase analysis of
    the closed form.

    Returns ``displacement`` (node displacement per cycle / L, the same for every node since the shape returns),
    ``spread`` (max - min of the nodes' displacements / L), ``t_bar``, ``x`` (node positions / L, (n_t, n)),
    ``tail`` (tail displacement / L), ``s_bar``.
    """
    if loads is None:
        squirm_closed_form(amplitude, region, load_share, share_model)  # validates share_model and load_share
    pat = SquareWave(amplitude=amplitude, region=region, surfaces="same")
    _, eps_unit = unit_response(pat)
    s_bar = np.linspace(0.0, 1.0, n_segments + 1)
    ds = 1.0 / n_segments
    t_grid = np.arange(n_cycles * steps_per_cycle + 1) / steps_per_cycle

    def shape(tb):
        return (s_bar + eps_unit * field_integral(square_pieces(pat, tb), s_bar)) * length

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

    tr = track_1d(shape, node_loads, t_grid)
    x = tr["x"] / length
    disp = x[-1] - x[0]
    return {"displacement": float(disp.mean()) / n_cycles, "spread": float(np.ptp(disp)), "t_bar": t_grid, "x": x,
            "tail": x[:, 0] - x[0, 0], "s_bar": s_bar}


# ------------------------------------------------------------------------------------------------ load share
def _bending_bands(n: int, dx: float, stiffness: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Diagonals ``(k0, k1, k2)`` of the bending stiffness ``K = EI dx D^T D`` (``D`` = second differences over
    ``dx^2`` at the ``n - 1`` interior nodes of ``n + 1``): main, first and second off-diagonal (N/m)."""
    c = np.array([1.0, -2.0, 1.0]) / dx**2
    k0, k1, k2 = np.zeros(n + 1), np.zeros(n), np.zeros(n - 1)
    rows = np.arange(n - 1)
    for a in range(3):
        np.add.at(k0, rows + a, c[a] * c[a])
        for b in range(a + 1, 3):
            if b - a == 1:
                np.add.at(k1, rows + a, c[a] * c[b])
            else:
                np.add.at(k2, rows + a, c[a] * c[b])
    scale = stiffness * dx
    return k0 * scale, k1 * scale, k2 * scale


def _band_matvec(bands, x: np.ndarray) -> np.ndarray:
    """``K x`` for the symmetric pentadiagonal ``K`` given by its diagonals (elementwise: no BLAS threads)."""
    k0, k1, k2 = bands
    y = k0 * x
    y[:-1] += k1 * x[1:]
    y[1:] += k1 * x[:-1]
    y[:-2] += k2 * x[2:]
    y[2:] += k2 * x[:-2]
    return y


def _band_solve(bands, free: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve ``K_II x = rhs`` on the free nodes ``free`` (sorted indices) by a banded Cholesky factorisation
    (``K_II`` keeps bandwidth 2 in the reduced ordering); pure Python loops over the nodes, so it is not slowed
    down by BLAS threads on a busy machine."""
    k0, k1, k2 = bands
    m = free.size
    gaps = np.diff(free)
    a0 = k0[free].tolist()
    a1 = np.where(gaps == 1, k1[free[:-1]], np.where(gaps == 2, k2[np.minimum(free[:-1], k2.size - 1)], 0.0))
    a1 = a1.tolist()
    two = (free[2:] - free[:-2]) == 2
    a2 = np.where(two, k2[np.minimum(free[:-2], k2.size - 1)], 0.0).tolist() if m > 2 else []
    d, e, g = [0.0] * m, [0.0] * m, [0.0] * m
    for p in range(m):
        v = a0[p]
        if p >= 1:
            v -= e[p - 1] ** 2
        if p >= 2:
            v -= g[p - 2] ** 2
        if v <= 0.0:
            raise np.linalg.LinAlgError("bending matrix not positive definite on the free nodes")
        d[p] = math.sqrt(v)
        if p + 1 < m:
            e[p] = (a1[p] - (g[p - 1] * e[p - 1] if p >= 1 else 0.0)) / d[p]
        if p + 2 < m:
            g[p] = a2[p] / d[p]
    b = rhs.tolist()
    y = [0.0] * m
    for p in range(m):
        v = b[p]
        if p >= 1:
            v -= e[p - 1] * y[p - 1]
        if p >= 2:
            v -= g[p - 2] * y[p - 2]
        y[p] = v / d[p]
    x = [0.0] * m
    for p in range(m - 1, -1, -1):
        v = y[p]
        if p + 1 < m:
            v -= e[p] * x[p + 1]
        if p + 2 < m:
            v -= g[p] * x[p + 2]
        x[p] = v / d[p]
    return np.array(x)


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
    ``q L`` exactly (``K`` annihilates constants).  Solved by an active-set iteration: from ``active`` (default: the
    two ends), solve the equality-constrained problem, drop every contact with ``lambda < 0`` and add the deepest
    penetration of every run of penetrating nodes, until neither is left (that is the KKT point; 5-20 iterations
    here); a one-change-at-a-time primal active set is the fallback should it cycle.  The linear solves are banded
    (:func:`_band_solve`).  Returns ``w``, ``reactions``, ``active`` (bool, in contact), ``iterations``.
    """
    gap = np.asarray(gap, dtype=float)
    n = gap.size - 1
    dx = length / n
    bands = _bending_bands(n, dx, bending_stiffness)
    mass = np.full(n + 1, dx)
    mass[[0, -1]] = 0.5 * dx
    f = weight * mass

    def solve(act):
        w = gap.copy()
        free = np.flatnonzero(~act)
        if free.size:
            rhs = -f[free] - _band_matvec(bands, np.where(act, gap, 0.0))[free]
            w[free] = _band_solve(bands, free, rhs)
        lam = _band_matvec(bands, w) + f
        lam[~act] = 0.0
        return w, lam

    if active is None:
        act = np.zeros(n + 1, dtype=bool)
        act[[0, -1]] = True
    else:
        act = np.asarray(active, bool).copy()
    if max_iter is None:
        max_iter = 4 * (n + 1)
    seen = set()
    lam_tol = 1e-9 * weight * dx
    w_tol = 1e-12 * max(float(np.abs(gap).max()), 1e-12 * length)
    for it in range(max_iter):
        if act.sum() < 2:
            act[[0, -1]] = True
        w, lam = solve(act)
        drop = act & (lam < -lam_tol)
        viol = gap - w
        bad = np.flatnonzero(~act & (viol > w_tol))
        add = np.zeros_like(act)
        if bad.size:  # the deepest penetration of every run of penetrating nodes
            for run in np.split(bad, np.flatnonzero(np.diff(bad) > 1) + 1):
                add[run[np.argmax(viol[run])]] = True
        if not drop.any() and not add.any():
            return {"w": w, "reactions": lam, "active": act, "iterations": it + 1}
        act = (act & ~drop) | add
        key = act.tobytes()
        if key in seen:  # cycling: fall back
            break
        seen.add(key)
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


CORNER_GAIN = (3.0 - math.sqrt(3.0)) / 2.0
"""Weight moved across one corner of a step, per ``q a`` (:func:`squirm_load_share`): 0.634."""


def lift_span(bending_stiffness: float, step: float, weight: float) -> float:
    """Span ``a`` (m) over which a heavy beam lifts off the low side of a step of height ``step`` (m):
    ``a = (24 EI step / ((2 sqrt 3 - 3) q))^(1/4)`` (derivation in :func:`squirm_load_share`)."""
    return (24.0 * bending_stiffness * abs(step) / ((2.0 * math.sqrt(3.0) - 3.0) * weight)) ** 0.25


def squirm_share_threshold_estimate(poisson: float = -0.3, amplitude: float = 0.24, region: float = 1.0 / 3.0, *,
                                    length: float = LENGTH, height: float = HEIGHT, width: float = WIDTH,
                                    density: float = DENSITY, gravity: float = GRAVITY) -> float:
    """Closed-form estimate of :func:`squirm_share_threshold` for the region in the middle (Pa): the corner model of
    :func:`squirm_load_share` with ``delta / L + 2 CORNER_GAIN a / L = 1/2``."""
    a = (0.5 - region) * length / (2 * CORNER_GAIN)
    inertia = height**4 / 12.0 if height == width else width * height**3 / 12.0
    q = weight_per_length(height, width, density, gravity)
    step = abs(poisson * amplitude * height / 2.0)
    return (2.0 * math.sqrt(3.0) - 3.0) * q * a**4 / (24.0 * inertia * step)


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
                      region: float = 1.0 / 3.0, t_bar: float = 0.5, *, n_elements: int = 600,
                      length: float = LENGTH, height: float = HEIGHT, width: float = WIDTH,
                      density: float = DENSITY, gravity: float = GRAVITY,
                      active: np.ndarray | None = None) -> dict:
    r"""Share of the weight carried by the squirm's extended region: a heavy elastic beam (``EI``, ``I = h^4 / 12``
    for the square section, ``q = rho g h d``) on rigid ground whose region's bottom face protrudes by
    ``g = -nu T h / 2`` (:func:`squirm_gap`), solved by :func:`beam_on_rigid_ground`; default ``t_bar = 0.5``, the
    region in the middle ``[L/3, 2L/3]``; ``n_elements`` beam elements (the share converges as ``1 / n``: 0.7512 /
    0.7535 / 0.7547 / 0.7553 at n = 150 / 300 / 600 / 1200 for E = 1e7 Pa).

    Scaling: in linear beam theory the solution depends only on ``EI |g| / q`` against ``L`` and ``delta`` (``w = |g|
    w~`` removes ``|g|`` from the potential divided by ``q |g|``).

    Closed-form estimate (one corner of a long step, both sides long).  Beside a step of height ``g`` the beam lifts
    off the low side over a span ``a`` and off the high side over ``b``, touching the corner.  On each span
    ``EI w^(4) = -q`` with ``w = w' = w" = 0`` at its touchdown (rigid ground: no moment there, a concentrated
    reaction allowed); at the corner the deflections match the step and slope and moment are continuous.  With
    ``r = b / a`` this gives ``r^3 + 3 r^2 - 2 = 0``, ``r = sqrt 3 - 1``, the low side's touchdown reaction
    ``(sqrt 3 - 1) q a / 2`` and

    .. math::  a = \left(\frac{24}{2\sqrt3 - 3}\,\frac{EI\,|g|}{q}\right)^{1/4} \approx 2.68
               \left(\frac{EI\,|g|}{q}\right)^{1/4},

    so each corner moves ``(3 - sqrt 3) / 2 q a = 0.634 q a`` of the low side's weight onto the high side (the
    high side's lifted part stays on it).  A thickened region in the middle has two corners:
    ``share ~ delta / L + 1.268 a / L``; a thinned one ``share ~ delta / L - 1.268 a / L`` (clipped to [0, 1]),
    valid while ``a`` is shorter than the sides and ``b < delta / 2`` (about E < 1.5e6 Pa for the defaults;
    ``a = 0.366 m`` at 1e7 Pa, beyond it the beam only touches at the corners and its ends, as the QP shows).  The
    estimate's ``E`` at share 1/2 (thickened): ``a = (L/2 - delta) / 1.268``, ``E = (2 sqrt 3 - 3) q a^4 /
    (24 I |g|)`` = 1.66e5 Pa for the defaults (QP: 1.96 / 1.80 / 1.73 / 1.69e5 Pa at n = 150 / 300 / 600 / 1200,
    extrapolated 1.66e5: the corner model is exact where it applies).  ``lift_length`` also reports the classical
    ``(72 EI |g| / q)^(1/4)`` (zero slope on the high side), which overestimates ``a`` by 9 %.  Limits: soft
    (``a << delta``) the region carries its length fraction ``delta / L``; stiff (``a >~ L``) a thickened region
    carries everything (the beam rides on its corners), a thinned one nothing (the beam spans it).

    Returns ``share``, ``share_estimate``, ``gap`` (m), ``bending_stiffness`` (N m^2), ``weight`` (q, N/m),
    ``lift_span`` (``a``, m), ``lift_length`` (the 72 formula, m), ``contacts`` (nodes in contact), ``active``,
    ``w`` (m).
    """
    inertia = height**4 / 12.0 if height == width else width * height**3 / 12.0
    ei = young * inertia
    q = weight_per_length(height, width, density, gravity)
    s_bar = np.linspace(0.0, 1.0, n_elements + 1)
    gap = squirm_gap(s_bar, t_bar, amplitude=amplitude, region=region, poisson=poisson, height=height)
    res = beam_on_rigid_ground(gap, bending_stiffness=ei, weight=q, length=length, active=active)
    in_region = squirm_gap(s_bar, t_bar, amplitude=1.0, region=region, poisson=-1.0, height=2.0) > 0
    dz = abs(poisson * amplitude * height / 2.0)
    span = lift_span(ei, dz, q)
    ell = _region_measure(SquareWave(amplitude=amplitude, region=region, surfaces="same"), t_bar)
    corners = 2.0 * CORNER_GAIN * span / length if 0.0 < ell < 1.0 else 0.0
    estimate = float(np.clip(ell + (corners if poisson < 0 else -corners), 0.0, 1.0))
    return {"share": float(res["reactions"][in_region].sum() / (q * length)), "share_estimate": estimate,
            "gap": float(gap.max() if poisson < 0 else gap.min()), "bending_stiffness": ei, "weight": q,
            "lift_span": span, "lift_length": (72.0 * ei * dz / q) ** 0.25, "contacts": int(res["active"].sum()),
            "active": res["active"], "w": res["w"]}


def squirm_share_threshold(poisson: float = -0.3, amplitude: float = 0.24, region: float = 1.0 / 3.0,
                           t_bar: float = 0.5, *, share: float = 0.5, young_range: tuple[float, float] = (1e3, 1e10),
                           n_elements: int = 600, rel_tol: float = 1e-3, **beam) -> float:
    """Young's modulus (Pa) above which the thickened (``poisson < 0``) region carries more than ``share`` of the
    weight (bisection in ``log E`` on :func:`squirm_load_share`, which rises monotonically with ``E``).  It scales as
    ``1 / (|nu| T)`` (only ``E I |g| / q`` matters)."""
    if poisson >= 0:
        raise ValueError("only a thickened region (poisson < 0) can carry more than its length fraction")
    lo, hi = math.log(young_range[0]), math.log(young_range[1])
    f_lo = squirm_load_share(math.exp(lo), poisson, amplitude, region, t_bar, n_elements=n_elements, **beam)["share"]
    f_hi = squirm_load_share(math.exp(hi), poisson, amplitude, region, t_bar, n_elements=n_elements, **beam)["share"]
    if not f_lo < share < f_hi:
        raise ValueError(f"share {share} not bracketed by E in {young_range}: {f_lo:.3f} .. {f_hi:.3f}")
    while hi - lo > rel_tol:
        mid = 0.5 * (lo + hi)
        r = squirm_load_share(math.exp(mid), poisson, amplitude, region, t_bar, n_elements=n_elements, **beam)
        if r["share"] > share:
            hi = mid
        else:
            lo = mid
    return math.exp(0.5 * (lo + hi))


def squirm_beam_loads(young: float = 1.0e7, poisson: float = -0.3, amplitude: float = 0.24,
                      region: float = 1.0 / 3.0, **beam) -> Callable[[float, np.ndarray], np.ndarray]:
    """``loads(t_bar, s_bar)`` for :func:`squirm_quasi_static`: the nodal ground reactions (N) of
    :func:`squirm_load_share`'s beam at every instant, so that the
    friction capacities follow the region as it enters, travels and leaves."""
    inertia_h = beam.pop("height", HEIGHT)
    width = beam.pop("width", WIDTH)
    inertia = inertia_h**4 / 12.0 if inertia_h == width else width * inertia_h**3 / 12.0
    q = weight_per_length(inertia_h, width, beam.pop("density", DENSITY), beam.pop("gravity", GRAVITY))
    length = beam.pop("length", LENGTH)
    if beam:
        raise TypeError(f"unexpected arguments {sorted(beam)}")

    def loads(t_bar: float, s_bar: np.ndarray) -> np.ndarray:
        gap = squirm_gap(s_bar, t_bar, amplitude=amplitude, region=region, poisson=poisson, height=inertia_h)
        res = beam_on_rigid_ground(gap, bending_stiffness=young * inertia, weight=q, length=length)
        return np.maximum(res["reactions"], 0.0)

    return loads


# ------------------------------------------------------------------------------------------------ creep
def creep_bump(amplitude: float = 0.16, region: float = 1.0 / 3.0, *, length: float = LENGTH,
               height: float = HEIGHT, width: float = WIDTH, n_segments: int = 600) -> dict:
    r"""The creeping bump (``SquareWave(profile="extend-middle")``, surfaces opposite): shape, height, excess length.

    Inside the region (material length ``delta = region L``) the curvature is ``kappa = 2 T / h`` (1/m): ``-kappa``
    (top concave) on the two outer quarters and ``+kappa`` (top convex) on the middle half.  With
    ``d theta / ds = -kappa_pitch`` and ``theta = 0`` on the flat part behind, going from the back to the front of the
    region the tangent angle rises linearly to ``alpha``, falls to ``-alpha`` and returns to 0:

    .. math::  \alpha = \kappa \frac{\delta}{4} = \frac{T \delta}{2 h}, \qquad \Delta\theta_{net} = \alpha - 2 \alpha
               + \alpha = 0,

    so the bump is four circular arcs of radius ``R = h / (2 T)`` and the beam ahead is parallel to the beam behind
    (a ruck).  Integrating ``(cos theta, sin theta)`` exactly (each arc of angle ``alpha`` climbs ``R (1 - cos
    alpha)`` and advances ``R sin alpha``):

    .. math::  H = 2 R (1 - \cos\alpha) = \frac{h}{T} (1 - \cos\alpha), \qquad
               c = 4 R \sin\alpha = \delta\,\frac{\sin\alpha}{\alpha}, \qquad
               e = \delta - c = \delta \left(1 - \frac{\sin\alpha}{\alpha}\right) \approx \frac{\delta \alpha^2}{6},

    height ``H`` of the centre line above the flat parts, chord ``c``, excess length ``e`` (arc minus chord).  The
    outer quarters are concave up, so the bump leaves the ground tangentially at its two ends and nothing of it is
    below the flat parts.  Returns the closed forms (``alpha``, ``radius``, ``height``, ``chord``, ``excess``; m, rad)
    and the same from the exact integration by :func:`square_shape` with the region in the middle of the beam
    (``height_num``, ``chord_num``, ``excess_num``, ``net_angle``, ``min_z``, and ``shape`` (n, 2)).
    """
    pat = SquareWave(amplitude=amplitude, region=region, profile="extend-middle")
    kappa, _ = unit_response(pat, height, width)
    delta = region * length
    alpha = kappa * delta / 4.0
    radius = 1.0 / kappa
    closed = {"alpha": alpha, "radius": radius, "height": 2 * radius * (1 - math.cos(alpha)),
              "chord": 4 * radius * math.sin(alpha), "excess": delta - 4 * radius * math.sin(alpha)}
    t_mid = (0.5 + region / 2) / pat.speed  # the region centred on the beam
    pieces = square_pieces(pat, t_mid)
    marks = np.array(sorted({b for lo, hi, _ in pieces for b in (lo, hi)}))
    s_bar = np.unique(np.concatenate([np.linspace(0.0, 1.0, n_segments + 1), marks,
                                      [0.5 * (marks[1] + marks[2])]]))
    r, theta = square_shape(pat, t_mid, s_bar, length=length, height=height, width=width)
    back, front = np.searchsorted(s_bar, marks[0]), np.searchsorted(s_bar, marks[-1])
    closed.update({
        "height_num": float(r[:, 1].max()), "chord_num": float(r[front, 0] - r[back, 0]),
        "excess_num": float(delta - (r[front, 0] - r[back, 0])), "net_angle": float(theta[-1] - theta[0]),
        "min_z": float(r[:, 1].min()), "shape": r, "s_bar": s_bar,
    })
    return closed


def ground_frame_shape(pattern: SquareWave, t_bar: float, s_bar: np.ndarray, *, length: float = LENGTH,
                       height: float = HEIGHT, width: float = WIDTH) -> np.ndarray:
    """The shape of :func:`square_shape` turned so that the flat (unbent) part at the head -- or, once the region
    has reached the head, the one at the tail -- lies along ``+x`` at ``z = 0`` (m, (n, 2)); ``x`` is measured from
    the nodes' mean position, which moves continuously when the reference part changes."""
    r, theta = square_shape(pattern, t_bar, s_bar, length=length, height=height, width=width)
    pieces = square_pieces(pattern, t_bar)
    head_free = not pieces or max(hi for _, hi, _ in pieces) < 1.0
    ref = len(s_bar) - 1 if head_free else 0
    q = (rotation_2d(-theta[ref]) @ (r - r[ref]).T).T
    mass = np.gradient(np.asarray(s_bar, float))  # origin of x at the centre of the nodes: continuous in time
    q[:, 0] -= np.sum(q[:, 0] * mass) / np.sum(mass)
    return q


def creep_quasi_static(amplitude: float = 0.16, region: float = 1.0 / 3.0, *, n_cycles: int = 1,
                       n_segments: int = 600, steps_per_cycle: int = 1200, length: float = LENGTH,
                       height: float = HEIGHT, width: float = WIDTH, contact_tol: float = 1e-9) -> dict:
    r"""Creeping by tracking material points (:func:`track_1d`, rug-ruck kinematics).

    The shape is taken in the frame of the flat parts (:func:`ground_frame_shape`); the nodes at ``z < contact_tol``
    are on the ground and carry loads proportional to their length on the ground (trapezoid weights of the flat
    segments); the lifted bump carries none.  The part with the larger friction capacity sticks
    (:func:`coulomb_translation`).

    Phases (closed form).  *Wholly on the beam*: the bump has the constant chord ``c``, so the flat parts behind and
    ahead of it are at a fixed distance and move as one rigid group, which sticks (it carries all the load); the
    material streams through the bump at ``v``, and a point that the bump has passed lies ``e`` ahead of where it
    was.  *Forming at the tail* (front at ``v tau < delta``): there is no flat part behind the bump yet; the partial
    bump is a lifted curl (its outer quarter is concave up, so the curl rises from the junction and its tail end is
    above the ground until the bump is complete), the only ground contact is the head part, which sticks, and the
    tail end moves forward by the partial excess ``ell - X(ell)`` (``X`` = horizontal extent of the curl).
    *Dissolving at the head*: the mirror image, the tail part sticks and the head end moves forward by ``e``.  So no
    ground contact ever slides, whatever the capacities, and every point moves forward (with the wave) by exactly

    .. math::  D = e = \delta \left(1 - \frac{\sin\alpha}{\alpha}\right), \qquad \alpha = \frac{T \delta}{2 h},

    per cycle (0.0156 L for the defaults).  In no phase are there two ground groups moving relative to each other,
    so the question which part slides never arises; :func:`planar_quasi_static`, which finds its own contacts, gives
    the same ``e``.  Returns ``displacement`` (per cycle / L, node mean), ``spread`` (max - min
    over the nodes / L), ``excess`` (closed form / L), ``t_bar``, ``x`` (node positions / L), ``max_slide`` (largest
    displacement of a node between two instants at which it is on the ground, / L), ``min_z`` (m; >= 0: nothing
    below the ground), ``s_bar``.
    """
    pat = SquareWave(amplitude=amplitude, region=region, profile="extend-middle")
    s_bar = np.linspace(0.0, 1.0, n_segments + 1)
    ds = length / n_segments
    t_grid = np.arange(n_cycles * steps_per_cycle + 1) / steps_per_cycle
    min_z = [0.0]
    cache: dict = {}

    def frame(tb):
        if tb not in cache:
            if len(cache) > 8:
                cache.clear()
            cache[tb] = ground_frame_shape(pat, tb, s_bar, length=length, height=height, width=width)
        return cache[tb]

    def shape(tb):
        return frame(tb)[:, 0]

    def loads(tb):
        q = frame(tb)
        min_z[0] = min(min_z[0], float(q[:, 1].min()))
        on = q[:, 1] < contact_tol
        seg = (on[:-1] & on[1:]).astype(float)
        return _node_weights_from_segments(seg, ds)

    tr = track_1d(shape, loads, t_grid)
    x = tr["x"] / length
    # slides: a node on the ground at two consecutive instants must not move
    slide = 0.0
    prev_on = frame(t_grid[0])[:, 1] < contact_tol
    for k in range(1, t_grid.size):
        on = frame(t_grid[k])[:, 1] < contact_tol
        both = on & prev_on
        if both.any():
            slide = max(slide, float(np.abs(x[k, both] - x[k - 1, both]).max()))
        prev_on = on
        min_z[0] = min(min_z[0], float(frame(t_grid[k])[:, 1].min()))
    disp = x[-1] - x[0]
    bump = creep_bump(amplitude, region, length=length, height=height, width=width, n_segments=60)
    return {"displacement": float(disp.mean()) / n_cycles, "spread": float(np.ptp(disp)),
            "excess": bump["excess"] / length, "t_bar": t_grid, "x": x, "max_slide": slide, "min_z": min_z[0],
            "s_bar": s_bar}


# ------------------------------------------------------------------------------------------------ turnover
def _cycle_difference(res: dict, lag: int) -> float:
    """Largest difference between cycle ``k`` and cycle ``k + lag`` (all ``k``) of the trajectory relative to the
    cycle's start: centre of mass ``x - x_start``, ``z`` (m) and ``psi - psi_start`` (rad)."""
    spc = res["steps_per_cycle"]
    n_cycles = (len(res["t_bar"]) - 1) // spc
    worst = 0.0
    for k in range(n_cycles - lag):
        a = slice(k * spc, (k + 1) * spc + 1)
        b = slice((k + lag) * spc, (k + lag + 1) * spc + 1)
        dx = (res["com"][a, 0] - res["com"][a.start, 0]) - (res["com"][b, 0] - res["com"][b.start, 0])
        dz = res["com"][a, 1] - res["com"][b, 1]
        dpsi = (res["psi"][a] - res["psi"][a.start]) - (res["psi"][b] - res["psi"][b.start])
        worst = max(worst, float(np.abs(dx).max()), float(np.abs(dz).max()), float(np.abs(dpsi).max()))
    return worst


def turnover_quasi_static(amplitude: float = 0.24, region: float = 1.0 / 3.0, *, n_cycles: int = 4,
                          n_segments: int = 120, steps_per_cycle: int = 800, length: float = LENGTH,
                          height: float = HEIGHT, width: float = WIDTH, periodic_tol: float = 1e-6) -> dict:
    r"""SquareTurnOver (Fig 9a-b): ``SquareWave(amplitude)``, surfaces opposite, by :func:`planar_quasi_static`.

    The region bends to the central angle ``phi = 2 T delta / h`` (3.2 rad at T = 0.24: a little more than a half
    turn, radius ``R = h / (2 T) = 0.104 m``), so the body is straight - arc - straight, a hook while the region
    enters and leaves, a hairpin (arms ``2 R`` apart, converging by ``phi - pi = 0.058 rad``) while it is wholly on.
    The arms' centre lines stay at least 0.19 m apart (about 4 h): self-contact never arises and the centre
    line never crosses itself (``crossed`` is False; it would for ``phi`` well above pi, e.g. 4 rad).

    What the model does (defaults, converged in N and the time step).  Cycle 1 (upright): the tail curls down onto its
    tip; the beam stands on the tail tip and the head end (the tail tip carries more, so the head end slides in);
    when the hairpin has formed it tips over the tail tip onto the tail part, head part on top pointing back; the
    fold then rolls toward ``-x`` laying the tail part down (the stuck tail part never moves: rolling-carpet
    kinematics) and unrolls at the head.  The beam ends straight, upside down and reversed, tail where it started:
    an end-over-end flip about the tail end, ``Delta psi = +pi`` (the head goes up and over backward; counter-
    clockwise with ``+x`` right and ``+z`` up, i.e. ``-pi`` right-handed about ``+y``) and ``Delta x_com = -L``.
    Cycle 2 (upside down, head at ``-x``): the tail now curls up over the beam, the fold rolls toward the head, the
    growing upper arm overhangs the head end and the beam tips over it and straightens, pivoting about the head end:
    again ``+pi`` and ``-L``, back upright.  So the motion is periodic with period two cycles (upright / upside down
    alternate), every cycle moves the beam by ``-L`` (to 1e-7; toward the original tail: against the wave in the
    upright cycles, along the wave direction of the reversed beam in the upside-down ones) and turns it by a half
    turn in the same sense: it tumbles like a wheel of circumference ``2 L``.  That is the end-over-end bound:
    a rigid beam flipped about one end moves its centre by ``L`` per half turn; here the pivot end never slides (it
    is the contact nearest the centre of mass throughout), so the bound is reached exactly.  Where two separate
    supports change their distance the lighter one slides (``slip``: about 0.66 m and 0.55 m of sliding per
    cycle, alternately).

    Threshold: the turnover needs ``phi > pi`` (found to 0.003 rad: T = 0.2352, ``phi = pi - 0.006``, no turnover;
    T = 0.2358, ``phi = pi + 0.002``, turnover as above).  Below it the hairpin stands on its two ends all cycle,
    leaning back, upright, then forward (the tail end sticks until it is upright, then the head end), and lies down
    upright again ``0.79 L`` further back (0.60 L at T = 0.2, 0.17 L at T = 0.1): still against the wave, without
    turning.  The paper's 3.2 rad is only 0.058 rad above the threshold.

    Returns the :func:`planar_quasi_static` dict plus ``displacement`` (per cycle / L, one per cycle),
    ``rotation`` (rad per cycle), ``relative_to_wave`` (per cycle: displacement times the sign of the head's
    direction at the cycle's start; negative = against the wave), ``upright`` (top face up at each cycle's start),
    ``period`` (smallest lag in cycles, 1 or 2, at which the cycles repeat to ``periodic_tol``; 0 if neither),
    ``cycle_difference`` (the lag-1 and lag-2 differences), ``central_angle`` (rad), ``flip_bound`` (L per half
    turn, / L = 1), ``slip_per_cycle`` (m).
    """
    pat = SquareWave(amplitude=amplitude, region=region)
    res = planar_quasi_static(pat, n_cycles=n_cycles, n_segments=n_segments, steps_per_cycle=steps_per_cycle,
                              length=length, height=height, width=width)
    kappa, _ = unit_response(pat, height, width)
    disp = np.diff(res["cycle_com"][:, 0]) / length
    rot = np.diff(res["cycle_psi"])
    head_dir = np.sign(np.cos(res["cycle_psi"][:-1]))
    upright = np.cos(res["cycle_psi"][:-1]) > 0  # tail frame's +z = top face: up when psi ~ 0 mod 2 pi
    diffs = {lag: _cycle_difference(res, lag) for lag in (1, 2) if lag < n_cycles}
    period = next((lag for lag in (1, 2) if lag in diffs and diffs[lag] < periodic_tol), 0)
    slip = np.nan_to_num(res["slip"][1:]).reshape(n_cycles, -1).sum(axis=1)
    res.update({"displacement": disp, "rotation": rot, "relative_to_wave": disp * head_dir, "upright": upright,
                "period": period, "cycle_difference": diffs, "central_angle": kappa * region * length,
                "flip_bound": 1.0, "slip_per_cycle": slip})
    return res


# --------------------------------------------------------------------------- a mode spec's reference values
# For the speed-error study's reference column (``BenchMode.formula`` names these): duck-typed over a mode spec.
def squirm_efficiency_for(spec) -> float:
    """Squirm: quasi-static distance per cycle / L when the thickened (nu < 0) region sticks, T, or when the rest
    sticks (nu > 0), T delta / L: the Poisson sign picks the part that carries the beam."""
    r = squirm_closed_form(spec.pattern.amplitude, spec.pattern.region, share_model="constant")
    return abs(r["region_sticks"] if spec.poisson < 0 else r["outside_sticks"])


def turnover_efficiency_for(spec) -> float:
    """SquareTurnOver: quasi-static distance per cycle / L of the shape-changing body pivoting on its supports, two
    cycles (an upright and an upside-down one)."""
    p = spec.pattern
    r = turnover_quasi_static(p.amplitude, p.region, n_cycles=2, length=spec.length, height=spec.height)
    return float(abs(np.mean(r["displacement"])))


def creep_efficiency_for(spec) -> float:
    """Creep: the bump's excess length (arc - chord) per L, carried once along the beam per cycle while the flat
    parts stick."""
    p = spec.pattern
    return creep_bump(p.amplitude, p.region, length=spec.length, height=spec.height)["excess"] / spec.length
