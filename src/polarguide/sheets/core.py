"""Printed polar sheets for the ship's operating manual (``polarguide sheets``).

A manual is a multi-page A4 portrait **vector** PDF written with matplotlib polar axes and
``PdfPages``:

1. a cover page: ship and particulars, loadings and GMs covered, sea states, the method and its
   limits in plain words, provenance (ship-file hash, SHA-256 of the cube file, versions), the
   date and the statement that the guidance is only a supporting tool for the master's decision
   making (MSC.1/Circ.1228, paragraph 1.3);
2. an index of the sheets (one or more pages);
3. one sheet per loading and GM: a grid of polar diagrams, one per sea state (columns:
   significant wave height Hs, rows: peak period Tp). More than 3 Hs x 4 Tp sea states continue
   on further pages of the same sheet.

Polar diagram convention (:mod:`polarguide.units`): the diagram shows the tip of the own-ship
speed vector with the waves coming from the top, so 0 deg up = head seas, 180 deg down =
following seas, clockwise. The angles printed are the angle of the waves off the bow
(0 = head seas, 90 = beam seas, 180 = following seas; the angle of encounter alpha of
MSC.1/Circ.1228), which is ``180 - mu`` for the cube's wave heading ``mu``. The cube holds
``mu = 0..180`` only (the hull is symmetric); the right half of each diagram is drawn from it
and the left half is its mirror image. Radius: ship speed through the water [kn]. Each cell is
a cell between neighbouring computed speeds and headings, with the worst zone of its four
computed corners: the cell rule of the dashboard and of "print this view"
(:func:`polarguide.cube.query.node_zones` and :func:`polarguide.cube.query.cell_zones`, so paper
equals screen). The sheets never interpolate in GM, Hs or Tp: the GMs and sea states printed
are exactly those computed.

Zones, thresholds, colours and hatches come from :mod:`polarguide.risk.zones` (the dashboard uses the
same module). Colour is never the only cue: every zone has its hatch pattern; ``monochrome=True``
uses the ``print-mono`` palette (greys plus hatches) for black-and-white printers.

The output is reproducible: fonts are embedded as TrueType (``pdf.fonttype = 42``, DejaVu Sans
as shipped with matplotlib), the PDF metadata carry no creation date and no producer, and the
date printed comes from the cube (or an explicit argument), never from the wall clock, so the
same cube and options give byte-identical PDFs. Files are written under a temporary name and
then renamed (``os.replace``).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import hashlib
import json
import math
import os
import re
import sys
import tempfile
import textwrap
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from polarguide import __version__

from polarguide.risk import zones
from polarguide.cube.io import open_cube
from polarguide.errors import InputError
from polarguide.units import screen_angles_from_wave_heading

__all__ = [
    "ANGLE_LABELS",
    "SUPPORTING_TOOL",
    "ManualResult",
    "Selection",
    "SheetsInputError",
    "add_subparser",
    "draw_polar",
    "make_manual",
    "make_sheet_png",
    "RC_PARAMS",
    "file_sha256",
    "polar_cells",
    "run_cli",
    "screen_intervals",
    "select",
    "sheet_figures",
]

A4_PORTRAIT_IN = (8.27, 11.69)
"""A4 portrait page size. [in]"""

MAX_COLS = 3
"""Hs columns per page; more Hs values continue on another page."""
MAX_ROWS = 4
"""Tp rows per page; more Tp values continue on another page."""
INDEX_ROWS_PER_PAGE = 40

ANGLE_LABELS = (
    (0.0, "head seas"),
    (45.0, "bow quartering"),
    (90.0, "beam seas"),
    (135.0, "stern quartering"),
    (180.0, "following seas"),
)
"""(angle of the waves off the bow [deg], words) printed around every polar diagram."""

SUPPORTING_TOOL = (
    "This guidance is only a supporting tool for the master's decision making "
    "(MSC.1/Circ.1228, paragraph 1.3). It does not replace the master's judgement of the "
    "actual situation, seamanship and the ship's approved stability information.")
"""The statement printed on the cover page (and, shortened, in the footer of every page)."""

FOOTER_NOTE = "A supporting tool only: the master's judgement decides (MSC.1/Circ.1228, 1.3)."

MODEL_WORDS = {
    "1dof": "roll alone (one degree of freedom), the restoring moment varying in the waves as in "
            "the damped Mathieu equation",
    "1.5dof": "roll in the time domain on righting levers computed from the hull lines on the "
              "passing waves, with heave and pitch balanced quasi-statically",
    "3dof": "coupled heave, roll and pitch in the time domain",
}

RC_PARAMS = {
    "pdf.fonttype": 42,           # TrueType (CID) fonts, embedded and searchable
    "ps.fonttype": 42,
    "font.family": "DejaVu Sans",  # shipped with matplotlib: the same glyphs on every machine
    "svg.hashsalt": "polarguide",  # fixed ids should an SVG ever be written from these figures
    "svg.fonttype": "none",
    "hatch.linewidth": 0.45,
    "axes.unicode_minus": False,
    "path.simplify": False,
}
_PDF_METADATA = {"CreationDate": None, "Producer": None, "ModDate": None}

_NUM = re.compile(r"^[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$")


class SheetsInputError(InputError):
    """A ``sheets`` option is invalid: a loading, GM or sea state not in the cube, a bad date,
    threshold or output path."""


# ----------------------------------------------------------------------------------------------
# selection
@dataclass(frozen=True)
class Selection:
    """What a manual covers: indices into the cube's coordinates, in cube order.

    Attributes
    ----------
    loadings : tuple of str
        Loading names.
    gm_m : tuple of float
        Metacentric heights (free-surface corrected). [m]
    hs_m : tuple of float
        Significant wave heights (the sheet columns). [m]
    tp_s : tuple of float
        Peak periods (the sheet rows). [s]
    pairs : tuple of (float, float) or None
        With explicit sea-state pairs, the (Hs [m], Tp [s]) pairs drawn; other cells of the
        Hs x Tp grid stay empty. None: the full grid.
    """

    loadings: tuple
    gm_m: tuple
    hs_m: tuple
    tp_s: tuple
    pairs: tuple | None = None

    def drawn(self, hs: float, tp: float) -> bool:
        """True if the sea state (Hs [m], Tp [s]) is drawn."""
        return self.pairs is None or (hs, tp) in self.pairs

    @property
    def n_sea_states(self) -> int:
        """Number of sea states drawn on each sheet."""
        return len(self.pairs) if self.pairs is not None else len(self.hs_m) * len(self.tp_s)


def _text(target, *args, **kw):
    """``target.text`` without ligatures: plain glyphs extract as plain text and need no extra
    font subset in the PDF (matplotlib >= 3.11 shapes text with HarfBuzz)."""
    t = target.text(*args, **kw)
    if hasattr(t, "set_fontfeatures"):
        t.set_fontfeatures(["-liga"])
    return t


def _label(ds) -> str:
    src = ds.attrs.get("source_path")
    return Path(src).name if src else "cube"


def _fmt_list(vals, unit=""):
    txt = ", ".join(f"{v:g}" for v in vals)
    return f"{txt} {unit}".rstrip()


def _match_numbers(ds, coord: str, wanted, field: str, unit: str) -> list[float]:
    """Cube coordinate values matching the wanted numbers (cube order, no duplicates)."""
    have = np.asarray(ds[coord].values, dtype=float)
    if wanted is None:
        return [float(v) for v in have]
    wanted = [wanted] if np.isscalar(wanted) else list(wanted)
    if not wanted:
        raise SheetsInputError("an empty selection", source=_label(ds), field=field, value=[])
    idx = set()
    for w in wanted:
        try:
            wf = float(w)
        except (TypeError, ValueError):
            raise SheetsInputError(f"{w!r} is not a number", source=_label(ds), field=field,
                                   value=w) from None
        hit = np.flatnonzero(np.isclose(have, wf, rtol=0.0, atol=1e-6 * max(1.0, abs(wf))))
        if not math.isfinite(wf) or hit.size == 0:
            raise SheetsInputError(
                f"{w} {unit} is not in the cube (it has {_fmt_list(have, unit)}); the sheets "
                "print only computed values, they do not interpolate", source=_label(ds),
                field=field, value=w)
        idx.add(int(hit[0]))
    return [float(have[i]) for i in sorted(idx)]


def select(cube, loadings=None, gms=None, hs=None, tp=None, sea_states=None) -> Selection:
    """Check a selection of loadings, GMs and sea states against a cube.

    Parameters
    ----------
    cube : xarray.Dataset
        An opened cube (:func:`polarguide.cube.io.open_cube`).
    loadings : str or sequence of str, optional
        Loading names; None: all.
    gms : float or sequence of float, optional
        GM values that must be cube coordinates; None: all. [m]
    hs, tp : float or sequence of float, optional
        Significant wave heights [m] and peak periods [s]; the sheets show their full grid
        (every Hs with every Tp). None: all of the cube's.
    sea_states : sequence of (float, float), optional
        Explicit (Hs [m], Tp [s]) pairs instead of ``hs``/``tp``.

    Returns
    -------
    Selection

    Raises
    ------
    SheetsInputError
        A value that is not in the cube, an empty selection, or ``sea_states`` together with
        ``hs``/``tp``. The message names the option and the value.
    """
    ds = cube
    names = [str(v) for v in ds["loading"].values]
    if loadings is None:
        sel_ld = names
    else:
        loadings = [loadings] if isinstance(loadings, str) else list(loadings)
        if not loadings:
            raise SheetsInputError("an empty selection", source=_label(ds),
                                   field="loading (--loading)", value=[])
        for ld in loadings:
            if ld not in names:
                raise SheetsInputError(
                    f"loading {ld!r} is not in the cube (it has "
                    f"{', '.join(repr(n) for n in names)})", source=_label(ds),
                    field="loading (--loading)", value=ld)
        sel_ld = [n for n in names if n in loadings]
    sel_gm = _match_numbers(ds, "gm_m", gms, "gm_m (--gm)", "m")
    if sea_states is not None:
        if hs is not None or tp is not None:
            raise SheetsInputError("give either sea-state pairs or Hs/Tp lists, not both",
                                   source=_label(ds), field="sea_states (--sea-state)",
                                   value=list(sea_states))
        pairs = []
        for item in sea_states:
            try:
                h, t = item
            except (TypeError, ValueError):
                raise SheetsInputError("a sea state is a pair (Hs [m], Tp [s])",
                                       source=_label(ds), field="sea_states (--sea-state)",
                                       value=item) from None
            (h,) = _match_numbers(ds, "hs_m", [h], "hs_m (--sea-state)", "m")
            (t,) = _match_numbers(ds, "tp_s", [t], "tp_s (--sea-state)", "s")
            pairs.append((h, t))
        if not pairs:
            raise SheetsInputError("an empty selection", source=_label(ds),
                                   field="sea_states (--sea-state)", value=[])
        pairs = tuple(sorted(set(pairs)))
        sel_hs = sorted({p[0] for p in pairs})
        sel_tp = sorted({p[1] for p in pairs})
    else:
        pairs = None
        sel_hs = _match_numbers(ds, "hs_m", hs, "hs_m (--hs)", "m")
        sel_tp = _match_numbers(ds, "tp_s", tp, "tp_s (--tp)", "s")
    return Selection(tuple(sel_ld), tuple(sel_gm), tuple(sel_hs), tuple(sel_tp), pairs)


# ----------------------------------------------------------------------------------------------
# cube helpers
def _open(cube):
    """(Dataset, path of the file it was read from or None)."""
    if isinstance(cube, (str, os.PathLike)):
        ds = open_cube(cube)
    else:
        ds = cube
    src = ds.attrs.get("source_path")
    path = Path(src) if src and Path(src).is_file() else None
    return ds, path


def file_sha256(path) -> str:
    """SHA-256 of a file's bytes, as hex."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _manual_date(ds, date) -> str:
    """The date printed: explicit argument, else the cube's creation date; never the clock."""
    if date is None:
        created = str(ds.attrs.get("created", "")).strip()
        m = re.match(r"^(\d{4}-\d{2}-\d{2})", created)
        if m:
            return m.group(1)
        return "not recorded (the cube has no creation time)"
    if isinstance(date, _dt.datetime):
        return date.date().isoformat()
    if isinstance(date, _dt.date):
        return date.isoformat()
    try:
        return _dt.date.fromisoformat(str(date).strip()[:10]).isoformat()
    except ValueError:
        raise SheetsInputError("expected an ISO date YYYY-MM-DD", field="date (--date)",
                               value=date) from None


