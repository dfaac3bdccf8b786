"""The paper's surface-strain fields and their conversion to per-segment curvature and axial strain.

Every pattern is a small frozen dataclass, callable as ``pattern(s_bar, t_bar) -> strains`` where ``strains`` has
shape ``(4, len(s_bar))`` in face order :data:`FACES` = (top, bottom, left, right); strains are dimensionless
(extension positive).  ``t_bar = t / P`` is time in periods and may exceed 1 (patterns are periodic unless stated).
Sign conventions are documented in :mod:`beamloco.actuation`.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Protocol

import numpy as np

FACES = ("top", "bottom", "left", "right")
TOP, BOTTOM, LEFT, RIGHT = range(4)


class Pattern(Protocol):
    """A surface-strain field: ``(s_bar, t_bar) -> strains[4, n]`` (faces in :data:`FACES` order)."""

    def __call__(self, s_bar: np.ndarray, t_bar: float) -> np.ndarray: ...


def check_range(name: str, value: float, lo: float, hi: float, lo_open: bool = False, hi_open: bool = False) -> None:
    """Raise ``ValueError`` naming ``name`` unless ``value`` is a number in the interval (``lo_open`` / ``hi_open``:
    open ends).  NaN and bools are refused; +inf only where the interval is closed at ``hi = inf`` ("off")."""
    number = isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(value, (bool, np.bool_))
    unbounded = number and hi == math.inf and not hi_open and value == math.inf
    if not number or not (math.isfinite(value) or unbounded):
        raise ValueError(f"{name}={value!r} must be a finite number")
    if not ((value > lo if lo_open else value >= lo) and (value < hi if hi_open else value <= hi)):
        lb, rb = "(" if lo_open else "[", ")" if hi_open else "]"
        raise ValueError(f"{name}={value!r} is outside the allowed range {lb}{lo:g}, {hi:g}{rb}")


def triangle(
    t_bar: np.ndarray | float, rise: float = 0.5, fall: float = 0.5, hold: float | None = None
) -> np.ndarray:
    """Periodic bend profile in [0, 1]: linear rise over ``rise`` periods, hold at 1, linear fall over ``fall``.

    With the defaults this is Fig 1b's triangle: ``2 t_bar`` for ``t_bar < 0.5`` and ``2 (1 - t_bar)`` after.
    ``hold=None`` holds for ``1 - rise - fall`` periods, so the fall ends with the period; a given ``hold`` starts the
    fall at ``rise + hold`` and keeps the profile at 0 (flat) from ``rise + hold + fall`` to the end of the period.
    A ``fall`` shorter than ``rise`` is the quick release of Fig 3d (release rate ``lambda = 1 / (fall P)``, full
    curvature per second; ``hold=0`` releases as soon as the full bend is reached) and a short ``rise`` the quick
    bend of Fig 3h.
    """
    tau = np.mod(np.asarray(t_bar, dtype=float), 1.0)
    end = 1.0 if hold is None else rise + hold + fall
    up = np.clip(tau / rise, 0.0, 1.0)
    down = np.clip((end - tau) / fall, 0.0, 1.0)
    return np.minimum(up, down)


@dataclasses.dataclass(frozen=True, kw_only=True)
class BendPattern:
    """Out-of-plane bending of the beam in two parts (Figs 1, 3, 4, 5).

    The upper surface is extended by ``T(t)`` and the lower one contracted by ``-T(t)``; a part of length ``l`` bent
    uniformly to central angle ``theta`` has curvature ``theta / l`` and therefore ``T = theta h / (2 l)``.
    Fig 1 (crawling) is the special case ``theta_tail = theta_head = theta_max / 2``: the whole beam is an arc of
    central angle ``theta(t) = 2 L T1 / h`` (see :func:`crawl_bend`).
    """

    theta_tail: float
    """Maximum central angle of the tail part, ``0 <= s_bar < split`` (rad); the paper's theta_L-max."""
    theta_head: float
    """Maximum central angle of the head part, ``split <= s_bar <= 1`` (rad); the paper's theta_R-max."""
    height: float
    """Beam height h (m), used to convert the angle into surface strain."""
    length: float
    """Beam length L (m)."""
    split: float = 0.5
    """Where the tail part ends, as a fraction of L."""
    rise: float = 0.5
    """Duration of the bending ramp, in periods."""
    fall: float = 0.5
    """Duration of the unbending (release) ramp, in periods; release rate ``lambda = 1 / (fall P)`` (1/s)."""
    hold: float | None = None
    """Time at full bend before the release starts, in periods; None = ``1 - rise - fall`` (the release ends with
    the period).  With a given hold the beam stays flat from ``rise + hold + fall`` to the end of the period."""

    def __post_init__(self) -> None:
        check_range("theta_tail", self.theta_tail, -4 * math.pi, 4 * math.pi)
        check_range("theta_head", self.theta_head, -4 * math.pi, 4 * math.pi)
        check_range("height", self.height, 0.0, math.inf, lo_open=True, hi_open=True)
        check_range("length", self.length, 0.0, math.inf, lo_open=True, hi_open=True)
        check_range("split", self.split, 0.0, 1.0, lo_open=True, hi_open=True)
        check_range("rise", self.rise, 0.0, 1.0, lo_open=True)
        check_range("fall", self.fall, 0.0, 1.0, lo_open=True)
        if self.rise + self.fall > 1.0 + 1e-12:
            raise ValueError(f"rise + fall = {self.rise + self.fall} exceeds one period")
        if self.hold is not None:
            check_range("hold", self.hold, 0.0, 1.0)
            total = self.rise + self.hold + self.fall
            if total > 1.0 + 1e-12:
                raise ValueError(f"rise + hold + fall = {total:g} exceeds one period")

    def max_strain(self) -> np.ndarray:
        """Peak upper-surface strain T_max of each part (tail, head)."""
        parts = np.array([self.split, 1.0 - self.split]) * self.length
        return np.array([self.theta_tail, self.theta_head]) * self.height / (2.0 * parts)

    def __call__(self, s_bar: np.ndarray, t_bar: float) -> np.ndarray:
        s_bar = np.asarray(s_bar, dtype=float)
        t_tail, t_head = self.max_strain()
        t1 = np.where(s_bar < self.split, t_tail, t_head) * triangle(t_bar, self.rise, self.fall, self.hold)
        strains = np.zeros((4, s_bar.size))
        strains[TOP] = t1
        strains[BOTTOM] = -t1
        return strains


