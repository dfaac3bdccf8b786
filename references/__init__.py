"""Independent, MuJoCo-free references in numpy, one module per family of locomotion modes."""
