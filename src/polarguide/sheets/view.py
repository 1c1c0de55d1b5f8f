""""Print this view": the bridge page's current polar, advice and notes on one A4 page.
"""

from __future__ import annotations


import textwrap


from polarguide import __version__

from polarguide.sheets.polar import draw_polar
from polarguide.sheets.selection import _text
from polarguide.sheets.style import RC_PARAMS, SUPPORTING_TOOL, _figure, _legend, _palette, zone_rule_text

__all__ = []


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
