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
5. writes ``NAME_offsets.csv`` and ``NAME.toml`` atomically, validated as import-grid does.
"""

from __future__ import annotations

import math
import re
import os
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from polarguide.errors import InputError
from polarguide.ship import gridimport as GI
from polarguide.ship.model import STATION_OVERHANG_FRACTION

__all__ = ["UNITS", "parse_axes", "read_mesh", "mesh_triangles", "cut_mesh_sections",
           "import_mesh", "add_subparser", "run_cli", "main"]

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

    As :func:`polarguide.ship.gridimport.cut_sections`, for triangles instead of grid blocks.
    """
    zmin, zmax = float(tris[..., 2].min()), float(tris[..., 2].max())
    gap_tol = 2.0 * max(tol_m, 1e-3 * (zmax - zmin))
    out = []
    for xs in np.asarray(stations_x, float):
        segs = GI._cut_triangles(tris, float(xs))
        if len(segs) == 0:
            continue
        segs = segs.copy()
        segs[..., 0] = np.abs(segs[..., 0])       # both sides fold onto the half-breadth
        env = GI._envelope(segs, tol_m, gap_tol)
        if env is None:
            continue
        y, z = env
        if simplify_m > 0 and len(y) > 2:
            idx = GI._simplify(y, z, simplify_m)
            y, z = y[idx], z[idx]
        if y[-1] > top_tol_m and z[-1] < deck_z_m - tol_m:
            y = np.append(y, y[-1])
            z = np.append(z, deck_z_m)
        z = np.maximum.accumulate(np.minimum(z, deck_z_m))
        if len(y) < 2:
            continue
        out.append((float(xs), y, z))
    return out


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
    if not isinstance(name, str) or not GI._NAME_RE.match(name):
        raise InputError("name must be letters, digits, '.', '_' or '-' (it becomes the file "
                         "name)", field="--name", value=name)
    if isinstance(n_stations, bool) or not isinstance(n_stations, int) or \
            not 5 <= n_stations <= 1000:
        raise InputError("must be an integer in 5..1000", field="--stations", value=n_stations)
    v, f = read_mesh(path)
    tris = mesh_triangles(v, f, axes=axes, units=units, scale=scale)
    tris[..., 2] -= tris[..., 2].min()
    ymin, ymax = float(tris[..., 1].min()), float(tris[..., 1].max())
    if ymin < -1e-6 * (ymax - ymin) and ymax > 1e-6 * (ymax - ymin):
        tris[..., 1] -= 0.5 * (ymin + ymax)    # both sides: centre on the centre plane
    x_lo, x_hi = float(tris[..., 0].min()), float(tris[..., 0].max())
    x_ap = x_lo if x_ap_m is None else GI._finite(x_ap_m, "--x-ap", positive=False)
    tris[..., 0] -= x_ap
    x_lo, x_hi = x_lo - x_ap, x_hi - x_ap
    lpp = (x_hi - x_lo) if lpp_m is None else GI._finite(lpp_m, "--lpp")
    ztop = float(tris[..., 2].max())
    if ztop <= 0:
        raise InputError("the mesh has no height (all z equal): check --axes", source=src,
                         field="z", value=ztop)
    if lpp <= 0:
        raise InputError("the mesh has no length (all x equal): check --axes", source=src,
                         field="x", value=lpp)
    lim_lo, lim_hi = -STATION_OVERHANG_FRACTION * lpp, (1 + STATION_OVERHANG_FRACTION) * lpp
    if x_lo < lim_lo - 1e-6 or x_hi > lim_hi + 1e-6:
        raise InputError(f"the mesh spans x = {x_lo:.2f}..{x_hi:.2f} m from the AP, beyond "
                         f"{lim_lo:.2f}..{lim_hi:.2f} m (Lpp {lpp:g} m plus "
                         f"{STATION_OVERHANG_FRACTION:.0%} overhang): check --lpp, --x-ap, "
                         "--axes and --units", source=src, field="x",
                         value=(round(x_lo, 3), round(x_hi, 3)))
    deck = ztop if deck_z_m is None else GI._finite(deck_z_m, "--deck-z")
    if deck < ztop - 1e-6 * lpp:
        raise InputError(f"deck below the top of the mesh ({ztop:.3f} m above the keel)",
                         field="--deck-z", value=deck)
    speed = GI._finite(service_speed_kn, "--service-speed-kn", allow_none=True)
    given = {"--draft": draft_m, "--kg": kg_m, "--kxx": kxx_m}
    if any(x is not None for x in given.values()):
        missing = [k for k, x in given.items() if x is None]
        if missing:
            raise InputError(f"a loading needs --draft, --kg and --kxx together; missing "
                             f"{', '.join(missing)}", field=missing[0], value=None)
        draft_m, kg_m, kxx_m = (GI._finite(x, k) for k, x in given.items())
        trim_m = GI._finite(trim_m, "--trim", positive=False)
    with_loading = draft_m is not None

    simp = 1e-5 * lpp if simplify_m is None else GI._finite(simplify_m, "simplify_m",
                                                             positive=False)
    stations = cut_mesh_sections(tris, GI.station_positions(x_lo, x_hi, lpp, n_stations), deck,
                                 tol_m=min(1e-4, 1e-6 * lpp), simplify_m=simp,
                                 top_tol_m=1e-5 * lpp)
    if len(stations) < 3:
        raise InputError("the mesh yields fewer than three stations", source=src)
    breadth = 2.0 * max(float(s[1].max()) for s in stations)
    if breadth <= 0:
        raise InputError("the mesh has no breadth (all y = 0): check --axes", source=src,
                         field="y", value=0)
    breadth = math.ceil(breadth * 1e4) / 1e4

    desc = (f"Imported by polarguide ship import-mesh from {Path(src).name}: units {units}, "
            f"scale {scale:g}, axes {axes}, AP at the mesh's converted x = {x_ap:.3f} m, "
            f"baseline at its lowest point; {len(stations)} stations cut from the mesh, "
            f"topsides continued vertically from its top ({ztop:.3f} m) to the deck at "
            f"{deck:g} m.")
    return GI.write_ship_files(out_dir, name, stations, tool="import-mesh", description=desc,
                               lpp_m=lpp, breadth_m=breadth, deck_m=deck,
                               service_speed_kn=speed,
                               loading=(dict(name=loading_name, draft_m=draft_m, trim_m=trim_m,
                                             kg_m=kg_m, kxx_m=kxx_m) if with_loading else None),
                               overwrite=overwrite, source=src)