def _attr(ds, key, fmt="{}", missing="not recorded"):
    v = ds.attrs.get(key)
    if v is None or (isinstance(v, str) and not v.strip()):
        return missing
    try:
        return fmt.format(v)
    except (ValueError, TypeError):
        return str(v)


_GUIDES: dict = {}


def _guide(ds):
    """The dashboard's reader of this cube (kept while the dataset lives)."""
    from polarguide.cube.query import CubeGuide

    key = id(ds)
    hit = _GUIDES.get(key)
    if hit is None or hit[0] is not ds:
        if len(_GUIDES) > 8:
            _GUIDES.clear()
        hit = _GUIDES[key] = (ds, CubeGuide(ds))
    return hit[1]


def sheet_cell_zones(ds, loading, gm, hs, tp, thresholds):
    """Zones of the cells of one printed polar, the dashboard's cell rule at a computed point.

    Parameters
    ----------
    ds : xarray.Dataset
        The cube.
    loading : str
    gm, hs, tp : float
        Computed GM [m], Hs [m] and Tp [s] of the cube.
    thresholds : polarguide.risk.zones.Thresholds

    Returns
    -------
    numpy.ndarray of int8, shape (n_speed - 1, n_heading - 1)
        Cell (i, j) lies between speeds i, i + 1 and headings j, j + 1 of the cube.
    """
    return _guide(ds).query(loading, gm, hs, tp, thresholds).cell_zones()


def _sheet_data(ds, loading, gm, hs, tp, thresholds):
    """(speed [kn], heading [deg], cell zones (speed - 1 x heading - 1), max roll at the
    computed nodes (speed x heading) [deg])."""
    s = _guide(ds).query(loading, gm, hs, tp, thresholds)
    return (np.asarray(s.speed_kn, float), np.asarray(s.heading_deg, float), s.cell_zones(),
            s.max_roll_deg)


