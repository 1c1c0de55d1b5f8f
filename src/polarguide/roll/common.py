"""Shared pieces of the roll solvers: the result type and input checking.

Nothing here is physics: it turns user arguments (scalars or per-case arrays) into the flat,
contiguous arrays the kernels take, and rejects bad input with :class:`InputError`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, DTypeLike, NDArray

from polarguide.errors import InputError

#: Relative slack when checking that a driving series covers the simulated duration.
_COVER_TOL = 1e-9


@dataclass(frozen=True)
class RollResult:
    """Outcome of a batch of roll simulations (one entry per case).

    Attributes
    ----------
    max_roll : ndarray of float, shape (n_case,)
        Largest |roll| over the time steps at or after ``skip`` (for a capsized case, up to and
        including the first step beyond the capsize angle). [rad]
    capsized : ndarray of bool, shape (n_case,)
        True when |roll| exceeded the capsize angle; that case's run stopped there.
    time_to_capsize : ndarray of float, shape (n_case,)
        Time at which |roll| crossed the capsize angle, interpolated linearly between the two
        steps around the crossing; NaN if the case did not capsize. [s]
    record : ndarray of int, shape (n_record,)
        Case indices whose histories were kept.
    history : ndarray of float, shape (n_record, n_max + 1)
        Roll at t = k * dt of each recorded case, NaN after the run stopped. [rad]
    history_time : ndarray of float, shape (n_record, n_max + 1)
        The matching times k * dt. [s]
    """

    max_roll: NDArray[np.float64]
    capsized: NDArray[np.bool_]
    time_to_capsize: NDArray[np.float64]
    record: NDArray[np.int64]
    history: NDArray[np.float64]
    history_time: NDArray[np.float64]


def case_count(**arrays: ArrayLike) -> int:
    """Number of cases implied by scalar or 1-D per-case arguments (broadcast together)."""
    shapes = {}
    for name, value in arrays.items():
        shape = np.shape(value)
        if len(shape) > 1:
            raise InputError(f"must be a scalar or a 1-D per-case array, got shape {shape}",
                             field=name, value=shape)
        shapes[name] = shape
    try:
        shape = np.broadcast_shapes(*shapes.values())
    except ValueError:
        raise InputError("per-case arrays have different lengths: "
                         + ", ".join(f"{k}{v}" for k, v in shapes.items() if v)) from None
    return int(shape[0]) if shape else 1


def per_case(name: str, value: ArrayLike, n_case: int, *, dtype: DTypeLike = np.float64,
             finite: bool = True, positive: bool = False,
             nonnegative: bool = False) -> np.ndarray:
    """``value`` broadcast to a contiguous array of shape (n_case,), checked."""
    # always a fresh writable C array: numba compiles read-only views as a separate type
    arr = np.array(np.broadcast_to(np.asarray(value, dtype=dtype), (n_case,)), order="C")
    if dtype is np.float64:
        if finite and not np.all(np.isfinite(arr)):
            raise InputError("must be finite", field=name, value=arr[~np.isfinite(arr)][0])
        if positive and not np.all(arr > 0):
            raise InputError("must be positive", field=name, value=arr[~(arr > 0)][0])
        if nonnegative and not np.all(arr >= 0):
            raise InputError("must be >= 0", field=name, value=arr[~(arr >= 0)][0])
    return arr


def step_counts(dt: np.ndarray, duration: ArrayLike, n_case: int) -> np.ndarray:
    """Number of fixed steps, round(duration / dt), per case (at least 1)."""
    duration = per_case("duration", duration, n_case, positive=True)
    n_steps = np.rint(duration / dt).astype(np.int64)
    if np.any(n_steps < 1):
        raise InputError("duration must be at least one time step", field="duration",
                         value=duration[n_steps < 1][0])
    return n_steps


def driving_series(name: str, series: ArrayLike | None, n_case: int) -> np.ndarray:
    """A per-case driving series as float64[n_case, n_t] (a 1-D series serves every case).

    ``None`` gives the kernels' "absent" placeholder, float64[0, 2].
    """
    if series is None:
        return np.zeros((0, 2))
    arr = np.asarray(series, dtype=np.float64)
    if arr.ndim == 1:
        arr = np.broadcast_to(arr, (n_case, arr.shape[0]))
    if arr.ndim != 2 or arr.shape[0] != n_case or arr.shape[1] < 2:
        raise InputError(f"must have shape (n_case={n_case}, n_t >= 2) or (n_t,), "
                         f"got {np.shape(series)}", field=name, value=np.shape(series))
    if not np.all(np.isfinite(arr)):
        raise InputError("must be finite", field=name)
    return np.require(arr, dtype=np.float64, requirements=["C", "W"])


def check_series_cover(name: str, series: np.ndarray, series_dt: np.ndarray, dt: np.ndarray,
                       n_steps: np.ndarray) -> None:
    """Raise unless every case's series spans its whole run: (n_t - 1) * series_dt >= T."""
    if series.shape[0] == 0:
        return
    span = (series.shape[1] - 1) * series_dt
    needed = n_steps * dt
    short = span < needed * (1.0 - _COVER_TOL)
    if np.any(short):
        k = int(np.flatnonzero(short)[0])
        raise InputError(f"covers {span[k]:.6g} s but case {k} runs {needed[k]:.6g} s",
                         field=name, value=series.shape)


def history_rows(record: ArrayLike, n_case: int) -> tuple[np.ndarray, np.ndarray]:
    """(record indices, per-case history row or -1) from the cases the caller wants kept."""
    rec = np.atleast_1d(np.asarray(record, dtype=np.int64))
    if rec.size and (rec.min() < 0 or rec.max() >= n_case):
        raise InputError(f"case indices must be in 0..{n_case - 1}", field="record",
                         value=rec.tolist())
    if np.unique(rec).size != rec.size:
        raise InputError("case indices must not repeat", field="record", value=rec.tolist())
    rows = np.full(n_case, -1, dtype=np.int64)
    rows[rec] = np.arange(rec.size)
    return rec, rows


def new_history(record: np.ndarray, dt: np.ndarray,
                n_steps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """NaN-filled history and its time axis for the recorded cases."""
    n_max = int(n_steps.max()) if n_steps.size else 0
    history = np.full((record.size, n_max + 1), np.nan)
    history_time = dt[record][:, None] * np.arange(n_max + 1)[None, :]
    return history, history_time
