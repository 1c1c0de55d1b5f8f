"""Generate the synthetic lines of the embedded demo ship (data/ships/demo/).

The demo ship is a SYNTHETIC post-Panamax container ship with particulars close to the C11 class
(Lpp 262 m, B 40 m, D 24.45 m, design draft 12 m, CB about 0.6): a fine bow with pronounced flare
above the waterline and a bulb, a long parallel middle body with a round bilge, and a wide, flat
transom stern with buttocks rising aft. These are not the lines of any real ship; they only have
the features that make parametric roll possible.

Run:  python scripts/make_demo_ship.py  (rewrites data/ships/demo/demo_offsets.csv and demo.toml)
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

import numpy as np

LPP = 262.0
B = 40.0
D = 24.45
T = 12.0
HALF = B / 2

OUT = Path(__file__).resolve().parents[1] / "data" / "ships" / "demo"


def _smoothstep(t):
    t = np.clip(t, 0.0, 1.0)
    return t * t * (3 - 2 * t)


def waterline_half_breadth(xi):
    """Half-breadth at the design waterline over x/Lpp. [m]"""
    fwd = np.clip((xi - 0.52) / 0.48, 0, 1)
    aft = np.clip((0.36 - xi) / 0.36, 0, 1)
    b = HALF * (1 - fwd ** 1.7) ** 1.0
    b = b * (1 - 0.62 * aft ** 1.4)       # narrow waterline aft, wide flat stern above it
    return np.maximum(b, 0.25)


def deck_half_breadth(xi):
    """Half-breadth at the deck edge: full aft (wide stern), flared forward. [m]"""
    fwd = np.clip((xi - 0.70) / 0.30, 0, 1)
    return HALF * (1 - 0.72 * fwd ** 2.0)


def keel_height(xi):
    """Height of the lowest point of the section (rising buttocks aft). [m]"""
    aft = np.clip((0.30 - xi) / 0.30, 0, 1)
    return 11.4 * aft ** 1.5


def fullness(xi):
    """Superellipse exponent of the section below the waterline (large = boxy)."""
    mid = np.exp(-((xi - 0.45) / 0.22) ** 4)
    return 2.0 + 6.0 * mid


def flat_bottom_fraction(xi):
    """Half-width of the flat bottom as a fraction of the waterline half-breadth (flat aft)."""
    return 0.92 * np.clip((0.30 - xi) / 0.30, 0, 1) ** 0.7


def bulb_half_breadth(xi, z):
    """Half-breadth of the bulb (an ellipse in the section, fading aft of 0.93 Lpp). [m]"""
    zc, rz = 5.4, 3.9
    ry = 3.1 * np.clip((xi - 0.93) / 0.04, 0, 1) * np.sqrt(np.clip(1 - ((xi - 1.0) / 0.022) ** 2
                                                                   * (xi > 1.0), 0, 1))
    inside = np.clip(1 - ((z - zc) / rz) ** 2, 0, None)
    return ry * np.sqrt(inside)


FLARE_EXPONENT = 1.0
"""Shape of the topsides between waterline and deck (1 = straight flare)."""


def section(xi, n_points=44):
    """Half-breadth points (y, z) of one station, keel to deck edge. [m]"""
    zk = float(keel_height(xi))
    bwl = float(waterline_half_breadth(xi))
    bdk = float(deck_half_breadth(xi))
    n = float(fullness(xi))
    if xi > 1.0:  # bulb-only stations ahead of the FP
        zs = np.linspace(1.5, 9.3, n_points)
        y = bulb_half_breadth(xi, zs)
        y[0] = 0.0
        y[-1] = 0.0
        return y, zs
    depth = T - zk
    # cluster points at the bilge: cosine spacing below the waterline
    s = 0.5 * (1 - np.cos(np.linspace(0, np.pi, n_points // 2)))
    z_low = zk + depth * s
    eta = np.clip((T - z_low) / max(depth, 1e-6), 0, 1)
    bbot = bwl * float(flat_bottom_fraction(xi))
    y_low = bbot + (bwl - bbot) * (1 - eta ** n) ** (1 / n)
    # the flare runs on through the waterline: the ends lose breadth as the water falls, as
    # they gain it when it rises (a wall-sided midbody has no flare and is unaffected)
    slope = (bdk - bwl) / (D - T)
    y_low = np.maximum(np.minimum(y_low, bwl + slope * (z_low - T)), 0.0)
    if bbot <= 0:
        y_low[0] = 0.0
    z_up = np.linspace(T, D, n_points - n_points // 2 + 1)[1:]
    flare = ((z_up - T) / (D - T)) ** FLARE_EXPONENT
    y_up = bwl + (bdk - bwl) * flare
    y = np.concatenate([y_low, y_up])
    z = np.concatenate([z_low, z_up])
    if xi > 0.9:
        y = np.maximum(y, bulb_half_breadth(xi, z))
    return np.minimum(y, HALF), z


def stations():
    """Station positions: transom 2 m aft of the AP to the bulb 5 m ahead of the FP. [m]"""
    u = np.linspace(0, 1, 81)
    xi = 0.5 - 0.5 * np.cos(np.pi * u) * 0.55 - 0.225 * np.sin(np.pi * (u - 0.5)) * 0
    xi = np.unique(np.concatenate([np.linspace(0.0, 1.0, 67), np.linspace(0.9, 1.0, 11),
                                   np.linspace(0.0, 0.1, 11), [1.007, 1.014, 1.019]]))
    del u
    return np.concatenate([[-2.0 / LPP], xi])


def write_atomic(path: Path, text: str):
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    with os.fdopen(fd, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def offsets_csv() -> str:
    lines = ["x,y,z"]
    for xi in stations():
        y, z = section(max(xi, 0.0))
        x = xi * LPP
        for yy, zz in zip(y, z):
            lines.append(f"{x:.4f},{yy:.4f},{zz:.4f}")
    return "\n".join(lines) + "\n"


TOML = """# Embedded demo ship of polarguide.
# SYNTHETIC LINES: a post-Panamax container ship with particulars close to the C11 class, generated
# by scripts/make_demo_ship.py. Not the lines of any real ship.
schema_version = 1

