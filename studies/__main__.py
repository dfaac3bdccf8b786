"""``python -m beamloco.studies NAME [args]``: the same as ``beamloco study NAME [args]``."""

import sys

from beamloco.studies import main

if __name__ == "__main__":
    sys.exit(main())
