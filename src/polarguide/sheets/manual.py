"""The operating manual: a cover, a sea-state index and the polar sheets, as a byte-reproducible
A4 vector PDF (or single sheets as PNG).
"""

from __future__ import annotations

import datetime
import io
import math
import multiprocessing
import os
import textwrap
import threading
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from polarguide import __version__
from polarguide.constants import REGISTRY, STATUS_WORDS
from polarguide.cube.io import describe_cube
from polarguide.risk import zones
from polarguide.sheets.polar import draw_polar, polar_cells
from polarguide.sheets.selection import (
    Selection,
    SheetsInputError,
    _attr,
    _check_thresholds,
    _fmt_list,
    _info,
    _loading_thresholds,
    _natural_period,
    _open,
    _selection_args,
    _sheet_data,
    _sheet_stats,
    _text,
    select,
)
from polarguide.sheets.style import (
    _PDF_METADATA,
    A4_PORTRAIT_IN,
    COVER_WRAP,
    RC_PARAMS,
    SUPPORTING_TOOL,
    _atomic,
    _figure,
    _footer,
    _hline,
    _legend,
    _legend_entries,
    _palette,
    _wrap_lines,
    zone_rule_text,
)

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.figure import Figure

__all__ = ["ManualResult", "make_manual", "make_sheet_png", "sheet_figures"]

MAX_COLS = 2
"""Hs columns per page; more Hs values continue on another page (two columns: polars about
9 cm across, readable at arm's length)."""
MAX_ROWS = 3
"""Tp rows per page; more Tp values continue on another page."""
INDEX_ROWS_PER_PAGE = 40
CHUNK_PAGES = 24
"""Sheet pages per separately rendered part of a manual. Fixed, so that a manual's bytes do not
depend on how many processes rendered it."""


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


def _reset_page(fig, axes_cache):
    """Empty a sheet page for the next one, keeping its polar axes (making a polar axes costs
    more than drawing it): figure texts, legend and lines go, the axes lose their artists and
    are hidden until used again."""
    for art in list(fig.texts) + list(fig.legends) + list(fig.artists) + list(fig.lines):
        art.remove()
    for ax in axes_cache.values():
        for art in list(ax.collections) + list(ax.texts) + list(ax.lines) + list(ax.patches):
            art.remove()
        ax.set_visible(False)


def _polar_axes(fig, rect, axes_cache):
    key = tuple(round(v, 6) for v in rect)
    ax = axes_cache.get(key) if axes_cache is not None else None
    if ax is None:
        ax = fig.add_axes(rect, projection="polar")
        if axes_cache is not None:
            axes_cache[key] = ax
    ax.set_visible(True)
    return ax


def _safe_everywhere(speed_kn, heading_deg, zone) -> bool:
    """True when every cell of the polar, over the whole 0-180 deg of headings and from zero
    speed, is computed and safe (no caution, danger, capsize or missing cell)."""
    cells, _ = polar_cells(speed_kn, heading_deg, zone)
    return set(cells) == {zones.SAFE}


def _draw_safe_disc(fig, cx, cy, dw, dh, speed_kn, pal):
    """A polar that is safe everywhere: a plain disc in the safe colour that says so (a
    labelled diagram of one colour only slows the reader)."""
    from matplotlib.patches import (
        Ellipse,  # imported on use: keeps start-up short where no figure is drawn
    )

    fig.add_artist(Ellipse((cx, cy), dw, dh, transform=fig.transFigure,
                           facecolor=pal.zone[zones.SAFE], edgecolor=pal.foreground,
                           linewidth=0.6))
    _text(fig, cx, cy, f"{zones.ZONE_NAMES[zones.SAFE].upper()}\nat every computed\n"
          f"speed ({min(speed_kn):g} to {max(speed_kn):g} kn)\nand wave heading", ha="center",
          va="center", ma="center", fontsize=8.5, weight="bold", color=pal.foreground)


