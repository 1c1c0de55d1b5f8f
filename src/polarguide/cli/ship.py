"""``polarguide ship import-grid|import-mesh|bem``: ship file tools.

``import-grid`` and ``import-mesh`` write a ship TOML and offsets CSV from a structured hull
surface grid or a hull mesh; ``bem`` computes (or confirms) the cached radiation coefficients of
a ship's loadings (capytaine, the optional extra ``bem``).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from polarguide.ship import gridimport, meshimport


def add_subparser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``ship`` with its subcommands on the command line's subparsers."""
    s = subparsers.add_parser("ship", help="ship file tools: import a hull, compute BEM coefficients")
    ssub = s.add_subparsers(dest="ship_command", metavar="SHIPCOMMAND")
    _add_import_grid(ssub)
    _add_import_mesh(ssub)
    _add_bem(ssub)
    return s


def _grid_arguments(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """Add the ``import-grid`` options to a parser."""
    parser.add_argument("files", metavar="FILE", nargs="+",
                        help="grid files of 'x y z' lines (Tecplot POINT order); all are merged")
    parser.add_argument("--scale", metavar="LPP", type=float, required=True,
                        help="Lpp in m; grid coordinates are multiplied by it (grids divided by "
                             "Lpp, such as KCS: 230)")
    parser.add_argument("--x-aft", action="store_true",
                        help="the grid's x is positive aft (KCS: FP at -0.5, AP at +0.5)")
    parser.add_argument("--x-origin", choices=("midship", "ap"), default="midship",
                        help="where the grid's x = 0 is (default: midship)")
    parser.add_argument("--deck-z", metavar="M", type=float, default=None,
                        help="deck height above the keel; topsides continued vertically from the "
                             "top of the grid (default: the top of the grid)")
    _name_arguments(parser)
    return _ship_file_arguments(parser, gridimport.DEFAULT_STATIONS)


def _name_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the importers' ``--name`` and ``--out``."""
    parser.add_argument("--name", required=True, help="ship name and file stem")
    parser.add_argument("--out", metavar="DIR", required=True, help="output folder")


def _ship_file_arguments(parser: argparse.ArgumentParser,
                         default_stations: int) -> argparse.ArgumentParser:
    """Add the options both importers share: stations, what goes into the ship file, output."""
    parser.add_argument("--stations", metavar="N", type=int, default=default_stations,
                        help=f"number of stations (default {default_stations})")
    parser.add_argument("--service-speed-kn", metavar="V", type=float, default=None,
                        help="service speed written to the ship file (else a placeholder)")
    parser.add_argument("--draft", metavar="M", type=float, default=None,
                        help="add a [[loading]]: draft at midship (with --kg and --kxx)")
    parser.add_argument("--trim", metavar="M", type=float, default=0.0,
                        help="trim of that loading, by the stern positive (default 0)")
    parser.add_argument("--kg", metavar="M", type=float, default=None, help="KG of that loading")
    parser.add_argument("--kxx", metavar="M", type=float, default=None,
                        help="roll radius of gyration of that loading")
    parser.add_argument("--loading-name", default="design",
                        help="name of that loading (default 'design')")
    parser.add_argument("--force", action="store_true", help="replace an existing NAME.toml")
    parser.add_argument("--json", action="store_true",
                        help="print one JSON object with the written files and particulars")
    return parser


def _add_import_grid(subparsers) -> argparse.ArgumentParser:
    """Register ``import-grid`` on the ``ship`` command's subparsers; sets ``func=run_cli``."""
    p = subparsers.add_parser(
        "import-grid", help="turn a structured hull surface grid into a ship TOML and offsets CSV",
        description="Cut a structured hull surface grid (Tecplot POINT 'x y z' triples, such as "
                    "the KCS files) at stations, continue the topsides to the deck and write "
                    "NAME.toml and NAME_offsets.csv.")
    _grid_arguments(p)
    p.set_defaults(func=run_import_grid)
    return p


def run_import_grid(args: argparse.Namespace) -> int:
    """Run an ``import-grid`` command from parsed arguments; InputError propagates."""
    path = gridimport.import_grid(args.files, args.scale, name=args.name, out_dir=args.out,
                       x_aft=args.x_aft, deck_z_m=args.deck_z, x_origin=args.x_origin,
                       n_stations=args.stations, service_speed_kn=args.service_speed_kn,
                       draft_m=args.draft, kg_m=args.kg, kxx_m=args.kxx, trim_m=args.trim,
                       loading_name=args.loading_name, overwrite=args.force)
    return report_written(path, args.json)


def report_written(path: str | os.PathLike, as_json: bool) -> int:
    """Print what an importer wrote (one JSON object with ``as_json``); returns 0."""
    import tomllib  # imported on use: keeps the command line's start-up short

    doc = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    csv_path = Path(path).parent / doc["hull"]["offsets"]
    n_st = len({ln.split(",", 1)[0] for ln in csv_path.read_text().splitlines()[1:]})
    info = {"toml": str(path), "offsets": str(csv_path), "n_stations": n_st,
            "lpp_m": doc["ship"]["lpp_m"], "breadth_m": doc["ship"]["breadth_m"],
            "depth_m": doc["ship"]["depth_m"],
            "complete": "service_speed_kn" in doc["ship"] and "loading" in doc}
    if as_json:
        print(json.dumps(info))
    else:
        print(f"wrote {path} and {csv_path.name}: {n_st} stations, Lpp {info['lpp_m']} m, "
              f"B {info['breadth_m']} m, D {info['depth_m']} m")
        if not info["complete"]:
            print("note: add service_speed_kn and at least one [[loading]] before use",
                  file=sys.stderr)
    return 0


def _mesh_arguments(parser: argparse.ArgumentParser) -> argparse.ArgumentParser:
    """Add the ``import-mesh`` options to a parser."""
    parser.add_argument("mesh", metavar="HULL.stl", help="hull mesh (STL, OBJ, PLY, OFF, ...)")
    _name_arguments(parser)
    parser.add_argument("--units", choices=tuple(meshimport.UNITS), default="m",
                        help="unit of the mesh coordinates (default m)")
    parser.add_argument("--scale", type=float, default=1.0,
                        help="further factor on the coordinates, e.g. a model scale (default 1)")
    parser.add_argument("--axes", default="x,y,z",
                        help="signed mesh axes along ship x (forward), y (port), z (up); "
                             "default x,y,z; e.g. -x,y,z (x aft) or x,-z,y (y up)")
    parser.add_argument("--lpp", type=float, default=None, metavar="M",
                        help="length between perpendiculars (default: the mesh's length)")
    parser.add_argument("--x-ap", type=float, default=None, metavar="M",
                        help="AP position on the converted mesh x (default: its aft end)")
    parser.add_argument("--deck-z", type=float, default=None, metavar="M",
                        help="deck height above the keel (default: the top of the mesh)")
    return _ship_file_arguments(parser, meshimport.DEFAULT_STATIONS)


def _add_import_mesh(subparsers) -> argparse.ArgumentParser:
    """Register ``import-mesh`` on the ``ship`` command's subparsers."""
    p = subparsers.add_parser(
        "import-mesh", help="turn a hull mesh (STL, OBJ, ...) into a ship TOML and offsets CSV",
        description="Cut a hull surface mesh at stations and write NAME.toml and "
                    "NAME_offsets.csv (loadings are added to the TOML after, as import-grid).")
    _mesh_arguments(p)
    p.set_defaults(func=run_import_mesh)
    return p


def run_import_mesh(args: argparse.Namespace) -> int:
    """Run an ``import-mesh`` command from parsed arguments; InputError propagates."""
    path = meshimport.import_mesh(args.mesh, name=args.name, out_dir=args.out, units=args.units,
                       scale=args.scale, axes=args.axes, lpp_m=args.lpp, x_ap_m=args.x_ap,
                       deck_z_m=args.deck_z, n_stations=args.stations,
                       service_speed_kn=args.service_speed_kn, draft_m=args.draft, kg_m=args.kg,
                       kxx_m=args.kxx, trim_m=args.trim, loading_name=args.loading_name,
                       overwrite=args.force)
    return report_written(path, args.json)


def _add_bem(subparsers) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "bem", help="BEM radiation coefficients of the loadings (capytaine), cached beside the ship",
        description="Compute (or confirm) the cached radiation coefficients of a ship's loadings "
                    "(capytaine: pip install -e \".[bem]\"), written beside the ship file as "
                    "hydro_<loading>.nc; recomputed only when the stations or loading values "
                    "changed.")
    p.add_argument("ship", metavar="SHIP", help="ship TOML file or shipped ship name (demo)")
    p.add_argument("--loading", action="append", help="loading name (repeatable; default all)")
    p.add_argument("--jobs", type=int, default=1, help="parallel BEM jobs (default 1)")
    p.set_defaults(func=run_bem)
    return p


def run_bem(args: argparse.Namespace) -> int:
    """Run ``polarguide ship bem``; InputError propagates (exit 2)."""
    from polarguide.hydro import (
        bem,  # capytaine is optional: imported only for this command
    )
    from polarguide.ship.model import (
        load_ship,  # imported on use: keeps the command line's start-up short
    )

    ship = load_ship(args.ship)
    for name in args.loading or [ld.name for ld in ship.loadings]:
        rc = bem.ensure_coefficients(ship, name, n_jobs=args.jobs)
        print(f"{name}: {bem.cache_path(ship, name)} ({rc.attrs['n_panels']} panels, "
              f"capytaine {rc.attrs['capytaine_version']})")
    return 0
