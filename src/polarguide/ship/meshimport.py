"""Import a hull surface mesh (STL, OBJ, PLY, OFF, ... via trimesh) as a ship TOML and offsets CSV.

``polarguide ship import-mesh HULL.stl --name NAME --out DIR [--units m|mm|ft] [--scale S]
[--axes X,Y,Z] [--lpp M] [--x-ap M] [--deck-z M] [--stations N]``

1. reads the mesh with :mod:`trimesh` (any closed or open triangle mesh: one side or both, with
   or without deck and transom faces);
2. converts it to ship axes: ``--axes`` names, for the ship's x (forward), y (to port) and z
   (up), the signed mesh axis that points that way (default ``x,y,z``; for example
   ``-x,y,z`` for a mesh whose x runs aft, ``x,-z,y`` for a y-up mesh), then multiplies by the
   unit factor (``--units``: m 1, mm 0.001, ft 0.3048) and by ``--scale``; the lowest point
   becomes the baseline, the mesh's y = 0 the centre plane (a mesh of both sides that is not
   centred on y = 0 is centred), and ``x = 0`` is put at ``--x-ap`` (default: the aft end of the
   mesh);
3. cuts the triangles at stations (:func:`polarguide.ship.gridimport.station_positions`: denser
   towards the ends) and takes the outer envelope of each cut (as ``import-grid`` does):
   horizontal faces (deck, flat bottom) drop out, both sides merge into one half-section from
   the keel to the top;
4. continues the topsides vertically to ``--deck-z`` where the mesh stops below it;
5. writes ``NAME_offsets.csv`` and ``NAME.toml`` atomically, validated as import-grid does
   (:func:`polarguide.ship.writer.write_ship_files`).
"""

from __future__ import annotations

import math
import os
import re
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from polarguide.errors import InputError
from polarguide.ship import gridimport as GI
from polarguide.ship import writer
from polarguide.ship.writer import finite

__all__ = ["UNITS", "parse_axes", "read_mesh", "mesh_triangles", "cut_mesh_sections",
           "import_mesh"]

UNITS = {"m": 1.0, "mm": 1e-3, "ft": 0.3048}
"""Length unit factors to metres (international foot)."""

DEFAULT_STATIONS = 81
_AXIS_RE = re.compile(r"^([+-]?)([xyz])$")


def parse_axes(text: str) -> tuple[tuple[int, float], ...]:
    """``"x,y,z"``-style axis mapping -> ((mesh axis index, sign) for ship x, y, z).

    Raises
    ------
    polarguide.errors.InputError
        Not three signed axis letters, or an axis used twice.
    """
    parts = [p.strip().lower() for p in str(text).split(",")]
    out = []
    for p in parts:
        m = _AXIS_RE.match(p)
        if not m:
            raise InputError("expected three signed mesh axes such as 'x,y,z' or '-x,y,z'",
                             field="--axes", value=text)
        out.append(("xyz".index(m.group(2)), -1.0 if m.group(1) == "-" else 1.0))
    if len(out) != 3 or len({a for a, _ in out}) != 3:
        raise InputError("expected three different signed mesh axes such as 'x,y,z'",
                         field="--axes", value=text)
    return tuple(out)


def read_mesh(path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray]:
    """Vertices (n, 3) and triangles (m, 3) of a mesh file read with trimesh.

    Raises
    ------
    polarguide.errors.InputError
        Missing, unreadable or empty file, or a file trimesh cannot read as a triangle mesh.
    """
    import trimesh  # imported on use: only the mesh importer needs it

    src = str(path)
    p = Path(path)
    if not p.exists():
        raise InputError("mesh file not found", source=src)
    if p.is_dir():
        raise InputError("is a folder, not a mesh file", source=src)
    try:
        mesh = trimesh.load(str(p), force="mesh", process=False)
    except Exception as exc:  # trimesh raises many kinds for a bad file
        raise InputError(f"cannot read the mesh ({type(exc).__name__}: {exc})",
                         source=src) from None
    v = np.asarray(getattr(mesh, "vertices", np.empty((0, 3))), float)
    f = np.asarray(getattr(mesh, "faces", np.empty((0, 3))), int)
    if v.size == 0 or f.size == 0:
        raise InputError("the mesh has no triangles", source=src)
    if not np.isfinite(v).all():
        raise InputError("the mesh has non-finite vertex coordinates", source=src)
    return v, f


def mesh_triangles(vertices: ArrayLike, faces: ArrayLike, *, axes: str = "x,y,z",
                   units: str = "m", scale: float = 1.0) -> np.ndarray:
    """Triangles (m, 3, 3) in metres, ship-axis directions (origin not yet moved)."""
    if units not in UNITS:
        raise InputError("must be m, mm or ft", field="--units", value=units)
    if isinstance(scale, bool) or not isinstance(scale, (int, float)) or \
            not math.isfinite(scale) or scale <= 0:
        raise InputError("must be a positive number", field="--scale", value=scale)
    ax = parse_axes(axes) if isinstance(axes, str) else axes
    v = np.asarray(vertices, float)
    w = np.column_stack([s * v[:, a] for a, s in ax]) * UNITS[units] * scale
    return w[np.asarray(faces, int)]


