r"""An independent, MuJoCo-free numpy reference for the out-of-plane travelling wave of Fig 7 (Zhao et al.): the beam
rolling on its troughs like wheels (Wheel, Fig 7b), the closed ring (RingWheel, Fig 7c) and the beam climbing between
two walls (WallClimb, Fig 7d).

It shares nothing with the MuJoCo environment but the actuation conventions
(:class:`~beamloco.actuation.TravellingWave` with ``plane="pitch"`` and
:func:`~beamloco.actuation.surface_to_curvature`).  SI units throughout (m, s, rad); speeds are given as the distance
per period ``P`` divided by ``L`` ("body lengths per cycle"), so ``P`` never enters.

Geometry and signs
------------------
The beam moves in the vertical x-z plane (x horizontal, z up; angles counter-clockwise positive, i.e. from +x toward
+z).  ``s`` is the material arc length from the tail (0) to the head (L), ``s_bar = s / L``; at rest the beam lies
along +x, head in front, so "+" = toward the head.  The tangent is ``t = (cos theta, sin theta)`` and the top-face
normal ``n = (-sin theta, cos theta)``.  The pattern gives, per *material* length (as a MuJoCo pitch hinge turns
``kappa ds``),

.. math::  \kappa = \frac{\epsilon_{top} - \epsilon_{bottom}}{h} = \frac{(1+\alpha) T_{max}}{h}\sin\phi, \qquad
           \epsilon = \frac{(1-\alpha)T_{max}}{2}\sin\phi, \qquad \phi = 2\pi(\bar t - n \bar s),

``kappa > 0`` = arch (top convex), so ``d theta / ds = -kappa`` and ``d r / ds = (1 + eps) t``.  The top face lies at
``r + (h/2) n`` and the bottom face at ``r - (h/2) n``.

1. Infinite steady wave, no slip (:func:`wheel_no_slip`)
---------------------------------------------------------
In material coordinates the field depends on ``s - c t`` only, ``c = L / (n P)``.  In the *wave frame* (moving with
the pattern) the shape is therefore a steady curve, periodic with material wavelength ``lambda = L / n``, and the
material flows backward along it (toward -s) at ``c`` material length per time.  The curve's chord per wavelength,
``lambda <(1 + eps) e^{i theta}>`` (``<.>`` = mean over one material wavelength), is made horizontal (``theta`` gets
the constant that makes ``<(1 + eps) sin theta> = 0``): then all troughs lie on one line, the ground.  A surface point
``p = r - e n`` (``e = h/2``) of the bottom face at material ``sigma`` moves in the wave frame at

.. math::  \dot p = -c\,\frac{dp}{d\sigma} = -c\left[(1 + \epsilon + e\,\theta')\,t - e'\,n\right], \qquad
           \theta' = -\kappa,

i.e. at the trough (lowest point, ``theta = 0``, ``theta' = -kappa_c > 0``: the bottom face convex, ``e' = 0`` by
symmetry) it moves backward at ``c (1 + eps_c + |kappa_c| h/2) = c_s (1 + kappa~_c h/2)`` (``c_s = c (1 + eps_c)``
the centre line's speed, ``kappa~_c = |kappa_c| / (1 + eps_c)`` the curvature per current length).  The bracket is
the stretch of the bottom face at the contact: ``eps_c + |kappa_c| h/2 = eps_bottom = alpha T_max``.  No slip at the
troughs makes the wave frame move forward at ``V_w = c (1 + alpha T_max)``.  Each material point crosses one
wavelength of the wave frame backward per period, ``-lambda <(1 + eps) cos theta>``, so the displacement per cycle
(the same for every material point and for the centre of mass) is

.. math::  \frac{D}{L} = \frac{\pm 1}{n}\Big[\,1 + \epsilon_c + |\kappa_c|\,e_c - \langle (1+\epsilon)\cos\theta
           \rangle\,\Big] = \frac{\pm 1}{n}\Big[\,\alpha T_{max} + 1 - J_0(A)\Big], \qquad
           A = \frac{(1+\alpha)\,T_{max}\,L}{2\pi n h},

sign ``+`` = toward the head = *with* the wave (``direction``).  ``theta = -A cos phi`` exactly, so
``<cos theta> = J_0(A)`` (and ``<eps cos theta> = 0``).  Two parts: ``(1 - J_0) / n`` is the "ruck in a rug"
kinematics of a thin line (the arc of a wavelength exceeds its chord; a hump passing a material point carries it
forward by the difference), ``alpha T / n`` is the extra speed of the contact *surface*, stretched by ``alpha T`` at
the trough: it dominates (0.2 against 0.099 at the paper's numbers).  Small amplitude: ``1 - J_0(A) ~ <theta^2>/2 =
A^2 / 4``.  :func:`wheel_no_slip` integrates the curvature numerically (periodic spectral integration, no
small-amplitude approximation) and also reports the small-amplitude value and the analytic ``J_0`` form
(:func:`wheel_speed_analytic`).

2. Finite beam, quasi-static (:func:`wheel_quasi_static`)
----------------------------------------------------------
The beam is a chain of ``N`` rigid boxes (length ``ds = L / N``, height ``h``), as in the MuJoCo model: the ``N - 1``
joints at ``s_j = j ds`` turn by ``kappa(s_j) ds`` and box ``i`` has length ``ds (1 + eps(s_{i+1/2}))``.  The contact
candidates are the two bottom corners of each box (``r - (h/2) n`` at both ends of the box); the centre of mass is the
mean of the box centres (equal masses).  At each time step ``t_bar = k / n_steps``:

* *Placement* (:func:`settle`): from the previous orientation the rigid body is rotated about its lowest point toward
  its centre of mass (the potential energy ``U(phi) = max_i depth_i(phi)`` is descended exactly, corner by corner)
  until the lowest points (the supports, vertices of the lower convex hull) straddle the COM: two supports, or one
  directly below the COM.  If the COM leaves the span of the supports the body tips about the nearer one onto the
  next hull vertex.  The height is then set so that the supports touch ``z = 0``.
* *Normal loads*: static equilibrium of the rigid body: one support carries the weight ``W``; two supports share it
  by the lever rule.  More than two supports (e.g. equivalent troughs at exactly the same height, or a trough level
  with an end) are statically indeterminate on a rigid floor; the loads are taken as those of equal springs under
  the supports (a Winkler foundation): ``N_i = W [1/m + (x_G - xbar)(x_i - xbar) / sum (x_j - xbar)^2]``, which is
  the lever rule for ``m = 2``, dropping any support that would pull and re-solving.
* *Horizontal placement*: the supports of the previous step, loaded by ``N_i``, would move by ``a_i`` with the body's
  horizontal position held; the body's horizontal step ``v`` is chosen so that the net Coulomb friction vanishes,
  ``sum_i mu N_i sign(a_i + v) = 0`` with the sticking supports in the static range: ``-v`` is the load-weighted
  median of the ``a_i``.  The support holding the median sticks and the others slip (kinetic friction
  ``mu N_i``); equal ``a_i`` (equivalent troughs, see below) stick together.  Ties at exactly half the weight take
  the midpoint (both slip).  ``friction="no_slip"`` (the kinematic limit) instead takes the load-weighted mean and
  reports the mismatch ``max |a_i + v|``: it is zero (the no-slip motion is consistent) exactly when the supports
  move alike.

With a single, uniform friction coefficient the quasi-static Coulomb balance does not depend on ``mu`` (the condition
is homogeneous in ``mu``): ``mu`` only sets the dissipated work, reported as ``dissipation = sum mu N_i |slip_i| /
(W L)`` per cycle.

With ``N / n`` an integer the joint angles repeat every wavelength, so the boxes of one wavelength are translated
copies of those of the next: the troughs are at exactly the same height and move alike, and a beam resting on two
troughs rolls without slip exactly as the infinite wave.  ``periodic=True`` takes that infinite chain (orientation
fixed by the chord of one wavelength, equal loads on the lowest corners): it isolates the discretisation effect of
the corners (it tends to (1) as ``N -> infinity``); the finite beam adds the ends: when the COM leaves the span of its
troughs the beam tips onto an end corner, whose distance from the trough is not kept by the wave, so one of the two
slips (the less loaded).

3. Poisson offset (:func:`wheel_poisson_sensitivity`)
-----------------------------------------------------
With ``eps(z) = kappa z`` (``z`` from the centre line toward the top) a linear-elastic section contracts by
``eps_zz = -nu eps``, so the bottom face moves relative to the centre line by
``u(-h/2) - u(0) = int_0^{-h/2} eps_zz dz = -nu kappa h^2 / 8``: it lies at ``-(h/2 + nu kappa h^2/8)``, i.e. the
contact offset is

.. math::  e = \frac h2 + \nu\,\kappa\,\frac{h^2}{8} = \frac h2 - \nu\,|\kappa_c|\,\frac{h^2}{8}
           \quad\text{at a trough } (\kappa_c < 0):

the stretched, convex lower half thins for ``nu > 0`` and the contact surface moves more slowly.  With ``e`` in the
formula above ``D n / L = alpha T - nu (1 + alpha)^2 T^2 / 8 + 1 - J_0(A)``: the spread over ``nu = -0.3 .. 0.3`` is
``0.6 (1 + alpha)^2 T^2 / 8`` of ``n D / L`` (4.0 % at T = 0.2).  (The term is of second order in the strain, the order
of the geometric terms the linear section neglects.)

4. Ring (:func:`ring_rolling`)
------------------------------
Closed ring, material circumference ``L``, stress-free circle, top face = outer surface.  Curvature per material
length ``2 pi / L + kappa``, centre line stretched by ``1 + eps`` (:func:`chain_shape` with ``closed=True``).  Tangent
closure: ``sum_j q_j = 2 pi + ds sum_j kappa(s_j) = 2 pi`` exactly for an integer number of waves.  Position closure:
the perturbation of ``theta`` and ``eps`` contain only harmonics ``k n`` of the ring, so ``oint (1 + eps) e^{i theta}
ds`` (harmonic ``-1`` of the loop times harmonics ``k n``) vanishes for every integer ``n >= 2`` (and for the chain of
``N`` joints unless ``k n = 1 mod N``): the naive integration closes to round-off.  If the curvature is read per
*current* length (``theta' = -(2 pi / L + kappa)(1 + eps)``) the tangent misses by ``int kappa eps ds = (1 - alpha^2)
T^2 L / (4 h)`` (0.15 rad at alpha = 1/2, T = 0.2); :func:`chain_shape` closes any gap by the minimum-norm
(least-squares) correction of the joint angles (Gauss-Newton on the three closure conditions).

No-slip estimate (tank tread): in the wave frame the closed shape is steady and the material circulates along it at
``c`` (toward -s); the COM is fixed in that frame (the material distribution along the curve is steady).  The ring
rests on the point of its convex hull below the COM; by the symmetry of the sine the stable one is a flattest point,
``sin phi = -1``, ``K_c = 2 pi / L - (1 + alpha) T / h``, ``eps_c = -(1 - alpha) T / 2`` (stable because
``1 / K_c`` far exceeds the height of the COM: the shape frame does not rotate, it translates; the *material*
rotates by ``2 pi / n`` per period, opposite to the wave's sense of travel round the ring).  The outer face at the
contact moves at ``c (1 + eps_c + K_c h/2)`` (= ``c (1 + eps_top + pi h / L)``, the outer face's stretch), so the
centre moves per cycle

.. math::  \frac{|D|}{L} = \frac1n\left(1 + \epsilon_c + K_c \frac h2\right),

in the direction the wave runs along the ground contact (opposite to its direction over the top: the ring rolls
like a wheel turning with the material).  Unlike the beam there is no ``<cos theta>`` term: the loop returns every
material point after ``n`` periods.  :func:`ring_rolling` also gives the quasi-static chain (outer corners, same
engine as 2.).  Model note: reading the face strains relative to the *curved* rest fibres instead (top fibre
``(1 + eps_top)(1 + pi h / L)``) turns ``2 pi (1 + eps) / L + kappa`` per material length, makes the flattest side
slightly concave (``K_c = -0.03`` 1/m at the Fig 7c numbers) and lowers the contact speed by ``eps_top pi h / L``
(3 %); this module follows the brief's ``2 pi / L + kappa``.

5. Between two walls (:func:`wall_climb_no_slip`)
-------------------------------------------------
The beam stands vertically (head up: "+" = up) between walls normal to its bending plane.  Crests press on one wall
with the top face, troughs on the other with the bottom face; both faces are convex at their contacts and move in the
wave frame at ``c (1 + eps_c + |kappa_c| h/2)``, i.e. ``c (1 + T)`` on the top-face wall and ``c (1 + alpha T)`` on
the other, so for ``alpha = 1`` both walls admit the same wave-frame speed and the climb per cycle is the wheel's
``(1/n)(T + 1 - J_0(A))``.  Gravity only decides whether the contacts hold: they do while the wall friction, set by
the squeeze force (from ``E I``, not modelled), can carry the weight, ``mu sum N_i >= m g``.  Squeeze model: the gap
``g`` (between the walls) is less than the free outer extent ``w_0`` (peak-to-peak of the centre line + h); the walls
are assumed to flatten the wave *affinely*: the curvature field is scaled by ``s`` (the same sine, amplitude ``s A``,
axial strain unchanged) so that the outer extent is ``g``, and the contact surface stretch is the *actual* one,
``s |kappa_c| h/2`` (the actuation strain is not reached where the walls hold the beam back).  Then
``D/L = (1/n)(s alpha T + 1 - J_0(s A))``, falling to 0 as ``g -> h``.

Numbers (n = 2, T_max = 0.2, h = 0.05 m, L = 1 m; :func:`summary`)
-----------------------------------------------------------------
* Wheel, infinite wave, no slip: ``D/L = 0.14939`` per cycle with the wave (``A = 0.6366`` rad,
  ``J_0(A) = 0.90122``; parts 0.04939 geometric + 0.10000 surface); small amplitude 0.15066 (+0.85 %).
* Finite beam, Coulomb, mu = 0.4 (any mu), 2000 steps per cycle: N = 20: 0.150340, N = 40: 0.149622; the infinite
  chains of the same N: 0.150340 / 0.149622 (N = 200: 0.149401), so the corners cost +0.63 % / +0.15 % (``~ 1/N^2``)
  and the ends change D by < 1e-6 relative.  The COM leaves the span of the troughs only while a trough passes the
  middle (about 5 % of the cycle, ``t_bar ~ 0.70-0.79``): the beam then balances on that trough and leans on the
  tail or head corner, which carries little load and slips (3.6e-4 L per cycle at N = 20, 4.6e-5 L at N = 40) while
  the trough sticks.  Ends matter for a non-integer or single wave: -0.2 % at n = 1.5, -3.8 % at n = 1 (N = 18, 20).
* Poisson: 0.15239 / 0.14939 / 0.14639 at nu = -0.3 / 0 / +0.3, spread 4.0 %.
* Ring (alpha = 1/2): ``K_c = 0.2832`` 1/m, ``eps_c = -0.05``, ``|D|/L = 0.47854`` (quasi-static chain N = 40:
  0.47854), toward the side the wave runs along the contact; the shape frame does not rotate, the material turns by
  pi per cycle.  Naive closure gap 1e-16 (per material length; per current length: 0.15 rad, 22 mm).
* Wall, unsqueezed (gap = free extent 0.1468 m): 0.14939; squeezed to 0.14 / 0.12 / 0.10 m: 0.1346 / 0.0956 /
  0.0624.
"""

