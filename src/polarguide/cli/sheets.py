"""``polarguide sheets``: printed polar sheets for the operating manual.
"""

from __future__ import annotations


import argparse
import json
import re
from pathlib import Path



from polarguide.risk import zones
from polarguide.cube.io import open_cube
from polarguide.sheets.manual import make_manual, make_sheet_png
from polarguide.sheets.selection import SheetsInputError, _NUM, _manual_date, select

__all__ = ["add_subparser", "run_cli"]


# ----------------------------------------------------------------------------------------------
# command line
def _numbers(text: str, flag: str) -> list[float]:
    vals = []
    for part in str(text).split(","):
        part = part.strip()
        if not part:
            continue
        if not _NUM.match(part):
            raise SheetsInputError(f"expected comma-separated numbers, got {text!r}",
                                   field=flag, value=text)
        vals.append(float(part))
    if not vals:
        raise SheetsInputError(f"expected comma-separated numbers, got {text!r}", field=flag,
                               value=text)
    return vals


def _joined(values, flag):
    if values is None:
        return None
    out = []
    for v in values:
        out.extend(_numbers(v, flag))
    return out


def _pair(text: str):
    vals = _numbers(text.replace(":", ","), "--sea-state")
    if len(vals) != 2:
        raise SheetsInputError("expected HS,TP (two numbers: Hs [m], Tp [s])",
                               field="--sea-state", value=text)
    return tuple(vals)


