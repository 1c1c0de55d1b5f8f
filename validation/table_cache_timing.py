"""Wall time of one ``simulate_regular_hp`` run from a fresh process, with the GZ tables read
from the disk cache and built from scratch (an empty cache directory).

    python validation/table_cache_timing.py [--ship demo] [--loading "full load"]

Each measurement is a new Python process (numba's compiled functions come from its own cache in
both). Prints one line per run: cache state, wall time [s], max roll [deg].
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time

CHILD = r"""
import sys, time
t0 = time.perf_counter()
from polarguide.ship.model import load_ship
from polarguide.roll.simulate import simulate_regular_hp
ship = load_ship(sys.argv[1])
out = simulate_regular_hp(ship, sys.argv[2], None, 8.0, 5.0, 180.0, wave_period_s=12.95,
                          duration_s=600.0)
print(f"{time.perf_counter() - t0:.2f} {out['max_roll_deg']!r}")
"""


def run(ship, loading, cache_dir):
    env = dict(os.environ, POLARGUIDE_CACHE_DIR=cache_dir)
    t0 = time.perf_counter()
    res = subprocess.run([sys.executable, "-c", CHILD, ship, loading], env=env, check=True,
                         capture_output=True, text=True)
    wall = time.perf_counter() - t0
    inner, max_roll = res.stdout.split()
    return wall, float(inner), float(max_roll)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ship", default="demo")
    ap.add_argument("--loading", default="full load")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as d:
        for label in ("empty cache (tables built and written)", "cache read", "cache read"):
            wall, inner, mr = run(args.ship, args.loading, d)
            print(f"{label:40s} process {wall:6.2f} s  (in Python {inner:6.2f} s)  "
                  f"max roll {mr:.6f} deg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