def crawl_bend(theta_max: float, height: float, length: float) -> BendPattern:
    """Fig 1: ``T1 = T_max 2 t_bar`` (then ``T_max 2 (1 - t_bar)``) with ``T_max = theta_max h / (2 L)``."""
    return BendPattern(
        theta_tail=theta_max / 2, theta_head=theta_max / 2, height=height, length=length, split=0.5
    )


@dataclasses.dataclass(frozen=True, kw_only=True)
class TravellingWave:
    """Travelling sine wave of surface strain (Figs 2, 6, 7, 8, 12).

    ``plane="yaw"`` drives the lateral faces (in-plane bending, slithering): the left face gets
    ``T_max sin 2 pi (t_bar - n s_bar)`` and the right face ``-alpha T_max sin 2 pi (t_bar - n s_bar)``; the
    centre-line curvature is ``kappa_yaw = -(1 + alpha) T_max / d * sin(...)``, i.e. the paper's
    ``-kappa_max sin 2 pi (t_bar - s_bar)`` with ``kappa_max = 2 T_max / d`` for ``alpha = 1``.
    ``plane="pitch"`` drives top (``+``) and bottom (``-alpha``) faces instead (out-of-plane wave, Fig 7).
    The wave travels toward the head (+s) at ``L / (n P)``; ``direction=-1`` reverses it.

    ``alpha < 1`` (differential excitation, Fig 6a) leaves a mean axial strain ``(1 - alpha) T / 2`` on the centre
    line besides the curvature ``(1 + alpha) T / d``: the beam extends where one sign of bend passes and contracts
    where the other does (:meth:`axial_amplitude`), which is what makes it turn.

    ``opposed=True`` (spinning, Fig 6d): the head half ``s_bar >= 1/2`` carries the tail half's field turned by
    180 degrees about the vertical through the beam's middle, ``strains(s_bar) = swap_lateral(strains_tail(1 -
    s_bar))``: its wave runs the other way (head -> middle) and its strong face is the other lateral face.  Only
    that point symmetry makes the halves' thrusts cancel and their turning moments add; the mirror image (wave
    reversed, faces kept) would cancel the moments as well and cannot spin.
    """

    amplitude: float
    """T_max, peak surface strain of the first face (dimensionless)."""
    n_waves: float = 1.0
    """Number of wavelengths along the body, n (wavelength L / n)."""
    plane: str = "yaw"
    """"yaw" (lateral faces, in-plane bending) or "pitch" (top/bottom faces, out-of-plane bending)."""
    alpha: float = 1.0
    """Amplitude ratio of the second face, 0 <= alpha <= 1 (Fig 6a); alpha < 1 shifts the neutral plane."""
    direction: int = 1
    """+1: wave travels tail -> head (cyan -> orange); -1: head -> tail."""
    opposed: bool = False
    """True: the head half carries the tail half's field turned by 180 degrees about the middle (Fig 6d, spinning)."""

    def __post_init__(self) -> None:
        check_range("amplitude", self.amplitude, -1.0, 1.0)
        check_range("n_waves", self.n_waves, 0.0, 50.0, lo_open=True)
        check_range("alpha", self.alpha, 0.0, 1.0)
        if self.plane not in ("yaw", "pitch"):
            raise ValueError(f"plane={self.plane!r} must be 'yaw' or 'pitch'")
        if self.direction not in (1, -1):
            raise ValueError(f"direction={self.direction!r} must be +1 or -1")
        if not isinstance(self.opposed, (bool, np.bool_)):
            raise ValueError(f"opposed={self.opposed!r} must be True or False")

    def _phase(self, s_bar: np.ndarray, t_bar: float) -> tuple[np.ndarray, np.ndarray]:
        """Wave phase ``2 pi (t_bar - direction n s')`` and the head-half flag, with ``s' = 1 - s_bar`` on an
        opposed head half."""
        s_bar = np.asarray(s_bar, dtype=float).ravel()
        turned = (s_bar >= 0.5) if self.opposed else np.zeros(s_bar.shape, dtype=bool)
        s_src = np.where(turned, 1.0 - s_bar, s_bar)
        return 2.0 * np.pi * (t_bar - self.direction * self.n_waves * s_src), turned

    def wave(self, s_bar: np.ndarray, t_bar: float) -> np.ndarray:
        """``sin 2 pi (t_bar - direction n s_bar)`` (``s_bar -> 1 - s_bar`` on an opposed head half)."""
        return np.sin(self._phase(s_bar, t_bar)[0])

    def _faces(self, w: np.ndarray, turned: np.ndarray) -> np.ndarray:
        strains = np.zeros((4, w.size))
        first, second = (LEFT, RIGHT) if self.plane == "yaw" else (TOP, BOTTOM)
        strong, weak = w, -self.alpha * w
        if self.opposed and self.plane == "yaw":  # the 180-degree turn about the vertical swaps the lateral faces
            strong, weak = np.where(turned, weak, strong), np.where(turned, strong, weak)
        strains[first] = strong
        strains[second] = weak
        return strains

    def __call__(self, s_bar: np.ndarray, t_bar: float) -> np.ndarray:
        phase, turned = self._phase(s_bar, t_bar)
        return self._faces(self.amplitude * np.sin(phase), turned)

    def rate(self, s_bar: np.ndarray, t_bar: float) -> np.ndarray:
        """Time derivative of the face strains, ``d strains / d t_bar`` (per period), shape ``(4, n)``: exact."""
        phase, turned = self._phase(s_bar, t_bar)
        return self._faces(2.0 * np.pi * self.amplitude * np.cos(phase), turned)

    def axial_amplitude(self) -> float:
        """Peak mean axial strain of the centre line, ``|1 - alpha| |T_max| / 2`` (0 for the symmetric wave)."""
        return 0.5 * abs(1.0 - self.alpha) * abs(self.amplitude)