def add_subparser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register the ``sheets`` command on the top-level subparsers; sets ``func=run_cli``."""
    p = subparsers.add_parser(
        "sheets", help="print polar sheets (A4 vector PDF) for the operating manual",
        description="Print the cube's polar diagrams as an A4 vector PDF for the ship's "
                    "operating manual: a cover page (ship, method, limits, provenance), an index "
                    "and one sheet per loading and GM with a polar for every sea state. The "
                    "same cube and options give byte-identical files.",
        epilog="--hs and --tp select a grid: every chosen Hs with every chosen Tp (each "
               "defaults to all of the cube's). --sea-state HS,TP picks single pairs instead. "
               "Values must be the cube's own coordinates: the sheets never interpolate. Lists "
               "take commas or spaces; give CUBE first. Example: polarguide sheets demo "
               "--loading 'full load' --gm 1.5,2.0 --hs 5 7 --out manual.pdf")
    p.add_argument("cube", metavar="CUBE", help="cube netCDF file or the name of a shipped cube "
                   "(demo)")
    p.add_argument("--loading", action="extend", nargs="+", metavar="NAME",
                   help="loadings to print (several names, or the flag repeated; default all)")
    p.add_argument("--gm", action="extend", nargs="+", metavar="M",
                   help="GMs to print, cube values [m]: 1.5,2.0 or 1.5 2.0 (default all)")
    p.add_argument("--hs", action="extend", nargs="+", metavar="M",
                   help="significant wave heights, cube values [m] (default all)")
    p.add_argument("--tp", action="extend", nargs="+", metavar="S",
                   help="peak periods, cube values [s] (default all)")
    p.add_argument("--sea-state", action="append", metavar="HS,TP", type=str,
                   help="one sea state, Hs [m] and Tp [s] (repeatable; instead of --hs/--tp)")
    p.add_argument("--monochrome", action="store_true",
                   help="greys and hatches for a black-and-white printer")
    p.add_argument("--caution-deg", type=float, default=zones.DEFAULT_CAUTION_DEG,
                   help="maximum roll where the caution zone starts [deg] (default "
                        f"{zones.DEFAULT_CAUTION_DEG:g}, as the dashboard)")
    p.add_argument("--danger-deg", type=float, default=None,
                   help="roll where the danger zone starts [deg] (default: the loading's roll "
                        f"limit max_roll_deg when the ship file gives one, else "
                        f"{zones.DEFAULT_DANGER_DEG:g}, as the dashboard)")
    p.add_argument("--date", help="date printed, YYYY-MM-DD (default: the cube's creation "
                   "date)")
    p.add_argument("--out", metavar="MANUAL.pdf", help="the PDF to write")
    p.add_argument("--png", metavar="SHEET.png",
                   help="also (or only) write the selected sheets as PNG; with several "
                        "sheets the names get _LOADING_gmGM")
    p.add_argument("--png-dpi", type=float, default=150.0, help="PNG resolution [dpi]")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run_cli)
    return p


def _slug(text):
    return re.sub(r"[^A-Za-z0-9.]+", "-", str(text)).strip("-") or "loading"


def run_cli(args: argparse.Namespace) -> int:
    """Run a ``sheets`` command from parsed arguments; InputError propagates (exit 2 in cli)."""
    if not args.out and not args.png:
        raise SheetsInputError("give --out MANUAL.pdf and/or --png SHEET.png",
                               field="--out", value=None)
    try:
        limits = args.danger_deg is None
        thresholds = zones.Thresholds(caution_deg=args.caution_deg,
                                      danger_deg=(zones.DEFAULT_DANGER_DEG if limits
                                                  else args.danger_deg))
    except ValueError as exc:
        raise SheetsInputError(str(exc), field="--caution-deg/--danger-deg",
                               value=[args.caution_deg, args.danger_deg]) from None
    gms = _joined(args.gm, "--gm")
    hs = _joined(args.hs, "--hs")
    tp = _joined(args.tp, "--tp")
    pairs = [_pair(s) for s in args.sea_state] if args.sea_state else None
    if pairs is not None and (hs is not None or tp is not None):
        raise SheetsInputError("give either --sea-state or --hs/--tp, not both",
                               field="--sea-state", value=args.sea_state)
    ds = open_cube(args.cube)
    _manual_date(ds, args.date)                      # a bad --date fails before any work
    sel = select(ds, args.loading, gms, hs=hs, tp=tp, sea_states=pairs)
    report = {"cube": ds.attrs.get("source_path"), "sheets": len(sel.loadings) * len(sel.gm_m)}
    if args.out:
        res = make_manual(ds, args.out, list(sel.loadings), list(sel.gm_m),
                          sea_states=list(sel.pairs) if sel.pairs is not None else None,
                          hs=None if sel.pairs is not None else list(sel.hs_m),
                          tp=None if sel.pairs is not None else list(sel.tp_s),
                          monochrome=args.monochrome, thresholds=thresholds, date=args.date,
                          loading_limits=limits)
        report.update(out=str(res.path), pages=res.pages, bytes=res.bytes,
                      index=[{"loading": ld, "gm_m": gm, "page": pg} for ld, gm, pg in res.sheets])
    if args.png:
        pngs = []
        base = Path(args.png)
        many = len(sel.loadings) * len(sel.gm_m) > 1
        for ld in sel.loadings:
            for gm in sel.gm_m:
                target = base.with_name(f"{base.stem}_{_slug(ld)}_gm{gm:g}{base.suffix or '.png'}"
                                        ) if many else base
                pngs += make_sheet_png(
                    ds, ld, gm, target,
                    sea_states=list(sel.pairs) if sel.pairs is not None else None,
                    hs=None if sel.pairs is not None else list(sel.hs_m),
                    tp=None if sel.pairs is not None else list(sel.tp_s),
                    monochrome=args.monochrome, thresholds=thresholds, date=args.date,
                    dpi=args.png_dpi, loading_limits=limits)
        report["png"] = [str(p) for p in pngs]
    if args.json:
        print(json.dumps(report))
    else:
        if args.out:
            n = report["sheets"]
            print(f"wrote {report['out']}: {report['pages']} pages ({n} sheet"
                  f"{'' if n == 1 else 's'}), {report['bytes']} bytes")
        for p in report.get("png", []):
            print(f"wrote {p}")
    return 0
