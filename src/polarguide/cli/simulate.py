"""``polarguide simulate``: roll in irregular seas (exposure statistics), in regular waves, or the
calm-water forced-heave experiment.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from polarguide.cli.common import _check_gm_flag, _float_list, _positive, print_json
from polarguide.errors import InputError

__all__ = []


def cmd_simulate(args: argparse.Namespace) -> int:
    from polarguide.roll import (
        simulate as S,  # imported on use: keeps the command line's start-up short
    )
    from polarguide.ship.model import (
        load_ship,  # imported on use: keeps the command line's start-up short
    )

    ship = load_ship(args.ship)
    _check_gm_flag(args.gm)
    ship.loading(args.loading)
    sea = [args.hs is not None or args.tp is not None,
           args.wave_height is not None or args.wave_period is not None,
           args.forced_heave is not None]
    if sum(sea) != 1:
        raise InputError("give exactly one of --hs/--tp, --wave-height/--wave-period or "
                         "--forced-heave", field="sea", value=None)
    if args.speed_kn is None or args.heading_deg is None:
        if not sea[2]:
            raise InputError("--speed-kn and --heading-deg are required", field="--speed-kn")
    duration = _positive(args.duration, "--duration")
    if sea[2]:
        args.model, choice = "3dof", "3dof (forced heave)"
    elif args.model is None:  # the model the ship's cube would use
        args.model, choice = S.default_model(ship, args.loading)
    else:
        choice = f"{args.model} (--model)"
    if sea[0]:
        if args.hs is None or args.tp is None:
            raise InputError("irregular seas need both --hs and --tp", field="--hs/--tp",
                             value=[args.hs, args.tp])
        if args.model not in ("1.5dof", "hp"):
            raise InputError("irregular seas run with --model 1.5dof or hp", field="--model",
                             value=args.model)
        out = _irregular(ship, args, duration)
    elif sea[1]:
        if args.wave_height is None or args.wave_period is None:
            raise InputError("regular waves need both --wave-height and --wave-period",
                             field="--wave-height/--wave-period",
                             value=[args.wave_height, args.wave_period])
        S._check_sea(1.0, 1.0, args.speed_kn, args.heading_deg, duration or 1200.0)
        out = _regular(ship, args, duration or 1200.0)
    else:
        vals = _float_list(args.forced_heave, "--forced-heave")
        if len(vals) != 2:
            raise InputError("expected AMP_M,OMEGA_RAD_S", field="--forced-heave",
                             value=args.forced_heave)
        amp, omega = vals
        from polarguide.roll import (
            threedof,  # imported on use: keeps the command line's start-up short
        )

        start = ({} if args.initial_roll_deg is None
                 else {"initial_roll_rad": math.radians(args.initial_roll_deg)})
        out = threedof.simulate_forced_heave(
            ship, args.loading, args.gm, amplitude_m=_positive(amp, "--forced-heave amplitude"),
            omega_rad_s=_positive(omega, "--forced-heave omega"), duration_s=duration or 600.0,
            **start)
        out = _degrees(out)
        out["model"] = "forced heave (3dof: zero speed, heave prescribed, free in roll)"
    # the model's own small-amplitude period (calm decay), the linear estimate beside it
    out = S.add_model_periods(out, ship, args.loading, args.gm, args.model,
                              0.0 if sea[2] else args.speed_kn)
    out["model_choice"] = choice
    series = {k: out.pop(k) for k in [k for k in out if isinstance(out[k], np.ndarray)]}
    if args.out:
        _write_series(args.out, series, out)
    summary = {"max_roll_deg": out.get("max_roll_deg"), "capsized": out.get("capsized"),
               "time_to_capsize_s": out.get("time_to_capsize_s"),
               "natural_roll_period_s": out.get("natural_roll_period_s"),
               "natural_roll_period_linear_s": out.get("natural_roll_period_linear_s"),
               "encounter_period_s": out.get("encounter_period_s"), "model": out.get("model"),
               "model_choice": out.get("model_choice")}
    summary.update({k: v for k, v in out.items() if k not in summary})
    if args.json:
        print_json(summary)
    else:
        for k, v in summary.items():
            print(f"  {k:28s} {v}")
    return 0


def _irregular(ship, args, duration):
    """Exposure statistics of an irregular (short-crested, optionally two-system) sea."""
    from polarguide.risk import (
        exposure,  # imported on use: keeps the command line's start-up short
    )
    from polarguide.risk.zones import (  # imported on use: keeps the command line's start-up short
        DEFAULT_CONFIDENCE,
        DEFAULT_EXPOSURE_H,
    )
    from polarguide.roll import (
        simulate as S,  # imported on use: keeps the command line's start-up short
    )
    from polarguide.sea.shortcrested import (
        WaveSystem,  # imported on use: keeps the command line's start-up short
    )

    if args.long_crested and args.spreading_s is not None:
        raise InputError("give --spreading-s or --long-crested, not both", field="--spreading-s",
                         value=args.spreading_s)
    spreading = math.inf if args.long_crested else args.spreading_s
    if spreading is not None and not spreading > 0:
        raise InputError("must be > 0", field="--spreading-s", value=spreading)
    swell = [args.swell_hs, args.swell_tp, args.swell_heading_deg]
    if any(v is not None for v in swell) and any(v is None for v in swell):
        raise InputError("a second wave system needs --swell-hs, --swell-tp and "
                         "--swell-heading-deg", field="--swell-hs/--swell-tp/--swell-heading-deg",
                         value=swell)
    for flag, v in (("--heading-deg", args.heading_deg), ("--swell-heading-deg",
                                                         args.swell_heading_deg)):
        if v is not None and not (math.isfinite(v) and -180 <= v <= 180):
            raise InputError("must lie in -180..180 (180 = head seas, positive from starboard)",
                             field=flag, value=v)
    systems = [WaveSystem(_positive(args.hs, "--hs"), _positive(args.tp, "--tp"),
                          args.heading_deg, spreading_s=spreading)]
    if swell[0] is not None:
        from polarguide.sea.shortcrested import (
            DEFAULT_SWELL_SPREADING_S,  # imported on use: keeps the command line's start-up short
        )

        systems.append(WaveSystem(_positive(args.swell_hs, "--swell-hs"),
                                  _positive(args.swell_tp, "--swell-tp"),
                                  args.swell_heading_deg,
                                  spreading_s=math.inf if args.long_crested
                                  else DEFAULT_SWELL_SPREADING_S))
    if args.exposure_h is not None:
        exposure_h = _positive(args.exposure_h, "--exposure-h")
        warmup = exposure.WARMUP_S
    elif duration:  # --duration alone: the simulated time; warm-up a third of it, at most 1800 s
        warmup = min(exposure.WARMUP_S, duration / 3.0)
        exposure_h = (duration - warmup) / 3600.0
    else:
        exposure_h, warmup = DEFAULT_EXPOSURE_H, exposure.WARMUP_S
    n = args.realizations if args.realizations is not None else 10
    if n < 1:
        raise InputError("must be >= 1", field="--realizations", value=n)
    conf = DEFAULT_CONFIDENCE if args.confidence is None else args.confidence
    if not 0.5 <= conf < 1:
        raise InputError("must lie in 0.5..1", field="--confidence", value=conf)
    if not (args.speed_kn >= 0 and math.isfinite(args.speed_kn)):
        raise InputError("must be >= 0", field="--speed-kn", value=args.speed_kn)
    phi0 = 0.0 if args.initial_roll_deg is None else args.initial_roll_deg
    out = S.simulate_statistics(ship, args.loading, args.gm, systems, args.speed_kn,
                                realizations=n, exposure_h=exposure_h, warmup_s=warmup,
                                initial_roll_deg=phi0, seed=args.seed,
                                thresholds_deg=exposure.DEFAULT_THRESHOLDS_DEG,
                                confidence=conf, record=1, model=args.model)
    out["max_roll_deg"] = out["most_probable_max_deg"]
    out["capsized"] = any(r["capsized"] for r in out["realizations"])
    caps = [r["time_to_capsize_s"] for r in out["realizations"] if r["capsized"]]
    out["time_to_capsize_s"] = min(caps) if caps else None
    out["statistic"] = ("max_roll_deg: most probable maximum within the exposure; "
                        + out["statistic"])
    from polarguide.constants import (
        KNOT,  # imported on use: keeps the command line's start-up short
    )

    out["encounter_period_s"] = float(S.peak_encounter_period(
        args.tp, args.speed_kn * KNOT, math.radians(abs(args.heading_deg))))
    if "roll_deg" in out:
        out["roll_deg"] = out["roll_deg"][0]
    return out


def _regular(ship, args, duration):
    from polarguide.roll import (
        simulate as S,  # imported on use: keeps the command line's start-up short
    )
    phi0 = {} if args.initial_roll_deg is None else {"initial_roll_deg": args.initial_roll_deg}
    if args.model == "1.5dof":
        return S.simulate_regular(ship, args.loading, args.gm, args.wave_height, args.speed_kn,
                                  args.heading_deg, wave_period_s=args.wave_period,
                                  duration_s=duration, **phi0)
    if args.model == "3dof":
        return S.simulate_regular_3dof(ship, args.loading, args.gm, args.wave_height,
                                       args.speed_kn, args.heading_deg,
                                       wave_period_s=args.wave_period, duration_s=duration,
                                       **phi0)
    if args.model == "1dof":
        return S.simulate_regular_1dof(ship, args.loading, args.gm, args.wave_height,
                                       args.speed_kn, args.heading_deg,
                                       wave_period_s=args.wave_period, duration_s=duration,
                                       **phi0)
    if args.model == "hp":
        return S.simulate_regular_hp(ship, args.loading, args.gm, args.wave_height,
                                     args.speed_kn, args.heading_deg,
                                     wave_period_s=args.wave_period, duration_s=duration,
                                     **phi0)
    raise InputError("unknown model (1dof, 1.5dof, 3dof, hp)", field="--model",
                     value=args.model)


def _degrees(out: dict) -> dict:
    """3-DOF results (SI) with the CLI's degree-named fields."""
    out = dict(out)
    for k in [k for k in out if k.endswith("_rad")]:
        out[k[:-4] + "_deg"] = np.rad2deg(out.pop(k))
    return out


