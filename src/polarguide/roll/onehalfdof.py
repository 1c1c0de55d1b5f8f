"""1.5-DOF parametric roll: dynamic roll on quasi-static KN tables in waves, batched.

Model (per case)::

    (I_xx + A44) phi'' + b1 phi' + b2 phi'|phi'| + b3 phi'^3
        + Delta g (KN(phi, s(t)) - KG_eff sin phi) = M_w(t)

Heave and pitch are not simulated: they are balanced quasi-statically inside the KN table
(the "half" degree of freedom). ``KN`` comes as a table on a uniform heel axis
0..phi_max (extended to negative heel by symmetry, KN(-phi) = -KN(phi)) and a uniform axis of
the driving parameter ``s``. Interpolation: C2 cubic spline in heel (:func:`heel_slopes`;
odd through 0, linear extrapolation beyond phi_max), linear in ``s``.

Two ways to drive ``s``:

* regular waves: ``s`` is the crest position as a phase in [0, 1) of one apparent wavelength
  and the table's ``s`` axis is the periodic grid ``j / n_s``. ``s(t) = s0 + rate t`` (mod 1);
  the caller gives the signed rate [1/s], e.g. for crest positions measured from the AP,
  ``rate = sign(cos mu) (omega - k V cos mu) / (2 pi)`` (crest moving forward: rate > 0).
* irregular seas: ``s`` is a given series per case, e.g. the signed Grim effective-wave
  amplitude zeta_eff(t) [m] (negative: trough amidships), and the table's ``s`` axis is any
  uniform grid; values outside it are clipped to its ends.

Series (``s_series``, ``moment``) are sampled at ``k * series_dt`` and interpolated linearly
in time inside the kernel, so they may be given at the solver step or coarser.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from scipy.interpolate import CubicSpline

from polarguide.constants import G
from polarguide.errors import InputError
from polarguide.roll import kernels
from polarguide.roll.common import (
    RollResult,
    case_count,
    check_series_cover,
    driving_series,
    history_rows,
    new_history,
    per_case,
    step_counts,
)

#: Largest |KN| accepted at zero heel (a symmetric hull has exactly 0 there). [m]
KN_ZERO_HEEL_TOL = 1e-6

#: Relative tolerance on the uniformity of table axes.
AXIS_TOL = 1e-9


def wave_slope_moment(mass: ArrayLike, gm_still: ArrayLike, slope: ArrayLike) -> np.ndarray:
    """Beam-sea roll moment of an effective wave slope, M = Delta g GM slope(t).

    Parameters
    ----------
    mass : array_like
        Displacement mass Delta. [kg]
    gm_still : array_like
        Metacentric height in still water. [m]
    slope : array_like
        Effective wave slope at the ship (e.g. k a sin(mu) cos(omega_e t + eps), summed over
        components, times a reduction factor). Broadcasts against the other two; per case a
        series of shape (n_case, n_t) with ``mass``, ``gm_still`` of shape (n_case, 1). [rad]

    Returns
    -------
    numpy.ndarray
        Roll moment, positive heeling to starboard. [N m]
    """
    return np.asarray(mass, float) * G * np.asarray(gm_still, float) * np.asarray(slope, float)


def table_axes(kn_table: ArrayLike, heel_axis: ArrayLike, s_axis: ArrayLike, *,
               periodic: bool) -> tuple[np.ndarray, float, float, float]:
    """Checked KN table float64[n_tables, n_heel, n_s] and its axis steps.

    Parameters
    ----------
    kn_table : array_like
        KN [m], shape (n_heel, n_s) for one table or (n_tables, n_heel, n_s).
    heel_axis : array_like
        Heel nodes, uniform from 0, shape (n_heel,). [rad]
    s_axis : array_like
        Uniform nodes of the driving parameter, shape (n_s,); for ``periodic`` exactly
        ``arange(n_s) / n_s`` (crest phase, no repeated end point).
    periodic : bool
        Whether ``s`` is a periodic crest phase.

    Returns
    -------
    table : numpy.ndarray
        float64[n_tables, n_heel, n_s], KN at zero heel set to exactly 0.
    heel_step : float
        [rad]
    s_first, s_step : float
        First node and step of the s axis.
    """
    table = np.array(kn_table, dtype=np.float64)
    if table.ndim == 2:
        table = table[None]
    heel = np.asarray(heel_axis, dtype=np.float64)
    s = np.asarray(s_axis, dtype=np.float64)
    if table.ndim != 3 or table.shape[1:] != (heel.size, s.size):
        raise InputError(f"shape {np.shape(kn_table)} does not match heel axis ({heel.size}) "
                         f"and s axis ({s.size})", field="kn_table", value=np.shape(kn_table))
    if heel.size < 5 or s.size < 2:
        raise InputError("needs at least 5 heel and 2 s nodes", field="kn_table",
                         value=table.shape)
    if not np.all(np.isfinite(table)):
        raise InputError("must be finite", field="kn_table")
    heel_step = float(heel[1] - heel[0])
    if heel[0] != 0.0 or heel_step <= 0 or not np.allclose(
            np.diff(heel), heel_step, rtol=AXIS_TOL, atol=0.0):
        raise InputError("must be uniform and start at 0", field="heel_axis",
                         value=heel[:3].tolist())
    if np.max(np.abs(table[:, 0, :])) > KN_ZERO_HEEL_TOL:
        raise InputError("KN at zero heel must be 0 for a symmetric hull", field="kn_table",
                         value=float(np.max(np.abs(table[:, 0, :]))))
    table[:, 0, :] = 0.0
    if periodic:
        if not np.allclose(s, np.arange(s.size) / s.size, rtol=0.0, atol=AXIS_TOL):
            raise InputError("a periodic crest-phase axis must be arange(n_s) / n_s",
                             field="s_axis", value=s[:3].tolist())
        s_first, s_step = 0.0, 1.0 / s.size
    else:
        s_step = float(s[1] - s[0])
        if s_step <= 0 or not np.allclose(np.diff(s), s_step, rtol=AXIS_TOL, atol=0.0):
            raise InputError("must be uniform and increasing", field="s_axis",
                             value=s[:3].tolist())
        s_first = float(s[0])
    return np.ascontiguousarray(table), heel_step, s_first, s_step


def heel_slopes(table: np.ndarray) -> np.ndarray:
    """dKN per heel step at the table nodes: the slopes of the C2 cubic spline in heel. [m]

    The spline has zero curvature at zero heel, which is exact for the odd extension
    KN(-phi) = -KN(phi) (an odd C2 function has f''(0) = 0), and the not-a-knot condition at
    the top. The kernels' Hermite cubic on these slopes is that spline: O(step^4) accurate and
    twice continuously differentiable, which also keeps adaptive reference solvers from
    stalling at heel nodes.

    Parameters
    ----------
    table : numpy.ndarray
        KN, shape (n_tables, n_heel, n_s), n_heel >= 5, on a uniform heel axis from 0. [m]

    Returns
    -------
    numpy.ndarray
        Same shape. [m per heel step]
    """

    spline = CubicSpline(np.arange(table.shape[1], dtype=np.float64), table, axis=1,
                         bc_type=((2, np.zeros((table.shape[0], table.shape[2]))),
                                  "not-a-knot"))
    return np.ascontiguousarray(spline(np.arange(table.shape[1], dtype=np.float64), 1))


def heel_polynomials(table: np.ndarray) -> np.ndarray:
    """Per-cell cubic coefficients of the heel spline, the form the kernels evaluate. [m]

    On heel cell i (u = phi / heel_step - i in [0, 1)) at each s node,
    KN = c0 + c1 u + c2 u^2 + c3 u^3 is the Hermite cubic on the node values and the spline
    slopes of :func:`heel_slopes`. The extra last cell (i = n_heel - 1) is the linear
    continuation beyond the table, c0 = KN(end), c1 = slope(end), c2 = c3 = 0.

    Parameters
    ----------
    table : numpy.ndarray
        KN, shape (n_tables, n_heel, n_s). [m]

    Returns
    -------
    numpy.ndarray
        Shape (n_tables, n_heel, n_s, 4), C-contiguous. [m]
    """
    slope = heel_slopes(table)
    k0, k1 = table[:, :-1], table[:, 1:]
    m0, m1 = slope[:, :-1], slope[:, 1:]
    d = k1 - k0
    poly = np.zeros(table.shape + (4,))
    poly[:, :-1, :, 0] = k0
    poly[:, :-1, :, 1] = m0
    poly[:, :-1, :, 2] = 3.0 * d - 2.0 * m0 - m1
    poly[:, :-1, :, 3] = m0 + m1 - 2.0 * d
    poly[:, -1, :, 0] = table[:, -1]
    poly[:, -1, :, 1] = slope[:, -1]
    return poly


def simulate_15dof(kn_table: ArrayLike, heel_axis: ArrayLike, s_axis: ArrayLike, *,
                   inertia: ArrayLike, mass: ArrayLike, kg_eff: ArrayLike, capsize_angle: ArrayLike,
                   dt: ArrayLike, duration: ArrayLike, table_index: ArrayLike = 0,
                   b1: ArrayLike = 0.0, b2: ArrayLike = 0.0, b3: ArrayLike = 0.0,
                   phi_0: ArrayLike = np.radians(5.0), phi_dot_0: ArrayLike = 0.0,
                   skip: ArrayLike = 0.0, crest_phase_0: ArrayLike = 0.0,
                   crest_phase_rate: ArrayLike | None = None, s_series: ArrayLike | None = None,
                   moment: ArrayLike | None = None, series_dt: ArrayLike | None = None,
                   record: ArrayLike = (), parallel: bool = True) -> RollResult:
    """Simulate a batch of 1.5-DOF roll cases on KN tables with fixed-step RK4.

    Give either ``crest_phase_rate`` (regular waves, periodic ``s_axis``) or ``s_series``
    (irregular seas, ``s_axis`` of the series' quantity), not both. Per-case parameters are
    scalars or 1-D arrays over cases and broadcast together.

    Parameters
    ----------
    kn_table : array_like
        KN [m], shape (n_heel, n_s) or (n_tables, n_heel, n_s); see :func:`table_axes`.
    heel_axis : array_like
        Heel nodes, uniform from 0 to phi_max, shape (n_heel,). [rad]
    s_axis : array_like
        Uniform nodes of s, shape (n_s,): ``arange(n_s) / n_s`` for regular waves, or e.g. the
        signed effective wave amplitude [m] for irregular seas.
    inertia : array_like
        Roll inertia including added inertia, I_xx + A44. [kg m2]
    mass : array_like
        Displacement mass Delta. [kg]
    kg_eff : array_like
        KG plus free-surface correction. [m]
    capsize_angle : array_like
        |roll| at which the case counts as capsized and stops (angle of vanishing stability
        or pi/2); at most phi_max of the table. [rad]
    dt : array_like
        Time step. [s]
    duration : array_like
        Simulated time; the run takes round(duration / dt) steps. [s]
    table_index : array_like of int, optional
        Which table each case uses.
    b1, b2, b3 : array_like, optional
        Damping moment b1 p + b2 p|p| + b3 p^3 of the roll rate p: [N m s], [N m s2], [N m s3].
    phi_0, phi_dot_0 : array_like, optional
        Initial roll [rad] and roll rate [rad s-1].
    skip : array_like, optional
        Transient excluded from ``max_roll``. [s]
    crest_phase_0, crest_phase_rate : array_like, optional
        Regular waves: s(t) = crest_phase_0 + crest_phase_rate t (mod 1). [-], [s-1]
    s_series : array_like, optional
        Irregular seas: s at k * series_dt, shape (n_case, n_t) or (n_t,); clipped to the
        table's s range. [unit of s_axis]
    moment : array_like, optional
        External roll moment M_w at k * series_dt, shape (n_case, n_t) or (n_t,), e.g. from
        :func:`wave_slope_moment`. [N m]
    series_dt : array_like, optional
        Sample interval of ``s_series`` and ``moment``; ``dt`` by default. [s]
    record : sequence of int, optional
        Cases whose roll history is returned.
    parallel : bool, optional
        True: numba ``prange`` over cases. False: one thread (for dask workers). Identical
        results.

    Returns
    -------
    RollResult
        ``max_roll`` [rad], ``capsized``, ``time_to_capsize`` [s] per case, and histories.
    """
    args = prepare_15dof(kn_table, heel_axis, s_axis, inertia, mass, kg_eff, capsize_angle,
                         dt, duration, table_index, b1, b2, b3, phi_0, phi_dot_0, skip,
                         crest_phase_0, crest_phase_rate, s_series, moment, series_dt)
    n_case = args["n_case"]
    record, rows = history_rows(record, n_case)
    history, history_time = new_history(record, args["dt"], args["n_steps"])
    max_abs = np.zeros(n_case)
    capsized = np.zeros(n_case, dtype=np.bool_)
    t_cap = np.full(n_case, np.nan)
    kernel = kernels.roll_15dof_parallel if parallel else kernels.roll_15dof_serial
    kernel(args["poly"], args["heel_step"], args["s_first"], args["s_step"],
           args["periodic"], args["table_index"], args["inertia"], args["mass"],
           args["kg_eff"], args["b1"], args["b2"], args["b3"], args["phi_0"], args["phi_dot_0"],
           args["capsize_angle"], args["dt"], args["n_steps"], args["skip"],
           args["crest_phase_0"], args["crest_phase_rate"], args["s_series"], args["moment"],
           args["series_dt"],
           history, rows, max_abs, capsized, t_cap)
    return RollResult(max_abs, capsized, t_cap, record, history, history_time)


def prepare_15dof(kn_table: ArrayLike, heel_axis: ArrayLike, s_axis: ArrayLike, inertia: ArrayLike,
                  mass: ArrayLike, kg_eff: ArrayLike, capsize_angle: ArrayLike, dt: ArrayLike,
                  duration: ArrayLike, table_index: ArrayLike, b1: ArrayLike, b2: ArrayLike,
                  b3: ArrayLike, phi_0: ArrayLike, phi_dot_0: ArrayLike, skip: ArrayLike,
                  crest_phase_0: ArrayLike, crest_phase_rate: ArrayLike | None,
                  s_series: ArrayLike | None, moment: ArrayLike | None,
                  series_dt: ArrayLike | None) -> dict:
    """Checked, flat per-case arrays for the 1.5-DOF kernel (shared with the scipy reference)."""
    if (s_series is None) == (crest_phase_rate is None):
        raise InputError("give exactly one of crest_phase_rate (regular waves) and s_series "
                         "(irregular seas)", field="s_series")
    periodic = s_series is None
    table, heel_step, s_first, s_step = table_axes(kn_table, heel_axis, s_axis,
                                                   periodic=periodic)
    n_case = case_count(inertia=inertia, mass=mass, kg_eff=kg_eff, capsize_angle=capsize_angle,
                        dt=dt, duration=duration, table_index=table_index, b1=b1, b2=b2, b3=b3,
                        phi_0=phi_0, phi_dot_0=phi_dot_0, skip=skip,
                        crest_phase_0=crest_phase_0,
                        crest_phase_rate=0.0 if crest_phase_rate is None else crest_phase_rate,
                        series_dt=0.0 if series_dt is None else series_dt)
    if s_series is not None and np.ndim(s_series) == 2:
        n_case = max(n_case, np.shape(s_series)[0])
    if moment is not None and np.ndim(moment) == 2:
        n_case = max(n_case, np.shape(moment)[0])
    out = {"n_case": n_case, "table": table, "poly": heel_polynomials(table),
           "heel_step": heel_step, "s_first": s_first, "s_step": s_step, "periodic": periodic,
           "heel_max": heel_step * (table.shape[1] - 1)}
    ti = np.array(np.broadcast_to(np.asarray(table_index), (n_case,)), order="C")
    if not np.issubdtype(ti.dtype, np.integer) or ti.min() < 0 or ti.max() >= table.shape[0]:
        raise InputError(f"must be integers in 0..{table.shape[0] - 1}", field="table_index",
                         value=np.unique(ti)[:5].tolist())
    out["table_index"] = ti.astype(np.int64)
    for name, value, kw in (("inertia", inertia, {"positive": True}),
                            ("mass", mass, {"positive": True}), ("kg_eff", kg_eff, {}),
                            ("b1", b1, {}), ("b2", b2, {}), ("b3", b3, {}),
                            ("phi_0", phi_0, {}), ("phi_dot_0", phi_dot_0, {}),
                            ("dt", dt, {"positive": True}), ("skip", skip, {}),
                            ("capsize_angle", capsize_angle, {"positive": True}),
                            ("crest_phase_0", crest_phase_0, {})):
        out[name] = per_case(name, value, n_case, **kw)
    if np.any(out["capsize_angle"] > out["heel_max"] * (1 + AXIS_TOL)):
        raise InputError(f"exceeds the table's largest heel {out['heel_max']:.6g} rad",
                         field="capsize_angle", value=float(out["capsize_angle"].max()))
    out["crest_phase_rate"] = per_case("crest_phase_rate",
                                       0.0 if crest_phase_rate is None else crest_phase_rate,
                                       n_case)
    out["n_steps"] = step_counts(out["dt"], duration, n_case)
    out["s_series"] = driving_series("s_series", s_series, n_case)
    out["moment"] = driving_series("moment", moment, n_case)
    out["series_dt"] = per_case("series_dt", out["dt"] if series_dt is None else series_dt,
                                n_case, positive=True)
    for name in ("s_series", "moment"):
        check_series_cover(name, out[name], out["series_dt"], out["dt"], out["n_steps"])
    return out
