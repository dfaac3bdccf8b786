#!/usr/bin/env python
"""Speed against error over a ladder of resolutions (N x dt, solver/contact variants) for every registered mode.

Writes results/speed_error.md, .json and .png.  Same as ``beamloco bench speed-error``; see ``beamloco.bench``.

    python scripts/bench_speed_error.py                      # all modes, full ladder
    python scripts/bench_speed_error.py --modes Crawl --segments 10,20 --timesteps-ms 1,2
"""

import sys

from beamloco.bench import main

if __name__ == "__main__":
    raise SystemExit(main(["speed-error", *sys.argv[1:]]))
