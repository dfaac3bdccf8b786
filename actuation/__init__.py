"""Surface-strain actuation patterns of the paper, in pure numpy (no MuJoCo import).

Conventions (fixed once, tested in ``tests/test_actuation.py``):

* Arc length ``s`` runs from the **tail** (``s = 0``, the left end of Figs 1 and 3, cyan in the paper's colouring) to
  the **head** (``s = L``, right end, orange).  ``s_bar = s / L``.  The beam starts straight along the world ``+x``
  axis with the head in front, so "forward" is ``+x``.
* A travelling wave ``sin 2 pi (t_bar - n s_bar)`` therefore travels from tail to head (cyan to orange) at
  ``L / (n P)``, exactly as the paper writes it.
* Surface strains are given on four faces in the order ``(top, bottom, left, right)``; ``left`` is the ``+y`` side of
  the beam when it points along ``+x``.  Extension is positive.
* Curvatures (1/m) in the body frame of the beam:
  ``kappa_pitch = (eps_top - eps_bottom) / h``  (positive: arch, top convex, as in Fig 1b) and
  ``kappa_yaw = (eps_right - eps_left) / d``  (positive: counter-clockwise seen from above).
  ``eps_axial`` is the mean of the faces that are driven.
"""

from beamloco.actuation.patterns import (
    FACES,
    Pattern,
    TravellingWave,
    SquareWave,
    HelixWave,
    BendPattern,
    check_range,
    disabled_ranges,
    excitation_mask,
    surface_to_curvature,
    crawl_bend,
    triangle,
)

__all__ = [
    "FACES",
    "Pattern",
    "TravellingWave",
    "SquareWave",
    "HelixWave",
    "BendPattern",
    "check_range",
    "disabled_ranges",
    "excitation_mask",
    "crawl_bend",
    "surface_to_curvature",
    "triangle",
]
