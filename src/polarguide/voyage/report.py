"""Outputs of a screened voyage: a table in words, JSON, CSV, netCDF and a printed voyage page.

Every output names the route, the schedule, the forecast (centre, run time, files) and the cube
it came from, and the zone rule. Files are written atomically (a temporary file, then a rename).
"""

from __future__ import annotations

import csv
import json
import math
import os
import textwrap
from pathlib import Path

import numpy as np
import xarray as xr

from polarguide.errors import InputError
from polarguide.files import atomic_write
from polarguide.risk.zones import LABEL, MPL_HATCH, NO_DATA, PALETTES, SAFE, ZONE_NAMES
from polarguide.voyage.assess import Voyage
from polarguide.voyage.forecast import PERIOD_KINDS, SYSTEM_NAMES
from polarguide.voyage.route import format_time

__all__ = [
    "step_rows",
    "summary",
    "table_text",
    "to_json",
    "write_csv",
    "write_netcdf",
    "write_output",
    "write_pdf",
]


def _f(x, nd=2):
    x = float(x)
    return None if not math.isfinite(x) else round(x, nd)


def step_rows(voy: Voyage) -> list[dict]:
    """One flat dict per step (the CSV and JSON rows)."""
    rows = []
    for s in voy.steps:
        r = {"time": format_time(s.time_s), "time_s": s.time_s, "lat_deg": _f(s.lat_deg, 4),
             "lon_deg": _f(s.lon_deg, 4), "leg": s.leg + 1, "course_deg": _f(s.course_deg, 1),
             "speed_kn": _f(s.speed_kn, 2), "zone": ZONE_NAMES[s.zone],
             "zone_source": s.zone_source, "zone_cube": ZONE_NAMES[s.zone_cube],
             "forecast": s.forecast, "dominant": s.dominant, "assessment": s.text,
             "live": s.live_text, "advice": s.advice_text,
             "changes": [{"kind": c.kind, "course_deg": _f(c.course_deg, 1),
                          "speed_kn": _f(c.speed_kn, 2), "change": _f(c.change, 2),
                          "distance_kn": _f(c.distance_kn, 2), "delay_h": _f(c.delay_h, 1),
                          "text": c.text} for c in s.changes],
             "systems": []}
        for x in s.seas:
            r["systems"].append({
                "system": x.system, "hs_m": _f(x.hs_m), "from_deg": _f(x.from_deg, 1),
                "period_s": _f(x.period_s), "period_kind": x.period_kind,
                "tp_s": _f(x.tp_s), "tp_alternatives_s": [_f(a) for a in x.tp_alt_s],
                "heading_deg": _f(x.heading_deg, 1), "relative_deg": _f(x.relative_deg, 1),
                "zone": ZONE_NAMES[x.zone] if x.matters else "not assessed",
                "p_upper_caution": _f(x.p_caution, 4), "p_upper_danger": _f(x.p_danger, 4),
                "max_roll_deg": _f(x.max_roll_deg, 2), "matters": x.matters, "note": x.text})
        rows.append(r)
    return rows


def summary(voy: Voyage) -> dict:
    z = voy.zones
    counts = {ZONE_NAMES[k]: int(np.sum(z == k)) for k in ZONE_NAMES}
    first = next((s for s in voy.steps if s.zone not in (SAFE,)), None)
    return {"steps": len(voy.steps), "worst_zone": ZONE_NAMES[voy.worst()], "counts": counts,
            "first_not_safe": format_time(first.time_s) if first else None,
            "departure": format_time(voy.plan.departure_s),
            "arrival": format_time(voy.plan.arrival_s),
            "distance_nm": _f(float(np.sum(voy.plan.leg_length_m)) / 1852.0, 1),
            "elapsed_s": _f(voy.elapsed_s, 2), "live_points": voy.live_points,
            "live_elapsed_s": _f(voy.live_elapsed_s, 1)}


def to_json(voy: Voyage) -> dict:
    """The voyage as one JSON-ready object: provenance, summary, notes, period kinds, steps."""
    return {"provenance": voy.provenance(), "summary": summary(voy), "notes": list(voy.notes),
            "period_kinds": PERIOD_KINDS, "leg_changes": leg_rows(voy), "steps": step_rows(voy)}


