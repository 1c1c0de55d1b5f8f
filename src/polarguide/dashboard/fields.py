"""Number entry fields that never coerce what a master types.

A :class:`NumberField` is a text box with a parser: a decimal comma is read as a decimal point
(and shown as one); anything else that is not one number in the field's range is refused
visibly (the box is marked ``pg-invalid``, a one-line reason appears under it, the last valid
value is kept and :attr:`NumberField.problem` names it for the page's status). The value is
applied when the box loses focus or on Enter, or after a short pause in typing
(:data:`TYPING_PAUSE_MS`), so that the page never shows an entry it is not using.
"""

from __future__ import annotations

import math
import re

import panel as pn
import param

TYPING_PAUSE_MS = 900
"""A typed value is applied after this long without a keystroke. [ms]"""

_NUMBER = re.compile(r"^[+-]?(\d+(\.\d*)?|\.\d+)$")


def parse_number(text: str | None, lo: float, hi: float, *, allow_empty: bool = False,
                 unit: str = "") -> tuple[float | None, str | None]:
    """Read one number from ``text``.

    Parameters
    ----------
    text : str or None
    lo, hi : float
        The range the field accepts (inclusive).
    allow_empty : bool
        An empty entry means "none" (optional fields).
    unit : str
        For the reason's wording.

    Returns
    -------
    (value, reason) : (float or None, str or None)
        ``reason`` is None when the entry is accepted; ``value`` is None for an accepted empty
        entry and for a refused one.
    """
    s = "" if text is None else str(text).strip()
    if not s:
        return (None, None) if allow_empty else (None, "empty: type a number")
    s = s.replace("\u2212", "-")
    if "," in s:
        if s.count(",") == 1 and "." not in s:
            s = s.replace(",", ".")             # a decimal comma
        else:
            return None, "not one number (one decimal point or comma only)"
    if not _NUMBER.match(s):
        return None, "not one number"
    v = float(s)
    if not math.isfinite(v):
        return None, "not one number"
    if not lo <= v <= hi:
        u = f" {unit}" if unit else ""
        return None, f"out of range: {format_number(lo, 3)}-{format_number(hi, 3)}{u}"
    return v, None


def format_number(v: float | None, decimals: int) -> str:
    """``v`` rounded to ``decimals`` places, without trailing zeros (``1.45``, ``40``)."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return ""
    t = f"{round(float(v), decimals):.{decimals}f}"
    if "." in t:
        t = t.rstrip("0").rstrip(".")
    return "0" if t in ("-0", "") else t


class NumberField(pn.viewable.Viewer):
    """A labelled number entry: a text box, its one-line reason, a parsed value.

    Parameters
    ----------
    label : str
        With the unit in it, e.g. ``"GM, corrected [m]"``.
    value : float or None
    lo, hi : float
        Accepted range (inclusive).
    decimals : int
        Places shown.
    css : str
        CSS hook of the box (``pg-gm-input`` ...).
    allow_empty : bool
    unit : str
        For messages.
    """

    value = param.Number(default=None, allow_None=True)
    problem = param.String(default="", doc="Why the text in the box is not used ('' if it is).")

    def __init__(self, *, label, value=None, lo, hi, decimals=2, css, width=150,
                 allow_empty=False, unit="", **params):
        super().__init__(value=value, **params)
        self.label, self.lo, self.hi, self.decimals = label, lo, hi, decimals
        self.css, self.allow_empty, self.unit = css, allow_empty, unit
        self.box = pn.widgets.TextInput(label=label, value=format_number(value, decimals),
                                        width=width, css_classes=[css])
        self.reason = pn.pane.HTML("", css_classes=["pg-reason", f"{css}-reason"],
                                   width=width, margin=(0, 10, 4, 10), visible=False)
        self._layout = pn.Column(self.box, self.reason, margin=0, width=width + 20)
        self._typing = 0
        self._syncing = False
        self._from_text = False
        self.box.param.watch(self._on_commit, "value")
        self.box.param.watch(self._on_typing, "value_input")
        self.param.watch(self._on_value, "value")

    def __panel__(self):
        return self._layout

    @property
    def css_classes(self) -> list[str]:
        return self.box.css_classes

    @property
    def name_text(self) -> str:
        return self.label.split(" [")[0]

    def _shown(self, v):
        return format_number(v, self.decimals) + (f" {self.unit}" if self.unit and v is not None
                                                  else "")

    # ------------------------------------------------------------------------------------
    def apply_text(self, text: str | None, *, rewrite: bool = True) -> bool:
        """Parse ``text``; accept it (value and normalised text) or refuse it (mark, reason)."""
        v, why = parse_number(text, self.lo, self.hi, allow_empty=self.allow_empty,
                              unit=self.unit)
        if why is None:
            self._mark("")
            if rewrite:
                self._set_box(format_number(v, self.decimals))
            if v != self.value:
                self._from_text = not rewrite
                try:
                    self.value = v
                finally:
                    self._from_text = False
            return True
        kept = ("none (the field stays empty)" if self.value is None
                else f"the last valid {self._shown(self.value)}")
        shown = str(text).strip() if text is not None else ""
        self._mark(f"'{shown}' refused ({why}); using {kept}", why)
        return False

    def refuse(self, text: str, why: str) -> None:
        """Mark ``text`` refused for a reason found outside the field (e.g. caution above
        danger); the value stays as it is."""
        self._set_box(str(text))
        self._mark(f"'{str(text).strip()}' refused ({why}); using {self._kept()}", why)

    def _mark(self, problem, why=""):
        cls = [self.css] + (["pg-invalid"] if problem else [])
        if list(self.box.css_classes) != cls:
            self.box.css_classes = cls
        self.reason.object = f"{why}; kept {self._kept()}" if problem else ""
        self.reason.visible = bool(problem)
        full = f"{self.name_text}: {problem}" if problem else ""
        if self.problem != full:
            self.problem = full

    def _kept(self):
        return "none" if self.value is None else self._shown(self.value)

    def _set_box(self, text):
        if self.box.value != text:
            self._syncing = True
            try:
                self.box.value = text
            finally:
                self._syncing = False

    def _on_commit(self, event):
        if not self._syncing:
            self._typing += 1                   # a pending pause timer is now void
            self.apply_text(event.new)

    def _on_typing(self, event):
        if self._syncing:
            return
        self._typing += 1
        gen = self._typing
        doc = pn.state.curdoc
        if doc is None or doc.session_context is None:
            return

        def later():
            if gen == self._typing and self.box.value_input == event.new:
                self.apply_text(event.new, rewrite=False)
        doc.add_timeout_callback(later, TYPING_PAUSE_MS)

    def _on_value(self, event):
        """A value set by the program (a loading's default, a test): show it."""
        v = event.new
        if v is not None and isinstance(v, float) and not math.isfinite(v):
            self.value = None
            return
        if not self._from_text:             # never rewrite a box while it is being typed in
            self._set_box(format_number(v, self.decimals))
        if self.problem:
            self._mark("")