from __future__ import annotations

import math

import numpy as np

from beamloco.actuation import TravellingWave, surface_to_curvature
from beamloco.references._common import rotation_2d

__all__ = [
    "bessel_j0",
    "pitch_fields",
    "steady_wave",
    "wheel_speed_analytic",
    "wheel_no_slip",
    "wheel_poisson_sensitivity",
    "chain_shape",
    "settle",
    "quasi_static",
    "wheel_quasi_static",
    "ring_contact_analytic",
    "ring_rolling",
    "wall_climb_no_slip",
    "summary",
]

TIE = 1e-11
"""Relative tolerance (of the body size) under which two points count as equally low (supports)."""


# ------------------------------------------------------------------------------------------------- helpers
def bessel_j0(x: float) -> float:
    """Bessel function J_0(x) by its power series (|x| < 10; dimensionless)."""
    x = float(x)
    if abs(x) > 10:
        raise ValueError("bessel_j0: |x| <= 10 only")
    term, total, k = 1.0, 1.0, 0
    while abs(term) > 1e-18:
        k += 1
        term *= -(x / 2) ** 2 / k**2
        total += term
    return total


def _check_wave(wave) -> None:
    if getattr(wave, "plane", None) != "pitch":
        raise ValueError(f"{wave!r}: the out-of-plane modes need a TravellingWave with plane='pitch'")
    if getattr(wave, "opposed", False):
        raise ValueError("opposed waves are not periodic along the body; not supported here")