[ship]
name = "Demo post-Panamax container ship"
description = "Synthetic lines (scripts/make_demo_ship.py): bow flare, bulb, wide flat transom; C11-like particulars."
lpp_m = 262.0
breadth_m = 40.0
depth_m = 24.45
service_speed_kn = 24.0
minimum_speed_kn = 5.0

[hull]
offsets = "demo_offsets.csv"

[appendages]
bilge_keel_length_m = 40.0
bilge_keel_breadth_m = 0.4

{loadings}
"""

LOADING = """[[loading]]
name = "{name}"
draft_m = {draft}
trim_m = 0.0
kg_m = {kg:.2f}
free_surface_correction_m = {fsc}
kxx_m = {kxx}
kyy_m = 65.5
"""

# name, draft [m], target GM [m], free surface [m], kxx [m]
LOADINGS = [("full load", 12.0, 1.5, 0.1, 15.6), ("light load", 10.0, 2.3, 0.1, 15.2)]


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    write_atomic(OUT / "demo_offsets.csv", offsets_csv())
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))
    from polarguide.ship.hydrostatics import upright_particulars
    from polarguide.ship.model import read_offsets

    hull = read_offsets(OUT / "demo_offsets.csv", LPP, D, B)
    blocks = []
    for name, draft, gm, fsc, kxx in LOADINGS:
        up = upright_particulars(hull, draft, 0.0, LPP)
        kg = up.km_m - gm - fsc
        blocks.append(LOADING.format(name=name, draft=draft, kg=kg, fsc=fsc, kxx=kxx))
        cb = up.volume_m3 / (LPP * B * draft)
        print(f"{name}: V={up.volume_m3:.0f} m3 CB={cb:.3f} KB={up.kb_m:.2f} BM={up.bm_m:.2f} "
              f"KM={up.km_m:.2f} KG={kg:.2f} LCB={up.lcb_m:.1f} Awp={up.waterplane_area_m2:.0f}")
    write_atomic(OUT / "demo.toml", TOML.format(loadings="\n".join(blocks)))


if __name__ == "__main__":
    main()