def leg_rows(voy: Voyage) -> list[dict]:
    """The speed changes for whole legs (:func:`polarguide.voyage.assess.leg_speed_changes`)."""
    return [{"leg": c.leg + 1, "planned_kn": _f(c.planned_kn), "speed_kn": _f(c.speed_kn),
             "clears": c.clears, "steps_not_safe_before": c.before,
             "steps_not_safe_after": c.after, "worst_after": ZONE_NAMES[c.worst_after],
             "arrival": format_time(c.arrival_s), "text": c.text} for c in voy.leg_changes]


def table_text(voy: Voyage, width: int | None = None) -> str:
    """The timeline as a text table for the terminal (zone in words, never colour alone)."""
    p = voy.provenance()
    lines = [f"Voyage: {p['route']} ({p['route_format']}), {p['schedule']}",
             f"Forecast: {p['forecast']}",
             (f"Cube: {p['cube']}; loading {voy.loading!r}, GM {voy.gm_m:g} m; caution from "
              f"{voy.thresholds.caution_deg:g} deg, danger from {voy.thresholds.danger_deg:g} "
              f"deg (chance within {voy.thresholds.exposure_h:g} h at "
              f"{voy.thresholds.confidence:.0%} confidence, limit {voy.thresholds.p_limit:.0%})"),
             ""]
    names = []
    for s in voy.steps:
        for x in s.seas:
            if x.system not in names:
                names.append(x.system)
    head = f"{'time (UTC)':<17} {'leg':>3} {'lat':>6} {'lon':>7} {'crs':>4} {'kn':>5}  "
    head += "  ".join(f"{SYSTEM_NAMES[n]:^20}" for n in names)
    head += f"  {'zone':<9} advised change"
    lines.append(head)
    sub = " " * 47 + "  ".join(f"{'Hs':>4} {'Tp':>4} {'from':>4} {'mu':>4}" for _ in names)
    lines.append(sub)
    for s in voy.steps:
        cells = []
        by = {x.system: x for x in s.seas}
        for n in names:
            x = by.get(n)
            if x is None or not np.isfinite(x.hs_m):
                cells.append(f"{'-':>4} {'-':>4} {'-':>4} {'-':>4}")
            else:
                cells.append(f"{x.hs_m:4.1f} {x.tp_s:4.1f} {x.from_deg:4.0f} "
                             f"{x.heading_deg:4.0f}")
        zone = ZONE_NAMES[s.zone] + ("*" if s.zone_source == "live" else "")
        adv = s.advice_text if s.zone != NO_DATA else (
            "no forecast" if not s.forecast else "not assessed")
        lines.append(f"{format_time(s.time_s):<17} {s.leg + 1:>3} {s.lat_deg:6.2f} "
                     f"{s.lon_deg:7.2f} {s.course_deg:4.0f} {s.speed_kn:5.1f}  "
                     + "  ".join(cells) + f"  {zone:<9} {adv}")
    lines.append("")
    lines.append("Hs [m], Tp [s] (the cube's peak period the forecast period converts to), from "
                 "[deg true], mu = wave heading [deg] (180 head seas, 0 following); "
                 "* = live two-system assessment.")
    for c in voy.leg_changes:
        lines.append("Speed for the whole leg: " + c.text)
    sm = summary(voy)
    lines.append(f"Worst: {sm['worst_zone']}; steps by zone: " + ", ".join(
        f"{k} {v}" for k, v in sm["counts"].items() if v))
    lines += [f"note: {n}" for n in voy.notes]
    return "\n".join(lines)


def write_csv(voy: Voyage, path: str | os.PathLike) -> Path:
    """One row per step; systems as column groups; provenance in ``#`` comment lines."""

    rows = step_rows(voy)
    names = []
    for r in rows:
        for x in r["systems"]:
            if x["system"] not in names:
                names.append(x["system"])
    base = ["time", "lat_deg", "lon_deg", "leg", "course_deg", "speed_kn", "zone",
            "zone_source", "zone_cube", "dominant"]
    sysk = ["hs_m", "from_deg", "period_s", "period_kind", "tp_s", "heading_deg", "zone",
            "p_upper_caution", "p_upper_danger"]
    cols = base + [f"{n}_{k}" for n in names for k in sysk] + ["advice", "assessment"]

    def write(tmp):
        with open(tmp, "w", newline="") as f:
            f.writelines(f"# {k}: {v}\n" for k, v in voy.provenance().items())
            w = csv.writer(f)
            w.writerow(cols)
            for r in rows:
                by = {x["system"]: x for x in r["systems"]}
                vals = [r[k] for k in base]
                for n in names:
                    x = by.get(n, {})
                    vals += [x.get(k) for k in sysk]
                vals += [r["advice"], r["assessment"]]
                w.writerow(["" if v is None else v for v in vals])
    return atomic_write(path, write)


