"""Generate a small ship with flare from the waterline: the out-of-sample hull of the validation.

    python validation/ships/make_flare100.py      # writes validation/ships/flare100/

SYNTHETIC LINES, not those of any real ship: Lpp 100 m, waterline breadth 16 m, draft 6 m,
depth 9 m; flat bottom with a round bilge below the waterline; above it the sides flare out at
FLARE_DEG from the waterline itself on every station (GZ / sin(phi) grows from upright: the
immersed side widens at once). The files are written by the hull importers' writer
(:func:`polarguide.ship.writer.write_ship_files`) and the loading's KG is set for GM
GM_M [m] from the project's own hydrostatics; kxx is set for a linear roll period of about 16 s
with the simplified Ikeda damping and the assumed added inertia.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

OUT = Path(__file__).resolve().parent / "flare100"
NAME = "flare100"
LPP, B_WL, T, D = 100.0, 16.0, 6.0, 9.0
FLARE_DEG = 20.0
GM_M = 0.74
KXX_M = 6.25
LOADING = "design"


def waterline_half_breadth(xi):
    """Half-breadth at the waterline over x / Lpp (a fine bow, a fuller stern). [m]"""
    fwd = np.clip((xi - 0.55) / 0.45, 0.0, 1.0)
    aft = np.clip((0.35 - xi) / 0.35, 0.0, 1.0)
    b = 0.5 * B_WL * (1 - fwd ** 2.0) ** 0.8 * (1 - 0.75 * aft ** 2.2)
    return np.maximum(b, 0.25)


def fullness(xi):
    """Section exponent below the waterline: 6 amidships (round bilge, flat bottom), 1.6 at
    the ends (V-shaped)."""
    mid = np.exp(-((xi - 0.45) / 0.28) ** 4)
    return 1.6 + 4.4 * mid


def section(xi, n_low=22, n_up=8):
    """(y, z) of one station from the keel (z = 0) to the deck. [m]"""
    bwl = float(waterline_half_breadth(xi))
    n = float(fullness(xi))
    s = 0.5 * (1 - np.cos(np.linspace(0.0, np.pi, n_low)))
    z_low = T * s
    y_low = bwl * (1 - (1 - z_low / T) ** n) ** (1 / n)
    y_low[0] = min(0.5 * bwl, 0.6 * bwl * (n - 1.6) / 4.4 + 0.05)  # flat of bottom
    y_low = np.maximum.accumulate(np.maximum(y_low, 0.05))
    z_up = np.linspace(T, D, n_up + 1)[1:]
    y_up = bwl + math.tan(math.radians(FLARE_DEG)) * (z_up - T)
    return np.concatenate([y_low, y_up]), np.concatenate([z_low, z_up])


def stations():
    xi = np.unique(np.concatenate([np.linspace(0.0, 1.0, 51), np.linspace(0.9, 1.0, 6),
                                   np.linspace(0.0, 0.1, 6)]))
    out = []
    for x in xi:
        y, z = section(x)
        out.append((x * LPP, y, z))
    return out


def main() -> int:
    from polarguide.ship.writer import write_ship_files
    from polarguide.ship.model import load_ship
    from polarguide.ship import hydrostatics as H

    st = stations()
    b_max = 2 * max(float(np.max(y)) for _, y, _ in st)
    kw = dict(tool="generate (validation/ships/make_flare100.py)",
              description=("Synthetic lines (validation/ships/make_flare100.py): L 100 m, "
                           f"B 16 m at the waterline, T 6 m, flare {FLARE_DEG:g} deg from the "
                           "waterline on every station. Not the lines of any real ship."),
              lpp_m=LPP, breadth_m=round(b_max + 0.01, 2), deck_m=D, service_speed_kn=16.0,
              overwrite=True, source=str(Path(__file__).name))
    ld = {"name": LOADING, "draft_m": T, "trim_m": 0.0, "kg_m": 5.0, "kxx_m": KXX_M}
    path = write_ship_files(OUT, NAME, st, loading=ld, **kw)
    ship = load_ship(path)
    km = H.resolve_loading(ship, LOADING).upright.km_m
    ld["kg_m"] = round(km - GM_M, 4)
    path = write_ship_files(OUT, NAME, st, loading=ld, **kw)
    ship = load_ship(path)
    r = H.resolve_loading(ship, LOADING)
    print(f"{path}: V {r.volume_m3:.0f} m3, KM {r.upright.km_m:.3f} m, KG {ld['kg_m']} m, "
          f"GM {r.gm_m:.3f} m, CB {r.volume_m3 / (LPP * B_WL * T):.3f}, B max {b_max:.2f} m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
