"""Day, dusk and night colours of the bridge page (text, surfaces, zone words, alarm).

After the day/dusk/night conventions of shipborne navigation displays (IHO S-52 colour tables,
IEC 62288): by day dark text on a light background; at dusk and at night light text on a black
background, the night table dim enough to keep the watch's night vision (no large light areas;
text only as bright as a 7:1 contrast needs). Red is kept for danger and the alarm.

Every text colour here has a contrast of at least 7:1 (WCAG 2 enhanced level) against the
background it is drawn on; ``tests/test_e2e_palettes.py`` measures that in the browser. The
cell fills of the polar are the zone colours of :data:`polarguide.risk.zones.PALETTES`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from polarguide.risk.zones import CAPSIZE, CAUTION, DANGER, NO_DATA, PALETTES, SAFE


@dataclass(frozen=True)
class Theme:
    """Colours of one display mode (CSS colour strings)."""

    name: str
    background: str
    surface: str          # inputs, buttons
    text: str
    muted: str            # secondary text, still >= 7:1
    border: str
    focus: str
    invalid: str          # a refused input: border and reason
    zone_text: dict = field(default_factory=dict)
    alarm_bg: str = "#a00000"
    alarm_text: str = "#ffffff"
    overlay: str = "#1f3f7a"     # Circ.1228 outlines and their words
    own: str = "#000000"
    option: str = "#145214"

    @property
    def zone_fill(self) -> dict[int, str]:
        return PALETTES[self.name].zone


THEMES = {
    "day": Theme("day", background="#ffffff", surface="#ffffff", text="#111111",
                 muted="#333333", border="#5a5a5a", focus="#000000", invalid="#a00000",
                 zone_text={SAFE: "#1b5e20", CAUTION: "#5e4500", DANGER: "#a00000",
                            CAPSIZE: "#7a0000", NO_DATA: "#444444"},
                 alarm_bg="#a00000", alarm_text="#ffffff", overlay="#1f3f7a", own="#000000",
                 option="#145214"),
    "dusk": Theme("dusk", background="#101010", surface="#181818", text="#c8c8c8",
                  muted="#bdbdbd", border="#6a6a6a", focus="#e0e0e0", invalid="#ff8a80",
                  zone_text={SAFE: "#8fcf8f", CAUTION: "#e0b040", DANGER: "#ff8a80",
                             CAPSIZE: "#ff9e9e", NO_DATA: "#b8b8b8"},
                  alarm_bg="#a00000", alarm_text="#ffffff", overlay="#9fb6e0", own="#d0d0d0",
                  option="#7fc07f"),
    "night": Theme("night", background="#000000", surface="#000000", text="#9a9a9a",
                   muted="#969696", border="#4a4a4a", focus="#9a9a9a", invalid="#ff6a50",
                   zone_text={SAFE: "#70b070", CAUTION: "#c09a30", DANGER: "#ff6a50",
                              CAPSIZE: "#ff7a70", NO_DATA: "#969696"},
                   alarm_bg="#400000", alarm_text="#ffb0a0", overlay="#8c9ccc", own="#9a9a9a",
                   option="#60a860"),
}


def page_css(theme: Theme) -> str:
    """The palette as CSS custom properties on the page's root (they inherit into every
    shadow root), plus Panel's and Bokeh's own colour properties."""
    t = theme
    zt = t.zone_text
    return (
        f":host {{ --pg-bg: {t.background}; --pg-surface: {t.surface}; --pg-fg: {t.text}; "
        f"--pg-muted: {t.muted}; --pg-border: {t.border}; --pg-focus: {t.focus}; "
        f"--pg-invalid: {t.invalid}; --pg-alarm-bg: {t.alarm_bg}; "
        f"--pg-alarm-fg: {t.alarm_text}; "
        f"--pg-zone-safe: {zt[SAFE]}; --pg-zone-caution: {zt[CAUTION]}; "
        f"--pg-zone-danger: {zt[DANGER]}; --pg-zone-capsize: {zt[CAPSIZE]}; "
        f"--pg-zone-nodata: {zt[NO_DATA]}; "
        f"--panel-background-color: {t.background}; --panel-on-background-color: {t.text}; "
        f"--panel-surface-color: {t.surface}; --panel-on-surface-color: {t.text}; "
        f"--background-color: {t.background}; --background-text-color: {t.text}; "
        f"--surface-color: {t.surface}; --surface-text-color: {t.text}; "
        f"--panel-border-color: {t.border}; "
        f"background-color: {t.background}; color: {t.text}; min-height: 100vh; "
        f"accent-color: {t.focus}; }}")


COMPONENT_CSS = (
    ":host { color: var(--pg-fg, #111111); } "
    "input, select, textarea, .bk-input, .bk-btn { background-color: var(--pg-surface, #ffffff) "
    "!important; color: var(--pg-fg, #111111) !important; border: 1px solid "
    "var(--pg-border, #5a5a5a) !important; background-image: none !important; "
    "font-size: 15px; } "
    "option { background-color: var(--pg-surface, #ffffff); color: var(--pg-fg, #111111); } "
    "input:focus, select:focus, .bk-btn:focus { outline: 2px solid var(--pg-focus, #000000) "
    "!important; } "
    "label, .bk-input-group, .bk-input-group label, .bk-header, .bk-tab, .bk-tab.bk-active, "
    "div, span, b, td, th, p, h1, h2, h3 { color: var(--pg-fg, #111111) !important; } "
    ".bk-header { background-color: var(--pg-bg, #ffffff) !important; } "
    ".bk-tab { background-color: var(--pg-bg, #ffffff) !important; border-color: "
    "var(--pg-border, #5a5a5a) !important; font-size: 15px; } "
    ".bk-tab.bk-active { font-weight: bold; border-bottom: 3px solid var(--pg-fg, #111111) "
    "!important; } "
    ".bk-btn.bk-active { outline: 2px solid var(--pg-fg, #111111); font-weight: bold; } "
    ".bk-btn[disabled], .bk-btn.bk-disabled, input[disabled] { opacity: 1 !important; "
    "border-style: dashed !important; } "
    ".bk-header, .bk-tab, :host { border-color: var(--pg-border, #5a5a5a) !important; } "
    ".pg-zone-safe, .pg-zone-safe * { color: var(--pg-zone-safe) !important; } "
    ".pg-zone-caution, .pg-zone-caution * { color: var(--pg-zone-caution) !important; } "
    ".pg-zone-danger, .pg-zone-danger * { color: var(--pg-zone-danger) !important; } "
    ".pg-zone-capsize, .pg-zone-capsize * { color: var(--pg-zone-capsize) !important; } "
    ".pg-zone-nodata, .pg-zone-nodata * { color: var(--pg-zone-nodata) !important; } "
    ".pg-muted, .pg-muted * { color: var(--pg-muted) !important; } "
    ".pg-reason, .pg-reason * { color: var(--pg-invalid) !important; font-weight: bold; } "
    ":host(.pg-invalid) input { border: 3px solid var(--pg-invalid) !important; } "
    ".pg-alarm-box, .pg-alarm-box * { background-color: var(--pg-alarm-bg) !important; "
    "color: var(--pg-alarm-fg) !important; } "
    "table { border-collapse: collapse; } td, th { padding: 1px 6px; text-align: left; }")
"""Component styling that follows the palette through the custom properties of
:func:`page_css`; given to every pane and widget of the page."""