def _wave(wave, amplitude: float, n_waves: float, alpha: float, direction: int) -> TravellingWave:
    if wave is None:
        wave = TravellingWave(amplitude=amplitude, n_waves=n_waves, plane="pitch", alpha=alpha, direction=direction)
    _check_wave(wave)
    return wave


def pitch_fields(wave, s_bar, t_bar: float, height: float, width: float = 0.05) -> tuple[np.ndarray, np.ndarray]:
    """``(kappa, eps)`` of the pattern at ``s_bar`` (fractions of L) and ``t_bar`` (periods): pitch curvature per
    material length (1/m, positive = arch, top convex) and centre-line axial strain (dimensionless), from
    :func:`~beamloco.actuation.surface_to_curvature` with section height ``height`` and width ``width`` (m)."""
    kappa, _, eps = surface_to_curvature(wave(np.asarray(s_bar, dtype=float), t_bar), height, width)
    return kappa, eps


def _periodic_integral(f: np.ndarray, period: float) -> np.ndarray:
    """Zero-mean antiderivative of a periodic sample ``f`` (uniform grid over one ``period``), spectrally; the mean of
    ``f`` must vanish."""
    n = f.size
    F = np.fft.rfft(f)
    k = 2 * np.pi * np.fft.rfftfreq(n, d=period / n)
    G = np.zeros_like(F)
    G[1:] = F[1:] / (1j * k[1:])
    return np.fft.irfft(G, n)


def _periodic_derivative(f: np.ndarray, period: float) -> np.ndarray:
    n = f.size
    k = 2 * np.pi * np.fft.rfftfreq(n, d=period / n)
    return np.fft.irfft(1j * k * np.fft.rfft(f), n)


