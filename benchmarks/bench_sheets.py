"""Benchmark: ``polarguide sheets demo``, the full demo manual (every loading, GM and sea state).

Prints the wall time, the pages and the polars per page. Goal: <= 60 s.

Run:  python benchmarks/bench_sheets.py [--out manual.pdf]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

GOAL_S = 60.0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=None, help="where to write the PDF (default: a temp dir)")
    args = ap.parse_args(argv)
    from polarguide.sheets import manual

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(args.out) if args.out else Path(tmp) / "demo_manual.pdf"
        t0 = time.perf_counter()
        res = manual.make_manual("demo", out)
        dt = time.perf_counter() - t0
        sel = res.selection
        n_polars = len(sel.loadings) * len(sel.gm_m) * sel.n_sea_states
        print(f"demo manual: {res.pages} pages, {n_polars} polars "
              f"({manual.MAX_COLS} x {manual.MAX_ROWS} per page), {res.bytes / 1e6:.1f} MB, "
              f"{dt:.1f} s (goal <= {GOAL_S:g} s: {'OK' if dt <= GOAL_S else 'OVER'})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