def _natural_period(ds, loading, gm):
    try:
        return float(ds["natural_roll_period_s"].sel(loading=loading, gm_m=gm).values)
    except (KeyError, ValueError, TypeError):
        return float("nan")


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


def screen_intervals(mu_lo, mu_hi):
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
    from matplotlib.path import Path

    t0, t1 = math.radians(a0_deg), math.radians(a1_deg)
    if r0 <= 0.0:
        verts = [(t0, r1), (t1, r1), (t1, 0.0), (t0, 0.0)]
    else:
        verts = [(t0, r1), (t1, r1), (t1, r0), (t0, r0)]
    verts.append(verts[0])
    codes = [Path.MOVETO, Path.LINETO, Path.LINETO, Path.LINETO, Path.CLOSEPOLY]
    return Path(np.array(verts, float), codes, _interpolation_steps=2)


def polar_cells(speed_kn, heading_deg, zone):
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

HATCH_DENSITY = 2
"""Repeat factor of the shared hatch patterns: the sheets' cells are small in print."""


def _hatch(z):
    """Matplotlib hatch of a zone for print: :data:`polarguide.risk.zones.MPL_HATCH`, denser."""
    return (zones.MPL_HATCH[z] * HATCH_DENSITY) or None


def _palette(monochrome):
    return zones.PALETTES["print-mono" if monochrome else "print"]


def _hatch_color(monochrome):
    return "#000000" if monochrome else "#333333"


def _set_hatchcolor(artist, color):
    """Hatch colour apart from the edge colour (matplotlib >= 3.10); older: the edge colour."""
    if hasattr(artist, "set_hatchcolor"):
        artist.set_hatchcolor(color)
    else:  # pragma: no cover - matplotlib < 3.10 draws hatches in the edge colour
        artist.set_edgecolor(color)


def _label_alignment(screen_deg):
    """Text alignment of a label just outside the circle at a screen angle. [deg]"""
    sx, sy = math.sin(math.radians(screen_deg)), math.cos(math.radians(screen_deg))
    ha = "center" if abs(sx) < 0.2 else ("left" if sx > 0 else "right")
    va = "center" if abs(sy) < 0.2 else ("bottom" if sy > 0 else "top")
    return ha, va