# ------------------------------------------------------------------------------------- 1. infinite steady wave
def steady_wave(kappa: np.ndarray, eps: np.ndarray, *, wavelength: float, height: float,
                poisson: float = 0.0) -> dict:
    """The steady shape of one material wavelength of an infinite wave, from samples of the curvature ``kappa``
    (1/m per material length, zero mean) and axial strain ``eps`` on a uniform periodic grid of material
    ``wavelength`` (m), beam height ``height`` (m), Poisson ratio ``poisson`` (face offset ``e = h/2 + nu kappa
    h^2/8``).

    The chord of the wavelength is made horizontal.  Returns ``theta`` (rad), ``z`` (m, centre line, zero mean),
    ``mean_cos = <(1 + eps) cos theta>``, ``mean_theta2 = <theta^2>``, the bottom contact (lowest point of the bottom
    face, index ``i_bottom``) and the top contact (highest point of the top face, ``i_top``) with their along-ground
    surface stretch ``stretch_bottom`` / ``stretch_top`` (``|dp/d sigma|_x``: the contact surface moves at ``c``
    times it in the wave frame), and the outer extent ``extent`` = highest top face - lowest bottom face (m).
    """
    kappa = np.asarray(kappa, dtype=float)
    eps = np.broadcast_to(np.asarray(eps, dtype=float), kappa.shape)
    if abs(kappa.mean()) > 1e-9 * max(1.0, np.abs(kappa).max()):
        raise ValueError("the curvature must have zero mean over a wavelength (a periodic, straight-on-average wave)")
    theta = -_periodic_integral(kappa, wavelength)
    stretch = 1.0 + eps
    chord = np.mean(stretch * np.exp(1j * theta))
    theta = theta - np.angle(chord)
    mean_cos = float(np.abs(chord))
    z = _periodic_integral(stretch * np.sin(theta) - np.mean(stretch * np.sin(theta)), wavelength)
    e = 0.5 * height + poisson * kappa * height**2 / 8.0
    de = _periodic_derivative(e, wavelength)
    dtheta = -kappa
    z_bot = z - e * np.cos(theta)
    z_top = z + e * np.cos(theta)
    ib, it = int(np.argmin(z_bot)), int(np.argmax(z_top))
    # d/dsigma of p = r -+ e n, x component: (1 + eps -+ e theta') cos theta +- e' sin theta
    sb = (stretch * np.cos(theta) + e * dtheta * np.cos(theta) + de * np.sin(theta))[ib]
    st = (stretch * np.cos(theta) - e * dtheta * np.cos(theta) - de * np.sin(theta))[it]
    return dict(theta=theta, z=z, kappa=kappa, eps=eps, offset=e, mean_cos=mean_cos,
                mean_theta2=float(np.mean(theta**2)), theta_amplitude=float(np.abs(theta).max()),
                i_bottom=ib, i_top=it, stretch_bottom=float(sb), stretch_top=float(st),
                kappa_bottom=float(kappa[ib]), kappa_top=float(kappa[it]), eps_bottom=float(eps[ib]),
                eps_top=float(eps[it]), offset_bottom=float(e[ib]), offset_top=float(e[it]),
                extent=float(z_top[it] - z_bot[ib]), centre_extent=float(z.max() - z.min()))


def wheel_speed_analytic(amplitude: float, n_waves: float, *, alpha: float = 1.0, length: float = 1.0,
                         height: float = 0.05, poisson: float = 0.0) -> float:
    """Closed form of the no-slip wheel speed, body lengths per cycle toward the head (wave tail -> head):
    ``(1/n) [alpha |T| - nu (1 + alpha)^2 T^2 / 8 + 1 - J_0(A)]``, ``A = (1 + alpha)|T| L / (2 pi n h)``.
    ``amplitude`` T_max (face strain), ``length`` L and ``height`` h in m, ``poisson`` nu."""
    T = abs(amplitude)
    A = (1 + alpha) * T * length / (2 * math.pi * n_waves * height)
    return (alpha * T - poisson * (1 + alpha) ** 2 * T**2 / 8 + 1 - bessel_j0(A)) / n_waves


def wheel_no_slip(wave=None, *, amplitude: float = 0.2, n_waves: float = 2.0, alpha: float = 1.0,
                  direction: int = 1, length: float = 1.0, height: float = 0.05, width: float = 0.05,
                  poisson: float = 0.0, n_grid: int = 4096) -> dict:
    """No-slip speed of the infinite steady wave rolling on its troughs (module docstring, section 1).

    ``wave``: a pitch :class:`~beamloco.actuation.TravellingWave` (default: built from ``amplitude`` T_max,
    ``n_waves``, ``alpha``, ``direction``); ``length`` L, ``height`` h, ``width`` d in m; ``poisson`` nu (contact
    offset ``h/2 + nu kappa h^2/8``); ``n_grid`` samples per wavelength.

    Returns ``speed`` (D/L per cycle, + = toward the head), ``small_amplitude`` (the same with
    ``1 - <cos theta>`` replaced by ``<theta^2>/2``), ``analytic`` (:func:`wheel_speed_analytic`), the two parts
    ``geometric = (1 - <(1+eps) cos theta>)/n`` and ``surface = (stretch_c - 1)/n`` (both signed with the
    direction), ``mean_cos``, ``theta_amplitude`` A (rad), the contact curvature ``kappa_contact`` (1/m, < 0: bottom
    convex), ``eps_contact``, ``offset_contact`` (m) and ``surface_strain`` = stretch of the bottom face at the
    contact - 1.
    """
    wave = _wave(wave, amplitude, n_waves, alpha, direction)
    n = float(wave.n_waves)
    lam = length / n
    sigma = np.arange(n_grid) * lam / n_grid
    kappa, eps = pitch_fields(wave, sigma / length, 0.0, height, width)
    sh = steady_wave(kappa, eps, wavelength=lam, height=height, poisson=poisson)
    sign = float(wave.direction)
    if not sh["kappa_bottom"] < 0:
        raise RuntimeError("the lowest point is not a trough with a convex bottom face")
    geometric = (1.0 - sh["mean_cos"]) / n
    surface = (sh["stretch_bottom"] - 1.0) / n
    small = (0.5 * sh["mean_theta2"]) / n + surface
    return dict(speed=sign * (geometric + surface), small_amplitude=sign * small,
                analytic=sign * wheel_speed_analytic(wave.amplitude, n, alpha=wave.alpha, length=length,
                                                     height=height, poisson=poisson),
                geometric=sign * geometric, surface=sign * surface, mean_cos=sh["mean_cos"],
                theta_amplitude=sh["theta_amplitude"], kappa_contact=sh["kappa_bottom"],
                eps_contact=sh["eps_bottom"], offset_contact=sh["offset_bottom"],
                surface_strain=sh["stretch_bottom"] - 1.0, extent=sh["extent"], n_waves=n)


