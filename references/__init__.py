"""Independent, MuJoCo-free references in numpy: each models one family of the paper's locomotion modes from the
prescribed strain pattern alone, to check the environment against.

* :mod:`~beamloco.references.slither`: quasi-static Coulomb slithering, turning, spinning, damaged beams (Eq (1)).
* :mod:`~beamloco.references.wheel`: the out-of-plane wave rolling without slip (Wheel, RingWheel, WallClimb).
* :mod:`~beamloco.references.helix`: the helical modes (HelixRoll, PillarClimb, PipeClimb).
* :mod:`~beamloco.references.square`: the square-wave modes (Squirm, Creep, SquareTurnOver).
* :mod:`~beamloco.references.swim`: swimming in water (resistive forces, Lighthill's slender-body theory).
* :mod:`~beamloco.references.sand`: sand-swimming in granular resistive forces (the law: :mod:`beamloco.laws.rft`).

They share only the actuation conventions (:mod:`beamloco.actuation`), the laws of :mod:`beamloco.laws` and their
helpers (:mod:`~beamloco.references._common`); none imports MuJoCo, Gymnasium or the environment, and the environment
imports none of them (``tests/test_layers.py``).
"""
