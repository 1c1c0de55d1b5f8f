"""The reference tables of the checks: the SGISC C1 wave cases and the IACS Rec.34 North Atlantic
scatter table, read from ``data/tables`` (copies with their provenance).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from polarguide.constants import const
from polarguide.errors import InputError
from polarguide.ship.model import data_dir

__all__ = []


# ----------------------------------------------------------------------------------------------
# Data tables

def tables_dir() -> Path:
    """Folder of the shipped reference tables (``data/tables``)."""

    return data_dir() / "tables"


@dataclass(frozen=True)
class C1WaveCases:
    """The 16 regular-wave cases of SGISC Level 2 check C1 (arrays over cases)."""

    tz_s: np.ndarray
    weight: np.ndarray
    wave_length_m: np.ndarray
    wave_height_m: np.ndarray


@lru_cache(maxsize=1)
def c1_wave_cases() -> C1WaveCases:
    """The C1 wave cases from ``data/tables/sgisc_pr_level2_c1_wave_cases.csv``.

    Returns
    -------
    C1WaveCases
        Zero-crossing period [s], weight W_i [-], wave length lambda_i [m], height H_i [m].
    """
    path = tables_dir() / const("C1_WAVE_CASES")
    rows = _read_csv(path)
    if rows[0] != ["case", "Tz_s", "W_i", "lambda_i_m", "H_i_m"] or len(rows) != 17:
        raise InputError("expected header case,Tz_s,W_i,lambda_i_m,H_i_m and 16 cases",
                         source=str(path), value=rows[0])
    arr = _numbers(rows[1:], path)
    return C1WaveCases(tz_s=arr[:, 1], weight=arr[:, 2], wave_length_m=arr[:, 3],
                       wave_height_m=arr[:, 4])


@dataclass(frozen=True)
class ScatterTable:
    """A wave scatter table: occurrences over (Hs row, Tz column) bins."""

    hs_m: np.ndarray
    tz_s: np.ndarray
    occurrence: np.ndarray
    total: float

    @property
    def weight(self) -> np.ndarray:
        """Occurrence over the total, shape (n_hs, n_tz). [-]"""
        return self.occurrence / self.total


@lru_cache(maxsize=1)
def rec34_table() -> ScatterTable:
    """IACS Rec.34 North Atlantic scatter table (occurrences per 100 000 observations).

    Returns
    -------
    ScatterTable
        Hs bin centres 0.5..16.5 m (17), Tz bin centres 1.5..18.5 s (18), occurrences (17, 18),
        total 100 000.
    """
    path = tables_dir() / const("REC34_TABLE")
    rows = _read_csv(path)
    head = rows[0]
    body = [r for r in rows[1:] if r[0] != "ColSum"]
    if head[0] != "Hs\\Tz" or head[-1] != "RowSum" or len(body) != 17 or len(head) != 20:
        raise InputError("expected a 17 x 18 table with header Hs\\Tz,...,RowSum",
                         source=str(path), value=head[:3])
    tz = np.array([float(v) for v in head[1:-1]])
    arr = _numbers(body, path)
    return ScatterTable(hs_m=arr[:, 0], tz_s=tz, occurrence=arr[:, 1:-1], total=100_000.0)


def _read_csv(path: Path) -> list[list[str]]:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"reference table not readable ({exc.strerror})", source=str(path)) \
            from None
    return [r for r in csv.reader(text.splitlines()) if r]


def _numbers(rows, path) -> np.ndarray:
    try:
        return np.array([[float(v) for v in r] for r in rows])
    except ValueError:
        raise InputError("non-numeric cell", source=str(path)) from None
