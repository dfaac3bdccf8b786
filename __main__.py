"""``python -m beamloco``: the command line, same as the ``beamloco`` console script (see :mod:`beamloco.cli`)."""

import sys

from beamloco.cli import main

if __name__ == "__main__":
    sys.exit(main())