@dataclasses.dataclass(frozen=True, kw_only=True)
class SquareWave:
    """Travelling square wave of surface strain (Fig 9): a region of length ``delta = region L`` sweeps the beam once
    per period, strain ``T_max`` inside it and none outside.

    ``H(s_bar, t_bar) = 1`` where ``(1 + region) (t_bar - n) - s_bar`` lies in ``(0, region]`` (``n`` = whole periods,
    ``s_bar`` measured from the tail; from the head for ``direction = -1``): the region enters at the tail at the
    start of each period and leaves at the head at its end, travelling at ``v = (1 + region) L / P``.  The paper's
    Fig 9e is ``region = 1/3``: ``4 (t_bar - n) - 3 s_bar in (0, 1]``, ``v = delta / (P / 4)``.

    ``surfaces="opposite"`` (Fig 9a): top ``+T``, bottom ``-T`` -- bending, curvature ``2 T / h`` (turning over).
    ``surfaces="same"`` (Fig 9c): top and bottom both ``+T`` -- pure axial strain ``T`` (squirming).
    ``profile="uniform"``: ``T = T_max`` over the whole region (Figs 9a-e).  ``profile="extend-middle"`` (creeping,
    Figs 9f-g, as read here): ``+T_max`` on the region's middle half and ``-T_max`` on its two outer quarters, so that
    with ``surfaces="opposite"`` the region bends into a bump whose net turning angle is zero (the beam ahead of and
    behind it stays parallel to the ground) and with ``"same"`` it is an extension flanked by contractions of zero
    net length change.
    ``plane="yaw"`` puts the field on the left (first) and right faces instead of top and bottom.
    """

    amplitude: float
    """T_max, strain of the first face inside the region (dimensionless, extension positive)."""
    region: float = 1.0 / 3.0
    """Region length delta / L, in (0, 1]; the paper's 1/3."""
    surfaces: str = "opposite"
    """``"opposite"``: the second face gets ``-T`` (bending); ``"same"``: ``+T`` (axial strain)."""
    profile: str = "uniform"
    """``"uniform"`` or ``"extend-middle"`` (see the class docstring)."""
    plane: str = "pitch"
    """``"pitch"``: top (first) / bottom faces; ``"yaw"``: left (first) / right faces."""
    direction: int = 1
    """+1: the region travels tail -> head (cyan -> orange); -1: head -> tail."""

    def __post_init__(self) -> None:
        check_range("amplitude", self.amplitude, -1.0, 1.0)
        check_range("region", self.region, 0.0, 1.0, lo_open=True)
        if self.surfaces not in ("opposite", "same"):
            raise ValueError(f"surfaces={self.surfaces!r} must be 'opposite' (bending) or 'same' (axial)")
        if self.profile not in ("uniform", "extend-middle"):
            raise ValueError(f"profile={self.profile!r} must be 'uniform' or 'extend-middle'")
        if self.plane not in ("yaw", "pitch"):
            raise ValueError(f"plane={self.plane!r} must be 'yaw' or 'pitch'")
        if self.direction not in (1, -1):
            raise ValueError(f"direction={self.direction!r} must be +1 or -1")

    @property
    def speed(self) -> float:
        """Travelling speed of the region, in body lengths per period: ``1 + region`` (the paper's
        ``v = delta / (P / 4)`` at ``region = 1/3``)."""
        return 1.0 + self.region

    def profile_at(self, s_bar: np.ndarray, t_bar: float) -> np.ndarray:
        """``H`` (and the creeping profile's -1 flanks): +1 / -1 / 0 at each ``s_bar``."""
        s_bar = np.asarray(s_bar, dtype=float).ravel()
        s_src = s_bar if self.direction == 1 else 1.0 - s_bar
        tau = float(t_bar) - math.floor(float(t_bar))
        u = self.speed * tau - s_src  # position behind the region's front, in L: (0, region] is inside
        inside = (u > 0.0) & (u <= self.region)
        if self.profile == "uniform":
            return inside.astype(float)
        x = u / self.region  # 0 at the front, 1 at the back
        middle = (x > 0.25) & (x <= 0.75)
        return np.where(inside, np.where(middle, 1.0, -1.0), 0.0)

    def __call__(self, s_bar: np.ndarray, t_bar: float) -> np.ndarray:
        f = self.amplitude * self.profile_at(s_bar, t_bar)
        strains = np.zeros((4, f.size))
        first, second = (TOP, BOTTOM) if self.plane == "pitch" else (LEFT, RIGHT)
        strains[first] = f
        strains[second] = -f if self.surfaces == "opposite" else f
        return strains

    def axial_amplitude(self) -> float:
        """Peak axial strain of the centre line: ``|T_max|`` for ``surfaces="same"``, 0 for bending."""
        return abs(self.amplitude) if self.surfaces == "same" else 0.0