def _write_series(path, series, meta):
    """Time series to CSV or netCDF, atomically."""
    import os  # imported on use: keeps the command line's start-up short
    import tempfile  # imported on use: keeps the command line's start-up short
    from pathlib import Path  # imported on use: keeps the command line's start-up short

    p = Path(path)
    if p.suffix.lower() not in (".csv", ".nc"):
        raise InputError("must end in .csv or .nc", field="--out", value=str(path))
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.", suffix=".part")
    os.close(fd)
    try:
        keys = list(series)
        n = min(len(series[k]) for k in keys)
        if p.suffix.lower() == ".csv":
            with open(tmp, "w") as f:
                f.write(",".join(keys) + "\n")
                rows = np.column_stack([np.asarray(series[k][:n], float) for k in keys])
                np.savetxt(f, rows, delimiter=",", fmt="%.6g")
        else:
            import xarray as xr  # imported on use: keeps the command line's start-up short

            t = np.asarray(series.get("time_s", np.arange(n)), float)[:n]
            ds = xr.Dataset({k: (("time_s",), np.asarray(v[:n], float)) for k, v in series.items()
                             if k != "time_s"}, coords={"time_s": t})
            ds.attrs.update({k: (int(v) if isinstance(v, (bool, np.bool_)) else
                                 v if isinstance(v, (int, float)) else str(v))
                             for k, v in meta.items() if v is not None})
            ds.to_netcdf(tmp)
        os.replace(tmp, p)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def add_subparser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``simulate`` on the command line's subparsers."""
    r = sub.add_parser("simulate", help="roll in regular or irregular seas, or forced heave")
    r.add_argument("ship", metavar="SHIP", help="ship TOML file or shipped ship name (demo)")
    r.add_argument("--loading", required=True)
    r.add_argument("--gm", type=float, help="GM instead of the loading's [m]")
    r.add_argument("--speed-kn", type=float, help="ship speed [kn]")
    r.add_argument("--heading-deg", type=float, help="wave heading, 180 = head seas [deg]")
    r.add_argument("--hs", type=float, help="significant wave height [m] (irregular, JONSWAP)")
    r.add_argument("--tp", type=float, help="peak period [s]")
    r.add_argument("--seed", type=int, default=1, help="seed of the random phases")
    r.add_argument("--wave-height", type=float, help="regular wave height [m]")
    r.add_argument("--wave-period", type=float, help="regular wave period [s]")
    r.add_argument("--forced-heave", metavar="AMP_M,OMEGA_RAD_S",
                   help="calm-water forced heave AMP*cos(OMEGA t), zero speed, free in roll")
    r.add_argument("--spreading-s", type=float,
                   help="cos-2s directional spreading parameter of irregular seas (default 10, "
                        "a wind sea; 25-75 for swell)")
    r.add_argument("--long-crested", action="store_true",
                   help="long-crested irregular sea (no spreading)")
    r.add_argument("--realizations", type=int,
                   help="independent realisations of an irregular sea (default 10)")
    r.add_argument("--exposure-h", type=float,
                   help="exposure time of the statistics, after a 1800 s warm-up (default 1) [h]")
    r.add_argument("--initial-roll-deg", type=float,
                   help="initial heel at rest, every model (irregular default 0: the sea "
                        "alone; regular waves and forced heave 5) [deg]")
    r.add_argument("--confidence", type=float,
                   help="one-sided confidence of the Clopper-Pearson bounds (default 0.9)")
    r.add_argument("--swell-hs", type=float, help="second wave system (swell): Hs [m]")
    r.add_argument("--swell-tp", type=float, help="second wave system: peak period [s]")
    r.add_argument("--swell-heading-deg", type=float,
                   help="second wave system: heading, signed -180..180, positive from "
                        "starboard [deg]")
    r.add_argument("--model", choices=["1dof", "1.5dof", "3dof", "hp"],
                   help="roll model (default: the cube's, hp, where the loading's BEM "
                        "coefficients exist, else 1.5dof; the output's model_choice says which "
                        "and why); hp: roll driven through linear dynamic heave and pitch")
    r.add_argument("--duration", type=float, help="simulated time [s]")
    r.add_argument("--out", help="time series file (.csv or .nc)")
    r.add_argument("--json", action="store_true")
    r.set_defaults(func=cmd_simulate)

    return r
