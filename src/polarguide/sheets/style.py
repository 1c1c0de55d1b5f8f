"""Page style of the printed polar sheets: A4 figure, fonts, zone palette and hatching for
monochrome print, footer, legend and the atomic PDF write.
"""

from __future__ import annotations

import os
import tempfile
import textwrap
from pathlib import Path

from polarguide import __version__
from polarguide.cube.query import legend_entries
from polarguide.risk import zones
from polarguide.sheets.selection import SheetsInputError, _text

__all__ = ["SUPPORTING_TOOL", "RC_PARAMS"]

A4_PORTRAIT_IN = (8.27, 11.69)
"""A4 portrait page size. [in]"""

SUPPORTING_TOOL = (
    "This guidance is only a supporting tool for the master's decision making "
    "(MSC.1/Circ.1228, paragraph 1.3). It does not replace the master's judgement of the "
    "actual situation, seamanship and the ship's approved stability information.")
"""The statement printed on the cover page (and, shortened, in the footer of every page)."""

FOOTER_NOTE = "A supporting tool only: the master's judgement decides (MSC.1/Circ.1228, 1.3)."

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


def _figure():
    from matplotlib.figure import (
        Figure,  # imported on use: keeps start-up short where no figure is drawn
    )

    return Figure(figsize=A4_PORTRAIT_IN)


def _footer(fig, ds, info, page, n_pages, pal):
    _text(fig, 0.06, 0.022, f"{info['ship']}  |  polarguide {__version__}  |  cube SHA-256 "
          f"{info['cube_sha_short']}  |  {info['date']}", fontsize=6.5, color=pal.foreground)
    _text(fig, 0.94, 0.022, f"page {page} of {n_pages}", fontsize=7, ha="right",
          color=pal.foreground)
    _text(fig, 0.06, 0.035, FOOTER_NOTE, fontsize=6.5, color=pal.foreground)
    fig.add_artist(_hline(fig, 0.045, pal.grid))


def _hline(fig, y, color):
    from matplotlib.lines import (
        Line2D,  # imported on use: keeps start-up short where no figure is drawn
    )

    return Line2D([0.06, 0.94], [y, y], transform=fig.transFigure, color=color, linewidth=0.5)


def _legend_entries(thresholds, probability):

    return legend_entries(thresholds, probability)


def zone_rule_text(thresholds: zones.Thresholds, probability: bool) -> str:
    """The zone rule in words: the probability rule of :mod:`polarguide.risk.zones` for cubes with
    exceedance probabilities, else the maximum-roll thresholds (as on the dashboard)."""
    if probability:
        return "Zone rule: " + zones.zone_definition_text(thresholds) + "."
    return (f"Zone rule: caution from {thresholds.caution_deg:g} deg, danger from "
            f"{thresholds.danger_deg:g} deg of the cube's maximum-roll statistic; capsize risk "
            f"where a realisation capsized; no data: not assessed.")


def _legend(fig, thresholds, monochrome, y_top, probability=False):
    from matplotlib.patches import (
        Patch,  # imported on use: keeps start-up short where no figure is drawn
    )

    pal = _palette(monochrome)
    handles, labels = [], []

    for z, text in legend_entries(thresholds, probability):
        p = Patch(facecolor=pal.zone[z], edgecolor=pal.grid, linewidth=0.4,
                  hatch=_hatch(z))
        _set_hatchcolor(p, _hatch_color(monochrome))
        handles.append(p)
        labels.append(text)                 # each entry names its zone first
    leg = fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, y_top), ncol=2,
                     fontsize=7, frameon=False, handlelength=2.6, handleheight=1.6,
                     columnspacing=1.5)

    for t in leg.get_texts():
        if hasattr(t, "set_fontfeatures"):
            t.set_fontfeatures(["-liga"])


COVER_WRAP = 112
"""Characters per cover line (7.8 pt DejaVu Sans on the A4 text width)."""


def _wrap_lines(text, width=COVER_WRAP):
    out = []
    for para in text.split("\n"):
        out.extend(textwrap.wrap(para, width, subsequent_indent="   " if para[:2] in
                                 ("- ", "1.", "2.", "3.", "4.", "5.") else "") or [""])
    return out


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