@dataclasses.dataclass(frozen=True, kw_only=True)
class HelixWave:
    """The helical wave of Fig 8: the slithering wave on the lateral faces plus the same wave on the top / bottom
    faces a quarter period later (``lag = 1/4``), so the beam bends in both planes at once.

    Left face ``T sin phi``, right face ``-T sin phi``, top face ``T sin(phi - 2 pi lag)``, bottom its negative, with
    ``phi = 2 pi (t_bar - direction n s_bar)``.  At ``lag = 1/4`` the curvature vector has the constant magnitude
    ``kappa = 2 T / h`` (h = d) and turns about the centre line at ``2 pi n / L`` per metre: a centre line with
    bending-only joints then takes the shape of a helix of curvature ``kappa`` and torsion ``2 pi n / L`` (radius
    ``kappa / (kappa^2 + k^2)``), which the wave screws along the body.

    ``head_amplitude`` (Fig 8c, climbing round a pillar, "for better twine"): ``T`` on the head's last half
    wavelength, ``s_bar > 1 - 1 / (2 n)``, instead of ``amplitude``.
    """

    amplitude: float
    """T_max, peak surface strain of each face (dimensionless)."""
    n_waves: float = 2.0
    """Number of wavelengths along the body, n (wavelength L / n)."""
    lag: float = 0.25
    """Delay of the top / bottom wave behind the lateral one, in periods (the paper's P / 4)."""
    direction: int = 1
    """+1: wave travels tail -> head (cyan -> orange); -1: head -> tail."""
    head_amplitude: float | None = None
    """T_max on the head's last half wavelength (None: ``amplitude`` everywhere)."""

    def __post_init__(self) -> None:
        check_range("amplitude", self.amplitude, -1.0, 1.0)
        check_range("n_waves", self.n_waves, 0.0, 50.0, lo_open=True)
        check_range("lag", self.lag, -1.0, 1.0)
        if self.direction not in (1, -1):
            raise ValueError(f"direction={self.direction!r} must be +1 or -1")
        if self.head_amplitude is not None:
            check_range("head_amplitude", self.head_amplitude, -1.0, 1.0)

    def amplitudes(self, s_bar: np.ndarray) -> np.ndarray:
        """T_max at each ``s_bar``: ``head_amplitude`` on the head's last half wavelength, else ``amplitude``."""
        s_bar = np.asarray(s_bar, dtype=float).ravel()
        if self.head_amplitude is None:
            return np.full(s_bar.shape, float(self.amplitude))
        return np.where(s_bar > 1.0 - 0.5 / self.n_waves, self.head_amplitude, self.amplitude)

    def _phase(self, s_bar: np.ndarray, t_bar: float) -> np.ndarray:
        return 2.0 * np.pi * (t_bar - self.direction * self.n_waves * np.asarray(s_bar, dtype=float).ravel())

    def _faces(self, s_bar: np.ndarray, t_bar: float, wave, scale: float) -> np.ndarray:
        """``scale * T * wave(phase)`` on the left face, ``wave(phase - 2 pi lag)`` on the top, minus on the
        opposite faces."""
        phase, amp = self._phase(s_bar, t_bar), scale * self.amplitudes(s_bar)
        strains = np.empty((4, phase.size))
        strains[LEFT] = amp * wave(phase)
        strains[RIGHT] = -strains[LEFT]
        strains[TOP] = amp * wave(phase - 2.0 * np.pi * self.lag)
        strains[BOTTOM] = -strains[TOP]
        return strains

    def __call__(self, s_bar: np.ndarray, t_bar: float) -> np.ndarray:
        return self._faces(s_bar, t_bar, np.sin, 1.0)

    def rate(self, s_bar: np.ndarray, t_bar: float) -> np.ndarray:
        """Time derivative of the face strains, ``d strains / d t_bar`` (per period), shape ``(4, n)``: exact."""
        return self._faces(s_bar, t_bar, np.cos, 2.0 * np.pi)

    def axial_amplitude(self) -> float:
        """0: each pair of opposite faces carries equal and opposite strains (pure bending)."""
        return 0.0