def wheel_poisson_sensitivity(wave=None, *, poissons=(-0.3, 0.0, 0.3), amplitude: float = 0.2,
                              n_waves: float = 2.0, length: float = 1.0, height: float = 0.05,
                              n_grid: int = 4096) -> dict:
    """No-slip wheel speed (D/L per cycle) at each Poisson ratio of ``poissons`` with the contact offset
    ``h/2 + nu kappa h^2/8`` (module docstring, section 3); ``spread = (max - min) / |speed(nu = 0)|`` and the
    analytic spread ``2 max|nu| (1 + alpha)^2 T^2 / 8 / (n |D0| / L)``.  Other arguments as :func:`wheel_no_slip`."""
    wave = _wave(wave, amplitude, n_waves, 1.0, 1)
    speeds = {float(nu): wheel_no_slip(wave, length=length, height=height, poisson=nu, n_grid=n_grid)["speed"]
              for nu in poissons}
    base = wheel_no_slip(wave, length=length, height=height, poisson=0.0, n_grid=n_grid)["speed"]
    vals = np.array(list(speeds.values()))
    nu_range = max(poissons) - min(poissons)
    analytic = nu_range * (1 + wave.alpha) ** 2 * wave.amplitude**2 / 8 / (wave.n_waves * abs(base))
    return dict(speeds=speeds, speed_nu0=base, spread=float((vals.max() - vals.min()) / abs(base)),
                spread_analytic=float(analytic))


# ------------------------------------------------------------------------------------------ chain geometry
def chain_shape(wave, t_bar: float, *, n_segments: int, length: float = 1.0, height: float = 0.05,
                width: float = 0.05, closed: bool = False, rest_curvature: float = 0.0, face: str = "bottom",
                curvature_per: str = "material", close_gap: bool = True) -> dict:
    """Body-frame shape of the chain of ``n_segments`` rigid boxes at ``t_bar`` (periods), in the x-z plane.

    Box ``i`` (``i = 0`` at the tail) has the angle ``theta_i`` (box 0 along +x), length ``ds (1 + eps(s_{i+1/2}))``,
    ``ds = length / n_segments`` (m); the joint at ``s_j = j ds`` turns by ``q_j = (rest_curvature + kappa(s_j)) ds``
    (rad; ``theta_i = -sum_{j <= i} q_j``), times ``1 + eps(s_j)`` with ``curvature_per="current"``.  ``closed=True``:
    a ring, joints at ``j = 0 .. N-1`` (joint 0 between the last box and the first), ``rest_curvature`` (1/m) e.g.
    ``2 pi / L``; its closure gap (tangent, rad, and end-to-start position, m) is reported as ``gap_naive`` and, with
    ``close_gap``, removed by the minimum-norm Gauss-Newton correction of the joint angles (``gap_closed``).

    Returns ``nodes`` (N+1, 2) (m), ``theta`` (N,), ``points`` (2N, 2): the two corners of each box on the face
    ``face`` ("bottom": ``r - (h/2) n``, "top": ``r + (h/2) n``; order: left, right corner of box 0, box 1, ...),
    ``com`` (2,) (mean of the box centres), ``q`` (joint angles) and the gaps.
    """
    N = int(n_segments)
    ds = length / N
    j = np.arange(N) if closed else np.arange(1, N)
    kj, ej = pitch_fields(wave, j / N, t_bar, height, width)
    _, eseg = pitch_fields(wave, (np.arange(N) + 0.5) / N, t_bar, height, width)
    q = (rest_curvature + kj) * ds
    if curvature_per == "current":
        q = q * (1.0 + ej)
    elif curvature_per != "material":
        raise ValueError("curvature_per must be 'material' or 'current'")
    ell = ds * (1.0 + eseg)

    def build(q):
        inner = q[1:] if closed else q
        theta = -np.concatenate([[0.0], np.cumsum(inner)])
        steps = ell[:, None] * np.stack([np.cos(theta), np.sin(theta)], axis=1)
        nodes = np.vstack([[0.0, 0.0], np.cumsum(steps, axis=0)])
        return theta, nodes

    def gap(q, theta, nodes):
        turn = float(np.sum(q))
        return np.array([turn - 2 * math.pi * round(turn / (2 * math.pi)), *(nodes[-1] - nodes[0])])

    theta, nodes = build(q)
    gap_naive = gap(q, theta, nodes) if closed else None
    gap_closed = gap_naive
    if closed and close_gap:
        g = gap_naive
        for _ in range(20):
            if np.abs(g).max() < 1e-15 * max(1.0, length):
                break
            # d theta_i / d q_j = -1 for 1 <= j <= i; d node_N / d theta_i = ell_i (-sin, cos) theta_i
            dn = ell[:, None] * np.stack([-np.sin(theta), np.cos(theta)], axis=1)
            tail = np.cumsum(dn[::-1], axis=0)[::-1]  # sum over i >= j
            J = np.zeros((3, N))
            J[0] = 1.0
            J[1:, 1:] = -tail[1:].T
            q = q - J.T @ np.linalg.solve(J @ J.T, g)
            theta, nodes = build(q)
            g = gap(q, theta, nodes)
        gap_closed = g
    normal = np.stack([-np.sin(theta), np.cos(theta)], axis=1)
    off = {"bottom": -0.5, "top": 0.5}[face] * height
    points = np.empty((2 * N, 2))
    points[0::2] = nodes[:-1] + off * normal
    points[1::2] = nodes[1:] + off * normal
    com = 0.5 * (nodes[:-1] + nodes[1:]).mean(axis=0)
    return dict(nodes=nodes, theta=theta, points=points, com=com, q=q, ell=ell, ds=ds,
                gap_naive=gap_naive, gap_closed=gap_closed)


