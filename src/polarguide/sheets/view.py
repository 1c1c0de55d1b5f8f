""""Print this view": the bridge page's current polar, advice and notes on one A4 page.
"""

from __future__ import annotations

import io
import textwrap
from collections.abc import Sequence
from typing import TYPE_CHECKING

from polarguide import __version__
from polarguide.sheets.polar import draw_polar
from polarguide.sheets.selection import _text
from polarguide.sheets.style import (
    RC_PARAMS,
    SUPPORTING_TOOL,
    _figure,
    _legend,
    _palette,
    zone_rule_text,
)

if TYPE_CHECKING:
    from polarguide.cube.query import PolarSlice
    from polarguide.risk.zones import Thresholds

__all__ = []


VIEW_WRAP_CHARS = 118
"""Characters per printed text line of the view (wrapped at spaces, never cut). [-]"""


def _to_polar(x, y):
    """Screen (x right, y up = head seas) [kn] -> (theta clockwise from up [rad], r [kn])."""
    import numpy as np
    x, y = np.asarray(x, float), np.asarray(y, float)
    return np.arctan2(x, y), np.hypot(x, y)


def view_pdf(pslice: PolarSlice, *, ship_name: str, lines: Sequence[str] = (),
             thresholds: Thresholds | None = None, monochrome: bool = False,
             stamp: str = "", header: Sequence[str] = (),
             own: tuple[float, float, str] | None = None,
             options: Sequence[tuple[float, float, str]] = (), bands: Sequence[dict] = (),
             compass: Sequence[tuple] = (), footer: Sequence[str] = ()) -> bytes:
    """The bridge view on A4 ("print this view"): everything the screen shows.

    Parameters
    ----------
    pslice : polarguide.cube.query.PolarSlice
        The interpolated polar (zones at the cube's speeds and headings).
    ship_name : str
    lines : sequence of str
        The advice, status and method texts as on the screen, printed in full (wrapped at
        spaces, continued on further pages, never cut).
    thresholds : polarguide.risk.zones.Thresholds, optional
        Defaults to the slice's.
    monochrome : bool
    stamp : str
        Time stamp or other identification printed in the footer (the caller's choice, so
        that the same view gives the same bytes).
    header : sequence of str
        The page header's lines (ship, cube description).
    own : (float, float, str), optional
        Own ship: speed [kn], screen angle [deg] (0 = up = head seas, clockwise), label.
    options : sequence of (float, float, str)
        Recommended points, as ``own``.
    bands : sequence of dict
        Circ.1228 outlines: ``{"xs": [...], "ys": [...], "text": str, "dash": str}`` in the
        screen's coordinates [kn] (x right, y up).
    compass : sequence of (float, str[, float])
        Labels round the rim: screen angle [deg], text (true courses and words), and the
        label's radius as a fraction of the outer ring (default 1.12).
    footer : sequence of str
        Lines printed at the foot of every page.

    Returns
    -------
    bytes
        The PDF.
    """

    import matplotlib  # imported on use: keeps start-up short where no figure is drawn
    import numpy as np
    from matplotlib.backends.backend_pdf import (
        PdfPages,  # imported on use: keeps start-up short where no figure is drawn
    )

    thr = pslice.thresholds if thresholds is None else thresholds
    pal = _palette(monochrome)
    buf = io.BytesIO()
    paragraphs = []                 # a paragraph is never split across pages
    for line in lines:
        for part in str(line).split("\n"):
            paragraphs.append(textwrap.wrap(part, VIEW_WRAP_CHARS, break_long_words=False,
                                            break_on_hyphens=False) or [""])
    dash_mpl = {"dashed": (0, (4, 2)), "dotdash": (0, (4, 2, 1, 2)), "dotted": (0, (1, 2)),
                "solid": "solid"}

    def foot(fig):
        y = 0.048
        for ln in list(footer) + [SUPPORTING_TOOL]:
            for part in textwrap.wrap(ln, 150, break_long_words=False):
                _text(fig, 0.06, y, part, fontsize=6.5, color=pal.foreground)
                y -= 0.011
        _text(fig, 0.06, max(y, 0.008), f"polarguide {__version__}  {stamp}", fontsize=6.5,
              color=pal.foreground)

    with matplotlib.rc_context(RC_PARAMS):
        with PdfPages(buf, metadata={"Title": "polarguide view", "Creator": "polarguide",
                                     "CreationDate": None, "Producer": None}) as pdf:
            fig = _figure()
            fig.patch.set_facecolor(pal.background)
            _text(fig, 0.06, 0.972, "Parametric roll polar: current view", fontsize=8,
                  color=pal.foreground)
            _text(fig, 0.94, 0.972, ship_name, fontsize=8, ha="right", color=pal.foreground)
            y = 0.958
            for h in header:
                for part in textwrap.wrap(str(h), 150, break_long_words=False):
                    _text(fig, 0.06, y, part, fontsize=6.5, color=pal.foreground)
                    y -= 0.010
            _text(fig, 0.06, y - 0.008, f"{pslice.loading}: GM {pslice.gm_m:.2f} m, Hs "
                  f"{pslice.hs_m:g} m, Tp {pslice.tp_s:g} s", fontsize=12, weight="bold",
                  color=pal.foreground)
            if not pslice.in_range:
                _text(fig, 0.55, y - 0.008, "OUTSIDE THE CUBE: NOT ASSESSED", fontsize=10,
                      weight="bold", color=pal.foreground)
            ax = fig.add_axes([0.23, 0.47, 0.54, 0.32], projection="polar")
            draw_polar(ax, pslice.speed_kn, pslice.heading_deg, pslice.cell_zones(),
                       monochrome=monochrome, fontsize=7, angle_labels=not compass)
            r_max = ax.get_ylim()[1]
            ink = pal.foreground
            for b in bands:
                th, r = _to_polar(b["xs"], b["ys"])
                ax.plot(np.append(th, th[:1]), np.append(r, r[:1]), color="#1f3f7a",
                        lw=1.0, ls=dash_mpl.get(b.get("dash"), "solid"), zorder=4)
                if b.get("text"):
                    k = int(np.argmax(np.sin(th)))
                    _text(ax, th[k], min(r[k], r_max) * 1.02, b["text"], fontsize=6.5,
                          color="#1f3f7a", ha="left", va="center", zorder=5, clip_on=False)
            for v, deg, label in options:
                th = np.deg2rad(deg)
                ax.plot([th], [v], marker="o", ms=6, color="#145214", zorder=6)
                _text(ax, th, v, f" {label}", fontsize=7, weight="bold", color="#145214",
                      ha="left", va="bottom", zorder=6)
            if own is not None:
                v, deg, label = own
                th = np.deg2rad(deg)
                ax.plot([0, th], [0, v], color=ink, lw=2.0, zorder=7)
                ax.plot([th], [v], marker=(3, 0, -deg), ms=9, color=ink, zorder=7)
                _text(ax, th, v, f"  {label}", fontsize=7, weight="bold", color=ink,
                      ha="left", va="bottom", zorder=7)
            for entry in compass:
                deg, label = entry[0], entry[1]
                rf = entry[2] if len(entry) > 2 else 1.12
                th = np.deg2rad(deg)
                d = round(deg) % 360
                ha = "center" if d in (0, 180) else ("left" if d < 180 else "right")
                _text(ax, th, r_max * rf, str(label), fontsize=6.5, ha=ha, va="center",
                      ma="center", color=ink, clip_on=False, linespacing=1.0)
            _legend(fig, thr, monochrome, 0.43, probability=pslice.p_upper is not None)
            rule = zone_rule_text(thr, pslice.p_upper is not None)
            y = 0.365
            for part in textwrap.wrap(rule, 150, break_long_words=False):
                _text(fig, 0.06, y, part, fontsize=6.5, color=pal.foreground)
                y -= 0.010
            y -= 0.006
            bottom = 0.075 + 0.011 * (len(footer) + 2)
            step = 0.0125
            k = 0
            while True:
                while k < len(paragraphs) and (y - step * len(paragraphs[k]) > bottom - step
                                               or y > 0.9):
                    for ln in paragraphs[k]:
                        _text(fig, 0.06, y, ln, fontsize=7.5, color=pal.foreground)
                        y -= step
                    k += 1
                foot(fig)
                pdf.savefig(fig)
                if k >= len(paragraphs):
                    break
                fig = _figure()                         # the text continues, never cut
                fig.patch.set_facecolor(pal.background)
                _text(fig, 0.06, 0.972, "Parametric roll polar: current view (continued)",
                      fontsize=8, color=pal.foreground)
                y = 0.95
    return buf.getvalue()