def excitation_mask(s_bar: np.ndarray, disabled: tuple[tuple[float, float], ...]) -> np.ndarray:
    """True where a point ``s_bar`` keeps its excitation: outside every damaged range ``(s0, s1)`` (closed, as
    fractions of L) of ``disabled``."""
    s_bar = np.asarray(s_bar, dtype=float)
    keep = np.ones(s_bar.shape, dtype=bool)
    for s0, s1 in disabled:
        keep &= ~((s_bar >= s0) & (s_bar <= s1))
    return keep


def disabled_ranges(value, field: str = "disabled") -> tuple[tuple[float, float], ...]:
    """``value`` (None, one range ``(s0, s1)``, a sequence of ranges, or a flat sequence ``s0, s1, s0', s1', ...``
    as the CLI's ``--set disabled=0.4,0.6`` gives; fractions of L) as a tuple of ranges, validated:
    ``0 <= s0 < s1 <= 1``; raises ``ValueError`` naming ``field`` and the bad range."""
    if value is None:
        return ()
    ranges = list(value) if isinstance(value, (tuple, list)) else [value]
    flat = all(isinstance(v, (int, float, np.integer, np.floating)) for v in ranges)
    if flat and ranges and len(ranges) % 2 == 0:
        ranges = [tuple(ranges[k : k + 2]) for k in range(0, len(ranges), 2)]
    out = []
    for r in ranges:
        if not (isinstance(r, (tuple, list)) and len(r) == 2):
            raise ValueError(
                f"{field}={value!r}: each range must be a pair (s0, s1) of fractions of L, got {r!r}"
            )
        s0, s1 = r
        check_range(f"{field} s0", s0, 0.0, 1.0)
        check_range(f"{field} s1", s1, 0.0, 1.0)
        if not s0 < s1:
            raise ValueError(f"{field} range ({s0:g}, {s1:g}) is empty or inverted: need s0 < s1 (fractions of L)")
        out.append((float(s0), float(s1)))
    return tuple(out)


