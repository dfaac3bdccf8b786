r"""An independent, MuJoCo-free numpy reference for the helical modes of Fig 8 (Sec 3.2.3, "Helix rolling"): the
beam rolling on flat ground (HelixRoll, Fig 8a-b), climbing around a vertical pillar (PillarClimb, Fig 8c) and inside a
vertical pipe (PipeClimb, Fig 8c).

It shares nothing with the MuJoCo environment but the conventions; the pattern is restated here
(:func:`helix_face_strains`, :func:`helix_curvatures`; the tests check it against
:func:`~beamloco.actuation.surface_to_curvature`).  SI units throughout (m, s, rad, N, Pa, kg/m^3); speeds are
distances per period ``P`` ("per cycle"), so ``P`` never enters, and also in body lengths per cycle (over ``L``).

Pattern and signs
-----------------
Beam of length ``L`` along body x from the tail (``s = 0``) to the head (``s = L``), ``s_bar = s / L``, square section
``h x d`` (``h = d``), body z = top face, y = left.  ``phi = 2 pi (t_bar - D n s_bar)``, ``t_bar = t / P``,
``D = direction = +-1`` (``+1``: the wave runs tail -> head at ``c = L / (n P)`` material length per time).  The
lateral faces carry the slithering wave (left ``T sin phi``, right ``-T sin phi``), the top face the same a quarter
period later (``T sin(phi - pi/2)``), the bottom its negative, so (``kappa_pitch = (eps_top - eps_bottom) / h``,
``kappa_yaw = (eps_right - eps_left) / d``, the MuJoCo hinge conventions: the next segment is turned about the local
+y axis by ``kappa_pitch ds`` and about the local +z axis by ``kappa_yaw ds``)

.. math:: \kappa_{pitch} = -\frac{2T}{h}\cos\phi, \qquad \kappa_{yaw} = -\frac{2T}{d}\sin\phi, \qquad
          \epsilon_{axial} = 0 .

For ``h = d`` the curvature vector ``omega = (0, kappa_pitch, kappa_yaw)`` (material frame, no twist component: the
joints are bending-only) has the constant magnitude ``kappa = 2 T / h`` and turns about the local x axis at
``d phi / ds = -D k``, ``k = 2 pi n / L``.  (``h != d`` makes the curvature magnitude oscillate: no circular helix; the
functions that need one refuse it.)

1. Geometry (:func:`helix_parameters`, :func:`centre_line`, :func:`compare_compositions`)
-----------------------------------------------------------------------------------------
With ``R' = R omega^`` (frame columns = body axes), the tangent obeys ``t' = kappa_yaw e_y - kappa_pitch e_z`` and
the lateral axes ``e_y' = -kappa_yaw t``, ``e_z' = kappa_pitch t``: the segment frames are a twist-free (Bishop)
frame.  The principal normal makes the angle ``theta = phi + pi/2`` with ``e_y`` (about ``t``), and the torsion of a
curve in a twist-free frame is the rate of that angle, so the centre line is a circular helix with

.. math:: \kappa = \frac{2T}{h}, \qquad \tau = \frac{d\theta}{ds} = -D\,k, \qquad
          R = \frac{\kappa}{\kappa^2 + k^2}, \qquad b = \frac{\tau}{\kappa^2+k^2}, \qquad
          q = \sqrt{R^2 + b^2} = \frac{1}{\sqrt{\kappa^2 + k^2}},

``D = +1`` gives a LEFT-handed helix (negative torsion), ``D = -1`` a right-handed one; ``b`` is the axial advance per
radian (signed like the torsion), ``2 pi |b|`` the pitch, ``2 pi q`` the arc length per turn, ``L / (2 pi q)`` the
number of turns.  At fixed torsion the radius is largest, ``1 / (2k)``, at ``kappa = k``.  The chain of ``N``
segments (joints at ``s_j = j L / N``, ``j = 1 .. N-1``) is integrated exactly: ``composition="exp"`` turns each joint
by the exponential map of ``ds omega`` (a ball joint set to the material curvature), ``composition="hinges"`` by
``R_y(kappa_pitch ds) R_z(kappa_yaw ds)`` (two hinges in series, pitch first, as MuJoCo composes the joints of one
body in their order; ``order="alternate"`` swaps the order at every other joint).

For ``composition="exp"`` the chain is an *exact* discrete helix: the joint rotations are conjugates
``E_j = X_j E_0 X_j^T`` (``X_j`` the rotation about x by the phase advance), so ``R_j X_j`` advances by the constant
rotation ``E_0 X(-D k ds)``: every segment is the screw image of the previous one, and all joints (and all segment
centres) lie exactly on circular helices (whose ``R``, ``b`` approach the continuum ones at ``O((kappa ds)^2)``).  The
phase ``t_bar`` only turns the whole centre line rigidly about the tail tangent (``phi -> phi + 2 pi t_bar``
conjugates every joint by ``X(2 pi t_bar)``) and turns every section about its own axis by ``-2 pi t_bar``
relative to it: the *centre line is a rigid helix at all times, the cross-sections spin about it* at ``-2 pi`` rad per
period (both directions).  In the "wave frame" language the material flows along a steady helix at ``u = -D c``; the
two pictures differ by the screw motion that maps the helix onto itself (a material point at offset ``a`` along the
principal normal moves at ``u (1 - kappa a) t`` in the wave frame, i.e. at ``-u tau (t x o)`` -- a spin -- in the
rigid-centre-line frame, ``o`` its offset from the centre line).

Two hinges in series differ from the exp map at second order per joint: by Baker-Campbell-Hausdorff
``log(R_y(a) R_z(b)) = (ab/2, a, b) + O(3)``, a twist ``ab/2 = (kappa ds)^2 sin(2 phi) / 4`` per joint with zero mean.
But it does not average out in the shape: over the ``~1/(2 k ds)`` joints of half its period it accumulates into a
frame wobble of amplitude ``kappa^2 ds / (8k)``, i.e. a torsion oscillating by ``+-kappa^2 ds / 4`` at twice the wave
number (+-13 % at HelixRoll, N = 40) that *travels with the wave*: the helix is wobbly (its radius about the fitted
axis spans 62-96 mm instead of 77 mm at HelixRoll, N = 40; 46-64 mm instead of 53 mm for PipeClimb), the shape
changes non-rigidly by up to 60 mm per half period and the axis is tilted by 0.18 rad against the exp helix -- first
order in ``ds``.  Mean curvature and torsion still agree to ``O(ds^2)`` (-0.34 % / +0.05 %).  Alternating the hinge
order from joint to joint cancels the twist between neighbours: the wobble falls to 0.3 mm (radius +-0.2 mm, tilt
0.006 rad) at N = 40.  For the MuJoCo chain, alternate the order (or use many more segments).

Measurement (:func:`measure_curvature_torsion`, :func:`frame_curvature_torsion`): from points, four consecutive points
give the helix through them -- axis along the cross product of consecutive second differences (second differences of
a helix are perpendicular to its axis), turning angle from the perpendicular chords, ``R`` from chord and angle,
``b`` from the axial chord -- exact (round-off) for equally spaced samples of any circular helix with less than half a
turn between samples; for other curves the local osculating helix.  The joints of the exp chain are such a discrete
helix, but its torsion is that of the material only to ``O(ds^2)``: -2.7 % at HelixRoll with N = 40 (segment centres:
+1.4 %), so a 2 % test from points needs N >= 80.  From frames, the joint rotation vectors
``w_j = log(R_j^T R_{j+1})`` give ``kappa_pitch = w_y / ds``, ``kappa_yaw = w_z / ds`` (the actuator's variables), the
twist ``w_x / ds`` and the torsion ``(theta_{j+1} - theta_j) / ds`` + mean twist (``theta = atan2(-w_y, w_z)`` the
normal's angle): exact for the exp chain; for two hinges per joint the per-joint curvature is within 0.6 %
(HelixRoll, N = 40) and the mean torsion within 0.05 %, but the per-segment torsion oscillates (compare means over
whole wavelengths).

2. Rolling on flat ground (:func:`helix_roll_no_slip`, :func:`helix_roll_quasi_static`)
----------------------------------------------------------------------------------------
The helix lies with its axis horizontal on the lowest points of its turns.  In the rigid-centre-line frame the only
motion is the spin of the sections; what no-slip leaves free is the roll of the centre line about its axis (with
``V_lat = -Omega (R + a)``, a rolling cylinder).  Principle: the centre line does not roll.  (i) Quasi-statically,
gravity: the material is fixed on the rigid centre line, its centre of mass lies ``rho = R |sinc(pi N_t)|`` off the
axis (``N_t`` turns; 5.2 mm at HelixRoll), and rolling without slip costs no friction work, so the centre of mass stays
below the axis (rolling would lift it).  (ii) From rest in vacuum the angular momentum about the axis (of the centre
line's mass) is zero for the same motion.  Both select the same roll rate, zero, and the quasi-static Coulomb chain
below finds it by itself.  The contact surface (offset ``a`` below the centre line) then moves with the spin at
``2 pi a`` per period along the binormal at the lowest point, ``(chi R a_hat - b y_L) / q`` (``a_hat`` the axis toward
the head, ``y_L = z x a_hat`` its left, ``chi`` the handedness), and no slip carries the beam the other way:

.. math:: \frac{D_{fwd}}{\text{cycle}} = D\,\frac Ln\,\frac{k\,a\,\kappa}{\sqrt{\kappa^2+k^2}}
          = D\, 2\pi a \cos\beta, \qquad
          \frac{D_{lat}}{\text{cycle}} = \frac Ln\,\frac{a\,k^2}{\sqrt{\kappa^2+k^2}} = 2\pi a\sin\beta, \qquad
          \frac{|D_{lat}|}{|D_{fwd}|} = \frac{|b|}{R} = \frac{k}{\kappa} = \frac{\pi n h}{T L},

``tan beta = |b| / R``; ``+`` fwd = toward the head, ``+`` lat = to the left of the head-ward axis, for both
directions (reversal = time reversal + left-right mirror: fwd flips, lat does not).  The total is ``2 pi a`` per cycle,
the section's perimeter: a rod spinning on the ground.  At the paper's HelixRoll numbers ``k / kappa = 0.785``: this
model puts the beam *forward faster than laterally*, contrary to the paper's "lateral faster"; lateral wins only for
``T < pi n h / L`` (0.157 at n = 2).  Small-amplitude limit: ``D_fwd -> D (L/n) a kappa = D (L/n) T`` (a = h/2),
``D_lat -> 2 pi a`` (the straight rod spinning in place rolls sideways); the principle becomes fragile there
(``rho ~ R -> 0``), so the limit is a property of the model, not a robust prediction.

Square sections (the MuJoCo boxes) roll on their corners like square wheels: a lone square advances its perimeter
``4 h`` per revolution (effective ``a = 2 h / pi``), several squares at different phases on one rigid helix up to
``2 pi h / sqrt 2`` (``a = h / sqrt 2``), against ``pi h`` for a round section (:func:`section_offsets`).
:func:`helix_roll_quasi_static` resolves this: the chain's centre line with the section of every segment a prism
(``section_vertices = 4``: the boxes; more: a round section) spinning about its own axis; at each instant the rigid
shape is settled on the ground by exact tipping about its lowest points (the 3-D version of
:func:`beamloco.references.wheel.settle`: rotate about the support vertex or edge nearest to the centre of mass, toward
it, until the next point touches, until the support polygon contains the centre of mass), loads by statics (three
supports) or a Winkler bed (more), and the horizontal step (translation and yaw) by the quasi-static Coulomb balance on
the previous supports (the minimum of the dissipation ``sum N_i |slip_i|``, solved exactly: one support sticks, or all
slip).  As in :mod:`beamloco.references.wheel` the balance is homogeneous in ``mu`` (uniform friction): the motion
does not depend on ``mu``.  The roll selection is
delicate: the 5 mm lever ``rho`` against anything that makes the lowest points of the turns uneven and *travelling*.
The sequential-hinge wobble (cm) is such a thing: it drags the centre line round its axis a full turn per cycle.

3. Pillar and pipe (:func:`climb_no_slip`, :func:`squeeze`, :func:`recommend_radius`, :func:`chain_envelope`)
---------------------------------------------------------------------------------------------------------------
Vertical cylinder, the helix coaxial with it, touching it along its innermost line (pillar, offset ``+a`` toward the
axis) or its outermost line (pipe, ``-a``).  A rigid screw of the centre line (rotation ``Omega`` about the axis,
axial translation ``V``) makes the spinning contact line stick: two conditions, two unknowns, unique:

.. math:: V = -D\,c\,k\,\frac{R}{q}\,a_s, \qquad \Omega = -c\,k\,\frac{|b|}{q}\,\frac{a_s}{r_c}, \qquad
          a_s = +a \text{ (pillar)}, \; -a \text{ (pipe)},

``r_c = R - a_s`` the contact radius; the centre of mass (fixed on the centre line) moves at ``V``: around a pillar
*against* the wave (to climb up, the wave must run down), inside a pipe *with* it -- the paper's two directions --
with the same magnitude ``(L/n) k a kappa / sqrt(kappa^2 + k^2)`` per cycle (``= (L/n) T k / sqrt(...)`` for a =
h/2: the contact fibre's strain ``T`` times the sine of the helix angle).  This is the lead's wave-frame result
``-+ u (kappa h/2)(b/q)`` (identical: ``kappa |b| = k R``).  So in this model the pipe is *not* intrinsically faster;
at the paper's amplitudes it is faster because the pipe uses ``T = 0.24`` against ``0.12`` around the pillar (x1.57 at
n = 3).  A squeezed helix carries its actual curvature ``kappa'`` into the formula (the spin is still ``2 pi`` per
cycle): a pillar opens the helix, which raises ``kappa'`` toward ``k`` (faster); a pipe squeezes it onto the lower
branch (slower).  :func:`climb_chain_kinematics` checks the formula on the discrete chain.

Squeeze (Coulomb budget): the cylinder forces the centre line onto radius ``R' = r_p + a`` (pillar) / ``r_i - a``
(pipe).  Torsion locked (``torsion="locked"``, the long-beam limit of the twist-free chain: a torsion ``tau' != -D k``
misaligns the curvature with the actuated one by an angle growing along ``s``): ``kappa'`` solves
``R' = kappa' / (kappa'^2 + k^2)`` (two branches about ``kappa' = k``; the one nearer the actuated ``kappa_0``;
``R' <= 1 / (2 k)``: no locked helix is wider, ``feasible=False``).  Kirchhoff equilibrium of the uniform helix with a
uniform bending moment ``M = E I (kappa' - kappa_0)`` about the binormal (twisting moment a reaction: no twist DOF),
free ends (no axial force and no axial torque transmitted through end zones that the cylinder can only push
radially) gives a uniform radial line load

.. math:: f_n = \frac{M}{R'^2 - b'^2}\quad(\text{along the principal normal, toward the axis}),

and the same total from the energy, ``|dU/dR'|`` with ``U = (E I L / 2)(kappa' - kappa_0)^2`` (envelope theorem: the
derivative of the constrained minimum is the sum of the radial contact forces; tested to agree).  End zones (about a
quarter turn at each end, where the beam lifts off and pushes with concentrated forces) and gravity's axial load are
neglected.  ``torsion="free"`` lets the uniform helix choose its torsion too, paying the misalignment through the
best alignment ``|sinc((|tau'| - k) L_p / 2)|`` over each stretch of length ``L_p`` (a Ritz estimate, softer than
locked; it relieves the locked model where the free helix sits at the widest radius ``1/(2k)``, as the pipe's does:
``kappa_0 = 9.6`` against ``k = 9.42``).  Friction capacity ``mu N`` against the weight ``m g``, ``m = rho L h d``;
``N`` scales with ``E I``, i.e. with ``E``, so the margin at a given radius is proportional to ``E`` (the interference
needed for a given margin shrinks with ``E``, about as ``1/E`` while the response is linear).  The touching radius
of a discrete chain (:func:`chain_envelope`: inner / outer extent of its swept boxes) differs from ``R -+ a`` by
about a millimetre at N = 40, comparable with the interference: refer a MuJoCo radius to it.

Numbers (L = 2 m, h = d = 0.05 m, rho = 1100, E = 1 MPa, mu = 0.3, m g = 53.96 N; :func:`summary`)
---------------------------------------------------------------------------------------------------
* Helices: HelixRoll (T = 0.2, n = 2): kappa = 8, tau = -2 pi 1/m (D = +1, left-handed), R = 77.31 mm,
  b = 60.72 mm/rad (pitch 381.5 mm), 3.24 turns, inner / outer R -+ h/2 = 52.3 / 102.3 mm (corners 42.0 / 112.7).
  PillarClimb body (T = 0.12, n = 3): kappa = 4.8, tau = -9.42, R = 42.91 mm, b = 84.25 mm/rad (pitch 529.4 mm),
  inner / outer 17.9 / 67.9 mm (corners 7.6 / 78.3); its head (T = 0.24) and PipeClimb (T = 0.24, n = 3):
  kappa = 9.6, R = 53.04 mm (the widest, 1/(2k) = 53.05 mm), b = 52.07 mm/rad (pitch 327.2 mm), 4.28 turns,
  inner / outer 28.0 / 78.0 mm (corners 17.7 / 88.4).  The N = 40 box chain's envelopes: pillar inner 7.1 mm, pipe
  outer 89.65 mm, PillarClimb head inner 16.7 mm.
* HelixRoll, no slip, round section (a = h/2): forward 0.1235 m (0.0618 L), lateral 0.0970 m (0.0485 L) per cycle,
  lateral / forward = 0.785.  Quasi-static Coulomb chain (N = 40, 200 steps per cycle, third cycle): round prisms
  0.1235 / 0.0965 m, boxes 0.1695 / 0.1332 m (x1.37: corner rolling; same ratio 0.785), roll 0, turn -0.006 rad per
  cycle, slip 1.7 / 12 mm per cycle.  Sequential hinges (N = 40): boxes 0.170 / -0.521 m with a full roll per cycle and
  0.33 m of slip; round 0.208 / 0.183 m, 0.32 m of slip; alternating hinges: boxes 0.1691 / 0.1351 m, round
  0.1233 / 0.0965 m (the exp chain's).
* Climb, no slip, unsqueezed, a = h/2: pillar 0.0713 m (0.0356 L) per cycle against the wave, orbiting the pillar at
  -7.8 rad per cycle; pipe 0.1121 m (0.0560 L) with the wave, 1.4 rad per cycle; ratio 1.57.  Corner contact
  (a = h/sqrt 2): 0.1008 / 0.1585 m.
* Squeeze, margin mu N / m g = 2: pillar interference 5.6 mm (locked) / 9.0 mm (free): r_p = 23.5 / 27.0 mm (face)
  or 13.1 / 16.6 mm (corners), the locked helix fitting pillars up to 28.1 / 17.7 mm; the PillarClimb head, a wider
  helix, does not touch.  Locked r_p at E = 0.5 / 1 / 2 / 4 MPa: 25.3 / 23.5 / 21.7 / 20.2 mm.  Pipe: any
  interference reaches margin 2 (5 um locked, 0.34 mm free); for 2-10 mm the margin is 5-7 in both models, but the
  squeeze flattens the helix (kappa' 7.1 at 2 mm, locked), slowing the climb.  At the radii suggested for the N = 40
  boxes: pillar r_p = 15 mm: margin 4.2 (locked) / 1.5 (free), climb 0.130 m per cycle, orbit -12 rad per cycle; pipe
  r_i = 86.5 mm: margin 7.4 / 7.2, climb 0.135 m per cycle; margins x0.5 at E = 0.5 MPa, x2 at 2 MPa.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from beamloco.references._common import check_direction, check_nonnegative, check_positive, convex_hull_ccw

__all__ = [
    "BEAM",
    "HelixParameters",
    "Chain",
    "CurveMeasure",
    "FrameMeasure",
    "helix_face_strains",
    "helix_curvatures",
    "helix_parameters",
    "pattern_helix",
    "section_offsets",
    "centre_line",
    "compare_compositions",
    "measure_curvature_torsion",
    "frame_curvature_torsion",
    "helix_roll_no_slip",
    "helix_roll_quasi_static",
    "climb_no_slip",
    "chain_envelope",
    "climb_chain_kinematics",
    "squeeze",
    "recommend_radius",
    "summary",
]

GRAVITY = 9.81
"""m/s^2."""

BEAM = dict(length=2.0, height=0.05, width=0.05, density=1100.0, young=1.0e6, poisson=-0.3, friction=0.3)
"""The beam of Sec 3.2 (SI: m, kg/m^3, Pa; Poisson ratio and friction coefficient dimensionless)."""

COMPOSITIONS = ("exp", "hinges")


# ------------------------------------------------------------------------------------------------- checks
def _check_square(height: float, width: float) -> None:
    check_positive("height", height)
    check_positive("width", width)
    if abs(height - width) > 1e-12 * max(height, width):
        raise ValueError(f"height={height!r} and width={width!r} must be equal: only a square section turns the "
                         "pattern into a circular helix (constant curvature)")


def _amplitude_profile(s_bar: np.ndarray, amplitude: float, head_amplitude, head_fraction) -> np.ndarray:
    if head_amplitude is None:
        return np.full(np.shape(s_bar), float(amplitude))
    return np.where(np.asarray(s_bar) > 1.0 - head_fraction, float(head_amplitude), float(amplitude))


def _head_fraction(n_waves: float, head_amplitude, head_fraction) -> float | None:
    if head_amplitude is None:
        return None
    check_nonnegative("head_amplitude", head_amplitude)
    frac = 0.5 / n_waves if head_fraction is None else head_fraction
    if not (0.0 < frac < 1.0):
        raise ValueError(f"head_fraction={head_fraction!r} must lie in (0, 1)")
    return float(frac)


# ------------------------------------------------------------------------------------------------- pattern
def helix_face_strains(s_bar, t_bar: float, *, amplitude: float = 0.2, n_waves: float = 2.0, direction: int = 1,
                       head_amplitude: float | None = None, head_fraction: float | None = None) -> np.ndarray:
    """Face strains ``(4, n)`` of the helix pattern in the order (top, bottom, left, right) at ``s_bar`` (fractions
    of L) and ``t_bar`` (periods): left ``T sin phi``, right ``-T sin phi``, top ``T sin(phi - pi/2)``, bottom its
    negative, ``phi = 2 pi (t_bar - direction n s_bar)``.  ``amplitude`` T (dimensionless face strain);
    ``head_amplitude`` replaces it on the last ``head_fraction`` of the length (default: half a wavelength,
    ``1 / (2 n)``), as the PillarClimb head."""
    check_nonnegative("amplitude", amplitude)
    check_positive("n_waves", n_waves)
    direction = check_direction(direction)
    frac = _head_fraction(n_waves, head_amplitude, head_fraction)
    s_bar = np.atleast_1d(np.asarray(s_bar, dtype=float))
    T = _amplitude_profile(s_bar, amplitude, head_amplitude, frac)
    phi = 2 * math.pi * (t_bar - direction * n_waves * s_bar)
    lateral = T * np.sin(phi)
    top = T * np.sin(phi - math.pi / 2)
    return np.stack([top, -top, lateral, -lateral])


def helix_curvatures(s_bar, t_bar: float, *, amplitude: float = 0.2, n_waves: float = 2.0, direction: int = 1,
                     height: float = 0.05, width: float = 0.05, head_amplitude: float | None = None,
                     head_fraction: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """``(kappa_pitch, kappa_yaw)`` (1/m per material length) of the helix pattern: ``(eps_top - eps_bottom) / h =
    -(2T/h) cos phi`` and ``(eps_right - eps_left) / d = -(2T/d) sin phi`` (section ``height`` h, ``width`` d in m;
    other arguments as :func:`helix_face_strains`)."""
    check_positive("height", height)
    check_positive("width", width)
    f = helix_face_strains(s_bar, t_bar, amplitude=amplitude, n_waves=n_waves, direction=direction,
                           head_amplitude=head_amplitude, head_fraction=head_fraction)
    return (f[0] - f[1]) / height, (f[3] - f[2]) / width


# ------------------------------------------------------------------------------------------------- helix
@dataclasses.dataclass(frozen=True)
class HelixParameters:
    """A circular helix of curvature ``curvature`` and torsion ``torsion``."""

    curvature: float
    """kappa (1/m), >= 0."""
    torsion: float
    """tau (1/m), signed: > 0 right-handed."""
    radius: float
    """R = kappa / (kappa^2 + tau^2) (m): radius of the cylinder carrying the centre line."""
    pitch_per_radian: float
    """b = tau / (kappa^2 + tau^2) (m per radian of turn, signed like the torsion)."""
    pitch: float
    """2 pi |b| (m per turn)."""
    arc_per_turn: float
    """2 pi q = 2 pi / sqrt(kappa^2 + tau^2) (m of centre line per turn)."""
    handedness: str
    """"right", "left" or "planar" (tau = 0)."""
    helix_angle: float
    """Angle between the tangent and the axis (rad), atan(R / |b|); pi/2 for a circle."""
    turns: float | None
    """Number of turns over ``length`` (None when no length was given)."""

    @property
    def q(self) -> float:
        """sqrt(R^2 + b^2) = 1 / sqrt(kappa^2 + tau^2) (m per radian of turn, along the centre line)."""
        return math.hypot(self.radius, self.pitch_per_radian)

    def inner_radius(self, offset: float) -> float:
        """R - offset (m): radius of the helix's innermost line at ``offset`` (m) from the centre line."""
        return self.radius - offset

    def outer_radius(self, offset: float) -> float:
        """R + offset (m)."""
        return self.radius + offset