def draw_polar(ax, speed_kn, heading_deg, zone, *, monochrome=False, fontsize=5.5,
               ring_labels=True, angle_labels=True):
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
    (screen angle ``180 - mu``), the left half is its mirror image. Rings, spokes and labels
    are drawn as plain artists rather than through the axes' tick machinery, which costs
    several times more on a page of twelve diagrams.
    """
    from matplotlib.collections import PathCollection
    from matplotlib.path import Path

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
        for off_bow, words in ANGLE_LABELS:
            for screen in sorted({off_bow, (360.0 - off_bow) % 360.0}):
                if off_bow in (0.0, 180.0):
                    text = f"{words} {off_bow:g}°"
                else:
                    text = words.replace(" ", "\n") + f"\n{off_bow:g}°"
                ha, va = _label_alignment(screen)
                _text(ax, math.radians(screen), r_max * 1.05, text, fontsize=fontsize, ha=ha,
                      va=va, ma="center", color=pal.foreground, clip_on=False,
                      linespacing=1.0)


# ----------------------------------------------------------------------------------------------
# page layout
def _chunks(seq, n):
    return [tuple(seq[i:i + n]) for i in range(0, len(seq), n)] or [()]


def _parts(sel: Selection):
    """Pages of one sheet: (hs values, tp values) blocks of at most MAX_COLS x MAX_ROWS."""
    out = []
    for tps in _chunks(list(sel.tp_s), MAX_ROWS):
        for hss in _chunks(list(sel.hs_m), MAX_COLS):
            if any(sel.drawn(h, t) for h in hss for t in tps):
                out.append((hss, tps))
    return out


def _figure():
    from matplotlib.figure import Figure

    return Figure(figsize=A4_PORTRAIT_IN)


def _footer(fig, ds, info, page, n_pages, pal):
    _text(fig, 0.06, 0.022, f"{info['ship']}  |  polarguide {__version__}  |  cube SHA-256 "
          f"{info['cube_sha_short']}  |  {info['date']}", fontsize=6.5, color=pal.foreground)
    _text(fig, 0.94, 0.022, f"page {page} of {n_pages}", fontsize=7, ha="right",
          color=pal.foreground)
    _text(fig, 0.06, 0.035, FOOTER_NOTE, fontsize=6.5, color=pal.foreground)
    fig.add_artist(_hline(fig, 0.045, pal.grid))


def _hline(fig, y, color):
    from matplotlib.lines import Line2D

    return Line2D([0.06, 0.94], [y, y], transform=fig.transFigure, color=color, linewidth=0.5)


def _legend_entries(thresholds, probability):
    from polarguide.cube.query import legend_entries

    return legend_entries(thresholds, probability)


def zone_rule_text(thresholds, probability):
    """The zone rule in words: the probability rule of :mod:`polarguide.risk.zones` for cubes with
    exceedance probabilities, else the maximum-roll thresholds (as on the dashboard)."""
    if probability:
        return "Zone rule: " + zones.zone_definition_text(thresholds) + "."
    return (f"Zone rule: caution from {thresholds.caution_deg:g} deg, danger from "
            f"{thresholds.danger_deg:g} deg of the cube's maximum-roll statistic; capsize risk "
            f"where a realisation capsized; no data: not assessed.")


def _legend(fig, thresholds, monochrome, y_top, probability=False):
    from matplotlib.patches import Patch

    pal = _palette(monochrome)
    handles, labels = [], []
    from polarguide.cube.query import legend_entries

    for z, text in legend_entries(thresholds, probability):
        p = Patch(facecolor=pal.zone[z], edgecolor=pal.grid, linewidth=0.4,
                  hatch=_hatch(z))
        _set_hatchcolor(p, _hatch_color(monochrome))
        handles.append(p)
        labels.append(f"{zones.ZONE_NAMES[z]}: {text}" if z == zones.SAFE else text)
    leg = fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, y_top), ncol=2,
                     fontsize=7, frameon=False, handlelength=2.6, handleheight=1.6,
                     columnspacing=1.5)

    for t in leg.get_texts():
        if hasattr(t, "set_fontfeatures"):
            t.set_fontfeatures(["-liga"])


def _draw_sheet_page(fig, ds, sel, loading, gm, hss, tps, thresholds, monochrome, info,
                     part, n_parts, sheet_no):
    pal = _palette(monochrome)
    fig.patch.set_facecolor(pal.background)
    thresholds = _loading_thresholds(ds, loading, thresholds, info)
    tr = _natural_period(ds, loading, gm)
    title = f"Sheet {sheet_no}: {loading}, GM {gm:.2f} m"
    if n_parts > 1:
        title += f" (part {part} of {n_parts})"
    _text(fig, 0.06, 0.965, "Parametric roll polar sheet", fontsize=8, color=pal.foreground)
    _text(fig, 0.94, 0.965, info["ship"], fontsize=8, ha="right", color=pal.foreground)
    _text(fig, 0.06, 0.945, title, fontsize=13, weight="bold", color=pal.foreground)
    tr_txt = f"natural roll period {tr:.1f} s" if math.isfinite(tr) else \
        "natural roll period not in the cube"
    _text(fig, 0.06, 0.928, f"Loading: {loading}.  GM {gm:.2f} m (free-surface corrected, "
          f"as computed).  Calm-water {tr_txt}.", fontsize=7.5, color=pal.foreground)
    key = ("Angle: direction the waves come from, off the bow: 0° up = head seas (waves from "
           "ahead), 90° = beam seas, 180° down = following seas; the left half mirrors the "
           "right (symmetric hull). Radius: ship speed through the water [kn], rings at the computed "
           "speeds, labelled on the left half. "
           "Columns: significant wave height Hs [m]; rows: peak period Tp [s]. Each cell lies "
           "between neighbouring computed speeds and headings and shows the worst zone of its "
           "four corners, as the bridge dashboard does (no interpolation in GM, Hs or Tp). "
           + zone_rule_text(thresholds, "p_exceed_upper" in ds))
    key_lines = textwrap.wrap(key, 150)
    for k, line in enumerate(key_lines):
        _text(fig, 0.06, 0.913 - 0.0115 * k, line, fontsize=6.5, color=pal.foreground)
    # the grid of polars, fixed cell size on every page (below the key)
    left, right, bottom = 0.06, 0.94, 0.115
    top = min(0.885, 0.913 - 0.0115 * len(key_lines) - 0.005)
    cw, ch = (right - left) / MAX_COLS, (top - bottom) / MAX_ROWS
    fw, fh = A4_PORTRAIT_IN
    diam_in = min(cw * fw - 0.95, ch * fh - 0.72)
    dw, dh = diam_in / fw, diam_in / fh
    x0 = left + 0.5 * (right - left - cw * len(hss))
    for r, tp in enumerate(tps):
        for c, hs in enumerate(hss):
            cx = x0 + cw * (c + 0.5)
            cy = top - ch * (r + 0.5) - 0.004
            if not sel.drawn(hs, tp):
                _text(fig, cx, cy, f"Hs {hs:g} m, Tp {tp:g} s\nnot selected", ha="center",
                      va="center", fontsize=6.5, color=pal.grid)
                continue
            sp, hd, z, _ = _sheet_data(ds, loading, gm, hs, tp, thresholds)
            ax = fig.add_axes((cx - dw / 2, cy - dh / 2, dw, dh), projection="polar")
            draw_polar(ax, sp, hd, z, monochrome=monochrome)
            _text(fig, cx, cy + dh / 2 + 0.024, f"Hs {hs:g} m, Tp {tp:g} s", ha="center",
                  va="bottom", fontsize=7.5, weight="bold", color=pal.foreground)
    _legend(fig, thresholds, monochrome, bottom - 0.002, probability="p_exceed_upper" in ds)


def _sheet_list(sel):
    return [(ld, gm) for ld in sel.loadings for gm in sel.gm_m]


def _plan(sel):
    """Pages: cover, index pages, then (loading, gm, hss, tps, part, n_parts, sheet_no)."""
    sheets = []
    parts = _parts(sel)
    for k, (ld, gm) in enumerate(_sheet_list(sel), start=1):
        for p, (hss, tps) in enumerate(parts, start=1):
            sheets.append((ld, gm, hss, tps, p, len(parts), k))
    n_index = max(1, math.ceil(len(_sheet_list(sel)) / INDEX_ROWS_PER_PAGE))
    return n_index, sheets


COVER_WRAP = 112
"""Characters per cover line (7.8 pt DejaVu Sans on the A4 text width)."""


def _wrap_lines(text, width=COVER_WRAP):
    out = []
    for para in text.split("\n"):
        out.extend(textwrap.wrap(para, width, subsequent_indent="   " if para[:2] in
                                 ("- ", "1.", "2.", "3.", "4.", "5.") else "") or [""])
    return out


def _cover_sections(ds, sel, thresholds, info):
    a = ds.attrs
    ship_bits = []
    for key, label, unit in [("lpp_m", "length between perpendiculars Lpp", "m"),
                             ("breadth_m", "breadth (moulded)", "m"),
                             ("depth_m", "depth (moulded)", "m"),
                             ("service_speed_kn", "service speed", "kn"),
                             ("minimum_speed_kn", "minimum manoeuvring speed", "kn")]:
        if a.get(key) is not None:
            ship_bits.append(f"{label} {float(a[key]):g} {unit}")
    load_lines = []
    for ld in sel.loadings:
        trs = [_natural_period(ds, ld, gm) for gm in sel.gm_m]
        trs = [t for t in trs if math.isfinite(t)]
        if not trs:
            tr = ""
        elif f"{min(trs):.1f}" == f"{max(trs):.1f}":
            tr = f"; calm-water natural roll period {min(trs):.1f} s"
        else:
            tr = f"; calm-water natural roll period {min(trs):.1f} to {max(trs):.1f} s"
        gm_txt = ", ".join(f"{g:.2f}" for g in sel.gm_m)
        load_lines.append(f"- {ld}: GM {gm_txt} m{tr}")
    if sel.pairs is None:
        seas = (f"Significant wave height Hs {_fmt_list(sel.hs_m, 'm')} with peak period Tp "
                f"{_fmt_list(sel.tp_s, 's')}: {sel.n_sea_states} sea states per sheet.")
    else:
        seas = ("Selected sea states (Hs, Tp): "
                + "; ".join(f"{h:g} m, {t:g} s" for h, t in sel.pairs)
                + f": {sel.n_sea_states} per sheet.")
    sp = ds["speed_kn"].values
    hd = ds["heading_deg"].values
    seas += (f" Ship speeds {sp.min():g} to {sp.max():g} kn ({sp.size} values); wave headings "
             f"{hd.size} values from {180 - hd.max():g}° to {180 - hd.min():g}° off the bow.")
    model = str(a.get("model", "")).strip()
    model_words = MODEL_WORDS.get(model, f"the roll model '{model}'" if model else
                                  "a roll model not recorded in the cube")
    stat = ds["max_roll_deg"].attrs.get("long_name", "maximum roll angle")
    spectrum = a.get("spectrum")
    waves = (f"irregular long-crested waves ({spectrum})" if spectrum else
             "irregular long-crested waves of the given Hs and Tp")
    nreal = _attr(ds, "realizations")
    runs = (f"{nreal} realisation{'' if nreal == '1' else 's'} of "
            f"{_attr(ds, 'duration_s', '{:g}')} s each, random seed {_attr(ds, 'seed')}")
    if model in MODEL_WORDS:
        runs = f"model {model}; {runs}"
    method = (
        f"For every loading, GM, sea state, ship speed and wave direction in the tables the "
        f"ship's roll was simulated in {waves} with {model_words} ({runs}). "
        f"Each cell shows the zone of the statistic '{stat}' and of capsizing. Zones: "
        f"{'; '.join(t for _, t in _legend_entries(thresholds, 'p_exceed_upper' in ds))}.")
    limits = "\n".join([
        "- Only the loadings and GMs listed were computed. Use the sheet of the actual, "
        "free-surface corrected GM; if it lies between two sheets, read both and follow the "
        "more severe. A GM outside the range covered is not assessed.",
        "- Real seas differ from the idealised ones: they are short-crested, may hold swell "
        "and wind sea from different directions, and Hs and Tp estimated on board are "
        "uncertain. Between two sea states, read both polars and follow the more severe.",
        "- Zone boundaries are approximate: each cell shows the worst of its four computed speed and "
        "heading, and the statistics come from a limited number of simulated realisations. "
        "Keep a margin from caution and danger cells.",
        "- Not modelled: wind, cargo shift, green water, water on deck, flooding, "
        "manoeuvring, shallow water, and changes of GM during the voyage (consumption, "
        "free surfaces, ice). Surf-riding, broaching and synchronous roll need the other "
        "checks of MSC.1/Circ.1228.",
        "- A safe cell does not mean that large roll cannot occur; a danger cell means that "
        "large roll was predicted for those conditions.",
    ])
    use = "\n".join([
        "1. Choose the sheet of the loading and the actual GM (index page).",
        "2. Choose the polar of the observed or forecast sea state (Hs, Tp).",
        "3. Find the ship's speed (radius) and the direction the dominant waves come from, off "
        "the bow (angle; head seas at the top). The cell shows the zone.",
        "4. In a caution or danger cell, consider a change of course and/or speed into a safe "
        "region, and watch the roll: the actual motion of the ship overrides these sheets.",
    ])
    prov = "\n".join([
        f"- Ship file and offsets SHA-256: {_attr(ds, 'ship_sha256')}",
        f"- Cube file: {info['cube_name']}, SHA-256: {info['cube_sha']}",
        f"- Cube created {_attr(ds, 'created')} by polarguide "
        f"{_attr(ds, 'polarguide_version')}; grid: {_short(_attr(ds, 'grid'), 70)}",
        f"- Sheets made by polarguide {__version__} (matplotlib {info['mpl']}); "
        f"{'monochrome' if info['monochrome'] else 'colour'} print.",
    ])
    return [
        ("Ship", f"{info['ship']}." + (" Particulars: " + "; ".join(ship_bits) + "."
                                       if ship_bits else "")),
        ("Loadings and GMs covered", "\n".join(load_lines)),
        ("Sea states", seas),
        ("Method", method),
        ("Limits", limits),
        ("How to use the sheets", use),
        ("Provenance", prov),
    ]


def _short(text, n):
    text = " ".join(str(text).split())
    return text if len(text) <= n else text[: n - 3] + "..."


def _draw_cover(fig, ds, sel, thresholds, info, n_pages):
    from matplotlib.patches import FancyBboxPatch

    pal = _palette(False)
    _text(fig, 0.08, 0.93, "Parametric roll guidance", fontsize=22, weight="bold")
    _text(fig, 0.08, 0.905, "Polar sheets for the ship's operating manual", fontsize=13)
    _text(fig, 0.08, 0.875, info["ship"], fontsize=16, weight="bold")
    note = "  (cube creation date)" if info["date_from_cube"] else ""
    _text(fig, 0.08, 0.855, f"Date: {info['date']}{note}", fontsize=9)
    # the statement first, boxed: the master reads it before any polar
    lines = textwrap.wrap(SUPPORTING_TOOL, 96)
    h = 0.016 * len(lines) + 0.016
    y_box = 0.835 - h
    fig.add_artist(FancyBboxPatch((0.08, y_box), 0.84, h, boxstyle="square,pad=0.0",
                                  transform=fig.transFigure, facecolor="#f2f2f2",
                                  edgecolor="#000000", linewidth=1.0))
    for k, line in enumerate(lines):
        _text(fig, 0.1, y_box + h - 0.02 - 0.016 * k, line, fontsize=9, weight="bold")
    # the sections, shrunk to fit when a cube covers many loadings
    sections = [(head, _wrap_lines(body, COVER_WRAP)) for head, body in
                _cover_sections(ds, sel, thresholds, info)]
    need = sum(0.022 + 0.0128 * len(body) for _, body in sections)
    top, bottom = y_box - 0.02, 0.06
    scale = min(1.0, (top - bottom) / need)
    y = top
    for head, body in sections:
        _text(fig, 0.08, y, head, fontsize=9.5 * max(scale, 0.7), weight="bold")
        y -= 0.015 * scale
        for line in body:
            _text(fig, 0.08, y, line, fontsize=7.8 * scale)
            y -= 0.0128 * scale
        y -= 0.007 * scale
    _footer(fig, ds, info, 1, n_pages, pal)


def _draw_index(fig, ds, sel, thresholds, info, rows, page, n_pages, first_sheet_no,
                n_index):
    pal = _palette(False)
    _text(fig, 0.08, 0.93, "Index of sheets", fontsize=16, weight="bold")
    if n_index > 1:
        _text(fig, 0.92, 0.93, f"index page {page - 1} of {n_index}", fontsize=8, ha="right")
    _text(fig, 0.08, 0.905, f"{info['ship']}.  Sea states on every sheet: "
          f"{sel.n_sea_states}; thresholds: caution {thresholds.caution_deg:g} deg, danger "
          f"{thresholds.danger_deg:g} deg.", fontsize=8)
    cols = [(0.08, "sheet", "left"), (0.16, "page", "left"), (0.23, "loading", "left"),
            (0.47, "GM [m]", "right"), (0.62, "roll period [s]", "right"),
            (0.79, "highest roll [deg]", "right"), (0.93, "danger cells", "right")]
    y = 0.875
    for x, t, ha in cols:
        _text(fig, x, y, t, fontsize=8, weight="bold", ha=ha)
    fig.add_artist(_hline(fig, y - 0.005, pal.grid))
    y -= 0.02
    for k, (ld, gm, first_page, n_parts, worst, danger_share) in enumerate(rows):
        tr = _natural_period(ds, ld, gm)
        pages = f"{first_page}" if n_parts == 1 else f"{first_page}-{first_page + n_parts - 1}"
        vals = [f"{first_sheet_no + k}", pages, _short(ld, 40), f"{gm:.2f}",
                f"{tr:.1f}" if math.isfinite(tr) else "-",
                f"{worst:.1f}" if math.isfinite(worst) else "no data",
                f"{100 * danger_share:.0f} %"]
        for (x, _, ha), v in zip(cols, vals):
            _text(fig, x, y, v, fontsize=8, ha=ha)
        y -= 0.018
    note = ("Roll period: calm-water natural roll period of the loading at that GM. Highest "
            "roll: the largest value of the cube's maximum-roll statistic on the sheet. Danger "
            "cells: share of the sheet's cells (all its sea states, speeds and headings) in the "
            "danger or capsize zone. Where the actual GM lies between two sheets, read both and "
            "follow the more severe.")
    for k, line in enumerate(textwrap.wrap(note, 130)):
        _text(fig, 0.08, y - 0.01 - 0.012 * k, line, fontsize=6.5)
    _footer(fig, ds, info, page, n_pages, pal)


def _loading_thresholds(ds, loading, thresholds, info=None):
    """The thresholds of one loading's sheets: the cube's exposure, confidence and probability
    limit, and (unless the danger angle was given) the loading's roll limit as danger angle."""
    from dataclasses import replace

    from polarguide.cube.query import cube_thresholds, thresholds_for_loading

    c = cube_thresholds(ds.attrs, thresholds.caution_deg, thresholds.danger_deg)
    t = replace(thresholds, exposure_h=c.exposure_h, confidence=c.confidence, p_limit=c.p_limit)
    if info is None or info.get("loading_limits", True):
        t = thresholds_for_loading(t, loading, _guide(ds).roll_limits)
    return t


