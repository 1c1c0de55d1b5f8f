"""Helpers shared by the commands: number lists from flags, JSON output, the exit status of bad
input.
"""

from __future__ import annotations

import json
import math
import warnings
from typing import Any

import numpy as np

from polarguide.errors import InputError

__all__ = []

EXIT_INPUT = 2


def _float_list(text: str, flag: str) -> list[float]:
    try:
        vals = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise InputError(f"expected comma-separated numbers, got {text!r}", field=flag,
                         value=text) from None
    if not vals or not all(math.isfinite(v) for v in vals):
        raise InputError(f"expected finite numbers, got {text!r}", field=flag, value=text)
    return vals


def _positive(value, flag):
    if value is None:
        return None
    if not math.isfinite(value) or value <= 0:
        raise InputError(f"must be a positive number, got {value}", field=flag, value=value)
    return value


def _check_gm_flag(gm):
    if gm is None:
        return
    if not math.isfinite(gm):
        raise InputError(f"must be a finite number, got {gm}", field="--gm", value=gm)
    if gm <= 0:
        from polarguide.errors import (
            StabilityWarning,  # imported on use: keeps the command line's start-up short
        )
        warnings.warn(f"--gm {gm}: GM <= 0, the ship is unstable upright", StabilityWarning,
                      stacklevel=2)


def _json_default(o):
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    if isinstance(o, np.bool_):
        return bool(o)
    raise TypeError(type(o))


def _clean(obj):
    """NaN -> None so that --json prints valid JSON."""
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, (float, np.floating)) and not math.isfinite(float(obj)):
        return None
    return obj


def print_json(obj: Any) -> None:
    print(json.dumps(_clean(obj), default=_json_default))