def surface_to_curvature(strains: np.ndarray, height: float, width: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Convert face strains ``[4, n]`` into ``(kappa_pitch, kappa_yaw, eps_axial)`` per point.

    A linear strain field over the section, ``eps(y, z) = eps_axial + kappa_pitch z - kappa_yaw y``, evaluated at
    the faces ``z = +-h/2`` (top/bottom) and ``y = +-d/2`` (left/right), gives
    ``kappa_pitch = (eps_top - eps_bottom) / h`` (1/m), ``kappa_yaw = (eps_right - eps_left) / d`` (1/m) and
    ``eps_axial`` = the mean over the faces that carry strain (a pair of opposite faces with equal and opposite
    strain gives zero).
    """
    strains = np.asarray(strains, dtype=float)
    if strains.ndim != 2 or strains.shape[0] != 4:
        raise ValueError(f"strains must have shape (4, n) in face order {FACES}, got {strains.shape}")
    if not (height > 0 and width > 0):
        raise ValueError(f"height={height} and width={width} must be positive")
    kappa_pitch = (strains[TOP] - strains[BOTTOM]) / height
    kappa_yaw = (strains[RIGHT] - strains[LEFT]) / width
    vertical = 0.5 * (strains[TOP] + strains[BOTTOM])
    lateral = 0.5 * (strains[LEFT] + strains[RIGHT])
    v_on = np.any(strains[[TOP, BOTTOM]] != 0.0, axis=0)
    l_on = np.any(strains[[LEFT, RIGHT]] != 0.0, axis=0)
    count = v_on.astype(float) + l_on.astype(float)
    eps_axial = np.where(count > 0, (vertical * v_on + lateral * l_on) / np.maximum(count, 1.0), 0.0)
    return kappa_pitch, kappa_yaw, eps_axial
