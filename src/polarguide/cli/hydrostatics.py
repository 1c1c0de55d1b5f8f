"""``polarguide hydrostatics``: still-water hydrostatics, GZ to the angle of vanishing stability,
GM and GZ on a wave.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from polarguide.cli.common import _check_gm_flag, _float_list, _positive, print_json
from polarguide.errors import InputError

__all__ = []


# ----------------------------------------------------------------------------------------------
def cmd_hydrostatics(args: argparse.Namespace) -> int:
    from polarguide.ship import (
        hydrostatics as H,  # imported on use: keeps the command line's start-up short
    )
    from polarguide.ship.model import (
        load_ship,  # imported on use: keeps the command line's start-up short
    )

    ship = load_ship(args.ship)
    _check_gm_flag(args.gm)
    st = H.resolve_loading(ship, args.loading, args.gm)
    up = st.upright
    full = H.full_stability_curve(ship.hull, st.volume_m3, st.lcg_m, st.kg_eff_m, 1.0)
    heels = _float_list(args.heel, "--heel") if args.heel else \
        list(np.arange(0.0, max(90.0, np.rad2deg(full.heel_rad[-1])) + 0.1, 5.0))
    if any(h < 0 or h > 180 for h in heels):
        raise InputError("heels must lie in 0..180 deg", field="--heel", value=args.heel)
    curve = H.stability_curve(ship.hull, st.volume_m3, st.lcg_m, st.kg_eff_m, np.deg2rad(heels))
    out = {
        "ship": ship.name, "loading": st.name,
        "volume_m3": up.volume_m3, "displacement_t": st.displacement_t, "draft_m": up.draft_m,
        "trim_m": up.trim_m, "lcb_m": up.lcb_m, "lcg_m": st.lcg_m, "kb_m": up.kb_m,
        "bm_m": up.bm_m, "km_m": up.km_m, "kg_m": st.kg_m,
        "free_surface_correction_m": st.free_surface_correction_m, "gm_m": st.gm_m,
        "waterplane_area_m2": up.waterplane_area_m2, "lcf_m": up.lcf_m, "bml_m": up.bml_m,
        "deck_edge_immersion_deg": np.rad2deg(full.deck_edge_immersion_rad),
        "vanishing_stability_deg": np.rad2deg(full.vanishing_rad),
        "gz": [{"heel_deg": h, "gz_m": g} for h, g in zip(heels, curve.gz_m)],
    }
    wave_flags = (args.wave_length, args.wave_height, args.crest)
    if any(v is not None for v in wave_flags):
        if args.wave_length is None or args.wave_height is None:
            raise InputError("wave hydrostatics need both --wave-length and --wave-height",
                             field="--wave-length/--wave-height",
                             value=[args.wave_length, args.wave_height])
        lam = _positive(args.wave_length, "--wave-length")
        hw = args.wave_height
        if not math.isfinite(hw) or hw < 0:
            raise InputError("must be >= 0", field="--wave-height", value=hw)
        crests = _float_list(args.crest, "--crest") if args.crest else \
            [i / 10 for i in range(10)]
        waves = []
        for c in crests:
            zeta = H.wave_profile(ship.hull.x, hw, lam, c * ship.lpp_m, args.heading_deg)
            gm = float(H.gm_in_waves(ship.hull, st.volume_m3, st.lcg_m, st.kg_eff_m, hw, lam,
                                     c * ship.lpp_m, args.heading_deg))
            cw = H.stability_curve(ship.hull, st.volume_m3, st.lcg_m, st.kg_eff_m,
                                   np.deg2rad(heels), zeta)
            waves.append({"crest": c, "gm_m": gm,
                          "sinkage_m": float(cw.level_m[0] - up.draft_m),
                          "trim_m": float(cw.tan_trim[0] * ship.lpp_m),
                          "gz": [{"heel_deg": h, "gz_m": g} for h, g in zip(heels, cw.gz_m)]})
        out["waves"] = waves
        gms = np.array([w["gm_m"] for w in waves])
        out["waves_summary"] = {"wave_length_m": lam, "wave_height_m": hw,
                                "heading_deg": args.heading_deg, "gm_max_m": gms.max(),
                                "gm_min_m": gms.min(), "gm_mean_m": gms.mean(),
                                "delta_gm_m": 0.5 * (gms.max() - gms.min())}
    if args.json:
        print_json(out)
        return 0
    print(f"{ship.name} - loading {st.name!r}")
    for key, label, unit in [("volume_m3", "volume", "m3"), ("displacement_t", "displacement", "t"),
                             ("draft_m", "draft (midship)", "m"), ("trim_m", "trim (by stern)", "m"),
                             ("lcb_m", "LCB from AP", "m"), ("kb_m", "KB", "m"), ("bm_m", "BMt", "m"),
                             ("km_m", "KMt", "m"), ("kg_m", "KG", "m"),
                             ("free_surface_correction_m", "free-surface correction", "m"),
                             ("gm_m", "GM (corrected)", "m"),
                             ("waterplane_area_m2", "waterplane area", "m2"),
                             ("deck_edge_immersion_deg", "deck-edge immersion", "deg"),
                             ("vanishing_stability_deg", "angle of vanishing stability", "deg")]:
        print(f"  {label:30s} {out[key]:12.3f} {unit}")
    print("  heel [deg]   GZ [m]")
    for row in out["gz"]:
        print(f"  {row['heel_deg']:10.1f} {row['gz_m']:8.3f}")
    if "waves" in out:
        s = out["waves_summary"]
        print(f"  on a wave of length {s['wave_length_m']} m, height {s['wave_height_m']} m:")
        print("  crest [x/Lpp]  GM [m]")
        for w in out["waves"]:
            print(f"  {w['crest']:13.2f} {w['gm_m']:7.3f}")
        print(f"  GM max {s['gm_max_m']:.3f}  min {s['gm_min_m']:.3f}  mean {s['gm_mean_m']:.3f}"
              f"  delta GM {s['delta_gm_m']:.3f} m")
    return 0


def add_subparser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``hydrostatics`` on the command line's subparsers."""
    h = sub.add_parser("hydrostatics", help="hydrostatics and GZ of a loading, on a flat sea or a wave")
    h.add_argument("ship", metavar="SHIP", help="ship TOML file or shipped ship name (demo)")
    h.add_argument("--loading", required=True, help="loading name from the ship file")
    h.add_argument("--gm", type=float, help="GM to use instead of the loading's [m]")
    h.add_argument("--heel", help="heels, comma separated [deg] (default 0,5,...,90)")
    h.add_argument("--wave-length", type=float, help="regular wave length [m]")
    h.add_argument("--wave-height", type=float, help="regular wave height, crest to trough [m]")
    h.add_argument("--crest", help="crest positions as fractions of Lpp from AP (default 0,0.1,..0.9)")
    h.add_argument("--heading-deg", type=float, default=180.0,
                   help="wave heading, 180 = head seas (stretches the wave along the hull) [deg]")
    h.add_argument("--json", action="store_true", help="print one JSON object")
    h.set_defaults(func=cmd_hydrostatics)

    return h