def helix_parameters(kappa: float, k: float, length: float | None = None) -> HelixParameters:
    """Radius, pitch, handedness and turns of the helix of curvature ``kappa`` (1/m, > 0) and signed torsion ``k``
    (1/m; the pattern gives ``-direction 2 pi n / L``) over ``length`` (m, optional)."""
    kappa = check_positive("kappa", kappa)
    if not (isinstance(k, (int, float, np.integer, np.floating)) and math.isfinite(k)):
        raise ValueError(f"k={k!r} must be a finite number (the signed torsion, 1/m)")
    k = float(k)
    s2 = kappa * kappa + k * k
    R, b = kappa / s2, k / s2
    turns = None
    if length is not None:
        turns = check_positive("length", length) * math.sqrt(s2) / (2 * math.pi)
    hand = "right" if k > 0 else "left" if k < 0 else "planar"
    return HelixParameters(curvature=kappa, torsion=k, radius=R, pitch_per_radian=b, pitch=2 * math.pi * abs(b),
                           arc_per_turn=2 * math.pi / math.sqrt(s2), handedness=hand,
                           helix_angle=math.atan2(R, abs(b)), turns=turns)


def pattern_helix(amplitude: float = 0.2, n_waves: float = 2.0, *, direction: int = 1, length: float = 2.0,
                  height: float = 0.05, width: float = 0.05) -> HelixParameters:
    """The continuum helix of the pattern: ``kappa = 2 T / h``, ``tau = -direction 2 pi n / L`` (square section,
    ``height == width``; m)."""
    _check_square(height, width)
    check_positive("amplitude", amplitude)
    check_positive("n_waves", n_waves)
    direction = check_direction(direction)
    length = check_positive("length", length)
    return helix_parameters(2 * amplitude / height, -direction * 2 * math.pi * n_waves / length, length)


