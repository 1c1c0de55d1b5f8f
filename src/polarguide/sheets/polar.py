"""One polar diagram on paper: speed rings, headings (180 deg = head seas at the top) and the
zone of each cell drawn as a wedge, hatched for monochrome print.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from polarguide.risk import zones
from polarguide.sheets.selection import _text
from polarguide.sheets.style import _hatch, _hatch_color, _palette, _set_hatchcolor
from polarguide.units import screen_angles_from_wave_heading

if TYPE_CHECKING:
    from matplotlib.axes import Axes

__all__ = ["ANGLE_LABELS", "draw_polar", "polar_cells", "screen_intervals"]

ANGLE_LABELS = (
    (0.0, "head seas"),
    (45.0, "bow quartering"),
    (90.0, "beam seas"),
    (135.0, "stern quartering"),
    (180.0, "following seas"),
)
"""(angle of the waves off the bow [deg], words) round every polar diagram; the number printed
is the cube's wave heading ``180 - off_bow`` (180 = head seas), as on the screen."""


# ----------------------------------------------------------------------------------------------
# the polar diagram
def _edges(values, lo=None, hi=None, single_half_width=1.0):
    """Cell edges around grid values: midpoints, half a step beyond the ends, clipped."""
    v = np.asarray(values, float)
    if v.size == 1:
        e = np.array([v[0] - single_half_width, v[0] + single_half_width])
    else:
        mid = 0.5 * (v[1:] + v[:-1])
        e = np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])
    if lo is not None:
        e = np.maximum(e, lo)
    if hi is not None:
        e = np.minimum(e, hi)
    return e


def screen_intervals(mu_lo: float, mu_hi: float) -> list[tuple[float, float]]:
    """Screen-angle intervals of a wave-heading cell and its mirror image.

    Parameters
    ----------
    mu_lo, mu_hi : float
        Wave-heading edges of the cell, ``0 <= mu_lo < mu_hi <= 180`` (0 = following seas,
        180 = head seas). [deg]

    Returns
    -------
    list of (float, float)
        Screen-angle intervals (0 = up = head seas, clockwise) [deg]: the right half
        ``180 - mu`` and its mirror ``360 - (180 - mu)``, merged into one interval across the
        centre line when the cell touches head (180) or following (0) seas.
    """
    right, _ = screen_angles_from_wave_heading([mu_hi, mu_lo])   # right half, ascending
    a0, a1 = float(right[0]), float(right[1])
    b0, b1 = 360.0 - a1, 360.0 - a0                                # the mirror image
    if a0 <= 0.0 and a1 >= 180.0:
        return [(0.0, 360.0)]
    if a0 <= 0.0:                                                  # touches head seas
        return [(b0 - 360.0, a1)]
    if a1 >= 180.0:                                                # touches following seas
        return [(a0, b1)]
    return [(a0, a1), (b0, b1)]


def _wedge(a0_deg, a1_deg, r0, r1):
    """Path of an annular sector in (screen angle [rad], r): the polar axes draw its arcs.

    Constant-radius edges of a path with ``_interpolation_steps > 1`` become true circular
    arcs (Bezier curves) in matplotlib's polar transform, so a cell needs 4 vertices instead
    of a polyline, and the PDF stays small.
    """
    from matplotlib.path import (
        Path,  # imported on use: keeps start-up short where no figure is drawn
    )

    t0, t1 = math.radians(a0_deg), math.radians(a1_deg)
    if r0 <= 0.0:
        verts = [(t0, r1), (t1, r1), (t1, 0.0), (t0, 0.0)]
    else:
        verts = [(t0, r1), (t1, r1), (t1, r0), (t0, r0)]
    verts.append(verts[0])
    codes = [Path.MOVETO, Path.LINETO, Path.LINETO, Path.LINETO, Path.CLOSEPOLY]
    return Path(np.array(verts, float), codes, _interpolation_steps=2)


def polar_cells(speed_kn: ArrayLike, heading_deg: ArrayLike,
                zone: ArrayLike) -> tuple[dict[int, list], float]:
    """Cells of a polar diagram grouped by zone.

    Parameters
    ----------
    speed_kn : array_like
        Cube speeds, increasing. [kn]
    heading_deg : array_like
        Cube wave headings in 0..180, increasing (0 = following, 180 = head seas). [deg]
    zone : array_like of int
        Zone per cell between neighbouring speeds and headings, shape
        (n_speed - 1, n_heading - 1), from :func:`polarguide.cube.query.cell_zones`; or, shape
        (n_speed, n_heading), one zone per computed point drawn around it (older use).

    Returns
    -------
    dict
        zone -> list of matplotlib paths in (screen angle [rad], speed [kn]);
        cells of one heading with equal zones at neighbouring speeds are merged into one
        sector; headings and speeds outside the cube's range are NO_DATA cells (in
        monochrome print an undrawn cell would look like the white safe zone).
    float
        Outer radius of the diagram. [kn]
    """
    sp = np.asarray(speed_kn, float)
    hd = np.asarray(heading_deg, float)
    zone = np.asarray(zone)
    if zone.shape == (sp.size - 1, hd.size - 1):          # cells between computed points
        r_e, h_e = sp, np.clip(hd, 0.0, 180.0)
    else:
        r_e = _edges(sp, lo=0.0, single_half_width=max(1.0, 0.1 * abs(sp[0])))
        h_e = _edges(hd, lo=0.0, hi=180.0, single_half_width=7.5)
    n_r, n_h = zone.shape
    out = {}
    for j in range(n_h):
        if h_e[j + 1] <= h_e[j]:
            continue
        # runs of equal zones along the radius become one sector: fewer, larger paths
        runs, i0 = [], 0
        for i in range(1, n_r + 1):
            if i == n_r or zone[i, j] != zone[i0, j]:
                runs.append((int(zone[i0, j]), r_e[i0], r_e[i]))
                i0 = i
        for a0, a1 in screen_intervals(h_e[j], h_e[j + 1]):
            for z, r0, r1 in runs:
                out.setdefault(z, []).append(_wedge(a0, a1, r0, r1))
    gaps = []
    if h_e[0] > 0.0:
        gaps.append((0.0, h_e[0]))
    if h_e[-1] < 180.0:
        gaps.append((h_e[-1], 180.0))
    for lo, hi in gaps:
        for a0, a1 in screen_intervals(lo, hi):
            out.setdefault(zones.NO_DATA, []).append(_wedge(a0, a1, r_e[0], r_e[-1]))
    if r_e[0] > 0.0:                     # below the lowest computed speed
        out.setdefault(zones.NO_DATA, []).append(_wedge(0.0, 360.0, 0.0, r_e[0]))
    return dict(sorted(out.items())), float(r_e[-1])