# --------------------------------------------------------------------------------- quasi-static placement
def settle(points: np.ndarray, com: np.ndarray, phi: float, *, tol: float | None = None) -> tuple[float, np.ndarray]:
    """Rest orientation of a rigid body on flat ground, reached from orientation ``phi`` (rad, counter-clockwise;
    world = ``R(phi)`` body) by tipping about its lowest point toward its centre of mass ``com`` until the lowest
    points straddle it (exact descent of ``U(phi) = max_i depth_i``, one hull vertex at a time).

    ``points`` (M, 2) and ``com`` (2,) in body coordinates (m).  Returns ``(phi, supports)``: the indices of the
    points at the lowest level (within ``tol``, default ``TIE`` times the body size)."""
    a = points[:, 0] - com[0]
    b = points[:, 1] - com[1]
    size = float(np.hypot(a, b).max())
    tol = TIE * size if tol is None else tol
    for _ in range(4 * len(a) + 20):
        c, s = math.cos(phi), math.sin(phi)
        depth = -(s * a + c * b)  # depth below the COM
        xw = c * a - s * b  # horizontal offset from the COM
        sup = np.flatnonzero(depth >= depth.max() - tol)
        lo, hi = xw[sup].min(), xw[sup].max()
        if lo <= tol and hi >= -tol:
            return phi, sup
        if hi < 0:  # COM to the right of every support: rotate clockwise about the rightmost one
            p, sgn = sup[np.argmax(xw[sup])], -1.0
        else:
            p, sgn = sup[np.argmin(xw[sup])], 1.0
        da, db = a - a[p], b - b[p]
        u = phi + np.arctan2(db, da)
        delta = np.mod(-sgn * u, math.pi)
        delta[np.hypot(da, db) < tol] = np.inf
        delta[sup] = np.where(delta[sup] < 1e-9, delta[sup] + math.pi, delta[sup])
        phi = phi + sgn * float(delta.min())
    raise RuntimeError("settle: no rest orientation found")


def _support_loads(x: np.ndarray) -> np.ndarray:
    """Load fractions of the supports at horizontal offsets ``x`` from the COM (m): 1 support: 1; 2: lever rule;
    more: equal springs (Winkler), dropping pulling supports."""
    active = np.ones(x.size, dtype=bool)
    while True:
        xa = x[active]
        m = xa.size
        loads = np.zeros(x.size)
        var = float(np.sum((xa - xa.mean()) ** 2))
        if m == 1 or var <= 1e-30:
            loads[active] = 1.0 / m
            return loads
        loads[active] = 1.0 / m + (0.0 - xa.mean()) * (xa - xa.mean()) / var
        if np.all(loads[active] >= -1e-12):
            return np.clip(loads, 0.0, None) / np.clip(loads, 0.0, None).sum()
        worst = np.flatnonzero(active)[np.argmin(loads[active])]
        active[worst] = False


def _weighted_median(values: np.ndarray, weights: np.ndarray) -> float:
    order = np.argsort(values)
    v, w = values[order], weights[order]
    cum = np.cumsum(w) / w.sum()
    k = int(np.searchsorted(cum, 0.5 - 1e-12))
    if abs(cum[k] - 0.5) < 1e-12 and k + 1 < v.size:
        return 0.5 * (v[k] + v[k + 1])
    return float(v[k])


def quasi_static(shape_fn, *, n_steps: int, n_cycles: int, friction: str = "coulomb", mu: float = 0.4,
                 phi0: float = 0.0, chord_fn=None, labels=None, length: float = 1.0) -> dict:
    """Advance a deforming rigid-body placement quasi-statically over ``n_cycles`` periods of ``n_steps`` steps.

    ``shape_fn(t_bar) -> dict(points=(M, 2), com=(2,), nodes=...)`` (body frame, m).  Orientation: :func:`settle` from
    the previous one (``phi0`` at the start), or, with ``chord_fn(shape) -> (2,)``, the orientation that makes that
    vector horizontal (an infinite periodic chain; equal loads on the lowest points).  Horizontal step: Coulomb balance
    (``friction="coulomb"``, load-weighted median) or the load-weighted mean (``"no_slip"``), see the module
    docstring.  ``mu`` only scales the reported dissipation.  ``labels`` (M,) names each point's class for the slip
    report.

    Returns ``com`` (steps+1, 2) world COM (m), ``phi`` (rad), ``speeds`` (COM x displacement / ``length`` per
    cycle), and per class of ``labels``: ``support_fraction`` (of the steps), ``slip_fraction`` (steps on which a
    support of that class slipped), ``slip_per_cycle`` (sum |slip| / L per cycle, last cycle), plus
    ``dissipation`` (sum mu N_i |slip_i| / (W L), last cycle), ``mismatch`` (max |a_i + v| / L, the inconsistency of
    no-slip) and ``consistent_fraction`` (steps with mismatch < 1e-9).
    """
    total = n_steps * n_cycles
    labels = None if labels is None else np.asarray(labels)
    X = 0.0
    phi = phi0
    coms, phis, nodes_w = [], [], []
    prev = None
    classes = [] if labels is None else sorted(set(labels.tolist()))
    sup_count = {c: 0 for c in classes}
    slip_count = {c: 0 for c in classes}
    slip_len = {c: 0.0 for c in classes}
    dissipation = 0.0
    mismatch = 0.0
    consistent = 0
    last_start = n_steps * (n_cycles - 1)
    for k in range(total + 1):
        sh = shape_fn(k / n_steps)
        P, G = sh["points"], sh["com"]
        if chord_fn is None:
            phi, sup = settle(P, G, phi)
        else:
            ch = chord_fn(sh)
            phi = -math.atan2(ch[1], ch[0])
            zz = P @ rotation_2d(phi).T
            size = float(np.hypot(*(P - G).T).max())
            sup = np.flatnonzero(zz[:, 1] <= zz[:, 1].min() + TIE * size)
        R = rotation_2d(phi)
        Pw = P @ R.T
        Gw = R @ G
        Z = -Pw[:, 1].min()
        if prev is not None:
            psup, ploads, pPw = prev
            a = Pw[psup, 0] - pPw[psup, 0]
            if friction == "coulomb":
                v = _weighted_median(-a, ploads)
            elif friction == "no_slip":
                v = float(np.sum(-a * ploads))
            else:
                raise ValueError("friction must be 'coulomb' or 'no_slip'")
            X += v
            slip = a + v
            mism = float(np.abs(slip).max()) / length
            mismatch = max(mismatch, mism)
            consistent += mism < 1e-9
            slipping = np.abs(slip) > 1e-12 * length
            if labels is not None:
                for c in classes:
                    here = labels[psup] == c
                    if here.any():
                        sup_count[c] += 1
                        slip_count[c] += bool(np.any(slipping & here))
                        if k > last_start:
                            slip_len[c] += float(np.abs(slip[here]).sum()) / length
            if k > last_start:
                dissipation += mu * float(np.sum(ploads * np.abs(slip))) / length
        xs = Pw[sup, 0] - Gw[0]
        loads = np.full(sup.size, 1.0 / sup.size) if chord_fn is not None else _support_loads(xs)
        prev = (sup, loads, Pw)
        coms.append(Gw + np.array([X, Z]))
        phis.append(phi)
        nodes_w.append(sh["nodes"] @ R.T + np.array([X, Z]))
    coms = np.array(coms)
    speeds = [(coms[(c + 1) * n_steps, 0] - coms[c * n_steps, 0]) / length for c in range(n_cycles)]
    return dict(com=coms, phi=np.array(phis), nodes=nodes_w, speeds=speeds, speed=speeds[-1],
                support_fraction={c: sup_count[c] / total for c in classes},
                slip_fraction={c: slip_count[c] / total for c in classes},
                slip_per_cycle=slip_len, dissipation=dissipation, mismatch=mismatch,
                consistent_fraction=consistent / total)