def section_offsets(height: float = 0.05, width: float = 0.05) -> dict:
    """Contact offsets ``a`` (m) of the section from the centre line: ``round`` h/2 (a round section of diameter h,
    or a face centre), ``corner`` the half diagonal sqrt(h^2 + d^2)/2 (a square's corner: the clearance that sets the
    contact radius of the spinning boxes), ``tumbling`` 2h/pi (flat ground: the perimeter 4h of a lone square
    tumbling on its corners per revolution, over 2 pi)."""
    _check_square(height, width)
    return dict(round=height / 2, corner=math.hypot(height, width) / 2, tumbling=2 * height / math.pi)


# ------------------------------------------------------------------------------------------------- chain
def _skew(w: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _exp_so3(w: np.ndarray) -> np.ndarray:
    """Rotation matrix of the rotation vector ``w`` (rad), Rodrigues."""
    th = float(np.linalg.norm(w))
    K = _skew(w)
    if th < 1e-9:
        return np.eye(3) + K + 0.5 * K @ K
    return np.eye(3) + math.sin(th) / th * K + (1 - math.cos(th)) / th**2 * (K @ K)


def _log_so3(Rm: np.ndarray) -> np.ndarray:
    """Rotation vector (rad) of the rotation matrix ``Rm`` (angle < pi)."""
    c = max(-1.0, min(1.0, 0.5 * (np.trace(Rm) - 1.0)))
    th = math.acos(c)
    v = 0.5 * np.array([Rm[2, 1] - Rm[1, 2], Rm[0, 2] - Rm[2, 0], Rm[1, 0] - Rm[0, 1]])
    if th < 1e-7:
        return v
    return v * th / math.sin(th)


def _axis_rotation(axis: str, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    if axis == "x":
        return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    if axis == "y":
        return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclasses.dataclass(frozen=True)
class Chain:
    """The centre line of ``N`` rigid segments at one instant, in the frame of the tail segment (tail end at the
    origin, tail segment along +x, its left +y, top +z)."""

    ds: float
    """Segment length L / N (m)."""
    s_joints: np.ndarray
    """(N-1,) material coordinate of the joints (m)."""
    kappa_pitch: np.ndarray
    """(N-1,) prescribed pitch curvature at the joints (1/m)."""
    kappa_yaw: np.ndarray
    """(N-1,) prescribed yaw curvature at the joints (1/m)."""
    rotations: np.ndarray
    """(N, 3, 3) segment frames (columns: the segment's x, y, z axes)."""
    nodes: np.ndarray
    """(N+1, 3) tail end, the N-1 joints, head end (m)."""
    centres: np.ndarray
    """(N, 3) segment centres (m)."""
    composition: str
    """"exp" or "hinges"."""

    @property
    def com(self) -> np.ndarray:
        """Centre of mass (m): the mean of the segment centres (equal segments)."""
        return self.centres.mean(axis=0)


def centre_line(*, length: float = 2.0, n_segments: int = 40, amplitude: float = 0.2, n_waves: float = 2.0,
                t_bar: float = 0.0, direction: int = 1, height: float = 0.05, width: float = 0.05,
                head_amplitude: float | None = None, head_fraction: float | None = None,
                composition: str = "exp", order: tuple[str, str] | str = ("pitch", "yaw")) -> Chain:
    """Integrate the frame chain of the helix pattern (module docstring, section 1).

    ``length`` L (m), ``n_segments`` N (joints at ``j L / N``), pattern as :func:`helix_curvatures` (``height`` h and
    ``width`` d in m), ``composition="exp"`` (exponential map of ``ds (0, kappa_pitch, kappa_yaw)`` per joint) or
    ``"hinges"`` (``R_y(kappa_pitch ds)`` then ``R_z(kappa_yaw ds)``, or the other ``order``, or
    ``order="alternate"``: pitch-yaw at even joints, yaw-pitch at odd ones, which cancels the second-order twist
    between neighbours).  Returns a :class:`Chain`."""
    length = check_positive("length", length)
    if not (isinstance(n_segments, (int, np.integer)) and n_segments >= 2):
        raise ValueError(f"n_segments={n_segments!r} must be an integer >= 2")
    if composition not in COMPOSITIONS:
        raise ValueError(f"composition={composition!r} must be one of {COMPOSITIONS}")
    if order != "alternate" and (not isinstance(order, (tuple, list)) or sorted(order) != ["pitch", "yaw"]):
        raise ValueError(f"order={order!r} must be ('pitch', 'yaw'), ('yaw', 'pitch') or 'alternate'")
    N = int(n_segments)
    ds = length / N
    s_j = np.arange(1, N) * ds
    kp, ky = helix_curvatures(s_j / length, t_bar, amplitude=amplitude, n_waves=n_waves, direction=direction,
                              height=height, width=width, head_amplitude=head_amplitude,
                              head_fraction=head_fraction)
    Rs = np.empty((N, 3, 3))
    Rs[0] = np.eye(3)
    for j in range(N - 1):
        if composition == "exp":
            E = _exp_so3(ds * np.array([0.0, kp[j], ky[j]]))
        else:
            parts = {"pitch": _axis_rotation("y", kp[j] * ds), "yaw": _axis_rotation("z", ky[j] * ds)}
            first, second = (("pitch", "yaw") if j % 2 == 0 else ("yaw", "pitch")) if order == "alternate" else order
            E = parts[first] @ parts[second]
        Rs[j + 1] = Rs[j] @ E
    steps = Rs[:, :, 0] * ds
    nodes = np.vstack([np.zeros(3), np.cumsum(steps, axis=0)])
    centres = nodes[:-1] + 0.5 * steps
    return Chain(ds=ds, s_joints=s_j, kappa_pitch=kp, kappa_yaw=ky, rotations=Rs, nodes=nodes, centres=centres,
                 composition=composition)


def compare_compositions(**pattern) -> dict:
    """Exp chain against the two-hinge chain of the same ``pattern`` (keywords of :func:`centre_line` except
    ``composition``): ``max_deviation`` / ``rms_deviation`` of the nodes (m, both chains from the same tail frame),
    ``max_deviation_rel`` (over L), ``aligned_max_deviation`` (m, after the best rigid alignment: the shape
    difference), ``axis_tilt`` (rad, between the mean helix axes), the hinge chain's joint twist (``twist_max`` rad
    per joint, against the BCH estimate ``twist_bch = (kappa ds)^2 / 4``, and ``twist_mean``), the amplitude of its
    per-segment torsion oscillation (``torsion_oscillation``, 1/m, against ``kappa^2 ds / 4``), and both chains'
    frame measures (``exp`` / ``hinges``: :class:`FrameMeasure`).

    The twist ``(kappa ds)^2 sin(2 phi) / 4`` per joint accumulates over the ``~1 / (2 k ds)`` joints of half its
    period into a frame wobble of amplitude ``kappa^2 ds / (8 k)`` about the tangent, i.e. a torsion oscillating by
    ``+-kappa^2 ds / 4`` at twice the wave number: zero mean (mean torsion and curvature agree to ``O(ds^2)``), but
    first order in ``ds`` for the shape: the hinge helix's axis is tilted by ``O(kappa^2 ds / k)`` against the exp
    helix grown from the same tail frame."""
    if "composition" in pattern:
        raise ValueError("compare_compositions sets composition itself")
    alt = pattern.pop("alternate", False)
    a = centre_line(composition="exp", **pattern)
    b = centre_line(composition="hinges", **({**pattern, "order": "alternate"} if alt else pattern))
    dev = np.linalg.norm(a.nodes - b.nodes, axis=1)
    aligned = np.linalg.norm(_kabsch_residual(b.nodes, a.nodes), axis=1)
    fa, fb = frame_curvature_torsion(a.rotations, a.ds), frame_curvature_torsion(b.rotations, b.ds)
    kmax = float(np.hypot(a.kappa_pitch, a.kappa_yaw).max())
    length = a.ds * a.rotations.shape[0]
    ax_a = measure_curvature_torsion(a.nodes).axis.mean(axis=0)
    ax_b = measure_curvature_torsion(b.nodes).axis.mean(axis=0)
    tilt = math.acos(max(-1.0, min(1.0, float(ax_a @ ax_b) / float(np.linalg.norm(ax_a) * np.linalg.norm(ax_b)))))
    return dict(max_deviation=float(dev.max()), rms_deviation=float(np.sqrt(np.mean(dev**2))),
                max_deviation_rel=float(dev.max()) / length, aligned_max_deviation=float(aligned.max()),
                axis_tilt=tilt, twist_max=float(np.abs(fb.twist).max() * b.ds),
                twist_bch=(kmax * a.ds) ** 2 / 4, twist_mean=float(fb.twist.mean() * b.ds),
                torsion_oscillation=float(np.sqrt(2.0) * np.std(fb.torsion)),
                torsion_oscillation_estimate=kmax**2 * a.ds / 4, exp=fa, hinges=fb)


def _kabsch_residual(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Residual ``B - (rigid image of A)`` after the least-squares rigid alignment of point set ``A`` onto ``B``."""
    a, b = A - A.mean(axis=0), B - B.mean(axis=0)
    U, _, Vt = np.linalg.svd(b.T @ a)
    D = np.diag([1.0, 1.0, float(np.sign(np.linalg.det(U @ Vt)))])
    return b - a @ (U @ D @ Vt).T


# ------------------------------------------------------------------------------------------------- measurement
@dataclasses.dataclass(frozen=True)
class CurveMeasure:
    """Local helix through each 4 consecutive points (arrays of length M - 3)."""

    curvature: np.ndarray
    """kappa (1/m)."""
    torsion: np.ndarray
    """tau (1/m), signed (> 0 right-handed)."""
    radius: np.ndarray
    """R (m)."""
    pitch_per_radian: np.ndarray
    """b (m / rad), signed like tau."""
    axis: np.ndarray
    """(M-3, 3) unit axis, oriented along the chords (toward the last point)."""

    @property
    def mean_curvature(self) -> float:
        return float(self.curvature.mean())

    @property
    def mean_torsion(self) -> float:
        return float(self.torsion.mean())


def measure_curvature_torsion(points) -> CurveMeasure:
    """Curvature and torsion of a curve from its consecutive points ``(M, 3)`` (m; M >= 4), by the helix through
    every 4 consecutive points: exact to round-off for equally spaced samples of a circular helix with less than half
    a turn between samples (the samples of the exp chain's joints or centres are such), otherwise the local helix
    (``O(ds^2)`` for a smooth curve; for the hinge chain, oscillating about the exp values with zero mean).  A
    straight stretch gives curvature 0 and torsion 0."""
    P = np.asarray(points, dtype=float)
    if P.ndim != 2 or P.shape[1] != 3 or P.shape[0] < 4:
        raise ValueError(f"points of shape {P.shape} must be (M >= 4, 3)")
    d = np.diff(P, axis=0)
    scale = float(np.linalg.norm(d, axis=1).max())
    if scale == 0.0:
        raise ValueError("points must not all coincide")
    dd = np.diff(d, axis=0)
    ax = np.cross(dd[:-1], dd[1:])
    na = np.linalg.norm(ax, axis=1)
    straight = na <= 1e-12 * scale**2 * np.maximum(np.linalg.norm(dd[:-1], axis=1), 1e-300) / scale
    straight |= np.linalg.norm(dd[:-1], axis=1) <= 1e-12 * scale
    ax = ax / np.where(na > 0, na, 1.0)[:, None]
    d1, d2 = d[:-2], d[1:-1]
    sgn = np.sign(np.einsum("ij,ij->i", d2, ax))
    sgn[sgn == 0] = 1.0
    ax = ax * sgn[:, None]
    h1 = np.einsum("ij,ij->i", d1, ax)
    h2 = np.einsum("ij,ij->i", d2, ax)
    p1 = d1 - h1[:, None] * ax
    p2 = d2 - h2[:, None] * ax
    n1, n2 = np.linalg.norm(p1, axis=1), np.linalg.norm(p2, axis=1)
    ca = np.einsum("ij,ij->i", p1, p2) / np.maximum(n1 * n2, 1e-300)
    sa = np.einsum("ij,ij->i", np.cross(p1, p2), ax) / np.maximum(n1 * n2, 1e-300)
    alpha = np.arctan2(sa, ca)  # signed turning angle about the axis
    with np.errstate(divide="ignore", invalid="ignore"):
        R = 0.5 * (n1 + n2) / (2 * np.abs(np.sin(alpha / 2)))
        b = 0.5 * (h1 + h2) / np.abs(alpha) * np.sign(alpha)
        s2 = R * R + b * b
        kappa, tau = R / s2, b / s2
    kappa = np.where(straight, 0.0, kappa)
    tau = np.where(straight, 0.0, tau)
    R = np.where(straight, np.inf, R)
    b = np.where(straight, 0.0, b)
    return CurveMeasure(curvature=kappa, torsion=tau, radius=R, pitch_per_radian=b, axis=ax)


@dataclasses.dataclass(frozen=True)
class FrameMeasure:
    """Material curvature and torsion from segment frames (joints: N-1 values, segments between joints: N-2)."""

    kappa_pitch: np.ndarray
    """(N-1,) w_y / ds (1/m): the pitch curvature a hinge chain's actuator sets."""
    kappa_yaw: np.ndarray
    """(N-1,) w_z / ds (1/m)."""
    curvature: np.ndarray
    """(N-1,) |(w_y, w_z)| / ds (1/m)."""
    twist: np.ndarray
    """(N-1,) w_x / ds (1/m); 0 for the exp chain."""
    torsion: np.ndarray
    """(N-2,) rate of the normal's angle about the tangent plus the mean twist of the two joints (1/m)."""

    @property
    def mean_curvature(self) -> float:
        return float(self.curvature.mean())

    @property
    def mean_torsion(self) -> float:
        return float(self.torsion.mean())


def frame_curvature_torsion(rotations, ds: float) -> FrameMeasure:
    """Measure the curvature and torsion of a chain from its segment frames ``rotations`` (N, 3, 3) (columns: the
    segment's x = tangent, y, z axes; any common rotation of all frames is irrelevant) and segment length ``ds`` (m):
    ``w_j = log(R_j^T R_{j+1})`` (the joint rotation vector, the same in both neighbours' frames), curvature
    ``|(w_y, w_z)| / ds``, twist ``w_x / ds``, and on each inner segment the torsion ``wrap(theta_{j+1} - theta_j) / ds
    + (twist_j + twist_{j+1}) / 2`` with ``theta = atan2(-w_y, w_z)`` the angle of the principal normal from the
    segment's y axis.  Exact for the exp chain; the joints must turn by less than pi and a torsion needs a nonzero
    curvature at both joints."""
    Rs = np.asarray(rotations, dtype=float)
    if Rs.ndim != 3 or Rs.shape[1:] != (3, 3) or Rs.shape[0] < 3:
        raise ValueError(f"rotations of shape {Rs.shape} must be (N >= 3, 3, 3)")
    ds = check_positive("ds", ds)
    w = np.array([_log_so3(Rs[j].T @ Rs[j + 1]) for j in range(Rs.shape[0] - 1)])
    kp, ky = w[:, 1] / ds, w[:, 2] / ds
    twist = w[:, 0] / ds
    theta = np.arctan2(-w[:, 1], w[:, 2])
    dth = np.angle(np.exp(1j * np.diff(theta)))
    torsion = dth / ds + 0.5 * (twist[1:] + twist[:-1])
    return FrameMeasure(kappa_pitch=kp, kappa_yaw=ky, curvature=np.hypot(kp, ky), twist=twist, torsion=torsion)


# ------------------------------------------------------------------------------------------ 2. rolling, no slip
@dataclasses.dataclass(frozen=True)
class RollNoSlip:
    """No-slip rolling of the helix on flat ground (module docstring, section 2), per cycle."""

    helix: HelixParameters
    contact_offset: float
    """a (m): distance of the contact surface from the centre line."""
    forward: float
    """Displacement along the helix axis per cycle (m), + = toward the head."""
    lateral: float
    """Displacement across it per cycle (m), + = to the left of the head-ward axis (seen from above)."""
    forward_bl: float
    """forward / L (body lengths per cycle)."""
    lateral_bl: float
    """lateral / L."""
    ratio: float
    """|lateral| / |forward| = k / kappa."""
    total: float
    """2 pi a (m per cycle): the spin of the contact surface."""
    com_offset: float
    """rho (m): distance of the centre of mass from the axis (what keeps the centre line from rolling)."""


def helix_roll_no_slip(amplitude: float = 0.2, n_waves: float = 2.0, *, direction: int = 1, length: float = 2.0,
                       height: float = 0.05, width: float = 0.05, contact_offset: float | None = None) -> RollNoSlip:
    """Closed-form no-slip rolling on flat ground: the centre line does not roll (gravity on the off-axis centre of
    mass; zero angular momentum from rest), the sections spin at 2 pi per cycle, the contact surface at
    ``contact_offset`` a (m; default h/2, a round section) below the centre line sticks.  ``amplitude`` T, ``n_waves``
    n, ``direction``, ``length`` L, ``height`` h = ``width`` d (m)."""
    hx = pattern_helix(amplitude, n_waves, direction=direction, length=length, height=height, width=width)
    a = height / 2 if contact_offset is None else check_positive("contact_offset", contact_offset)
    kappa, k = hx.curvature, abs(hx.torsion)
    root = math.hypot(kappa, k)
    lam = length / n_waves
    fwd = direction * lam * k * a * kappa / root
    lat = lam * a * k * k / root
    x = math.pi * hx.turns
    rho = hx.radius * abs(math.sin(x) / x)
    return RollNoSlip(helix=hx, contact_offset=a, forward=fwd, lateral=lat, forward_bl=fwd / length,
                      lateral_bl=lat / length, ratio=k / kappa, total=2 * math.pi * a, com_offset=rho)


# ------------------------------------------------------------------------------------- 3. pillar and pipe
WHERE = ("pillar", "pipe")


def _check_where(where: str) -> float:
    if where not in WHERE:
        raise ValueError(f"where={where!r} must be 'pillar' (outside a cylinder) or 'pipe' (inside)")
    return 1.0 if where == "pillar" else -1.0


@dataclasses.dataclass(frozen=True)
class ClimbNoSlip:
    """No-slip climb of a helix coaxial with a cylinder, per cycle."""

    where: str
    helix: HelixParameters
    contact_offset: float
    """a (m)."""
    contact_radius: float
    """r_c (m): radius of the contact line, R - a (pillar) or R + a (pipe)."""
    speed: float
    """Axial displacement per cycle (m) of the centre of mass, + = toward the head."""
    speed_bl: float
    """speed / L."""
    spin: float
    """Rotation of the centre line about the cylinder axis per cycle (rad), right-handed about the head-ward axis."""
    toward: str
    """"head" or "tail": "with the wave" when it is the way the wave runs (head for direction +1)."""
    with_wave: bool


def climb_no_slip(where: str = "pillar", *, amplitude: float = 0.12, n_waves: float = 3.0, direction: int = 1,
                  length: float = 2.0, height: float = 0.05, width: float = 0.05,
                  contact_offset: float | None = None, curvature: float | None = None) -> ClimbNoSlip:
    """Closed-form no-slip climb around a pillar (``where="pillar"``, contact on the helix's innermost line) or inside
    a pipe (``"pipe"``, outermost line): ``V = -D c k a_s R / q``, ``Omega = -c k a_s |b| / (q r_c)`` (module
    docstring, section 3).  ``curvature`` (1/m): the actual curvature of a squeezed helix (the torsion stays locked at
    ``-D 2 pi n / L``); default the actuated ``2 T / h``.  ``contact_offset`` a (m), default h/2."""
    sgn = _check_where(where)
    hx0 = pattern_helix(amplitude, n_waves, direction=direction, length=length, height=height, width=width)
    kappa = hx0.curvature if curvature is None else check_positive("curvature", curvature)
    hx = helix_parameters(kappa, hx0.torsion, length)
    a = height / 2 if contact_offset is None else check_positive("contact_offset", contact_offset)
    a_s = sgn * a
    r_c = hx.radius - a_s
    if r_c <= 0:
        raise ValueError(f"contact_offset={a!r} m exceeds the helix radius {hx.radius:.4g} m: the beam would wrap a "
                         "pillar of radius <= 0")
    k = abs(hx.torsion)
    lam = length / n_waves
    speed = -direction * lam * k * a_s * hx.radius / hx.q
    spin = -lam * k * a_s * abs(hx.pitch_per_radian) / (hx.q * r_c)
    toward = "head" if speed > 0 else "tail"
    return ClimbNoSlip(where=where, helix=hx, contact_offset=a, contact_radius=r_c, speed=speed,
                       speed_bl=speed / length, spin=spin, toward=toward,
                       with_wave=(speed > 0) == (direction > 0))


def chain_envelope(*, n_segments: int = 40, section_vertices: int = 4, n_along: int = 9, n_phases: int = 12,
                   composition: str = "exp", order: tuple[str, str] | str = ("pitch", "yaw"),
                   length: float = 2.0, height: float = 0.05, width: float = 0.05, amplitude: float = 0.12,
                   n_waves: float = 3.0, direction: int = 1) -> dict:
    """Inner and outer radius (m) of the swept chain about its helix axis: the radial extent, over a quarter cycle
    of spin (``n_phases`` instants) and over the whole beam, of points along the longitudinal edges of every
    segment's prism (``n_along`` per edge; ``section_vertices = 4``: the MuJoCo boxes, more: a round section).  These
    are the touching radii of a pillar (``inner``) and a pipe (``outer``) for that chain -- they differ from the
    continuum ``R -+ a`` by the chords (``O(kappa ds^2)``) and, for sequential hinges, by the wobble.  Also
    ``centre_radius`` (m, mean distance of the segment centres from the axis) and the continuum ``R``."""
    _check_square(height, width)
    pattern = dict(length=length, n_segments=n_segments, amplitude=amplitude, n_waves=n_waves,
                   direction=direction, height=height, width=width, composition=composition, order=order)
    m = int(section_vertices)
    sec = _section_vertices(m, height, width)
    xs = np.linspace(-0.5, 0.5, n_along)
    inner, outer = math.inf, 0.0
    ch0 = centre_line(**pattern)
    ax, cen, _ = _axis_line(ch0.nodes, ch0.com)
    span = 0.25 if m == 4 else 1.0 / m
    for tb in np.arange(n_phases) * span / n_phases:
        ch = centre_line(t_bar=float(tb), **pattern)
        X = _axis_rotation("x", -2 * math.pi * tb)
        Rs = np.einsum("ij,njk->nik", X, ch.rotations)
        C = ch.centres @ X.T
        if composition != "exp":
            ax, cen, _ = _axis_line(ch.nodes @ X.T, C.mean(axis=0))
        local = np.array([[x * ch.ds, y, z] for x in xs for y, z in sec])
        pts = (C[:, None, :] + np.einsum("nij,vj->nvi", Rs, local)).reshape(-1, 3) - cen
        rad = np.linalg.norm(pts - np.outer(pts @ ax, ax), axis=1)
        inner, outer = min(inner, float(rad.min())), max(outer, float(rad.max()))
    d = ch0.centres - cen
    d -= np.outer(d @ ax, ax)
    hx = pattern_helix(amplitude, n_waves, direction=direction, length=length, height=height, width=width)
    return dict(inner=inner, outer=outer, centre_radius=float(np.linalg.norm(d, axis=1).mean()),
                continuum_radius=hx.radius)


def climb_chain_kinematics(where: str = "pillar", *, amplitude: float = 0.12, n_waves: float = 3.0,
                           direction: int = 1, length: float = 2.0, height: float = 0.05, width: float = 0.05,
                           n_segments: int = 200, contact_offset: float | None = None, segment: int | None = None
                           ) -> dict:
    """Numerical check of :func:`climb_no_slip` on the exp chain: the helix axis is fitted to the chain's joints, the
    contact is the point of segment ``segment``'s (default: the middle one) round section nearest to the axis
    (pillar) or farthest from it (pipe), its material velocity is the section's spin (``-2 pi`` rad per cycle about
    the segment axis, from the chain at two instants: see the module docstring), and the screw (axial translation
    ``V``, rotation ``Omega`` about the axis) that stops it is solved.  Returns ``speed`` (m per cycle, + toward the
    head), ``spin`` (rad per cycle about the head-ward axis), ``radial`` (radial material velocity at the contact,
    m per cycle: 0 for a helix), ``contact_radius`` (m) and the spin measured from two chains (``spin_measured``, rad
    per cycle, a check of the rigid-centre-line picture)."""
    sgn = _check_where(where)
    a = height / 2 if contact_offset is None else check_positive("contact_offset", contact_offset)
    kw = dict(length=length, n_segments=n_segments, amplitude=amplitude, n_waves=n_waves, direction=direction,
              height=height, width=width)
    ch = centre_line(**kw)
    ax, centre, _ = _axis_line(ch.nodes, ch.com)
    i = ch.rotations.shape[0] // 2 if segment is None else int(segment)
    c, t = ch.centres[i], ch.rotations[i][:, 0]
    rad = c - centre
    rad -= (rad @ ax) * ax
    inward = -rad / np.linalg.norm(rad)
    n_in = inward - (inward @ t) * t
    n_in /= np.linalg.norm(n_in)
    o = sgn * a * n_in
    p = c + o
    v = -2 * math.pi * np.cross(t, o)  # m per cycle
    rp = p - centre
    rp -= (rp @ ax) * ax
    r_c = float(np.linalg.norm(rp))
    e_r = rp / r_c
    e_phi = np.cross(ax, e_r)
    # the same from two instants: the segment frame in the body frame X(-2 pi dt) R(dt) against R(0)
    dt = 1e-6
    ch2 = centre_line(t_bar=dt, **kw)
    Rb = _axis_rotation("x", -2 * math.pi * dt) @ ch2.rotations[i]
    w = _log_so3(ch.rotations[i].T @ Rb) / dt
    return dict(speed=-float(v @ ax), spin=-float(v @ e_phi) / r_c, radial=float(v @ e_r), contact_radius=r_c,
                spin_measured=float(w[0]), spin_off_axis=float(np.hypot(w[1], w[2])))


@dataclasses.dataclass(frozen=True)
class SqueezePart:
    """One stretch of uniform amplitude (the body, or the PillarClimb head) forced onto the cylinder."""

    length: float
    """L_p (m)."""
    amplitude: float
    """T of the stretch."""
    kappa0: float
    """Actuated curvature 2 T / h (1/m)."""
    free_radius: float
    """Radius of its free helix (m)."""
    in_contact: bool
    """The free helix would cut into the cylinder (so it is squeezed)."""
    curvature: float
    """kappa' on the cylinder (1/m); kappa0 when not in contact."""
    torsion: float
    """|tau'| (1/m): k when locked."""
    pitch_per_radian: float
    """|b'| (m / rad)."""
    moment: float
    """E I (kappa' - kappa0) (N m), the bending moment (for the free torsion: E I (kappa' - kappa0 S))."""
    line_load: float
    """Pressure per length on the cylinder (N/m), > 0 pressing; 0 when not in contact."""
    normal_force: float
    """line_load * L_p (N)."""


@dataclasses.dataclass(frozen=True)
class Squeeze:
    """Coulomb budget of a helix forced onto a cylinder."""

    where: str
    radius: float
    """Cylinder radius (m): r_p (pillar) or r_i (pipe)."""
    contact_offset: float
    """a (m)."""
    contact_radius: float
    """R' (m): centre-line radius on the cylinder, r_p + a or r_i - a."""
    torsion_model: str
    feasible: bool
    """False when no locked helix reaches R' (R' > 1 / (2k)): the beam cannot wrap it."""
    parts: tuple
    """:class:`SqueezePart` per stretch (body, then head)."""
    normal_force: float
    """Total pressure on the cylinder (N); inf when infeasible."""
    friction_capacity: float
    """mu N (N)."""
    weight: float
    """m g (N)."""
    margin: float
    """mu N / (m g)."""
    climb: ClimbNoSlip | None
    """No-slip climb of the stretch carrying most of the normal force, at its squeezed curvature (locked)."""
    head_slips: bool
    """Head and body are in contact with different squeezed curvatures (the head needs another screw: one slips)."""


def _branches(R: float, tau: float) -> tuple[float, float] | None:
    """The two curvatures of helices of radius ``R`` (m) and torsion ``tau`` (1/m): roots of
    ``kappa^2 - kappa / R + tau^2 = 0``; None when ``2 R tau > 1``."""
    disc = 1.0 - 4.0 * R * R * tau * tau
    if disc < 0:
        return None
    r = math.sqrt(disc)
    return (1.0 - r) / (2.0 * R), (1.0 + r) / (2.0 * R)


def _sinc(x: float) -> float:
    return 1.0 if abs(x) < 1e-12 else math.sin(x) / x


def _part_locked(Rc: float, kappa0: float, k: float, Lp: float, EI: float):
    br = _branches(Rc, k)
    if br is None:
        return None
    kap = min(br, key=lambda c: abs(c - kappa0))
    s2 = kap * kap + k * k
    b = k / s2
    moment = EI * (kap - kappa0)
    # Kirchhoff: f_n = M / (R'^2 - b'^2) along the principal normal (toward the axis) on the beam
    f_n = moment / (Rc * Rc - b * b)
    return dict(curvature=kap, torsion=k, pitch=b, moment=moment, f_n=f_n,
                energy=0.5 * EI * Lp * (kap - kappa0) ** 2)


def _part_free(Rc: float, kappa0: float, k: float, Lp: float, EI: float):
    """Ritz: uniform helix on radius Rc with its own torsion, alignment |sinc((tau - k) Lp / 2)|."""

    def energy(tau):
        br = _branches(Rc, tau)
        if br is None:
            return math.inf, None
        S = abs(_sinc((tau - k) * Lp / 2))
        best = None
        for kap in br:
            e = 0.5 * EI * Lp * (kap * kap + kappa0 * kappa0 - 2 * kap * kappa0 * S)
            if best is None or e < best[0]:
                best = (e, kap, S)
        return best[0], best

    tmax = 0.5 / Rc
    grid = np.linspace(1e-6 * tmax, tmax, 2001)
    vals = [energy(t)[0] for t in grid]
    i = int(np.argmin(vals))
    lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
    g = (math.sqrt(5) - 1) / 2
    for _ in range(80):
        m1, m2 = hi - g * (hi - lo), lo + g * (hi - lo)
        if energy(m1)[0] < energy(m2)[0]:
            hi = m2
        else:
            lo = m1
    tau = 0.5 * (lo + hi)
    e, (_, kap, S) = energy(tau)
    s2 = kap * kap + tau * tau
    b = tau / s2
    if abs(tau * tau - kap * kap) < 1e-9 * s2:  # at the widest helix: the envelope formula is singular
        d = 1e-7 * Rc
        f_n = -(_part_free(Rc + d, kappa0, k, Lp, EI)["energy"] - _part_free(Rc - d, kappa0, k, Lp, EI)["energy"]) \
            / (2 * d * Lp)
    else:
        # envelope theorem at the optimal torsion: dE/dR' = E I Lp (kappa' - kappa0 S) dkappa'/dR'
        f_n = -EI * (kap - kappa0 * S) * s2 * s2 / (tau * tau - kap * kap)
    return dict(curvature=kap, torsion=tau, pitch=b, moment=EI * (kap - kappa0 * S), f_n=f_n, energy=e)


def squeeze(radius: float, where: str = "pillar", *, amplitude: float = 0.12, n_waves: float = 3.0,
            direction: int = 1, length: float = 2.0, height: float = 0.05, width: float = 0.05,
            young: float = 1.0e6, density: float = 1100.0, friction: float = 0.3,
            head_amplitude: float | None = None, head_fraction: float | None = None,
            contact_offset: float | None = None, torsion: str = "locked") -> Squeeze:
    """Normal force and friction capacity of the helix forced onto a pillar of radius ``radius`` (m, ``where=
    "pillar"``) or into a pipe of inner radius ``radius`` (``"pipe"``) (module docstring, section 3).

    Pattern as :func:`helix_face_strains` (``head_amplitude`` on the last ``head_fraction``: a separate stretch);
    ``young`` E (Pa; E I = E d h^3 / 12), ``density`` rho (kg/m^3; m = rho L h d), ``friction`` mu;
    ``contact_offset`` a (m, default h/2; ``section_offsets()["corner"]`` for the MuJoCo boxes);
    ``torsion="locked"`` (|tau'| = k) or ``"free"`` (Ritz with the alignment penalty).  A stretch whose free helix
    clears the cylinder does not touch it (no force)."""
    sgn = _check_where(where)
    radius = check_positive("radius", radius)
    _check_square(height, width)
    if torsion not in ("locked", "free"):
        raise ValueError(f"torsion={torsion!r} must be 'locked' or 'free'")
    young = check_positive("young", young)
    density = check_positive("density", density)
    friction = check_positive("friction", friction)
    check_positive("amplitude", amplitude)
    length = check_positive("length", length)
    a = height / 2 if contact_offset is None else check_positive("contact_offset", contact_offset)
    Rc = radius + a if sgn > 0 else radius - a
    if Rc <= 0:
        raise ValueError(f"radius={radius!r} m: the pipe is narrower than the beam (its inner radius must exceed the "
                         f"contact offset a={a:.4g} m)")
    EI = young * width * height**3 / 12
    weight = density * length * height * width * GRAVITY
    k = 2 * math.pi * n_waves / length
    frac = _head_fraction(n_waves, head_amplitude, head_fraction)
    stretches = [(length * (1 - frac), amplitude), (length * frac, head_amplitude)] if frac else [(length, amplitude)]
    parts, feasible = [], True
    for Lp, T in stretches:
        kappa0 = 2 * T / height
        R_free = kappa0 / (kappa0**2 + k**2)
        touch = R_free < Rc if sgn > 0 else R_free > Rc
        if not touch:
            parts.append(SqueezePart(length=Lp, amplitude=T, kappa0=kappa0, free_radius=R_free, in_contact=False,
                                     curvature=kappa0, torsion=k, pitch_per_radian=k / (kappa0**2 + k**2),
                                     moment=0.0, line_load=0.0, normal_force=0.0))
            continue
        sol = (_part_locked if torsion == "locked" else _part_free)(Rc, kappa0, k, Lp, EI)
        if sol is None:
            feasible = False
            parts.append(SqueezePart(length=Lp, amplitude=T, kappa0=kappa0, free_radius=R_free, in_contact=True,
                                     curvature=math.nan, torsion=k, pitch_per_radian=math.nan, moment=math.nan,
                                     line_load=math.inf, normal_force=math.inf))
            continue
        press = -sgn * sol["f_n"]  # pillar pushes the beam outward (f_n < 0), pipe inward (f_n > 0)
        parts.append(SqueezePart(length=Lp, amplitude=T, kappa0=kappa0, free_radius=R_free, in_contact=True,
                                 curvature=sol["curvature"], torsion=sol["torsion"],
                                 pitch_per_radian=sol["pitch"], moment=sol["moment"], line_load=press,
                                 normal_force=press * Lp))
    N = sum(p.normal_force for p in parts)
    climb = None
    touching = [p for p in parts if p.in_contact]
    if feasible and touching:
        main = max(touching, key=lambda p: p.normal_force)
        kap = main.curvature if torsion == "locked" else _part_locked(Rc, main.kappa0, k, main.length, EI)
        if isinstance(kap, dict):
            kap = kap["curvature"]
        if kap is not None and kap > 0:
            climb = climb_no_slip(where, amplitude=main.amplitude, n_waves=n_waves, direction=direction,
                                  length=length, height=height, width=width, contact_offset=a, curvature=kap)
    head_slips = len(touching) > 1 and abs(touching[0].curvature - touching[1].curvature) > 1e-9 * touching[0].kappa0
    return Squeeze(where=where, radius=radius, contact_offset=a, contact_radius=Rc, torsion_model=torsion,
                   feasible=feasible, parts=tuple(parts), normal_force=N, friction_capacity=friction * N,
                   weight=weight, margin=friction * N / weight, climb=climb, head_slips=head_slips)


def _touch_radius(where: str, amplitude: float, n_waves: float, length: float, height: float, a: float) -> float:
    kappa0 = 2 * amplitude / height
    k = 2 * math.pi * n_waves / length
    R = kappa0 / (kappa0**2 + k**2)
    return R - a if where == "pillar" else R + a


def recommend_radius(where: str = "pillar", *, margin: float = 2.0, amplitude: float = 0.12, n_waves: float = 3.0,
                     **kw) -> dict:
    """The cylinder radius (m) at which the friction capacity of the squeezed helix is ``margin`` times the weight
    (:func:`squeeze`, same keywords ``kw``), searched from the touching radius (free helix's inner / outer radius at
    the contact offset) inward into the cylinder: larger for a pillar (up to the locked limit ``1/(2k) - a``), smaller
    for a pipe.  Returns ``radius``, ``touch`` (the touching radius), ``interference`` (|radius - touch|, m),
    ``limit`` (pillar: the widest locked helix's inner radius, m; pipe: the contact offset) and the :class:`Squeeze`
    at ``radius`` (``squeeze``)."""
    _check_where(where)
    margin = check_positive("margin", margin)
    height = kw.get("height", 0.05)
    length = kw.get("length", 2.0)
    a = kw.get("contact_offset") or height / 2
    touch = _touch_radius(where, amplitude, n_waves, length, height, a)
    k = 2 * math.pi * n_waves / length
    if where == "pillar":
        hi = 0.5 / k - a if kw.get("torsion", "locked") == "locked" else touch + 0.5 * length
        lo = touch
    else:
        lo, hi = a * (1 + 1e-9), touch
    if hi <= max(lo, 0.0):
        return dict(radius=math.nan, touch=touch, interference=math.nan, limit=hi, squeeze=None)

    def m(r):
        s = squeeze(r, where, amplitude=amplitude, n_waves=n_waves, **kw)
        return s.margin if s.feasible else math.inf

    # scan from the touching radius into the cylinder for the first crossing, then bisect
    rs = np.linspace(touch, hi if where == "pillar" else lo, 400)[1:]
    if where == "pillar":
        rs = rs[rs > 0]
    prev = touch
    for r in rs:
        if m(r) >= margin:
            a_, b_ = prev, r
            for _ in range(60):
                mid = 0.5 * (a_ + b_)
                if m(mid) >= margin:
                    b_ = mid
                else:
                    a_ = mid
            r_ok = b_
            return dict(radius=r_ok, touch=touch, interference=abs(r_ok - touch),
                        limit=hi if where == "pillar" else lo,
                        squeeze=squeeze(r_ok, where, amplitude=amplitude, n_waves=n_waves, **kw))
        prev = r
    return dict(radius=math.nan, touch=touch, interference=math.nan, limit=hi if where == "pillar" else lo,
                squeeze=None)


# ------------------------------------------------------------------------- 2b. rolling, quasi-static Coulomb
_TIE = 1e-10
"""Relative tolerance (of the body size) under which points count as equally low (supports)."""


def _section_vertices(m: int, height: float, width: float) -> np.ndarray:
    """(m, 2) section vertices (y, z) (m): the box corners for m = 4, else a regular m-gon of circumradius h/2."""
    if m == 4:
        return np.array([[width / 2, height / 2], [-width / 2, height / 2], [-width / 2, -height / 2],
                         [width / 2, -height / 2]])
    ang = 2 * math.pi * np.arange(m) / m
    return 0.5 * height * np.stack([np.cos(ang), np.sin(ang)], axis=1)


def _roll_shape(t_bar: float, pattern: dict, m: int) -> tuple[np.ndarray, np.ndarray, Chain]:
    """Contact points (vertices of each segment's end sections) and centre of mass at ``t_bar`` in the body frame
    (the chain turned by ``X(-2 pi t_bar)`` about the tail tangent, which keeps the exp chain's centre line fixed)."""
    ch = centre_line(t_bar=t_bar, **pattern)
    X = _axis_rotation("x", -2 * math.pi * t_bar)
    Rs = np.einsum("ij,njk->nik", X, ch.rotations)
    C = ch.centres @ X.T
    return _prism_points(Rs, C, ch.ds, pattern, m), C.mean(axis=0), ch


def _prism_points(Rs: np.ndarray, C: np.ndarray, ds: float, pattern: dict, m: int) -> np.ndarray:
    """(N 2 m, 3) vertices of the end sections of the prisms (frames ``Rs``, centres ``C``, length ``ds``)."""
    sec = _section_vertices(m, pattern["height"], pattern["width"])
    local = np.concatenate([np.column_stack([np.full(m, sgn * ds / 2), sec]) for sgn in (-1.0, 1.0)])
    pts = C[:, None, :] + np.einsum("nij,vj->nvi", Rs, local)
    return pts.reshape(-1, 3)


def _support_query(xy: np.ndarray, g: np.ndarray, tol: float):
    """Where the point ``g`` (2,) lies relative to the convex hull of the supports ``xy`` (k, 2): ``("inside",)``,
    or the nearest hull feature ``("vertex", i)`` / ``("edge", i, j)`` (indices into ``xy``)."""
    scale = float(np.ptp(xy, axis=0).max()) or 1.0
    hull = convex_hull_ccw(xy, tol=1e-14 * scale * scale)  # collinear within round-off of the supports' extent
    if hull.size >= 3:
        P = xy[hull]
        E = np.roll(P, -1, axis=0) - P
        cr = E[:, 0] * (g[1] - P[:, 1]) - E[:, 1] * (g[0] - P[:, 0])
        if np.all(cr >= -tol * np.linalg.norm(E, axis=1)):
            return ("inside",)
    best = None
    for a in range(hull.size):
        i = int(hull[a])
        d = float(np.hypot(*(g - xy[i])))
        if best is None or d < best[0]:
            best = (d, ("vertex", i))
        if hull.size >= 2:
            j = int(hull[(a + 1) % hull.size])
            e = xy[j] - xy[i]
            ee = float(e @ e)
            if ee > 0:
                u = float((g - xy[i]) @ e) / ee
                if 0.0 < u < 1.0:
                    d = abs(e[0] * (g[1] - xy[i, 1]) - e[1] * (g[0] - xy[i, 0])) / math.sqrt(ee)
                    if d < best[0]:
                        best = (d, ("edge", i, j))
    if best[0] <= tol:
        return ("inside",)
    return best[1]


def _rotation_about(axis: np.ndarray, angle: float) -> np.ndarray:
    return _exp_so3(axis * angle)


def _settle3d(P: np.ndarray, G: np.ndarray, Q: np.ndarray, max_iter: int = 200):
    """Tip the rigid body (points ``P`` (M, 3), centre of mass ``G``, body frame; orientation ``Q``) on the plane
    from ``Q`` until its support polygon contains the centre of mass: rotate about the support vertex or edge nearest
    to the centre of mass, toward it, until the next point touches (exact event angles).  Returns the new ``Q`` and
    the support indices."""
    size = float(np.linalg.norm(P - G, axis=1).max())
    tol = _TIE * size
    for _ in range(max_iter):
        W = P @ Q.T
        g = Q @ G
        z = W[:, 2]
        zmin = float(z.min())
        sup = np.flatnonzero(z <= zmin + tol)
        q = _support_query(W[sup, :2], g[:2], tol)
        if q[0] == "inside":
            return Q, sup
        if q[0] == "vertex":
            c = W[sup[q[1]]]
            dvec = g[:2] - c[:2]
            e = np.array([-dvec[1], dvec[0], 0.0]) / float(np.hypot(*dvec))
        else:
            c = W[sup[q[1]]]
            e = W[sup[q[2]]] - c
            e[2] = 0.0
            e /= float(np.linalg.norm(e))
            if np.cross(e, g - c)[2] > 0:
                e = -e
        r = W - c
        r[:, 2] = z - zmin
        A = r[:, 2]
        B = np.cross(e, r)[:, 2]
        cand = B < -tol * 1e-3
        if not np.any(cand):
            raise RuntimeError("settle: the body cannot tip toward its centre of mass (no point on that side)")
        phi = float(np.min(np.arctan2(A[cand], -B[cand])))
        Q = _rotation_about(e, phi) @ Q
    raise RuntimeError("settle: no stable support found")


def _support_loads(xy: np.ndarray, g: np.ndarray) -> np.ndarray:
    """Normal loads (fractions of the weight) of supports at ``xy`` (k, 2) under a centre of mass at ``g``: the
    minimum-norm solution of force and moment balance (statics for 3 supports, a Winkler bed of equal springs for
    more), dropping supports that would pull and re-solving."""
    active = np.ones(xy.shape[0], dtype=bool)
    while True:
        idx = np.flatnonzero(active)
        A = np.vstack([np.ones(idx.size), xy[idx, 0] - g[0], xy[idx, 1] - g[1]])
        sol, *_ = np.linalg.lstsq(A, np.array([1.0, 0.0, 0.0]), rcond=None)
        if np.all(sol >= -1e-12) or idx.size == 1:
            out = np.zeros(xy.shape[0])
            out[idx] = np.clip(sol, 0.0, None)
            return out / out.sum()
        active[idx[int(np.argmin(sol))]] = False


def _coulomb_planar(a: np.ndarray, r: np.ndarray, N: np.ndarray) -> np.ndarray:
    """Planar rigid increment ``u = (v_x, v_y, omega)`` minimising the dissipation ``sum N_i |a_i + v + omega z x
    r_i|`` (quasi-static Coulomb balance of the supports loaded by ``N``, displaced by ``a`` with the body held, at
    ``r`` from the centre of mass; m, rad).

    Exact for the few supports of a rigid body: for each support j the best increment that keeps j stuck (a convex
    1-D problem in ``omega``, safeguarded Newton on its monotone derivative) is valid when the other supports' net
    friction does not exceed j's capacity ``N_j``; the valid candidate of least dissipation is the minimum.  When none
    is valid every support slips and the (then smooth) dissipation is minimised by Newton's method from the best
    candidate."""
    k = a.shape[0]
    perp = np.stack([-r[:, 1], r[:, 0]], axis=1)
    scale = float(np.abs(a).max()) + float(np.abs(r).max()) * 1e-12 + 1e-300

    def dissipation(u):
        res = a + u[:2] + u[2] * perp
        return float(np.sum(N * np.hypot(res[:, 0], res[:, 1])))

    if k == 1:
        return np.array([-a[0, 0], -a[0, 1], 0.0])
    best, best_valid = None, None
    for j in range(k):
        m = np.arange(k) != j
        b, d, w = a[m] - a[j], perp[m] - perp[j], N[m]
        dd = np.sum(d * d, axis=1)

        terms = list(zip(b[:, 0].tolist(), b[:, 1].tolist(), d[:, 0].tolist(), d[:, 1].tolist(), w.tolist(),
                         dd.tolist()))
        tiny = 1e-15 * scale

        def deriv(om):  # plain floats: a handful of terms
            g = h = 0.0
            for bx, by, dx, dy, wi, di in terms:
                rx, ry = bx + om * dx, by + om * dy
                nr = math.hypot(rx, ry)
                if nr > tiny:
                    dr = dx * rx + dy * ry
                    g += wi * dr / nr
                    h += wi * (di * nr * nr - dr * dr) / nr**3
            return g, h

        om_scale = scale / (float(np.sqrt(dd.max())) + 1e-300)
        om = None
        # kinks: a second support i that can stick too (b_i parallel to d_i); optimal there if 0 is a subgradient
        cr = np.abs(b[:, 0] * d[:, 1] - b[:, 1] * d[:, 0])
        nb, nd = np.hypot(b[:, 0], b[:, 1]), np.sqrt(dd)
        for i in np.flatnonzero((cr <= 1e-6 * nb * nd + 1e-300) & (nd > 0)):
            oi = -float(b[i] @ d[i]) / float(dd[i])
            rr = b + oi * d
            nr = np.hypot(rr[:, 0], rr[:, 1])
            mask = np.arange(b.shape[0]) != i
            g_other = float(np.sum((w * np.sum(d * rr, axis=1))[mask] / np.maximum(nr[mask], 1e-300)))
            if abs(g_other) <= w[i] * nd[i]:
                om = oi
                break
        if om is None:
            # each term's derivative has the sign of omega - (its closest approach), so the minimum lies between
            # the extreme closest approaches; safeguarded Newton on the nondecreasing derivative
            close = -np.sum(b * d, axis=1) / np.maximum(dd, 1e-300)
            close = close[dd > 0]
            if close.size == 0:
                close = np.zeros(1)
            lo, hi = float(close.min()), float(close.max())
            if hi - lo <= 1e-13 * om_scale:
                lo, hi = lo - 1e-13 * om_scale, hi + 1e-13 * om_scale
            om = 0.5 * (lo + hi)
            for _ in range(100):
                g, h = deriv(om)
                if g > 0:
                    hi = om
                else:
                    lo = om
                nxt = om - g / h if h > 0 else 0.5 * (lo + hi)
                if not (lo < nxt < hi):
                    nxt = 0.5 * (lo + hi)
                if abs(nxt - om) <= 1e-13 * (abs(om) + om_scale) or hi - lo <= 1e-13 * om_scale:
                    om = nxt
                    break
                om = nxt
        u = np.array([-a[j, 0] - om * perp[j, 0], -a[j, 1] - om * perp[j, 1], om])
        res = b + om * d
        nr = np.hypot(res[:, 0], res[:, 1])
        ok = nr > 1e-12 * scale
        F = np.sum((w * ok / np.where(ok, nr, 1.0))[:, None] * res, axis=0)
        val = dissipation(u)
        if best is None or val < best[0]:
            best = (val, u)
        if float(np.hypot(*F)) <= N[j] * (1 + 1e-9) and (best_valid is None or val < best_valid[0]):
            best_valid = (val, u)
    if best_valid is not None:
        return best_valid[1]
    u = best[1]
    C = np.zeros((k, 2, 3))
    C[:, 0, 0] = C[:, 1, 1] = 1.0
    C[:, :, 2] = perp
    for _ in range(100):  # all slip: smooth and convex (regularised where it degenerates)
        res = a + u[:2] + u[2] * perp
        nrm = np.maximum(np.hypot(res[:, 0], res[:, 1]), 1e-12 * scale)
        grad = np.einsum("i,ijk,ij->k", N / nrm, C, res)
        M = (np.eye(2)[None] * (nrm**2)[:, None, None] - res[:, :, None] * res[:, None, :]) / (nrm**3)[:, None, None]
        H = np.einsum("i,ijk,ijl,ilm->km", N, C, M, C)
        H += (1e-12 * np.trace(H) + 1e-300) * np.eye(3)
        step = -np.linalg.lstsq(H, grad, rcond=None)[0]
        f0, t = dissipation(u), 1.0
        while dissipation(u + t * step) > f0 and t > 1e-6:
            t *= 0.5
        if dissipation(u + t * step) > f0:
            break
        u = u + t * step
        if np.linalg.norm(t * step) <= 1e-13 * (scale + np.linalg.norm(u)):
            break
    return u


def _axis_frame(nodes: np.ndarray, G: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Helix axis (unit, toward the head) and the unit offset of the centre of mass from it (body frame)."""
    ax, _, off = _axis_line(nodes, G)
    return ax, off


def _axis_line(nodes: np.ndarray, G: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Helix axis (unit, toward the head), a point on it (least-squares circle of the nodes projected on the plane
    normal to the axis) and the unit offset of ``G`` from it."""
    ax = measure_curvature_torsion(nodes).axis.mean(axis=0)
    ax /= np.linalg.norm(ax)
    e1 = np.cross(ax, [0.0, 0.0, 1.0] if abs(ax[2]) < 0.9 else [1.0, 0.0, 0.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(ax, e1)
    x, y = nodes @ e1, nodes @ e2
    A = np.column_stack([x, y, np.ones_like(x)])
    cx, cy, _ = np.linalg.lstsq(A, x * x + y * y, rcond=None)[0]
    centre = 0.5 * (cx * e1 + cy * e2)
    off = G - centre
    off -= (off @ ax) * ax
    n = float(np.linalg.norm(off))
    return ax, centre, (off / n if n > 1e-12 else e1)


@dataclasses.dataclass(frozen=True)
class RollQuasiStatic:
    """Quasi-static Coulomb rolling of the chain on flat ground (module docstring, section 2)."""

    com: np.ndarray
    """(steps + 1, 3) world centre of mass (m)."""
    yaw: np.ndarray
    """(steps + 1,) accumulated yaw of the body (rad, counter-clockwise seen from above)."""
    heading: np.ndarray
    """(steps + 1, 2) horizontal unit vector of the helix axis (toward the head)."""
    forward: list
    """Per cycle: displacement along the heading at the start of the cycle (m)."""
    lateral: list
    """Per cycle: displacement to its left (m)."""
    turn: list
    """Per cycle: change of the heading (rad)."""
    roll: list
    """Per cycle: roll of the body about the helix axis (rad, right-handed about the head-ward axis): 0 when the
    centre line keeps its centre of mass below the axis (the closed form's principle)."""
    axis_tilt: float
    """Largest angle of the helix axis from the horizontal over the run (rad)."""
    support_count: float
    """Mean number of supports."""
    slip_fraction: float
    """Fraction of steps on which some support slipped (|slip| > 1e-9 of the step scale)."""
    slip_per_cycle: float
    """sum |slip_i| over the last cycle (m), all supports."""
    dissipation: float
    """Last cycle: sum mu N_i |slip_i| (J), with mu and the weight W = m g."""
    no_slip: RollNoSlip
    """Closed form at the same pattern (round section of the prisms: contact offset h/2)."""

    @property
    def forward_last(self) -> float:
        return self.forward[-1]

    @property
    def lateral_last(self) -> float:
        return self.lateral[-1]


def helix_roll_quasi_static(*, amplitude: float = 0.2, n_waves: float = 2.0, direction: int = 1,
                            length: float = 2.0, height: float = 0.05, width: float = 0.05, n_segments: int = 40,
                            section_vertices: int = 4, n_steps: int = 400, n_cycles: int = 2,
                            friction: float = 0.3, density: float = 1100.0,
                            composition: str = "exp", order: tuple[str, str] | str = ("pitch", "yaw")
                            ) -> RollQuasiStatic:
    """Quasi-static Coulomb rolling of the chain on flat ground (module docstring, section 2).

    Pattern ``amplitude`` T, ``n_waves`` n, ``direction``; beam ``length``, ``height``, ``width`` (m), ``n_segments``
    prisms whose end sections are the contact candidates (``section_vertices = 4``: the MuJoCo box corners; ``m >=
    5``: a regular m-gon of circumradius h/2, a round section), ``n_steps`` instants per cycle over ``n_cycles``
    cycles.  ``friction`` mu and ``density`` (kg/m^3) only scale the reported dissipation (the motion does not
    depend on them).  Start: helix axis along world +x (toward the head), centre of mass below the axis."""
    _check_square(height, width)
    if not (isinstance(section_vertices, (int, np.integer)) and section_vertices >= 4):
        raise ValueError(f"section_vertices={section_vertices!r} must be an integer >= 4")
    if not (isinstance(n_steps, (int, np.integer)) and n_steps >= 8):
        raise ValueError(f"n_steps={n_steps!r} must be an integer >= 8")
    if not (isinstance(n_cycles, (int, np.integer)) and n_cycles >= 1):
        raise ValueError(f"n_cycles={n_cycles!r} must be an integer >= 1")
    friction = check_positive("friction", friction)
    density = check_positive("density", density)
    pattern = dict(length=length, n_segments=n_segments, amplitude=amplitude, n_waves=n_waves,
                   direction=direction, height=height, width=width, composition=composition, order=order)
    m = int(section_vertices)
    P0, G, ch0 = _roll_shape(0.0, pattern, m)
    ax_b, off_b = _axis_frame(ch0.nodes, G)
    B = np.column_stack([ax_b, off_b, np.cross(ax_b, off_b)])
    Wf = np.column_stack([[1.0, 0, 0], [0, 0, -1.0], [0, 1.0, 0]])
    Q = Wf @ B.T
    Q, sup = _settle3d(P0, G, Q)
    weight = density * length * height * width * GRAVITY
    total = n_steps * n_cycles
    Xh = np.zeros(2)
    yaw = 0.0
    coms, yaws, heads, tilts, nsup, rolls = [], [], [], [], [], []
    slipped, slip_len, diss = 0, 0.0, 0.0
    prev = None
    last_start = n_steps * (n_cycles - 1)

    def rz(a):
        c, s = math.cos(a), math.sin(a)
        return np.array([[c, -s], [s, c]])

    P = P0
    R0 = ch0.rotations
    C0 = ch0.centres
    for kstep in range(total + 1):
        if kstep > 0:
            tb = kstep / n_steps
            if composition == "exp":  # exact: the centre line is fixed, every section spins by -2 pi t_bar
                X0 = _axis_rotation("x", -2 * math.pi * tb)
                P = _prism_points(R0 @ X0, C0, ch0.ds, pattern, m)
            else:
                P, G, _ = _roll_shape(tb, pattern, m)
            Q, sup = _settle3d(P, G, Q)
        W = P @ Q.T
        g = Q @ G
        rel = W - g
        if prev is not None:
            psup, ploads, prel = prev
            a = rel[psup, :2] - prel[psup, :2]  # unyawed frame, centre of mass held
            u = _coulomb_planar(a, rel[psup, :2], ploads)
            res = a + u[:2] + u[2] * np.stack([-rel[psup, 1], rel[psup, 0]], axis=1)
            sl = np.linalg.norm(res, axis=1)
            scale = float(np.abs(a).max()) + 1e-300
            slipped += bool(np.any(sl > 1e-6 * scale))
            if kstep > last_start:
                slip_len += float(sl.sum())
                diss += friction * weight * float(np.sum(ploads * sl))
            Xh = Xh + rz(yaw) @ u[:2]
            yaw += float(u[2])
        loads = _support_loads(rel[sup, :2], np.zeros(2))
        nsup.append(sup.size)
        prev = (sup, loads, rel)
        zc = float(g[2] - W[:, 2].min())
        coms.append(np.array([Xh[0], Xh[1], zc]))
        yaws.append(yaw)
        axw = Q @ ax_b
        tilts.append(abs(math.asin(max(-1.0, min(1.0, float(axw[2]))))))
        hh = rz(yaw) @ axw[:2]
        heads.append(hh / np.linalg.norm(hh))
        ow = Q @ off_b  # the centre of mass's side of the axis (yaw does not change the roll)
        down = np.array([0.0, 0.0, -1.0]) - axw[2] * axw
        rolls.append(math.atan2(float(np.cross(down, ow) @ axw), float(down @ ow)))
    coms, heads = np.array(coms), np.array(heads)
    rolls = np.unwrap(np.array(rolls))
    fwd, lat, turn = [], [], []
    for c in range(n_cycles):
        i0, i1 = c * n_steps, (c + 1) * n_steps
        dvec = coms[i1, :2] - coms[i0, :2]
        hd = heads[i0]
        fwd.append(float(dvec @ hd))
        lat.append(float(hd[0] * dvec[1] - hd[1] * dvec[0]))
        turn.append(float(np.angle(complex(*heads[i1]) / complex(*hd))))
    ns = helix_roll_no_slip(amplitude, n_waves, direction=direction, length=length, height=height, width=width)
    roll = [float(rolls[(c + 1) * n_steps] - rolls[c * n_steps]) for c in range(n_cycles)]
    return RollQuasiStatic(com=coms, yaw=np.array(yaws), heading=heads, forward=fwd, lateral=lat, turn=turn,
                           roll=roll,
                           axis_tilt=float(max(tilts)), support_count=float(np.mean(nsup)),
                           slip_fraction=slipped / total, slip_per_cycle=slip_len, dissipation=diss, no_slip=ns)


# ------------------------------------------------------------------------------------------------ summary
PAPER_CASES = {
    "HelixRoll": dict(amplitude=0.2, n_waves=2.0),
    "PillarClimb": dict(amplitude=0.12, n_waves=3.0, head_amplitude=0.24),
    "PipeClimb": dict(amplitude=0.24, n_waves=3.0),
}
"""The three modes at the paper's amplitudes (L = 2 m, h = d = 0.05 m; the head of PillarClimb is the last half
wavelength)."""


def summary(quasi_static: bool = True, margin: float = 2.0, n_segments: int = 40) -> dict:
    """The headline numbers (module docstring): helices of the three cases (body and PillarClimb head), HelixRoll
    closed form and (``quasi_static``) the Coulomb chain with box and round sections for the exp chain and for
    sequential / alternating hinges, the no-slip climbs, the touching radii of the ``n_segments`` box chain
    (:func:`chain_envelope`), and the squeeze budgets: the radii recommended for friction ``margin`` x weight (both
    contact offsets, both torsion models), the locked face-contact radius at E = 0.5, 1, 2, 4 MPa, and the budget at
    the radii suggested for the MuJoCo boxes (pillar 15 mm, pipe 86.5 mm)."""
    off = section_offsets()
    out = {}
    for name, case in PAPER_CASES.items():
        hx = pattern_helix(case["amplitude"], case["n_waves"])
        env = {m: chain_envelope(n_segments=n_segments, section_vertices=m, amplitude=case["amplitude"],
                                 n_waves=case["n_waves"]) for m in (4, 32)}
        out[name] = dict(helix=hx, inner=hx.radius - off["round"], outer=hx.radius + off["round"],
                         inner_corner=hx.radius - off["corner"], outer_corner=hx.radius + off["corner"],
                         envelope_boxes=env[4], envelope_round=env[32])
    out["PillarClimb"]["head_helix"] = pattern_helix(0.24, 3.0)
    out["PillarClimb"]["head_envelope_boxes"] = chain_envelope(n_segments=n_segments, amplitude=0.24, n_waves=3.0)
    out["HelixRoll"]["no_slip"] = helix_roll_no_slip(0.2, 2.0)
    out["HelixRoll"]["no_slip_corner"] = helix_roll_no_slip(0.2, 2.0, contact_offset=off["corner"])
    out["HelixRoll"]["no_slip_tumbling"] = helix_roll_no_slip(0.2, 2.0, contact_offset=off["tumbling"])
    if quasi_static:
        for comp, order, ctag in (("exp", ("pitch", "yaw"), "exp"), ("hinges", ("pitch", "yaw"), "hinges"),
                                  ("hinges", "alternate", "alternate")):
            for tag, m in (("boxes", 4), ("round", 32)):
                r = helix_roll_quasi_static(section_vertices=m, n_segments=n_segments, n_steps=200, n_cycles=3,
                                            composition=comp, order=order)
                out["HelixRoll"][f"quasi_static_{ctag}_{tag}"] = dict(
                    forward=r.forward_last, lateral=r.lateral_last, turn=r.turn[-1], roll=r.roll[-1],
                    slip=r.slip_per_cycle, axis_tilt=r.axis_tilt)
    for name, where in (("PillarClimb", "pillar"), ("PipeClimb", "pipe")):
        T = PAPER_CASES[name]["amplitude"]
        out[name]["no_slip"] = climb_no_slip(where, amplitude=T, n_waves=3.0)
        out[name]["no_slip_corner"] = climb_no_slip(where, amplitude=T, n_waves=3.0, contact_offset=off["corner"])
        kw = dict(PAPER_CASES[name])
        rec = {}
        for ctag, a in (("round", off["round"]), ("corner", off["corner"])):
            for tor in ("locked", "free"):
                rec[(ctag, tor)] = recommend_radius(where, margin=margin, contact_offset=a, torsion=tor, **kw)
        out[name]["recommend"] = rec
        out[name]["recommend_vs_young"] = {
            E: recommend_radius(where, margin=margin, young=E, torsion="locked", **kw)["radius"]
            for E in (0.5e6, 1e6, 2e6, 4e6)}
        suggested = 0.015 if where == "pillar" else 0.0865
        out[name]["suggested_boxes"] = {
            (tor, E): squeeze(suggested, where, contact_offset=off["corner"], torsion=tor, young=E, **kw)
            for tor in ("locked", "free") for E in (0.5e6, 1e6, 2e6)}
    return out


# --------------------------------------------------------------------------- a mode spec's reference values
# For the speed-error study's reference column (``BenchMode.formula`` names these): duck-typed over a mode spec.
def helix_roll_speed_for(spec) -> float:
    """HelixRoll: no-slip forward speed (m/s) of the helix rolling on its lowest line, h/2 below the centre line."""
    p = spec.pattern
    r = helix_roll_no_slip(p.amplitude, p.n_waves, direction=p.direction, length=spec.length, height=spec.height)
    return r.forward / spec.period


def climb_for(spec) -> float:
    """PillarClimb / PipeClimb: no-slip climb per cycle (m) of the helix coaxial with the cylinder, touching it h/2
    from the centre line, counted up the cylinder."""
    p = spec.pattern
    where = "pillar" if spec.structure.pillar_radius is not None else "pipe"
    r = climb_no_slip(where, amplitude=p.amplitude, n_waves=p.n_waves, direction=p.direction, length=spec.length,
                      height=spec.height)
    return -r.speed if spec.structure.head_down else r.speed