def _draw_sheet_page(fig, ds, sel, loading, gm, hss, tps, thresholds, monochrome, info,
                     part, n_parts, sheet_no, axes_cache=None):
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
    full_key = ("Angle: wave heading as on the bridge screen and in the cube: 180° up = head "
                "seas (waves from ahead), 90° = beam seas, 0° down = following seas; the left "
                "half mirrors the right (symmetric hull). Radius: ship speed through the water "
                "[kn], rings at the computed speeds, labelled on the left half. "
                "Columns: significant wave height Hs [m]; rows: peak period Tp [s]. Each cell "
                "lies between neighbouring computed speeds and headings and shows the worst zone "
                "of its four corners, as the bridge dashboard does (no interpolation in GM, Hs "
                "or Tp). A sea state that is safe at every computed speed and heading is a plain "
                "disc that says so. " + zone_rule_text(thresholds, "p_exceed_upper" in ds) + " "
                + describe_cube(ds))
    full_lines = textwrap.wrap(full_key, 150)
    if part == 1:
        key_lines = full_lines
    else:
        # a short key: the zones are the legend below, the full key and the method stand on
        # the first page of the sheet
        key_lines = textwrap.wrap(
            "Reading: 180° up = head seas, 90° = beam seas, 0° down = following seas (the left "
            "half mirrors the right); radius: speed through the water [kn], rings labelled on "
            "the left half; columns Hs [m], rows Tp [s]; each cell shows the worst zone of its "
            "four computed corners; a plain disc: safe at every computed speed and heading. "
            f"Zones: the legend below. Full key and method: the first page of this sheet (part "
            f"1 of {n_parts}) and the cover.", 150)
    # a short key ends where the full one would: just above the polars
    y_key = 0.913 - 0.0115 * (len(full_lines) - len(key_lines))
    for k, line in enumerate(key_lines):
        _text(fig, 0.06, y_key - 0.0115 * k, line, fontsize=6.5, color=pal.foreground)
    # the grid of polars, the same cell size on every page of the sheet (below the full key)
    left, right, bottom = 0.06, 0.94, 0.115
    top = min(0.885, 0.913 - 0.0115 * len(full_lines) - 0.005)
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
            if _safe_everywhere(sp, hd, z):
                _draw_safe_disc(fig, cx, cy, dw, dh, sp, pal)
            else:
                ax = _polar_axes(fig, (cx - dw / 2, cy - dh / 2, dw, dh), axes_cache)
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