# ------------------------------------------------------------------------------------ 2. finite beam
def wheel_quasi_static(wave=None, *, amplitude: float = 0.2, n_waves: float = 2.0, alpha: float = 1.0,
                       direction: int = 1, n_segments: int = 20, mu: float = 0.4, length: float = 1.0,
                       height: float = 0.05, width: float = 0.05, n_steps: int = 1000, n_cycles: int = 2,
                       friction: str = "coulomb", periodic: bool = False) -> dict:
    """Quasi-static rolling of the finite beam (chain of ``n_segments`` boxes) on its bottom corners over
    ``n_cycles`` periods (module docstring, section 2).

    Wave as :func:`wheel_no_slip`; ``mu`` friction coefficient (static = kinetic; the motion does not depend on it),
    ``friction`` "coulomb" or "no_slip", ``periodic=True``: the infinite chain (needs ``n_segments / n`` integer).
    Returns the dict of :func:`quasi_static` (``speed``: D/L of the last cycle, + = toward the head) with the point
    classes "tail" (the tail box's outer bottom corner), "head" (the head box's) and "interior" (all other corners:
    the troughs).
    """
    wave = _wave(wave, amplitude, n_waves, alpha, direction)
    N = int(n_segments)
    labels = np.array(["interior"] * (2 * N), dtype=object)
    labels[0], labels[-1] = "tail", "head"
    per = N / wave.n_waves
    chord_fn = None
    if periodic:
        if abs(per - round(per)) > 1e-9:
            raise ValueError("periodic=True needs n_segments / n_waves to be an integer")
        m = int(round(per))
        chord_fn = lambda sh: sh["nodes"][m] - sh["nodes"][0]  # noqa: E731

    def shape(t):
        return chain_shape(wave, t, n_segments=N, length=length, height=height, width=width)

    s0 = shape(0.0)
    ch = s0["nodes"][-1] - s0["nodes"][0]
    out = quasi_static(shape, n_steps=n_steps, n_cycles=n_cycles, friction=friction, mu=mu,
                       phi0=-math.atan2(ch[1], ch[0]), chord_fn=chord_fn, labels=labels, length=length)
    out.update(n_segments=N, mu=mu, periodic=periodic)
    return out


# --------------------------------------------------------------------------------------------- 4. ring
def ring_contact_analytic(amplitude: float = 0.2, alpha: float = 0.5, n_waves: float = 2.0, *, length: float = 1.0,
                          height: float = 0.05) -> dict:
    """Analytic contact of the steady ring (flattest point, ``sin phi = -1``): ``K_c = 2 pi / L - (1 + alpha) T / h``
    (1/m per material length), ``eps_c = -(1 - alpha) T / 2``, outer-face stretch ``1 + eps_c + K_c h / 2`` and the
    no-slip distance per cycle ``|D| / L = stretch / n``."""
    T = amplitude
    K = 2 * math.pi / length - (1 + alpha) * T / height
    eps = -(1 - alpha) * T / 2
    stretch = 1 + eps + K * height / 2
    return dict(kappa_contact=K, eps_contact=eps, stretch=stretch, distance=stretch / n_waves)


def _principal_angle(nodes: np.ndarray) -> float:
    d = nodes[:-1] - nodes[:-1].mean(axis=0)
    c = d.T @ d
    _, v = np.linalg.eigh(c)
    return math.atan2(v[1, 1], v[0, 1])


def ring_rolling(wave=None, *, amplitude: float = 0.2, alpha: float = 0.5, n_waves: float = 2.0,
                 direction: int = 1, length: float = 1.0, height: float = 0.05, width: float = 0.05,
                 n_segments: int = 40, n_steps: int = 800, n_cycles: int = 2, friction: str = "coulomb",
                 n_fine: int = 2000) -> dict:
    """The ring (RingWheel, Fig 7c; module docstring, section 4): circumference ``length`` (m), stress-free circle,
    outer = top face, curvature ``2 pi / L + kappa`` per material length, centre line stretched by ``1 + eps``.

    Returns ``estimate`` (no-slip tank-tread distance per cycle / L, signed in world x; the ring is built with ``s``
    running clockwise, so the wave runs toward -x along the ground contact), computed from the steady ring of
    ``n_fine`` segments settled on the ground (contact found numerically); ``contact`` (its ``kappa``, ``eps``,
    ``s_bar``); ``quasi_static`` speed of the ``n_segments`` chain rolling on its outer corners (``friction`` as in
    :func:`quasi_static`); ``shape_rotation`` (rad per cycle of the principal axis: the shape frame) and
    ``material_rotation`` (rad per cycle of box 0); the closure gaps ``gap_naive`` / ``gap_closed`` of the chain and,
    for comparison, ``gap_current`` of the curvature read per current length.
    """
    wave = _wave(wave, amplitude, n_waves, alpha, direction)
    n = float(wave.n_waves)
    rest = 2 * math.pi / length
    kw = dict(length=length, height=height, width=width, closed=True, rest_curvature=rest, face="top")
    # no-slip estimate from the steady (fine) ring
    fine = chain_shape(wave, 0.0, n_segments=n_fine, **kw)
    phi, sup = settle(fine["points"], fine["com"], 0.0)
    ic = int(sup[0])
    seg = ic // 2
    s_c = (seg + (ic % 2)) / n_fine
    kc, ec = pitch_fields(wave, np.array([s_c]), 0.0, height, width)
    K = rest + float(kc[0])
    stretch = 1 + float(ec[0]) + K * height / 2
    t_world = rotation_2d(phi) @ np.array([math.cos(fine["theta"][seg]), math.sin(fine["theta"][seg])])
    estimate = wave.direction * stretch * t_world[0] / n
    # quasi-static chain
    N = int(n_segments)

    def shape(t):
        return chain_shape(wave, t, n_segments=N, **kw)

    qs = quasi_static(shape, n_steps=n_steps, n_cycles=n_cycles, friction=friction, phi0=0.0,
                      labels=np.array(["outer"] * (2 * N), dtype=object), length=length)
    pa = np.unwrap(2 * np.array([_principal_angle(nd) for nd in qs["nodes"]])) / 2
    last = slice(n_steps * (n_cycles - 1), None)
    s0 = shape(0.0)
    cur = chain_shape(wave, 0.0, n_segments=N, curvature_per="current", **kw)
    return dict(estimate=estimate, stretch=stretch, contact=dict(kappa=K, eps=float(ec[0]), s_bar=s_c),
                quasi_static=qs["speed"], quasi_static_run=qs,
                shape_rotation=float(pa[-1] - pa[n_steps * (n_cycles - 1)]),
                shape_angle_range=float(np.ptp(pa[last])),
                material_rotation=float(qs["phi"][-1] - qs["phi"][n_steps * (n_cycles - 1)]),
                gap_naive=s0["gap_naive"], gap_closed=s0["gap_closed"], gap_current=cur["gap_naive"],
                gap_current_closed=cur["gap_closed"])