def _sheet_stats(ds, sel, loading, gm, thresholds):
    worst, n, nd = -np.inf, 0, 0
    for hs in sel.hs_m:
        for tp in sel.tp_s:
            if not sel.drawn(hs, tp):
                continue
            _, _, z, roll = _sheet_data(ds, loading, gm, hs, tp, thresholds)
            if np.isfinite(roll).any():
                worst = max(worst, float(np.nanmax(roll)))
            n += z.size
            nd += int(np.count_nonzero((z == zones.DANGER) | (z == zones.CAPSIZE)))
    return (worst if math.isfinite(worst) else float("nan")), (nd / n if n else 0.0)


def _info(ds, path, date, monochrome):
    import matplotlib

    label = _manual_date(ds, date)
    sha = file_sha256(path) if path is not None else "not computed (cube not read from a file)"
    return {
        "ship": str(ds.attrs.get("ship_name", "unnamed ship")),
        "cube_name": path.name if path is not None else "in memory",
        "cube_sha": sha,
        "cube_sha_short": sha[:16] if path is not None else "n/a",
        "date": label,
        "date_from_cube": date is None and not label.startswith("not recorded"),
        "mpl": matplotlib.__version__,
        "monochrome": bool(monochrome),
    }


def _check_thresholds(thresholds):
    if not isinstance(thresholds, zones.Thresholds):
        raise SheetsInputError("thresholds must be a polarguide.risk.zones.Thresholds",
                               field="thresholds", value=thresholds)
    return thresholds


