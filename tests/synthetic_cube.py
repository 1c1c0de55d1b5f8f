"""A small cube with the schema of interfaces section 4, for tests of the readers (dashboard,
sheets, guidance) that must not depend on a cube build. Values come from a simple encounter-
period resonance model so that polars have plausible danger zones; they are test data only."""

from __future__ import annotations

import numpy as np
import xarray as xr

from polarguide.cube.io import COORD_ATTRS, VARIABLE_ATTRS, write_atomic_netcdf

G = 9.80665
KNOT = 1852 / 3600


def synthetic_cube(ship_name="Demo post-Panamax container ship", lpp_m=262.0, *, gm=None,
                   hs=None, tp=None, layout="max_roll", n_realizations=30,
                   max_roll_by_loading=None):
    """The synthetic cube; ``layout="probability"`` gives the layout of cubes with exposure statistics (exceedance
    probabilities within an exposure with their Clopper-Pearson upper bounds, ``n_realizations``
    per cell, ``threshold_deg`` 10..40 deg), ``"max_roll"`` the older one."""
    from polarguide.risk.zones import clopper_pearson_upper

    loading = np.array(["full load", "light load"])
    gm = np.array([1.0, 1.5, 2.0, 2.5] if gm is None else gm, float)
    hs = np.array([3.0, 5.0, 7.0] if hs is None else hs, float)
    tp = np.array([9.0, 11.0, 13.0, 15.0] if tp is None else tp, float)
    speed = np.arange(0.0, 25.0, 4.0)
    heading = np.arange(0.0, 181.0, 15.0)
    probability = layout == "probability"
    thr = (np.array([10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0]) if probability
           else np.array([15.0, 25.0, 40.0]))
    kxx = np.array([16.5, 16.0])
    tphi = 2 * np.pi * kxx[:, None] / np.sqrt(G * gm[None, :])            # (loading, gm)
    w = 2 * np.pi / tp
    u = speed * KNOT
    we = np.abs(w[:, None, None] - w[:, None, None] ** 2 / G * u[None, :, None]
                * np.cos(np.deg2rad(heading))[None, None, :])             # (tp, speed, heading)
    te = 2 * np.pi / we
    ratio = te[None, None] / (0.5 * tphi[:, :, None, None, None])         # (ld, gm, tp, sp, hd)
    tune = np.exp(-((ratio - 1) / 0.15) ** 2)
    longit = np.abs(np.cos(np.deg2rad(heading)))
    roll = (hs[None, None, :, None, None, None] * 6.0
            * tune[:, :, None] * longit[None, None, None, None, None, :]
            / gm[None, :, None, None, None, None] ** 0.5) + 2.0
    roll = np.broadcast_to(roll, (2, gm.size, hs.size, tp.size, speed.size,
                                  heading.size)).copy()
    p_exc = np.stack([np.clip((roll - t) / 10 + 0.5, 0, 1) for t in thr], axis=-1)
    p_cap = np.where(roll > 45, 0.2, 0.0)
    dims = ("loading", "gm_m", "hs_m", "tp_s", "speed_kn", "heading_deg")
    ds = xr.Dataset(
        {
            "max_roll_deg": (dims, roll, VARIABLE_ATTRS["max_roll_deg"]),
            "max_roll_q90_deg": (dims, roll * 1.2, VARIABLE_ATTRS["max_roll_q90_deg"]),
            "p_exceed": (dims + ("threshold_deg",), p_exc, VARIABLE_ATTRS["p_exceed"]),
            "p_capsize": (dims, p_cap, VARIABLE_ATTRS["p_capsize"]),
            "natural_roll_period_s": (("loading", "gm_m"), tphi,
                                      VARIABLE_ATTRS["natural_roll_period_s"]),
            "encounter_period_s": (("tp_s", "speed_kn", "heading_deg"), te,
                                   VARIABLE_ATTRS["encounter_period_s"]),
        },
        coords={"loading": ("loading", loading, COORD_ATTRS["loading"]),
                "gm_m": ("gm_m", gm, COORD_ATTRS["gm_m"]), "hs_m": ("hs_m", hs, COORD_ATTRS["hs_m"]),
                "tp_s": ("tp_s", tp, COORD_ATTRS["tp_s"]),
                "speed_kn": ("speed_kn", speed, COORD_ATTRS["speed_kn"]),
                "heading_deg": ("heading_deg", heading, COORD_ATTRS["heading_deg"]),
                "threshold_deg": ("threshold_deg", thr, COORD_ATTRS["threshold_deg"])},
        attrs={"title": "synthetic test cube", "ship_name": ship_name, "lpp_m": lpp_m,
               "breadth_m": 40.0, "service_speed_kn": 24.0, "minimum_speed_kn": 5.0,
               "ship_sha256": "0" * 64, "polarguide_version": "test", "model": "synthetic",
               "duration_s": 1800.0, "realizations": 1, "seed": 0, "grid": "synthetic",
               "created": "2026-01-01T00:00:00Z", "Conventions": "CF-1.11"})
    if probability:
        n = int(n_realizations)
        k = np.round(p_exc * n)
        ds["p_exceed"] = (dims + ("threshold_deg",), k / n,
                          {"units": "1", "long_name": "probability of exceeding the threshold "
                           "within the exposure"})
        ds["p_exceed_upper"] = (dims + ("threshold_deg",), clopper_pearson_upper(k, n, 0.9),
                                {"units": "1", "long_name": "one-sided 90 % upper confidence "
                                 "bound of p_exceed"})
        kc = np.round(p_cap * n)
        ds["p_capsize"] = (dims, kc / n, VARIABLE_ATTRS["p_capsize"])
        ds["p_capsize_upper"] = (dims, clopper_pearson_upper(kc, n, 0.9),
                                 {"units": "1", "long_name": "upper bound of p_capsize"})
        ds["n_realizations"] = (dims, np.full(roll.shape, n, np.int32),
                                {"units": "1", "long_name": "realisations per cell"})
        ds["max_roll_deg"].attrs["statistic"] = "most probable maximum over the exposure"
        ds.attrs.update({"exposure_s": 10800.0, "confidence": 0.9, "p_limit": 0.1,
                         "zone_definition": "synthetic", "realizations": n})
    if max_roll_by_loading is not None:
        import json

        ds.attrs["max_roll_deg_by_loading"] = json.dumps(max_roll_by_loading)
    return ds


def write_synthetic_cube(path, **kw):
    return write_atomic_netcdf(synthetic_cube(**kw), path)