def write_netcdf(voy: Voyage, path: str | os.PathLike) -> Path:
    """CF netCDF: time series along the route (dimension ``time``, per system variables),
    zones as integer flags with their meanings; provenance in the global attributes."""

    t = (np.array([s.time_s for s in voy.steps]) * 1e9).astype("datetime64[ns]")
    data = {
        "lat": ("time", [s.lat_deg for s in voy.steps], {"standard_name": "latitude",
                                                         "units": "degrees_north"}),
        "lon": ("time", [s.lon_deg for s in voy.steps], {"standard_name": "longitude",
                                                         "units": "degrees_east"}),
        "course_deg": ("time", [s.course_deg for s in voy.steps],
                       {"units": "degree", "long_name": "planned true course"}),
        "speed_kn": ("time", [s.speed_kn for s in voy.steps],
                     {"units": "knot", "long_name": "planned speed through the water"}),
        "leg": ("time", np.array([s.leg + 1 for s in voy.steps], "int16"),
                {"long_name": "leg number (leg n ends at waypoint n + 1)"}),
    }
    zone_attrs = {"flag_values": np.array(sorted(ZONE_NAMES), "int8"),
                  "flag_meanings": " ".join(ZONE_NAMES[k].replace(" ", "_")
                                            for k in sorted(ZONE_NAMES))}
    data["zone"] = ("time", np.array([s.zone for s in voy.steps], "int8"),
                    {"long_name": "zone at the step", **zone_attrs})
    data["zone_cube"] = ("time", np.array([s.zone_cube for s in voy.steps], "int8"),
                         {"long_name": "zone from the cube (worst over the systems)",
                          **zone_attrs})
    names = []
    for s in voy.steps:
        for x in s.seas:
            if x.system not in names:
                names.append(x.system)
    for n in names:
        def col(attr, n=n):
            out = []
            for s in voy.steps:
                x = next((y for y in s.seas if y.system == n), None)
                out.append(getattr(x, attr) if x is not None else np.nan)
            return np.asarray(out, float)
        kind = next((x.period_kind for s in voy.steps for x in s.seas if x.system == n), "")
        data[f"{n}_hs_m"] = ("time", col("hs_m"), {"units": "m", "long_name":
                                                    f"{SYSTEM_NAMES[n]} significant height"})
        data[f"{n}_from_deg"] = ("time", col("from_deg"), {
            "units": "degree", "long_name": f"{SYSTEM_NAMES[n]} direction waves come from"})
        data[f"{n}_period_s"] = ("time", col("period_s"), {
            "units": "s", "long_name": f"{SYSTEM_NAMES[n]} period as forecast: "
                                       f"{PERIOD_KINDS.get(kind, kind)}"})
        data[f"{n}_tp_s"] = ("time", col("tp_s"), {
            "units": "s", "long_name": f"{SYSTEM_NAMES[n]} peak period for the cube"})
        data[f"{n}_heading_deg"] = ("time", col("heading_deg"), {
            "units": "degree", "long_name": "wave heading (0 following, 180 head seas)"})
        data[f"{n}_zone"] = ("time", col("zone").astype("int8"), {
            "long_name": f"{SYSTEM_NAMES[n]} zone alone", **zone_attrs})
    ds = xr.Dataset(data, coords={"time": t})
    attrs = {}
    for k, v in voy.provenance().items():
        attrs[k] = v if isinstance(v, (int, float, str)) else json.dumps(v)
    attrs["Conventions"] = "CF-1.8"
    attrs["title"] = f"polarguide voyage screening: {voy.plan.route.name}"
    attrs["notes"] = "\n".join(voy.notes)
    attrs["advice"] = json.dumps([s.advice_text for s in voy.steps])
    ds.attrs.update(attrs)
    return atomic_write(path, lambda tmp: ds.to_netcdf(tmp, engine="netcdf4"))


