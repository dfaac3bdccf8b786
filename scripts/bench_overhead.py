#!/usr/bin/env python
"""Environment overhead: env.step against raw mujoco.mj_step (same model, frame skip), the Gymnasium Swimmer-v5 peer
measured in the same run, and batched stepping through mujoco.batch.Batch on 2 threads.

Writes results/overhead.md and .json.  Same as ``beamloco bench overhead``; see ``beamloco.bench``.
"""

import sys

from beamloco.bench import main

if __name__ == "__main__":
    raise SystemExit(main(["overhead", *sys.argv[1:]]))
