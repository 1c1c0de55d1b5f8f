"""The Bokeh polar diagram: speed on the radius, heading relative to the waves around, head seas up.

Drawing only: every number comes from :mod:`polarguide.guidance` (which reads the cube); angles
go through :mod:`polarguide.units` and :func:`polarguide.units.screen_to_math_rad`.

Data sources carry Bokeh ``name`` s (``<prefix>-cells``, ``<prefix>-own``, ...) so that browser
tests can find them with ``Bokeh.documents[0].get_model_by_name``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from bokeh.models import ColumnDataSource, HoverTool, Legend, LegendItem, Range1d
from bokeh.plotting import figure

from polarguide import units
from polarguide import units as units_mod
from polarguide.dashboard.theme import THEMES
from polarguide.guidance import advice as advice_mod
from polarguide.risk.zones import (
    CAPSIZE,
    CAUTION,
    DANGER,
    HATCH,
    LABEL,
    NO_DATA,
    PALETTES,
    SAFE,
    ZONE_NAMES,
    Thresholds,
    legend_entries,
    threshold_index,
)
from polarguide.rules import circ1228

if TYPE_CHECKING:
    from typing import Any

    from polarguide.cube.query import PolarSlice
    from polarguide.guidance.advice import Advice

ZONE_ORDER = (SAFE, CAUTION, DANGER, CAPSIZE, NO_DATA)
ZONE_CODE = {name: z for z, name in ZONE_NAMES.items()}
LABEL_PX = 16
"""Smallest spacing of the zone letters on screen; smaller cells carry the hatch only. [px]"""

# Circ.1228 overlay: outlines in a neutral colour (never red), one dash style per zone
SCREEN_STYLE = {
    "parametric": {"dash": "dashed", "hatch": "\\", "short": "TE\u2248TR/2"},
    "synchronous": {"dash": "dotdash", "hatch": "|", "short": "TE\u2248TR"},
    "high_waves": {"dash": "dotted", "hatch": "-", "short": "high waves"},
    "surf_riding": {"dash": "solid", "hatch": "v", "short": "surf-riding"},
}
OVERLAY = {k: t.overlay for k, t in THEMES.items()}
OWN = {k: t.own for k, t in THEMES.items()}
OPTION = {k: t.option for k, t in THEMES.items()}
TEXT = {k: t.text for k, t in THEMES.items()}

SCREEN_SLOTS = 8
"""Rows of the Circ.1228 overlay source, always all present: two branches each of TE near TR/2,
TE near TR and successive high waves, the surf-riding cone, one spare. Unused rows are
degenerate, invisible triangles. BokehJS rejects a patches source whose number of polygons
shrinks in the same document patch as other changes (``Out of bounds: 0 <= 0 < 0`` from its
ragged arrays, seen in chromium on GM below the cube); a fixed row count never shrinks."""


def _hatch(z):
    h = HATCH[int(z)]
    return h if h else " "


def _band_polygon(y_lo, y_hi, radius, cone=False, n=48):
    """Outline of the part of the disc of ``radius`` with y_lo <= y <= y_hi (and |x| <= -y)."""
    a, b = max(y_lo, -radius), min(y_hi, radius)
    if not a < b:
        return None
    ys = np.linspace(a, b, n)
    half = np.sqrt(np.maximum(radius**2 - ys**2, 0.0))
    if cone:
        half = np.minimum(half, np.maximum(-ys, 0.0))
    if np.all(half <= 1e-9):
        return None
    xs = np.concatenate([half, -half[::-1]])
    yy = np.concatenate([ys, ys[::-1]])
    return xs.tolist(), yy.tolist()


class PolarPlot:
    """One polar diagram and its data sources.

    Parameters
    ----------
    guide : polarguide.cube.query.CubeGuide
        Gives the grid (rings, spokes, radius).
    prefix : str
        Prefix of the Bokeh model names.
    size : int
        Frame width and height. [px]
    legend : bool
        Draw the zone legend (Bokeh) below the polar; the dashboard uses an HTML legend.
    """

    def __init__(self, guide, prefix="polar", size=560, legend=False, max_size=None):
        self.guide = guide
        self.prefix = prefix
        self.radius = float(guide.speed_kn[-1])
        R = self.radius
        self.size = size
        self.pad = pad = 1.45
        scale = {} if not max_size else {"sizing_mode": "scale_width", "aspect_ratio": 1,
                                          "min_width": size, "max_width": max_size}
        self.fig = figure(name=f"{prefix}-figure", width=size, height=size, **scale,
                          match_aspect=True, x_axis_type=None, y_axis_type=None,
                          x_range=Range1d(-R * pad, R * pad), y_range=Range1d(-R * pad, R * pad),
                          tools="pan,wheel_zoom,reset,save", toolbar_location="right",
                          min_border=4)
        self.fig.toolbar.logo = None
        self.fig.grid.visible = False
        self.fig.title.text_font_size = "13px"

        empty_cells = {k: [] for k in (
            "inner", "outer", "start", "end", "color", "hatch", "zone", "speed",
            "heading", "course", "roll", "pcap", "te", "pexc")}
        self.cells = ColumnDataSource(empty_cells, name=f"{prefix}-cells")
        self.labels = ColumnDataSource({"x": [], "y": [], "text": []}, name=f"{prefix}-labels")
        self.rings = ColumnDataSource({"r": [], "lx": [], "ly": [], "text": []},
                                      name=f"{prefix}-rings")
        self.compass = ColumnDataSource({"x0": [], "y0": [], "x1": [], "y1": [], "lx": [],
                                         "ly": [], "text": [], "align": []},
                                        name=f"{prefix}-compass")
        self.screen = ColumnDataSource(self._screen_data([]), name=f"{prefix}-screening")
        self.meta = ColumnDataSource({"rev": [0], "in_range": [0], "own_zone": ["no data"]},
                                     name=f"{prefix}-meta")
        self.fig.tags = [self.meta]           # in the document without a glyph
        self.own = ColumnDataSource({"x0": [], "y0": [], "x": [], "y": [], "angle": [],
                                     "text": []}, name=f"{prefix}-own")
        self.options = ColumnDataSource({"x": [], "y": [], "xo": [], "yo": [], "text": []},
                                        name=f"{prefix}-options")

        p = self.fig
        self.wedges = p.annular_wedge(
            x=0, y=0, inner_radius="inner", outer_radius="outer", start_angle="start",
            end_angle="end", fill_color="color", line_width=0.5, source=self.cells,
            name=f"{prefix}-wedges")
        # the second cue: one hatch layer per zone with a scalar pattern (a per-cell hatch
        # column makes BokehJS build one pattern canvas per cell on every redraw: seconds)
        self.hatch_sources, self.hatch_renderers = {}, {}
        for z in ZONE_ORDER:
            if not HATCH[z]:
                continue
            src = ColumnDataSource({"inner": [], "outer": [], "start": [], "end": []},
                                   name=f"{prefix}-hatch-{z}")
            self.hatch_sources[z] = src
            self.hatch_renderers[z] = p.annular_wedge(
                x=0, y=0, inner_radius="inner", outer_radius="outer", start_angle="start",
                end_angle="end", fill_alpha=0.0, line_alpha=0.0, hatch_pattern=HATCH[z],
                hatch_alpha=0.55, hatch_scale=8, source=src)
        self.cell_text = p.text(x="x", y="y", text="text", text_font_size="9px",
                                text_font_style="bold", text_align="center",
                                text_baseline="middle", source=self.labels)
        self.screen_patches = p.patches(xs="xs", ys="ys", fill_alpha="fill_alpha",
                                        line_alpha="alpha", line_width=1.6, line_dash="dash",
                                        hatch_pattern="hatch", hatch_alpha="hatch_alpha",
                                        hatch_scale=10, source=self.screen)
        self.screen_text = p.text(x="lx", y="ly", text="text", text_font_size="10px",
                                  text_align="left", text_baseline="middle", source=self.screen)
        self.ring_glyph = p.circle(x=0, y=0, radius="r", fill_alpha=0, line_width=0.8,
                                   source=self.rings)
        self.ring_text = p.text(x="lx", y="ly", text="text", text_font_size="10px",
                                text_align="left", text_baseline="bottom", source=self.rings)
        self.spokes = p.segment(x0="x0", y0="y0", x1="x1", y1="y1", line_width=0.6,
                                line_dash="dotted", source=self.compass)
        self.compass_text = p.text(x="lx", y="ly", text="text", text_font_size="11px",
                                   text_align="align", text_baseline="middle",
                                   source=self.compass)
        self.option_lines = p.segment(x0="xo", y0="yo", x1="x", y1="y", line_width=1.5,
                                      line_dash="dashed", source=self.options)
        self.option_marks = p.scatter(x="x", y="y", marker="circle", size=11, fill_alpha=0.9,
                                      line_width=1.5, source=self.options)
        self.option_text = p.text(x="x", y="y", text="text", text_font_size="11px",
                                  text_font_style="bold", x_offset=8, y_offset=-8,
                                  source=self.options)
        self.own_line = p.segment(x0="x0", y0="y0", x1="x", y1="y", line_width=3,
                                  source=self.own)
        self.own_mark = p.scatter(x="x", y="y", marker="triangle", size=16, angle="angle",
                                  line_width=1.5, source=self.own)
        self.own_text = p.text(x="x", y="y", text="text", text_font_size="11px",
                               text_font_style="bold", x_offset=10, y_offset=10,
                               source=self.own)
        p.add_tools(HoverTool(renderers=[self.wedges], tooltips=[
            ("zone", "@zone"), ("speed", "@speed kn"), ("wave heading", "@heading"),
            ("true course", "@course"), ("max roll", "@roll"), ("p capsize", "@pcap"),
            ("P(roll > caution), upper bound", "@pexc"), ("TE (Tp wave)", "@te")]))

        self.legend_renderers = {}
        if legend:
            items = []
            for z, text in legend_entries():
                r = p.rect(x=[1e6], y=[1e6], width=1, height=1, fill_color="#ffffff",
                           hatch_pattern=_hatch(z), hatch_alpha=0.55, line_color="#888888")
                self.legend_renderers[z] = r
                items.append(LegendItem(label=f"[{LABEL[z] or ' '}] {text}", renderers=[r]))
            self.legend = Legend(items=items, location="center", orientation="vertical",
                                 label_text_font_size="11px", glyph_width=22, glyph_height=14,
                                 spacing=1, padding=4, margin=2)
            p.add_layout(self.legend, "below")
        else:
            self.legend = None
        self._draw_rings()
        self.palette = "day"
        self.set_palette("day")

    # ------------------------------------------------------------------------------------
    def _draw_rings(self):
        step = _nice_step(self.radius)
        rs = list(np.arange(step, self.radius + 1e-9, step))
        if not rs or abs(rs[-1] - self.radius) > 1e-6:
            rs.append(self.radius)
        ang = np.deg2rad(282.0)               # labels just above the port beam spoke
        self.rings.data = {"r": rs, "lx": [r * np.sin(ang) for r in rs],
                           "ly": [r * np.cos(ang) for r in rs],
                           "text": [f"{r:g} kn" for r in rs]}

    def set_palette(self, name: str) -> None:
        """Switch the figure to the day, dusk or night palette (zone colours from zones.py)."""
        pal = PALETTES[name]
        self.palette = name
        p = self.fig
        p.background_fill_color = pal.background
        p.border_fill_color = pal.background
        p.styles = {"background-color": pal.background}     # no light seam round the canvas
        p.outline_line_color = pal.grid
        text = TEXT.get(name, pal.foreground)
        p.title.text_color = text
        for g in (self.ring_glyph, self.spokes):
            g.glyph.line_color = pal.grid
        for t in (self.ring_text, self.compass_text, self.own_text):
            t.glyph.text_color = text
        self.cell_text.glyph.text_color = "#000000" if name == "day" else text
        self.wedges.glyph.line_color = pal.background
        for r in self.hatch_renderers.values():
            r.glyph.hatch_color = pal.foreground
        ov = OVERLAY.get(name, OVERLAY["day"])
        self.screen_patches.glyph.line_color = ov
        self.screen_patches.glyph.fill_color = ov
        self.screen_patches.glyph.hatch_color = ov
        self.screen_text.glyph.text_color = ov
        own = OWN.get(name, OWN["day"])
        self.own_line.glyph.line_color = own
        self.own_mark.glyph.fill_color = own
        self.own_mark.glyph.line_color = pal.background
        opt = OPTION.get(name, OPTION["day"])
        for g in (self.option_lines, self.option_marks):
            g.glyph.line_color = opt
        self.option_marks.glyph.fill_color = opt
        self.option_text.glyph.text_color = opt
        if self.legend is not None:
            self.legend.background_fill_color = pal.background
            self.legend.border_line_color = pal.grid
            self.legend.label_text_color = text
            for z, r in self.legend_renderers.items():
                r.glyph.fill_color = pal.zone[z]
                r.glyph.hatch_color = pal.foreground
                r.glyph.line_color = pal.grid

    def set_thresholds(self, thresholds: Thresholds) -> None:
        """Write the thresholds into the legend."""
        if self.legend is None:
            return
        for item, (z, text) in zip(self.legend.items, legend_entries(thresholds)):
            item.label = {"value": f"[{LABEL[z] or ' '}] {text}"}

    # ------------------------------------------------------------------------------------
    def update(self, pslice: PolarSlice, course_deg: float, speed_kn: float,
               wave_from_deg: float, advice: Advice | None = None,
               bands: list[dict[str, Any]] | None = None, title: str = "",
               rev: int = 0) -> None:
        """Redraw from a :class:`polarguide.cube.query.PolarSlice` (one data push per source).

        Parameters
        ----------
        pslice : polarguide.cube.query.PolarSlice
        course_deg, speed_kn, wave_from_deg : float
            Own ship: true course [deg], speed [kn]; true direction the waves come from [deg].
        advice : polarguide.guidance.advice.Advice, optional
            Its options are drawn as numbered points.
        bands : list of dict, optional
            :func:`polarguide.rules.circ1228.circ1228_bands`; None hides the overlay.
        title : str
        rev : int
            Revision of the inputs drawn, written last into ``<prefix>-meta`` (with the
            own-ship zone) so that a browser can tell that the polar and the text panes
            show the same inputs.
        """
        pal = PALETTES[self.palette]
        self.fig.title.text = title
        cells, labels = self._cell_data(pslice, wave_from_deg, pal)
        _push(self.cells, cells)
        _push(self.labels, labels)
        zone_of = np.asarray([ZONE_CODE[n] for n in cells["zone"]], int)
        for z, src in self.hatch_sources.items():
            m = zone_of == z
            _push(src, {k: cells[k][m] for k in ("inner", "outer", "start", "end")})
        _push(self.compass, self._compass_data(wave_from_deg))
        _push(self.screen, self._screen_data(bands or []))
        ok = all(np.isfinite(v) for v in (course_deg, speed_kn, wave_from_deg))
        if ok:
            th = float(units.screen_angle_from_true(course_deg, wave_from_deg))
            x, y = units_mod.polar_xy(speed_kn, th)
            own = {"x0": [0.0], "y0": [0.0], "x": [float(x)], "y": [float(y)],
                   "angle": [float(-np.deg2rad(th))],
                   "text": [f"own ship {advice_mod._deg(course_deg)} {speed_kn:.1f} kn"]}
        else:
            own = {k: [] for k in ("x0", "y0", "x", "y", "angle", "text")}
        _push(self.own, own)
        opts = {"x": [], "y": [], "xo": [], "yo": [], "text": []}
        if advice is not None and ok:
            x0, y0 = own["x"][0], own["y"][0]
            for n, o in enumerate(advice.options, 1):
                th = float(units.screen_angle_from_true(o.course_deg, wave_from_deg))
                x, y = units_mod.polar_xy(o.speed_kn, th)
                opts["x"].append(float(x))
                opts["y"].append(float(y))
                opts["xo"].append(x0)
                opts["yo"].append(y0)
                opts["text"].append(str(n))
        _push(self.options, opts)
        own_zone = NO_DATA
        if ok:
            own_zone = int(pslice.zone_at(
                speed_kn, float(units.wave_heading_from_true(course_deg, wave_from_deg))))
        self.meta.data = {"rev": [int(rev)], "in_range": [int(bool(pslice.in_range))],
                          "own_zone": [ZONE_NAMES[own_zone]]}

    def _cell_data(self, s, wave_from_deg, pal):
        """Wedge columns (numeric ones as arrays) and the sparse label columns."""
        sp, hd = s.speed_kn, s.heading_deg
        cz = s.cell_zones()
        roll, pcap = s.cell_values()
        ns, nh = cz.shape
        i, j = np.meshgrid(np.arange(ns), np.arange(nh), indexing="ij")
        i, j = i.ravel(), j.ravel()
        inner, outer = sp[i], sp[i + 1]
        mu_lo, mu_hi = hd[j], hd[j + 1]
        z = cz.ravel().astype(int)
        tw = s.tp_s
        vm, mum = 0.5 * (inner + outer), 0.5 * (mu_lo + mu_hi)
        if np.isfinite(tw) and tw > 0:
            te = circ1228.encounter_period_s(tw, vm, mum)
        else:
            te = np.full(vm.shape, np.nan)
        # right half: screen angle 180 - mu (mu_hi -> smaller screen angle); left half mirrored
        right_lo, left_hi = units.screen_angles_from_wave_heading(mu_hi)
        right_hi, left_lo = units.screen_angles_from_wave_heading(mu_lo)
        left_hi = np.where(left_hi == 0.0, 360.0, left_hi)
        halves = ((right_lo, right_hi), (left_lo, left_hi))
        # a screen sector [lo, hi] clockwise == anticlockwise from angle(hi) to angle(lo)
        start = np.concatenate([units_mod.screen_to_math_rad(hi) for lo, hi in halves])
        end = np.concatenate([units_mod.screen_to_math_rad(lo) for lo, hi in halves])
        zone_col = [ZONE_NAMES[q] for q in z]
        color = [pal.zone[q] for q in z]
        hatch = [_hatch(q) for q in z]
        speed = [f"{a:g}-{b:g}" for a, b in zip(inner, outer)]
        heading = [f"{a:g}-{b:g} deg (180 = head seas)" for a, b in zip(mu_lo, mu_hi)]
        if np.isfinite(wave_from_deg):
            course = []
            for lo, hi in halves:
                c_lo = units.course_from_screen(lo, wave_from_deg)
                c_hi = units.course_from_screen(hi, wave_from_deg)
                course += [f"{advice_mod._deg(a)}-{advice_mod._deg(b)}" for a, b in zip(c_lo, c_hi)]
        else:
            course = ["-"] * (2 * z.size)
        rtxt = ["no data" if not np.isfinite(v) else f"{v:.1f} deg" for v in roll.ravel()]
        ptxt = ["no data" if not np.isfinite(v) else f"{v:.2f}" for v in pcap.ravel()]
        ttxt = ["-" if not np.isfinite(v) else f"{v:.1f} s" for v in te]
        pexc = ["-"] * z.size                  # probability cubes: the caution bound per cell
        if s.p_upper is not None:
            try:

                k = threshold_index(s.threshold_deg, s.thresholds.caution_deg)
                a = s.p_upper[..., k]
                st = np.stack([a[:-1, :-1], a[1:, :-1], a[:-1, 1:], a[1:, 1:]]).max(axis=0)
                pexc = ["no data" if not np.isfinite(v) else f"{100 * v:.3g} %"
                        for v in st.ravel()]
            except ValueError:
                pexc = ["no data"] * z.size
        cells = {"inner": np.concatenate([inner, inner]), "outer": np.concatenate([outer, outer]),
                 "start": start, "end": end, "color": color * 2, "hatch": hatch * 2,
                 "zone": zone_col * 2, "speed": speed * 2, "heading": heading * 2,
                 "course": course, "roll": rtxt * 2, "pcap": ptxt * 2, "te": ttxt * 2,
                 "pexc": pexc * 2}
        # letters where they fit: on a lattice spaced at least LABEL_PX apart on screen
        ppk = self.size / (2 * self.radius * self.pad)               # pixels per knot
        radial_px = (outer - inner) * ppk
        ki = np.maximum(1, np.ceil(LABEL_PX / np.maximum(radial_px, 1e-9))).astype(int)
        arc_px = vm * np.deg2rad(mu_hi - mu_lo) * ppk
        kj = np.maximum(1, np.ceil(LABEL_PX / np.maximum(arc_px, 1e-9))).astype(int)
        pick = (i % ki == 0) & (j % kj == 0) & (z != SAFE)
        lx, ly, text = [], [], []
        for lo, hi in halves:
            x, y = units_mod.polar_xy(vm[pick], 0.5 * (lo + hi)[pick])
            lx.append(x)
            ly.append(y)
            text += [LABEL[q] for q in z[pick]]
        labels = {"x": np.concatenate(lx), "y": np.concatenate(ly), "text": text}
        return cells, labels

    def _compass_data(self, wave_from_deg):
        R = self.radius
        d = {"x0": [], "y0": [], "x1": [], "y1": [], "lx": [], "ly": [], "text": [], "align": []}
        words = {0: "head seas", 90: "beam", 180: "following seas", 270: "beam"}
        for th in range(0, 360, 30):
            x1, y1 = units_mod.polar_xy(R, th)
            lx, ly = units_mod.polar_xy(R * 1.1, th)
            parts = []
            if np.isfinite(wave_from_deg):
                parts.append(advice_mod._deg(units.course_from_screen(th, wave_from_deg)))
            if th in words:
                parts.append(("\n" if th in (90, 270) else " ") + words[th])
            d["x0"].append(0.0)
            d["y0"].append(0.0)
            d["x1"].append(float(x1))
            d["y1"].append(float(y1))
            d["lx"].append(float(lx))
            d["ly"].append(float(ly))
            d["text"].append("".join(parts).strip())
            d["align"].append("center" if th in (0, 180) else ("left" if th < 180 else "right"))
        if np.isfinite(wave_from_deg):
            d["x0"].append(0.0)
            d["y0"].append(R)
            d["x1"].append(0.0)
            d["y1"].append(R)
            d["lx"].append(0.0)
            d["ly"].append(R * 1.22)
            d["text"].append(f"\u25bc waves from {advice_mod._deg(wave_from_deg)}")
            d["align"].append("center")
        return d

    def _screen_data(self, bands):
        """Overlay rows: one per band drawn, padded to :data:`SCREEN_SLOTS` invisible rows."""
        d = {"xs": [], "ys": [], "dash": [], "hatch": [], "lx": [], "ly": [], "text": [],
             "alpha": [], "fill_alpha": [], "hatch_alpha": []}
        R = self.radius
        for b in bands:
            poly = _band_polygon(b["y_lo"], b["y_hi"], R, cone=b["cone"])
            if poly is None:
                continue
            st = SCREEN_STYLE[b["key"]]
            d["xs"].append(poly[0])
            d["ys"].append(poly[1])
            d["dash"].append(st["dash"])
            d["hatch"].append(st["hatch"])
            ymid = 0.5 * (max(b["y_lo"], -R) + min(b["y_hi"], R))
            d["lx"].append(float(np.sqrt(max(R**2 - ymid**2, 0.0))) + 0.02 * R)
            d["ly"].append(float(ymid))
            d["text"].append(st["short"])
            d["alpha"].append(1.0)
            d["fill_alpha"].append(0.08)
            d["hatch_alpha"].append(0.35)
        for k in d:
            del d[k][SCREEN_SLOTS:]
        while len(d["xs"]) < SCREEN_SLOTS:             # invisible, zero-area filler rows
            for k, v in (("xs", [0.0, 0.0, 0.0]), ("ys", [0.0, 0.0, 0.0]), ("dash", "solid"),
                         ("hatch", " "), ("lx", 0.0), ("ly", 0.0), ("text", ""),
                         ("alpha", 0.0), ("fill_alpha", 0.0), ("hatch_alpha", 0.0)):
                d[k].append(list(v) if isinstance(v, list) else v)
        return d


def _same(a, b):
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        return a.shape == b.shape and a.dtype.kind == b.dtype.kind and bool(
            np.array_equal(a, b, equal_nan=a.dtype.kind == "f"))
    return list(a) == list(b)


def _push(source, new):
    """Send only the columns that changed (one small websocket patch), or replace all."""
    old = source.data
    if set(old) == set(new) and len({len(v) for v in new.values()}) <= 1 and all(
            len(old[k]) == len(v) for k, v in new.items()):
        changed = {k: v for k, v in new.items() if not _same(old[k], v)}
        if changed:
            source.data.update(changed)
    else:
        source.data = new


def _nice_step(r):
    for s in (1, 2, 4, 5, 10, 20, 50):
        if r / s <= 6:
            return float(s)
    return float(r / 5)
