"""Classical fixed-step RK4, the one template of the roll kernels.

Every roll kernel (:mod:`polarguide.roll.kernels`, :mod:`polarguide.roll.kernels3dof`,
:mod:`polarguide.roll.kernels_hproll`) integrates second-order equations ``x'' = a(x, x', t)``
written as the pair (x, v = x') with the helpers here, so that each does exactly the same
floating-point operations in the same order:

* stage states ``x + h * dx`` (h = dt / 2 for the two mid-step stages, dt for the last);
* the combination ``x + dt / 6 * (k1 + 2 k2 + 2 k3 + k4)``.

All are ``inline="always"`` and compiled with the kernels' flags (``fastmath={"contract"}``):
they are expanded into the calling kernel before LLVM sees it, so the caller's multiply-adds
are fused exactly as in a hand-written step. :func:`step_second_order` is a whole step for a
kernel whose acceleration is a function of the state and of what is known at the step's start,
middle and end (``node_*``: any value or tuple, passed through to the acceleration); a kernel
whose stages need more (a state prescribed at the stages, a surface filled between them) builds
its step from :func:`stage_pair` and :func:`combine_pair`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from numba import njit

_JIT = dict(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})


@njit(inline="always", **_JIT)
def step_fractions(step: float) -> tuple[float, float]:
    """The step's fractions ``(dt / 2, dt / 6)`` used by the stages and the combination. [s]"""
    return 0.5 * step, step / 6.0


@njit(inline="always", **_JIT)
def stage(x: float, slope: float, h: float) -> float:
    """A stage state ``x + h * slope``."""
    return x + h * slope


@njit(inline="always", **_JIT)
def combine(x: float, k1: float, k2: float, k3: float, k4: float, sixth: float) -> float:
    """The step's result ``x + sixth * (k1 + 2 k2 + 2 k3 + k4)`` (``sixth = dt / 6``)."""
    return x + sixth * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


@njit(inline="always", **_JIT)
def stage_pair(x: float, v: float, dx: float, dv: float, h: float) -> tuple[float, float]:
    """A stage state of the pair (x, v): ``(x + h dx, v + h dv)``, with dx, dv the previous
    stage's velocity and acceleration."""
    return stage(x, dx, h), stage(v, dv, h)


@njit(inline="always", **_JIT)
def combine_pair(x: float, v: float, dx: tuple[float, float, float, float],
                 dv: tuple[float, float, float, float], sixth: float) -> tuple[float, float]:
    """The step's result for the pair (x, v) from its four stage velocities ``dx`` and
    accelerations ``dv``."""
    return (combine(x, dx[0], dx[1], dx[2], dx[3], sixth),
            combine(v, dv[0], dv[1], dv[2], dv[3], sixth))


@njit(inline="always", **_JIT)
def step_second_order(acc: Callable[..., float], x: float, v: float, common: Any, node_start: Any,
                      node_mid: Any, node_end: Any, half: float, step: float,
                      sixth: float) -> tuple[float, float]:
    """One RK4 step of ``x'' = acc(x, x', common, node)``.

    ``acc`` is a numba function (best ``inline="always"``); ``common`` its arguments shared by
    the four stages, ``node_start``, ``node_mid`` (stages 2 and 3) and ``node_end`` those of the
    step's start, middle and end. ``half, step, sixth``: dt / 2, dt, dt / 6 [s]. Returns the
    pair (x, v) at the step's end.
    """
    a1 = acc(x, v, common, node_start)
    xb, vb = stage_pair(x, v, v, a1, half)
    a2 = acc(xb, vb, common, node_mid)
    xc, vc = stage_pair(x, v, vb, a2, half)
    a3 = acc(xc, vc, common, node_mid)
    xd, vd = stage_pair(x, v, vc, a3, step)
    a4 = acc(xd, vd, common, node_end)
    return combine_pair(x, v, (v, vb, vc, vd), (a1, a2, a3, a4), sixth)
