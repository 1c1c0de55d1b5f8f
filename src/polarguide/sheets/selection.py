"""What goes on the printed sheets: the selection of loadings, GMs and sea states from a cube,
its zones per sheet, and the cube's provenance for the cover and footers.
"""

from __future__ import annotations

import datetime as _dt
import hashlib
import math
import os
import re
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from polarguide.cube.io import open_cube
from polarguide.cube.query import CubeGuide, cube_thresholds, thresholds_for_loading
from polarguide.errors import InputError
from polarguide.risk import zones

if TYPE_CHECKING:
    import xarray as xr

__all__ = ["Selection", "SheetsInputError", "file_sha256", "select"]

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


def select(cube: xr.Dataset, loadings: str | Sequence[str] | None = None,
           gms: float | Sequence[float] | None = None, hs: float | Sequence[float] | None = None,
           tp: float | Sequence[float] | None = None,
           sea_states: Sequence[tuple[float, float]] | None = None) -> Selection:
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


def file_sha256(path: str | os.PathLike) -> str:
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

    key = id(ds)
    hit = _GUIDES.get(key)
    if hit is None or hit[0] is not ds:
        if len(_GUIDES) > 8:
            _GUIDES.clear()
        hit = _GUIDES[key] = (ds, CubeGuide(ds))
    return hit[1]


def sheet_cell_zones(ds: xr.Dataset, loading: str, gm: float, hs: float, tp: float,
                     thresholds: zones.Thresholds) -> np.ndarray:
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


def _loading_thresholds(ds, loading, thresholds, info=None):
    """The thresholds of one loading's sheets: the cube's exposure, confidence and probability
    limit, and (unless the danger angle was given) the loading's roll limit as danger angle."""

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
    import matplotlib  # imported on use: keeps start-up short where no figure is drawn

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