def _recalled_exposure_note() -> str:
    """The status of the zone rule's exposure time, when it is recalled (constants registry)."""
    c = REGISTRY["EXPOSURE_H"]
    if not c.recalled:
        return ""
    return (f"The default exposure time of the zones ({c.value:g} h) follows {c.source}; that "
            f"value is {STATUS_WORDS[c.status]}.")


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
    method = (
        f"For every loading, GM, sea state, ship speed and wave direction in the tables the "
        f"ship's roll was simulated. {describe_cube(ds)} Each cell shows the zone of "
        f"that statistic and of capsizing. Zones: "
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
        *([f"- {_recalled_exposure_note()}"] if _recalled_exposure_note() else []),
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
    from matplotlib.patches import (
        FancyBboxPatch,  # imported on use: keeps start-up short where no figure is drawn
    )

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
    parts = _parts(sel)
    if len(parts) > 1 and page == 2:
        # the sea-state index: which part of every sheet holds a sea state
        y -= 0.012
        _text(fig, 0.08, y, "Sea-state index: the part of every sheet (its first page + part "
              "- 1) that holds a sea state", fontsize=8, weight="bold")
        y -= 0.016
        for p_no, (hss, tps) in enumerate(parts, start=1):
            hs_txt = ", ".join(f"{h:g}" for h in hss)
            tp_txt = ", ".join(f"{t:g}" for t in tps)
            _text(fig, 0.08, y, f"part {p_no}: Hs {hs_txt} m  x  Tp {tp_txt} s", fontsize=7)
            y -= 0.0125
            if y < 0.12:
                break
    note = ("Roll period: calm-water natural roll period of the loading at that GM. Highest "
            "roll: the largest value of the cube's maximum-roll statistic on the sheet. Danger "
            "cells: share of the sheet's cells (all its sea states, speeds and headings) in the "
            "danger or capsize zone. Where the actual GM lies between two sheets, read both and "
            "follow the more severe.")
    for k, line in enumerate(textwrap.wrap(note, 130)):
        _text(fig, 0.08, y - 0.01 - 0.012 * k, line, fontsize=6.5)
    _footer(fig, ds, info, page, n_pages, pal)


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


def make_manual(cube: str | os.PathLike | xr.Dataset, out_path: str | os.PathLike,
                loadings: str | Sequence[str] | None = None,
                gms: float | Sequence[float] | None = None,
                sea_states: Sequence[tuple[float, float]] | None = None, *,
                hs: float | Sequence[float] | None = None,
                tp: float | Sequence[float] | None = None, monochrome: bool = False,
                thresholds: zones.Thresholds = zones.Thresholds(),
                date: str | datetime.date | None = None,
                loading_limits: bool = True) -> ManualResult:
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
    import matplotlib  # imported on use: keeps start-up short where no figure is drawn
    from matplotlib.backends.backend_pdf import (
        PdfPages,  # imported on use: keeps start-up short where no figure is drawn
    )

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

    def draw_head(pdf):
        fig = _figure()
        _draw_cover(fig, ds, sel, thresholds, info, n_pages)
        pdf.savefig(fig)
        for i in range(n_index):
            fig = _figure()
            chunk = rows[i * INDEX_ROWS_PER_PAGE:(i + 1) * INDEX_ROWS_PER_PAGE]
            _draw_index(fig, ds, sel, thresholds, info, chunk, 2 + i, n_pages,
                        1 + i * INDEX_ROWS_PER_PAGE, n_index)
            pdf.savefig(fig)

    jobs = [(sel, plan[k:k + CHUNK_PAGES], 2 + n_index + k, n_pages, thresholds, monochrome,
             info, meta)
            for k in range(0, len(plan), CHUNK_PAGES)]

    def _render_head():
        buf = io.BytesIO()
        with matplotlib.rc_context(RC_PARAMS), PdfPages(buf, metadata=meta) as pdf:
            draw_head(pdf)
        return buf.getvalue()

    def write(tmp):
        if len(jobs) <= 1:
            with matplotlib.rc_context(RC_PARAMS), PdfPages(tmp, metadata=meta) as pdf:
                draw_head(pdf)
                for job in jobs:
                    _draw_sheet_pages(pdf, ds, *job[:-1])
            return
        # a long manual: its sheet pages render in forked processes where that is safe (a
        # process whose only thread is this one) and here otherwise; the parts are joined in
        # order, so the bytes are the same whatever the number of processes
        n_proc = min(len(jobs), _usable_cores()) if _fork_is_safe() else 1
        if n_proc == 1:
            parts = [_render_head()] + [_render_sheet_pages(job, ds) for job in jobs]
        else:
            # the cube reaches the forked workers through their initializer, not pickled
            with ProcessPoolExecutor(n_proc, mp_context=multiprocessing.get_context("fork"),
                                     initializer=_set_worker_cube, initargs=(ds,)) as pool:
                futures = [pool.submit(_render_sheet_pages, job) for job in jobs]
                head = _render_head()
                parts = [head] + [f.result() for f in futures]
        _join_pdfs(parts, tmp, meta)

    out = _atomic(out_path, write, ".pdf.part")
    return ManualResult(out, n_pages, out.stat().st_size,
                        tuple((ld, gm, first_page[(ld, gm)]) for ld, gm in _sheet_list(sel)),
                        sel)


def _fork_is_safe() -> bool:
    """Forking copies only the calling thread: safe where it is the process's only Python
    thread (the command line), not inside a server with threads of its own."""
    return "fork" in multiprocessing.get_all_start_methods() and threading.active_count() == 1


def _usable_cores() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


def _draw_sheet_pages(pdf, ds, sel, plan, first_page, n_pages, thresholds, monochrome, info):
    """Add a run of sheet pages (one entry of the plan each) to an open PdfPages."""
    fig, axes_cache = _figure(), {}
    for k, (ld, gm, hss, tps, part, nparts, sheet_no) in enumerate(plan):
        _reset_page(fig, axes_cache)
        _draw_sheet_page(fig, ds, sel, ld, gm, hss, tps, thresholds, monochrome, info,
                         part, nparts, sheet_no, axes_cache)
        _footer(fig, ds, info, first_page + k, n_pages, _palette(monochrome))
        pdf.savefig(fig)


_WORKER_CUBE = None
"""The cube of a forked worker process (set by its initializer)."""


def _set_worker_cube(ds) -> None:
    global _WORKER_CUBE
    _WORKER_CUBE = ds


def _render_sheet_pages(job, ds=None) -> bytes:
    """PDF bytes of a run of sheet pages; in a worker process the cube is its own."""
    import matplotlib  # imported on use: keeps start-up short where no figure is drawn
    from matplotlib.backends.backend_pdf import (
        PdfPages,  # imported on use: keeps start-up short where no figure is drawn
    )

    *args, meta = job
    buf = io.BytesIO()
    with matplotlib.rc_context(RC_PARAMS), PdfPages(buf, metadata=meta) as pdf:
        _draw_sheet_pages(pdf, _WORKER_CUBE if ds is None else ds, *args)
    return buf.getvalue()


def _join_pdfs(parts: Sequence[bytes], out: str | os.PathLike, meta: dict) -> None:
    """Write the pages of several PDFs, in order, as one file (pypdf)."""
    if len(parts) == 1:
        Path(out).write_bytes(parts[0])
        return
    from pypdf import PdfReader, PdfWriter  # imported on use: only long manuals are joined

    writer = PdfWriter()
    for part in parts:
        writer.append(PdfReader(io.BytesIO(part)))
    # the manual's own metadata only (no producer, date or id: the same cube, the same bytes)
    writer.metadata = {f"/{k}": v for k, v in meta.items() if v is not None}
    with open(out, "wb") as f:
        writer.write(f)


def sheet_figures(cube: str | os.PathLike | xr.Dataset, loading: str, gm: float, *,
                  hs: float | Sequence[float] | None = None,
                  tp: float | Sequence[float] | None = None,
                  sea_states: Sequence[tuple[float, float]] | None = None,
                  monochrome: bool = False, thresholds: zones.Thresholds = zones.Thresholds(),
                  date: str | datetime.date | None = None,
                  loading_limits: bool = True) -> list[Figure]:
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


def make_sheet_png(cube: str | os.PathLike | xr.Dataset, loading: str, gm: float,
                   out_png: str | os.PathLike, *, hs: float | Sequence[float] | None = None,
                   tp: float | Sequence[float] | None = None,
                   sea_states: Sequence[tuple[float, float]] | None = None,
                   monochrome: bool = False, thresholds: zones.Thresholds = zones.Thresholds(),
                   date: str | datetime.date | None = None, dpi: float = 150,
                   loading_limits: bool = True) -> list[Path]:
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
    import matplotlib  # imported on use: keeps start-up short where no figure is drawn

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