def _selection_args(hs, tp, sea_states):
    return dict(hs=hs, tp=tp, sea_states=sea_states)


@dataclass(frozen=True)
class ManualResult:
    """What :func:`make_manual` wrote.

    Attributes
    ----------
    path : pathlib.Path
    pages : int
    bytes : int
        File size. [byte]
    sheets : tuple of (str, float, int)
        (loading, GM [m], first page) of every sheet.
    selection : Selection
    """

    path: Path
    pages: int
    bytes: int
    sheets: tuple
    selection: Selection


def _atomic(out_path, write, suffix):
    out = Path(out_path)
    if out.is_dir():
        raise SheetsInputError("is a directory, expected a file name", field="out (--out)",
                               value=str(out))
    if not out.parent.exists():
        raise SheetsInputError("folder does not exist", field="out (--out)", value=str(out))
    try:
        fd, tmp = tempfile.mkstemp(dir=out.parent, prefix=f".{out.name}.", suffix=suffix)
    except OSError as exc:
        raise SheetsInputError(f"cannot write there ({exc.strerror})", field="out (--out)",
                               value=str(out)) from None
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)
    return out


def make_manual(cube, out_path, loadings=None, gms=None, sea_states=None, *, hs=None, tp=None,
                monochrome=False, thresholds=zones.Thresholds(), date=None,
                loading_limits=True) -> ManualResult:
    """Write the polar sheets of a cube as a multi-page A4 vector PDF.

    Parameters
    ----------
    cube : str, os.PathLike or xarray.Dataset
        Cube file, name of a shipped cube (``demo``), or a Dataset from
        :func:`polarguide.cube.io.open_cube` (its file is hashed for the provenance).
    out_path : str or os.PathLike
        The PDF to write (under a temporary name first, then renamed).
    loadings : str or sequence of str, optional
        Loading names to print; None: all of the cube's.
    gms : float or sequence of float, optional
        GMs to print; each must be one of the cube's ``gm_m`` values. None: all. [m]
    sea_states : sequence of (float, float), optional
        (Hs [m], Tp [s]) pairs to print; the alternative to ``hs``/``tp``.
    hs, tp : float or sequence of float, optional
        Significant wave heights [m] and peak periods [s]; every Hs is printed with every Tp.
        None: all of the cube's.
    monochrome : bool
        Greys and hatches for a black-and-white printer.
    thresholds : polarguide.risk.zones.Thresholds
        Zone thresholds (the dashboard's defaults unless given). [deg]
    date : str, datetime.date or None
        Date printed on the pages (ISO ``YYYY-MM-DD``); None: the cube's creation date. The
        wall clock is never used, so the same cube gives the same bytes.
    loading_limits : bool
        A loading with a roll limit (``max_roll_deg`` in the ship file, the cube's
        ``max_roll_deg_by_loading``) takes it as its danger angle (the default); False: the
        ``thresholds``' danger angle for every loading.

    Returns
    -------
    ManualResult

    Raises
    ------
    polarguide.errors.CubeFileError
        Missing or corrupt cube.
    SheetsInputError
        A loading, GM or sea state not in the cube, a bad date or output path.
    """
    import matplotlib
    from matplotlib.backends.backend_pdf import PdfPages

    ds, path = _open(cube)
    thresholds = _check_thresholds(thresholds)
    sel = select(ds, loadings, gms, **_selection_args(hs, tp, sea_states))
    info = _info(ds, path, date, monochrome)
    n_index, plan = _plan(sel)
    n_pages = 1 + n_index + len(plan)
    first_page = {}
    for k, (ld, gm, *_rest) in enumerate(plan):
        first_page.setdefault((ld, gm), 2 + n_index + k)
    n_parts = len(_parts(sel))
    info["loading_limits"] = bool(loading_limits)
    rows = [(ld, gm, first_page[(ld, gm)], n_parts,
             *_sheet_stats(ds, sel, ld, gm, _loading_thresholds(ds, ld, thresholds, info)))
            for ld, gm in _sheet_list(sel)]
    meta = {"Title": f"Parametric roll polar sheets: {info['ship']}",
            "Subject": "Parametric roll guidance to the master (supporting tool only, "
                       "MSC.1/Circ.1228)",
            "Keywords": "parametric roll; polar diagram; operating manual",
            "Creator": f"polarguide {__version__}", **_PDF_METADATA}

    def write(tmp):
        with matplotlib.rc_context(RC_PARAMS), PdfPages(tmp, metadata=meta) as pdf:
            fig = _figure()
            _draw_cover(fig, ds, sel, thresholds, info, n_pages)
            pdf.savefig(fig)
            for i in range(n_index):
                fig = _figure()
                chunk = rows[i * INDEX_ROWS_PER_PAGE:(i + 1) * INDEX_ROWS_PER_PAGE]
                _draw_index(fig, ds, sel, thresholds, info, chunk, 2 + i, n_pages,
                            1 + i * INDEX_ROWS_PER_PAGE, n_index)
                pdf.savefig(fig)
            for k, (ld, gm, hss, tps, part, nparts, sheet_no) in enumerate(plan):
                fig = _figure()
                _draw_sheet_page(fig, ds, sel, ld, gm, hss, tps, thresholds, monochrome, info,
                                 part, nparts, sheet_no)
                _footer(fig, ds, info, 2 + n_index + k, n_pages, _palette(monochrome))
                pdf.savefig(fig)

    out = _atomic(out_path, write, ".pdf.part")
    return ManualResult(out, n_pages, out.stat().st_size,
                        tuple((ld, gm, first_page[(ld, gm)]) for ld, gm in _sheet_list(sel)),
                        sel)