def cut_mesh_sections(tris: np.ndarray, stations_x: ArrayLike, deck_z_m: float,
                      tol_m: float = 1e-4, simplify_m: float = 1e-3, top_tol_m: float = 1e-3
                      ) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """Half-section contours of a triangle mesh in ship axes at the given stations.

    As :func:`polarguide.ship.gridimport.cut_sections`, for triangles instead of grid blocks;
    both sides fold onto the half-breadth.
    """
    return GI.cut_triangle_sections(tris, stations_x, deck_z_m, tol_m, simplify_m, top_tol_m,
                                    fold_sides=True)


def import_mesh(path: str | os.PathLike, *, name: str, out_dir: str | os.PathLike,
                units: str = "m", scale: float = 1.0,
                axes: str = "x,y,z", lpp_m: float | None = None, x_ap_m: float | None = None,
                deck_z_m: float | None = None, n_stations: int = DEFAULT_STATIONS,
                service_speed_kn: float | None = None, draft_m: float | None = None,
                kg_m: float | None = None, kxx_m: float | None = None, trim_m: float = 0.0,
                loading_name: str = "design", overwrite: bool = False,
                simplify_m: float | None = None) -> Path:
    """Turn a hull mesh into ``NAME.toml`` and ``NAME_offsets.csv``.

    Parameters
    ----------
    path : path-like
        Mesh file (STL ASCII or binary, OBJ, PLY, OFF, ...; whatever trimesh reads).
    name : str
        Ship name and file stem.
    out_dir : path-like
        Output folder (created if missing).
    units : {"m", "mm", "ft"}
        Unit of the mesh coordinates.
    scale : float
        Further factor on the coordinates (a model-scale mesh: the scale ratio). [-]
    axes : str
        Signed mesh axes along ship x (forward), y (to port), z (up): ``"x,y,z"``.
    lpp_m : float, optional
        Length between perpendiculars; default the mesh's overall length. [m]
    x_ap_m : float, optional
        Position of the AP on the converted mesh's x (after axes, units and scale); default its
        aft end. [m]
    deck_z_m : float, optional
        Deck height above the keel; default the top of the mesh. [m]
    n_stations : int
        Stations cut (the nearest ones are moved onto the AP, midship and FP).
    service_speed_kn, draft_m, kg_m, kxx_m, trim_m, loading_name, overwrite, simplify_m
        As :func:`polarguide.ship.gridimport.import_grid`.

    Returns
    -------
    pathlib.Path
        The written ship TOML.

    Raises
    ------
    polarguide.errors.InputError
        Bad file or option (naming it and its value), or a result that does not validate.
    """
    src = str(path)
    writer.check_name(name)
    writer.check_n_stations(n_stations)
    v, f = read_mesh(path)
    tris = mesh_triangles(v, f, axes=axes, units=units, scale=scale)
    tris[..., 2] -= tris[..., 2].min()
    ymin, ymax = float(tris[..., 1].min()), float(tris[..., 1].max())
    if ymin < -1e-6 * (ymax - ymin) and ymax > 1e-6 * (ymax - ymin):
        tris[..., 1] -= 0.5 * (ymin + ymax)    # both sides: centre on the centre plane
    x_lo, x_hi = float(tris[..., 0].min()), float(tris[..., 0].max())
    x_ap = x_lo if x_ap_m is None else finite(x_ap_m, "--x-ap", positive=False)
    tris[..., 0] -= x_ap
    x_lo, x_hi = x_lo - x_ap, x_hi - x_ap
    lpp = (x_hi - x_lo) if lpp_m is None else finite(lpp_m, "--lpp")
    ztop = float(tris[..., 2].max())
    if ztop <= 0:
        raise InputError("the mesh has no height (all z equal): check --axes", source=src,
                         field="z", value=ztop)
    if lpp <= 0:
        raise InputError("the mesh has no length (all x equal): check --axes", source=src,
                         field="x", value=lpp)
    writer.check_x_span(x_lo, x_hi, lpp, what="mesh", frame="from the AP",
                        hint="--lpp, --x-ap, --axes and --units", source=src)
    deck = ztop if deck_z_m is None else finite(deck_z_m, "--deck-z")
    if deck < ztop - 1e-6 * lpp:
        raise InputError(f"deck below the top of the mesh ({ztop:.3f} m above the keel)",
                         field="--deck-z", value=deck)
    speed = finite(service_speed_kn, "--service-speed-kn", allow_none=True)
    loading = writer.loading_options(loading_name, draft_m, kg_m, kxx_m, trim_m)

    simp = 1e-5 * lpp if simplify_m is None else finite(simplify_m, "simplify_m", positive=False)
    stations = cut_mesh_sections(tris, GI.station_positions(x_lo, x_hi, lpp, n_stations), deck,
                                 tol_m=min(1e-4, 1e-6 * lpp), simplify_m=simp,
                                 top_tol_m=1e-5 * lpp)
    breadth = writer.section_breadth(stations, what="mesh", hint=": check --axes", source=src)

    desc = (f"Imported by polarguide ship import-mesh from {Path(src).name}: units {units}, "
            f"scale {scale:g}, axes {axes}, AP at the mesh's converted x = {x_ap:.3f} m, "
            f"baseline at its lowest point; {len(stations)} stations cut from the mesh, "
            f"topsides continued vertically from its top ({ztop:.3f} m) to the deck at "
            f"{deck:g} m.")
    return writer.write_ship_files(out_dir, name, stations, tool="import-mesh",
                                   description=desc, lpp_m=lpp, breadth_m=breadth, deck_m=deck,
                                   service_speed_kn=speed, loading=loading,
                                   overwrite=overwrite, source=src)