def _ring_values(speed_kn, max_rings=7):
    sp = [float(v) for v in speed_kn if v > 0]
    step = max(1, int(math.ceil(len(sp) / max_rings)))
    return sp[::-1][::step][::-1]


RING_LABEL_SCREEN_DEG = 210.0
"""Speed labels sit on the left half (mirror image): the same cells stay visible at 150 deg."""


def _label_alignment(screen_deg):
    """Text alignment of a label just outside the circle at a screen angle. [deg]"""
    sx, sy = math.sin(math.radians(screen_deg)), math.cos(math.radians(screen_deg))
    ha = "center" if abs(sx) < 0.2 else ("left" if sx > 0 else "right")
    va = "center" if abs(sy) < 0.2 else ("bottom" if sy > 0 else "top")
    return ha, va


def draw_polar(ax: Axes, speed_kn: ArrayLike, heading_deg: ArrayLike, zone: ArrayLike, *,
               monochrome: bool = False, fontsize: float = 5.5, ring_labels: bool = True,
               angle_labels: bool = True) -> None:
    """Draw one polar diagram of zones on a matplotlib polar axes.

    Parameters
    ----------
    ax : matplotlib.projections.polar.PolarAxes
    speed_kn : array_like
        Cube speeds. [kn]
    heading_deg : array_like
        Cube wave headings, 0..180 (0 = following, 180 = head seas). [deg]
    zone : array_like of int
        Zones per (speed, heading) (:func:`polarguide.risk.zones.classify`).
    monochrome : bool
        Greys and hatches for black-and-white printers (``print-mono`` palette).
    fontsize : float
        Size of the angle and ring labels. [pt]
    ring_labels, angle_labels : bool
        Label the speed rings in kn and the directions in words and degrees.

    Notes
    -----
    0 deg up = head seas, clockwise; the right half comes from the cube headings
    (screen angle ``180 - mu``), the left half is its mirror image (the directions are
    labelled on the right half). Rings, spokes and labels
    are drawn as plain artists rather than through the axes' tick machinery, which costs
    several times more on a page of twelve diagrams.
    """
    from matplotlib.collections import (
        PathCollection,  # imported on use: keeps start-up short where no figure is drawn
    )
    from matplotlib.path import (
        Path,  # imported on use: keeps start-up short where no figure is drawn
    )

    pal = _palette(monochrome)
    cells, r_max = polar_cells(speed_kn, heading_deg, zone)
    ax.set_theta_zero_location("N")
    ax.set_theta_direction(-1)
    ax.set_facecolor(pal.background)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.grid(False)
    for z, paths in cells.items():
        coll = PathCollection(paths, facecolors=pal.zone[z], edgecolors=pal.background,
                              linewidths=0.25, hatch=_hatch(z), zorder=1)
        _set_hatchcolor(coll, _hatch_color(monochrome))
        ax.add_collection(coll, autolim=False)
    ax.set_ylim(0.0, r_max)
    rings = _ring_values(speed_kn)
    lines = [Path(np.array([[0.0, v], [2.0 * np.pi, v]]), _interpolation_steps=2) for v in rings]
    spokes = sorted({a for off, _ in ANGLE_LABELS for a in (off, (360.0 - off) % 360.0)})
    lines += [Path(np.array([[math.radians(a), 0.0], [math.radians(a), r_max]]))
              for a in spokes]
    ax.add_collection(PathCollection(lines, facecolors="none", edgecolors=pal.grid,
                                     linewidths=0.35, zorder=2), autolim=False)
    ax.spines["polar"].set_color(pal.foreground)
    ax.spines["polar"].set_linewidth(0.6)
    if ring_labels:
        for v in rings:
            _text(ax, math.radians(RING_LABEL_SCREEN_DEG), v, f"{v:g} kn",
                  fontsize=fontsize - 0.5, ha="center", va="center", color=pal.foreground,
                  zorder=3, bbox=dict(boxstyle="square,pad=0.06", facecolor=pal.background,
                                      edgecolor="none", alpha=0.75))
    if angle_labels:
        # the right half only: the left one mirrors it (the key says so), and one label per
        # direction keeps the diagram quiet
        for off_bow, words in ANGLE_LABELS:
            for screen in (off_bow,):
                mu = 180.0 - off_bow              # the cube's wave heading: 180 = head seas
                if off_bow in (0.0, 180.0):
                    text = f"{words} {mu:g}°"
                else:
                    text = f"{words}\n{mu:g}°"
                ha, va = _label_alignment(screen)
                _text(ax, math.radians(screen), r_max * 1.05, text, fontsize=fontsize, ha=ha,
                      va=va, ma="center", color=pal.foreground, clip_on=False,
                      linespacing=1.0)