def sheet_figures(cube, loading, gm, *, hs=None, tp=None, sea_states=None, monochrome=False,
                  thresholds=zones.Thresholds(), date=None, loading_limits=True):
    """The page figures of one sheet (one per part), without cover and index.

    Parameters
    ----------
    cube : str, os.PathLike or xarray.Dataset
    loading : str
        Loading name.
    gm : float
        GM, one of the cube's values. [m]
    hs, tp, sea_states, monochrome, thresholds, date
        As for :func:`make_manual`.

    Returns
    -------
    list of matplotlib.figure.Figure
        A4 portrait figures; draw or save them inside ``matplotlib.rc_context(sheets.RC_PARAMS)``
        for the sheets' fonts.
    """
    ds, path = _open(cube)
    thresholds = _check_thresholds(thresholds)
    sel = select(ds, [loading], [gm], **_selection_args(hs, tp, sea_states))
    info = _info(ds, path, date, monochrome)
    info["loading_limits"] = bool(loading_limits)
    _, plan = _plan(sel)
    figs = []
    for ld, g, hss, tps, part, nparts, _ in plan:
        fig = _figure()
        _draw_sheet_page(fig, ds, sel, ld, g, hss, tps, thresholds, monochrome, info, part,
                         nparts, 1)
        _footer(fig, ds, info, part, nparts, _palette(monochrome))
        figs.append(fig)
    return figs