# ------------------------------------------------------------------------------------- 5. between two walls
def wall_climb_no_slip(wave=None, *, gap: float | None = None, amplitude: float = 0.2, n_waves: float = 2.0,
                       alpha: float = 1.0, direction: int = 1, length: float = 1.0, height: float = 0.05,
                       width: float = 0.05, n_grid: int = 4096) -> dict:
    """No-slip climbing speed of the beam standing between two walls (module docstring, section 5).

    ``gap`` (m): distance between the walls; None = the free outer extent ``w_0`` (touching, unsqueezed).  For
    ``h < gap < w_0`` the curvature is scaled by ``scale`` (bisection) so that the outer extent equals ``gap``.
    Returns ``speed`` (D/L per cycle, + = toward the head = up for a head-up beam; the mean of the two walls' values
    when they differ), ``speed_top_wall`` / ``speed_bottom_wall`` (the speed each wall's no-slip would give),
    ``consistent`` (both equal), ``free_extent`` (m), ``scale`` and ``contact`` False when ``gap >= w_0``
    (speed 0).
    """
    wave = _wave(wave, amplitude, n_waves, alpha, direction)
    n = float(wave.n_waves)
    lam = length / n
    sigma = np.arange(n_grid) * lam / n_grid
    kappa, eps = pitch_fields(wave, sigma / length, 0.0, height, width)

    def shape(scale):
        return steady_wave(scale * kappa, eps, wavelength=lam, height=height)

    free = shape(1.0)["extent"]
    if gap is None:
        gap = free
    if gap <= height:
        raise ValueError(f"gap={gap} must exceed the beam height h={height}")
    if gap > free * (1 + 1e-12):
        return dict(speed=0.0, speed_top_wall=0.0, speed_bottom_wall=0.0, consistent=True, free_extent=free,
                    gap=gap, scale=1.0, contact=False)
    lo, hi = 0.0, 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if shape(mid)["extent"] > gap:
            hi = mid
        else:
            lo = mid
    scale = 0.5 * (lo + hi) if gap < free else 1.0
    sh = shape(scale)
    sign = float(wave.direction)
    geometric = 1.0 - sh["mean_cos"]
    vb = sign * (geometric + sh["stretch_bottom"] - 1.0) / n
    vt = sign * (geometric + sh["stretch_top"] - 1.0) / n
    return dict(speed=0.5 * (vb + vt), speed_top_wall=vt, speed_bottom_wall=vb,
                consistent=bool(abs(vb - vt) < 1e-9), free_extent=free, gap=gap, scale=scale, contact=True,
                theta_amplitude=sh["theta_amplitude"])


# ------------------------------------------------------------------------------------------------ summary
def summary(n_steps: int = 2000) -> dict:
    """The headline numbers at the paper's values (n = 2, T_max = 0.2, h = 0.05 m, L = 1 m): wheel closed form,
    small amplitude, finite beam (mu = 0.4, N = 20 and 40, ``n_steps`` per cycle) against the periodic chains of the
    same N and of N = 200, Poisson spread, ring, wall (free and squeezed to gaps of 0.14 / 0.12 / 0.10 m)."""
    w = wheel_no_slip()
    out = dict(wheel=w["speed"], wheel_small=w["small_amplitude"], wheel_geometric=w["geometric"],
               wheel_surface=w["surface"])
    for N in (20, 40):
        fin = wheel_quasi_static(n_segments=N, n_steps=n_steps, mu=0.4)
        out[f"finite_{N}"] = fin["speed"]
        out[f"finite_{N}_slip"] = fin["slip_fraction"]
        out[f"finite_{N}_support"] = fin["support_fraction"]
        out[f"finite_{N}_slip_per_cycle"] = fin["slip_per_cycle"]
        out[f"periodic_{N}"] = wheel_quasi_static(n_segments=N, n_steps=n_steps, periodic=True)["speed"]
    out["periodic_200"] = wheel_quasi_static(n_segments=200, n_steps=4000, n_cycles=1, periodic=True)["speed"]
    out["poisson"] = wheel_poisson_sensitivity()
    ring = ring_rolling()
    out["ring"] = {k: ring[k] for k in ("estimate", "quasi_static", "shape_rotation", "material_rotation",
                                        "gap_naive", "gap_current", "gap_current_closed")}
    wall = wall_climb_no_slip()
    out["wall"] = wall["speed"]
    out["wall_free_extent"] = wall["free_extent"]
    out["wall_squeezed"] = {g: wall_climb_no_slip(gap=g)["speed"] for g in (0.14, 0.12, 0.1)}
    return out


# --------------------------------------------------------------------------- a mode spec's reference values
# For the speed-error study's reference column (``BenchMode.formula`` names these): duck-typed over a mode spec.
def wheel_efficiency_for(spec) -> float:
    """Wheel: no-slip distance per cycle / L of the steady wave rolling on its troughs."""
    return abs(wheel_no_slip(spec.pattern, length=spec.length, height=spec.height, width=spec.width)["speed"])


def ring_efficiency_for(spec) -> float:
    """RingWheel: no-slip (tank-track) distance per cycle / L."""
    p = spec.pattern
    return ring_contact_analytic(p.amplitude, p.alpha, p.n_waves, length=spec.length, height=spec.height)["distance"]


def wall_climb_for(spec) -> float:
    """WallClimb: no-slip climb per cycle (m) of the wave squeezed to the gap."""
    r = wall_climb_no_slip(spec.pattern, gap=spec.structure.walls_gap, length=spec.length, height=spec.height,
                           width=spec.width)
    return r["speed"] * spec.length