def write_output(voy: Voyage, path: str | os.PathLike) -> Path:
    """``.csv`` or ``.nc`` by the file's suffix."""
    suf = Path(path).suffix.lower()
    if suf == ".csv":
        return write_csv(voy, path)
    if suf == ".nc":
        return write_netcdf(voy, path)
    raise InputError("must end in .csv or .nc", field="--out", value=str(path))


def write_pdf(voy: Voyage, path: str | os.PathLike) -> Path:
    """The printed voyage page (A4 landscape): the route on a plain latitude/longitude chart
    coloured by zone, the timeline strip (zone, Hs and Tp of each system), the advised changes,
    and the provenance. Zones carry a hatch and a letter besides their colour."""
    import matplotlib  # imported on use: keeps start-up short where no figure is drawn

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # imported on use: keeps start-up short where no figure is drawn
    from matplotlib.backends.backend_pdf import (
        PdfPages,  # imported on use: keeps start-up short where no figure is drawn
    )
    from matplotlib.patches import (
        Patch,  # imported on use: keeps start-up short where no figure is drawn
    )

    pal = PALETTES["day"].zone
    st = voy.steps
    t_h = np.array([(s.time_s - voy.plan.departure_s) / 3600.0 for s in st])
    zones = np.array([s.zone for s in st])
    fig = plt.figure(figsize=(11.69, 8.27))
    gs = fig.add_gridspec(3, 2, height_ratios=[1.3, 0.32, 0.8], width_ratios=[1.0, 1.0],
                          hspace=0.5, wspace=0.12, left=0.06, right=0.94, top=0.89,
                          bottom=0.08)
    p = voy.provenance()
    fig.suptitle(f"Voyage screening against parametric roll: {p['route']}", fontsize=13,
                 fontweight="bold", x=0.06, ha="left")
    fig.text(0.06, 0.915, f"{p['schedule']}.  Forecast {p['forecast']}.  Cube "
             f"{Path(p['cube']).name}, loading {voy.loading!r}, GM {voy.gm_m:g} m.",
             fontsize=7.5)
    # map
    ax = fig.add_subplot(gs[0, 0])
    lat, lon = voy.plan.route.lat_deg, voy.plan.route.lon_deg
    ax.plot(lon, lat, "-", color="#555555", lw=0.8, zorder=1)
    ax.plot(lon, lat, "s", color="#111111", ms=3, zorder=3)
    for w in voy.plan.route.waypoints:
        ax.annotate(w.name, (w.lon_deg, w.lat_deg), fontsize=6, xytext=(2, 4),
                    textcoords="offset points")
    for s in st:
        ax.scatter([s.lon_deg], [s.lat_deg], s=30, c=[pal[s.zone]], edgecolors="#333333",
                   linewidths=0.4, hatch=MPL_HATCH[s.zone], zorder=2)
    ax.set_xlabel("longitude [deg]", fontsize=7)
    ax.set_ylabel("latitude [deg]", fontsize=7)
    ax.set_aspect(1.0 / max(0.2, math.cos(math.radians(float(np.nanmean(lat))))),
                  adjustable="datalim")
    ax.tick_params(labelsize=6)
    ax.grid(True, lw=0.3)
    ax.set_title("route by zone (plain latitude/longitude, no chart)", fontsize=8)
    # advice
    ax5 = fig.add_subplot(gs[0, 1])
    ax5.axis("off")
    lines, last = [], None
    for s in st:
        if s.zone == SAFE:
            last = None
            continue
        txt = s.advice_text or ("no forecast: not assessed" if not s.forecast else
                                "not assessed" if s.zone == NO_DATA else "no change found")
        key = (s.zone, txt.split(" (here at")[0])
        if key == last:
            continue
        last = key
        lines.append(f"{format_time(s.time_s)[5:]} leg {s.leg + 1} "
                     f"{ZONE_NAMES[s.zone].upper():<8} {txt}")
    if not lines:
        lines = ["Every step is safe by the cube: no change advised."]
    lines = [f"Whole leg: {c.text}" for c in voy.leg_changes] + lines
    more = len(lines) - 22
    lines = lines[:22] + ([f"... and {more} more (see the CSV/JSON output)"] if more > 0 else [])
    wrapped = []
    for ln in lines:
        wrapped += textwrap.wrap(ln, 88, subsequent_indent=" " * 22)
    ax5.text(0.0, 1.0, "Advised changes (smallest first, as the bridge page ranks them):\n"
             + "\n".join(wrapped), va="top", ha="left", family="monospace", fontsize=5.8,
             transform=ax5.transAxes)
    # zone strip
    ax2 = fig.add_subplot(gs[1, :])
    dt = float(np.median(np.diff(t_h))) if t_h.size > 1 else 3.0
    for k, (th, z) in enumerate(zip(t_h, zones)):
        w = dt if k + 1 >= t_h.size else min(dt, t_h[k + 1] - th)
        ax2.bar(th, 1.0, width=w, bottom=0, color=pal[int(z)], edgecolor="#333333",
                linewidth=0.2, hatch=MPL_HATCH[int(z)], align="edge")
        if LABEL[int(z)]:
            ax2.text(th + w / 2, 0.5, LABEL[int(z)], ha="center", va="center", fontsize=5)
    ax2.set_yticks([])
    ax2.set_xlim(t_h.min(), t_h.max() + dt)
    ax2.set_title("zone along the voyage (C caution, D danger, X capsize risk, ? no forecast "
                  "or not assessed)", fontsize=8)
    ax2.tick_params(labelsize=6)
    ax2.legend(handles=[Patch(facecolor=pal[k], hatch=MPL_HATCH[k], edgecolor="#333333",
                              label=ZONE_NAMES[k]) for k in sorted(ZONE_NAMES)],
               fontsize=6, ncol=1, loc="center left", bbox_to_anchor=(1.005, 0.5))
    # Hs and Tp per system
    names = []
    for s in st:
        for x in s.seas:
            if x.system not in names:
                names.append(x.system)
    ax3 = fig.add_subplot(gs[2, :], sharex=ax2)
    ax4 = ax3.twinx()
    styles = ["-", "--", ":", "-."]
    for k, n in enumerate(names):
        hs = [next((x.hs_m for x in s.seas if x.system == n), np.nan) for s in st]
        tp = [next((x.tp_s for x in s.seas if x.system == n), np.nan) for s in st]
        ax3.plot(t_h, hs, styles[k % 4], color="#1f3f7f", lw=1.2, label=f"{SYSTEM_NAMES[n]} Hs")
        ax4.plot(t_h, tp, styles[k % 4], color="#7f3f1f", lw=0.9, label=f"{SYSTEM_NAMES[n]} Tp")
    ax3.set_ylabel("Hs [m]", fontsize=7, color="#1f3f7f")
    ax4.set_ylabel("Tp for the cube [s]", fontsize=7, color="#7f3f1f")
    ax3.tick_params(labelsize=6)
    ax4.tick_params(labelsize=6)
    ax3.set_xlabel(f"hours after departure {format_time(voy.plan.departure_s)}", fontsize=7)
    ax3.grid(True, lw=0.3)
    h1, l1 = ax3.get_legend_handles_labels()
    h2, l2 = ax4.get_legend_handles_labels()
    ax3.legend(h1 + h2, l1 + l2, fontsize=6, ncol=4, loc="upper left")
    ax3.set_title("wave systems at the ship (forecast periods converted to the cube's Tp)",
                  fontsize=8)
    thr = voy.thresholds
    foot = (f"Zone rule: caution from {thr.caution_deg:g} deg, danger from {thr.danger_deg:g} "
            f"deg roll, when the chance within {thr.exposure_h:g} h may be "
            f"{thr.p_limit:.0%} or more ({thr.confidence:.0%} confidence). No forecast or a sea "
            f"outside the cube is never shown safe. " + " ".join(voy.notes[:2]))
    fig.text(0.06, 0.02, "\n".join(textwrap.wrap(foot, 230)[:3]), fontsize=5.5)

    def write(tmp):
        with PdfPages(tmp) as pdf:
            pdf.savefig(fig)
    try:
        return atomic_write(path, write)
    finally:
        plt.close(fig)