def make_sheet_png(cube, loading, gm, out_png, *, hs=None, tp=None, sea_states=None,
                   monochrome=False, thresholds=zones.Thresholds(), date=None,
                   dpi=150, loading_limits=True) -> list[Path]:
    """Export one sheet (one loading and GM) as PNG.

    Parameters
    ----------
    cube : str, os.PathLike or xarray.Dataset
    loading : str
        Loading name.
    gm : float
        GM, one of the cube's values. [m]
    out_png : str or os.PathLike
        The PNG to write. A sheet with more sea states than fit on a page gives further
        files ``NAME-2.png``, ``NAME-3.png``...
    hs, tp, sea_states, monochrome, thresholds, date
        As for :func:`make_manual`.
    dpi : float
        Resolution. [dots per inch]

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    import matplotlib

    if not (isinstance(dpi, (int, float)) and math.isfinite(dpi) and 20 <= dpi <= 1200):
        raise SheetsInputError("dpi must lie in 20..1200", field="dpi (--png-dpi)", value=dpi)
    out = Path(out_png)
    with matplotlib.rc_context(RC_PARAMS):
        figs = sheet_figures(cube, loading, gm, hs=hs, tp=tp, sea_states=sea_states,
                             loading_limits=loading_limits,
                             monochrome=monochrome, thresholds=thresholds, date=date)
        written = []
        for k, fig in enumerate(figs, start=1):
            target = out if k == 1 else out.with_name(f"{out.stem}-{k}{out.suffix or '.png'}")
            written.append(_atomic(target, lambda tmp, f=fig: f.savefig(
                tmp, format="png", dpi=dpi, metadata={"Software": None}), ".png.part"))
    return written


# ----------------------------------------------------------------------------------------------
# command line
def _numbers(text: str, flag: str) -> list[float]:
    vals = []
    for part in str(text).split(","):
        part = part.strip()
        if not part:
            continue
        if not _NUM.match(part):
            raise SheetsInputError(f"expected comma-separated numbers, got {text!r}",
                                   field=flag, value=text)
        vals.append(float(part))
    if not vals:
        raise SheetsInputError(f"expected comma-separated numbers, got {text!r}", field=flag,
                               value=text)
    return vals


def _joined(values, flag):
    if values is None:
        return None
    out = []
    for v in values:
        out.extend(_numbers(v, flag))
    return out


def _pair(text: str):
    vals = _numbers(text.replace(":", ","), "--sea-state")
    if len(vals) != 2:
        raise SheetsInputError("expected HS,TP (two numbers: Hs [m], Tp [s])",
                               field="--sea-state", value=text)
    return tuple(vals)


def add_subparser(subparsers) -> argparse.ArgumentParser:
    """Register the ``sheets`` command on the top-level subparsers; sets ``func=run_cli``."""
    p = subparsers.add_parser(
        "sheets", help="print polar sheets (A4 vector PDF) for the operating manual",
        description="Print the cube's polar diagrams as an A4 vector PDF for the ship's "
                    "operating manual: a cover page (ship, method, limits, provenance), an index "
                    "and one sheet per loading and GM with a polar for every sea state. The "
                    "same cube and options give byte-identical files.",
        epilog="--hs and --tp select a grid: every chosen Hs with every chosen Tp (each "
               "defaults to all of the cube's). --sea-state HS,TP picks single pairs instead. "
               "Values must be the cube's own coordinates: the sheets never interpolate. Lists "
               "take commas or spaces; give CUBE first. Example: polarguide sheets demo "
               "--loading 'full load' --gm 1.5,2.0 --hs 5 7 --out manual.pdf")
    p.add_argument("cube", metavar="CUBE", help="cube netCDF file or the name of a shipped cube "
                   "(demo)")
    p.add_argument("--loading", action="extend", nargs="+", metavar="NAME",
                   help="loadings to print (several names, or the flag repeated; default all)")
    p.add_argument("--gm", action="extend", nargs="+", metavar="M",
                   help="GMs to print, cube values [m]: 1.5,2.0 or 1.5 2.0 (default all)")
    p.add_argument("--hs", action="extend", nargs="+", metavar="M",
                   help="significant wave heights, cube values [m] (default all)")
    p.add_argument("--tp", action="extend", nargs="+", metavar="S",
                   help="peak periods, cube values [s] (default all)")
    p.add_argument("--sea-state", action="append", metavar="HS,TP", type=str,
                   help="one sea state, Hs [m] and Tp [s] (repeatable; instead of --hs/--tp)")
    p.add_argument("--monochrome", action="store_true",
                   help="greys and hatches for a black-and-white printer")
    p.add_argument("--caution-deg", type=float, default=zones.DEFAULT_CAUTION_DEG,
                   help="maximum roll where the caution zone starts [deg] (default "
                        f"{zones.DEFAULT_CAUTION_DEG:g}, as the dashboard)")
    p.add_argument("--danger-deg", type=float, default=None,
                   help="roll where the danger zone starts [deg] (default: the loading's roll "
                        f"limit max_roll_deg when the ship file gives one, else "
                        f"{zones.DEFAULT_DANGER_DEG:g}, as the dashboard)")
    p.add_argument("--date", help="date printed, YYYY-MM-DD (default: the cube's creation "
                   "date)")
    p.add_argument("--out", metavar="MANUAL.pdf", help="the PDF to write")
    p.add_argument("--png", metavar="SHEET.png",
                   help="also (or only) write the selected sheets as PNG; with several "
                        "sheets the names get _LOADING_gmGM")
    p.add_argument("--png-dpi", type=float, default=150.0, help="PNG resolution [dpi]")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run_cli)
    return p


def _slug(text):
    return re.sub(r"[^A-Za-z0-9.]+", "-", str(text)).strip("-") or "loading"


def run_cli(args: argparse.Namespace) -> int:
    """Run a ``sheets`` command from parsed arguments; InputError propagates (exit 2 in cli)."""
    if not args.out and not args.png:
        raise SheetsInputError("give --out MANUAL.pdf and/or --png SHEET.png",
                               field="--out", value=None)
    try:
        limits = args.danger_deg is None
        thresholds = zones.Thresholds(caution_deg=args.caution_deg,
                                      danger_deg=(zones.DEFAULT_DANGER_DEG if limits
                                                  else args.danger_deg))
    except ValueError as exc:
        raise SheetsInputError(str(exc), field="--caution-deg/--danger-deg",
                               value=[args.caution_deg, args.danger_deg]) from None
    gms = _joined(args.gm, "--gm")
    hs = _joined(args.hs, "--hs")
    tp = _joined(args.tp, "--tp")
    pairs = [_pair(s) for s in args.sea_state] if args.sea_state else None
    if pairs is not None and (hs is not None or tp is not None):
        raise SheetsInputError("give either --sea-state or --hs/--tp, not both",
                               field="--sea-state", value=args.sea_state)
    ds = open_cube(args.cube)
    _manual_date(ds, args.date)                      # a bad --date fails before any work
    sel = select(ds, args.loading, gms, hs=hs, tp=tp, sea_states=pairs)
    report = {"cube": ds.attrs.get("source_path"), "sheets": len(sel.loadings) * len(sel.gm_m)}
    if args.out:
        res = make_manual(ds, args.out, list(sel.loadings), list(sel.gm_m),
                          sea_states=list(sel.pairs) if sel.pairs is not None else None,
                          hs=None if sel.pairs is not None else list(sel.hs_m),
                          tp=None if sel.pairs is not None else list(sel.tp_s),
                          monochrome=args.monochrome, thresholds=thresholds, date=args.date,
                          loading_limits=limits)
        report.update(out=str(res.path), pages=res.pages, bytes=res.bytes,
                      index=[{"loading": ld, "gm_m": gm, "page": pg} for ld, gm, pg in res.sheets])
    if args.png:
        pngs = []
        base = Path(args.png)
        many = len(sel.loadings) * len(sel.gm_m) > 1
        for ld in sel.loadings:
            for gm in sel.gm_m:
                target = base.with_name(f"{base.stem}_{_slug(ld)}_gm{gm:g}{base.suffix or '.png'}"
                                        ) if many else base
                pngs += make_sheet_png(
                    ds, ld, gm, target,
                    sea_states=list(sel.pairs) if sel.pairs is not None else None,
                    hs=None if sel.pairs is not None else list(sel.hs_m),
                    tp=None if sel.pairs is not None else list(sel.tp_s),
                    monochrome=args.monochrome, thresholds=thresholds, date=args.date,
                    dpi=args.png_dpi, loading_limits=limits)
        report["png"] = [str(p) for p in pngs]
    if args.json:
        print(json.dumps(report))
    else:
        if args.out:
            n = report["sheets"]
            print(f"wrote {report['out']}: {report['pages']} pages ({n} sheet"
                  f"{'' if n == 1 else 's'}), {report['bytes']} bytes")
        for p in report.get("png", []):
            print(f"wrote {p}")
    return 0


def main(argv=None) -> int:
    """Stand-alone entry point (``python -m polarguide.sheets.core``): exit 0, 2 on bad input."""
    parser = argparse.ArgumentParser(prog="polarguide")
    add_subparser(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["sheets", *(sys.argv[1:] if argv is None else argv)])
    try:
        return run_cli(args)
    except InputError as exc:
        print(f"polarguide: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())


def view_pdf(pslice, *, ship_name: str, lines=(), thresholds=None, monochrome=False,
             stamp: str = "") -> bytes:
    """One A4 vector page of the polar the dashboard shows ("print this view").

    Parameters
    ----------
    pslice : polarguide.cube.query.PolarSlice
        The interpolated polar (zones at the cube's speeds and headings).
    ship_name : str
    lines : sequence of str
        Text printed under the polar (recommendation, warnings).
    thresholds : polarguide.risk.zones.Thresholds, optional
        Defaults to the slice's.
    monochrome : bool
    stamp : str
        Time stamp or other identification printed in the footer (the caller's choice, so
        that the same view gives the same bytes).

    Returns
    -------
    bytes
        The PDF.
    """
    import io

    import matplotlib
    from matplotlib.backends.backend_pdf import PdfPages

    thr = pslice.thresholds if thresholds is None else thresholds
    pal = _palette(monochrome)
    buf = io.BytesIO()
    with matplotlib.rc_context(RC_PARAMS):
        fig = _figure()
        fig.patch.set_facecolor(pal.background)
        _text(fig, 0.06, 0.965, "Parametric roll polar: current view", fontsize=8,
              color=pal.foreground)
        _text(fig, 0.94, 0.965, ship_name, fontsize=8, ha="right", color=pal.foreground)
        _text(fig, 0.06, 0.945, f"{pslice.loading}: GM {pslice.gm_m:.2f} m, Hs {pslice.hs_m:g} m,"
              f" Tp {pslice.tp_s:g} s", fontsize=13, weight="bold", color=pal.foreground)
        if not pslice.in_range:
            _text(fig, 0.06, 0.925, "OUTSIDE THE CUBE: NOT ASSESSED", fontsize=10,
                  weight="bold", color=pal.foreground)
        ax = fig.add_axes([0.12, 0.36, 0.76, 0.54], projection="polar")
        draw_polar(ax, pslice.speed_kn, pslice.heading_deg, pslice.cell_zones(),
                   monochrome=monochrome, fontsize=8)
        _legend(fig, thr, monochrome, 0.34, probability=pslice.p_upper is not None)
        rule = zone_rule_text(thr, pslice.p_upper is not None)
        for k, line in enumerate(textwrap.wrap(rule, 150)[:3]):
            _text(fig, 0.06, 0.262 - 0.012 * k, line, fontsize=7, color=pal.foreground)
        y = 0.22
        for line in list(lines)[:12]:
            _text(fig, 0.06, y, str(line)[:140], fontsize=8, color=pal.foreground)
            y -= 0.015
        _text(fig, 0.06, 0.035, SUPPORTING_TOOL, fontsize=6.5, color=pal.foreground)
        _text(fig, 0.06, 0.022, f"polarguide {__version__}  {stamp}", fontsize=6.5,
              color=pal.foreground)
        with PdfPages(buf, metadata={"Title": "polarguide view", "Creator": "polarguide",
                                     "CreationDate": None, "Producer": None}) as pdf:
            pdf.savefig(fig)
    return buf.getvalue()
