"""Radiation coefficients of a loaded ship: added mass and radiation damping from a panel BEM.

One concept: the frequency-dependent added mass ``A_ij(omega)`` and radiation damping
``B_ij(omega)`` of the hull at rest, in sway, heave, roll and pitch (and their couplings), from
linear potential flow (capytaine, a Nemoh-derived BEM; deep water, zero speed). They replace the
roll models' assumed added roll inertia, the half-circle-strip heave and pitch added masses and the
assumed heave/pitch damping, and the roll radiation damping replaces Ikeda's wave component
(:mod:`polarguide.hydro.damping`).

Mesh
----
The panel mesh is built from the ship's own stations (:class:`polarguide.ship.hull.Hull`): every
section contour is clipped at its rest water level, resampled at ``n_girth`` equal girth steps
from the keel (centre plane) to the waterline, and neighbouring sections are joined by
quadrilaterals; an immersed transom (or bulb nose) is closed by a flat end cap. The hull is
symmetric, so only the port half is meshed and capytaine's reflection symmetry about y = 0 gives
the other half (half the unknowns, a quarter of the dense matrix). The same builder closes the
hull up to the deck for the STL handed to other codes (:func:`hull_surface`).

Frame (capytaine's and ours agree): x forward, y to port, z up from the calm free surface. The
rotation centre of the roll and pitch modes is G of the loading: ``(LCG, 0, KG - T(LCG))``.

Cache
-----
Computing the coefficients of one loading takes about a minute on two cores, so they are computed
once (offline) and cached beside the ship file as ``hydro_<loading-slug>.nc`` with provenance:
the sha256 of the hull stations, the loading values, the water density, the mesh parameters and
the frequencies (``input_sha256``), capytaine's version and the mesh size. A cache whose hash
differs from the ship's is stale and is recomputed by :func:`ensure_coefficients` (or
``polarguide ship bem SHIP``). The roll models read the cache only
(:func:`cached_coefficients`): without a valid cache they keep the assumed values and say so in
their damping source, so that a model never starts a BEM run by itself.

GM changes move G vertically (KG); the roll coefficients about the moved G follow exactly from the
sway-roll terms: ``A44(zc + d) = A44 + 2 d A24 + d^2 A22`` (the same for B), ``A24(zc + d) = A24 +
d A22``, with d the rise of G (z up); heave and pitch are unchanged.
"""

from __future__ import annotations

import hashlib
import json
import logging
import math
import os
import re
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike

from polarguide.constants import G
from polarguide.errors import InputError
from polarguide.ship.hydrostatics import hull_reference_x, resolve_loading

if TYPE_CHECKING:
    from polarguide.ship.hull import Hull
    from polarguide.ship.model import Ship

#: Degrees of freedom computed, in capytaine's names, and their short names here.
DOFS = ("Sway", "Heave", "Roll", "Pitch")
#: Default frequencies of the cache: roll (0.2-0.3 rad/s) to heave and pitch resonance and the
#: encounter frequencies of head seas (0.5-1.0 rad/s). [rad s-1]
DEFAULT_OMEGAS_RAD_S = tuple(float(o) for o in np.unique(np.round(np.concatenate(
    [np.arange(0.10, 0.40, 0.025), np.arange(0.40, 1.201, 0.05)]), 4)))
#: Points per half-section contour (keel to waterline) of the BEM mesh.
DEFAULT_N_GIRTH = 20
#: Every how many stations of the hull a mesh station is taken (the end stations always).
DEFAULT_STATION_STEP = 1
#: Format version of the cache file (part of the hash).
CACHE_VERSION = 1
#: Panels smaller than this fraction of the mean panel area are dropped (degenerate). [-]
_MIN_PANEL_FRACTION = 1e-8


class HydrodynamicsUnavailable(InputError):
    """The coefficients cannot be computed here (capytaine is not installed)."""


class StaleCoefficientsWarning(UserWarning):
    """A cached coefficient file does not belong to the ship's current offsets or loading."""


# ----------------------------------------------------------------------------------------------
# mesh


def _clip_contour(y, z, level):
    """Half-section contour below ``level`` (keel on the centre plane first). [m]

    Returns (y, z) from the centre-plane keel point up to the waterline point, or None when the
    section is dry.
    """
    y = np.asarray(y, float)
    z = np.asarray(z, float)
    if y[0] > 0.0:  # flat bottom or transom edge: start on the centre plane
        y = np.concatenate([[0.0], y])
        z = np.concatenate([[z[0]], z])
    if level is None:
        return y, z
    if z[0] >= level:
        return None
    below = np.flatnonzero(z >= level)
    if below.size == 0:
        return y, z  # the section is submerged to its top (deck); clip at the deck
    k = int(below[0])
    t = (level - z[k - 1]) / (z[k] - z[k - 1])
    yw = y[k - 1] + t * (y[k] - y[k - 1])
    return np.concatenate([y[:k], [yw]]), np.concatenate([z[:k], [level]])


def _girth(y, z, n):
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))])
    if s[-1] <= 0:
        return np.full(n, y[0]), np.full(n, z[0])
    # keep the corner points of the contour (flat-bottom edge, knuckles) as nodes
    t = np.linspace(0.0, s[-1], n)
    return np.interp(t, s, y), np.interp(t, s, z)


def hull_surface(hull: Hull, levels_m: ArrayLike | None = None, *,
                 n_girth: int = DEFAULT_N_GIRTH, station_step: int = DEFAULT_STATION_STEP,
                 half: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Quadrilateral surface mesh of a hull from its stations, in ship axes.

    Parameters
    ----------
    hull : polarguide.ship.hull.Hull
    levels_m : array_like, optional
        Water level above the keel at every hull station (the wetted surface up to it, open at
        the waterline); None for the whole hull closed by the deck. [m]
    n_girth : int
        Points per half-section contour.
    station_step : int
        Use every ``station_step``-th station (the first and last always).
    half : bool
        Port half only (y >= 0), open on the centre plane.

    Returns
    -------
    vertices : numpy.ndarray
        (n_vertices, 3): x from the AP, y to port, z from the keel. [m]
    faces : numpy.ndarray
        (n_faces, 4) vertex indices, normals outward (into the water); a triangle repeats its
        last vertex.
    """
    if n_girth < 3:
        raise InputError("must be at least 3", field="n_girth", value=n_girth)
    if station_step < 1:
        raise InputError("must be at least 1", field="station_step", value=station_step)
    n_st = hull.n_stations
    idx = list(range(0, n_st, station_step))
    if idx[-1] != n_st - 1:
        idx.append(n_st - 1)
    lev = None if levels_m is None else np.asarray(levels_m, float)
    rings = []
    for i in idx:
        c = _clip_contour(hull.half_y[i], hull.half_z[i], None if lev is None else lev[i])
        if c is None:
            rings.append(None)
            continue
        yy, zz = _girth(c[0], c[1], n_girth)
        rings.append((float(hull.x[i]), yy, zz))
    wet = [k for k, r in enumerate(rings) if r is not None]
    if len(wet) < 2:
        raise InputError("fewer than two wetted stations", field="levels_m")
    if wet != list(range(wet[0], wet[-1] + 1)):
        raise InputError("the wetted stations are not contiguous", field="levels_m")
    rings = [rings[k] for k in wet]
    verts = []
    for x, yy, zz in rings:
        verts.append(np.column_stack([np.full(n_girth, x), yy, zz]))
    port = np.concatenate(verts)
    n_r = len(rings)

    def vid(r, j):
        return r * n_girth + j

    faces = []
    # port side: going aft->fore (r) and keel->top (j); outward normal has +y
    for r in range(n_r - 1):
        for j in range(n_girth - 1):
            faces.append([vid(r, j), vid(r, j + 1), vid(r + 1, j + 1), vid(r + 1, j)])
    # end caps (port half): fan from the centre-plane points
    caps = []
    for r, sign in ((0, -1.0), (n_r - 1, 1.0)):
        x, yy, zz = rings[r]
        if np.max(yy) > 1e-6:
            caps.append((r, sign))
    vertices = [port]
    n_v = port.shape[0]
    # centre-plane points of the caps: (x, 0, z_j) for each ring point
    for r, sign in caps:
        x, yy, zz = rings[r]
        base = n_v
        vertices.append(np.column_stack([np.full(n_girth, x), np.zeros(n_girth), zz]))
        n_v += n_girth
        for j in range(n_girth - 1):
            q = [base + j, base + j + 1, vid(r, j + 1), vid(r, j)]
            faces.append(q[::-1] if sign > 0 else q)  # bow cap faces forward, stern aft
    if lev is None:
        # deck (port half): from the top points to the centre plane
        base = n_v
        top = np.array([[x, 0.0, zz[-1]] for x, yy, zz in rings])
        vertices.append(top)
        n_v += n_r
        for r in range(n_r - 1):
            faces.append([vid(r, n_girth - 1), base + r, base + r + 1, vid(r + 1, n_girth - 1)])
    v = np.concatenate(vertices)
    f = np.array(faces, dtype=np.int64)
    if not half:
        m = v.copy()
        m[:, 1] = -m[:, 1]
        v = np.concatenate([v, m])
        f = np.concatenate([f, f[:, ::-1] + len(m)])
    v, f = _clean(v, f)
    return v, f


def _clean(v, f):
    """Merge coincident vertices, turn quads with a repeated vertex into triangles, drop
    degenerate panels."""
    key = np.round(v, 9)
    uniq, inv = np.unique(key, axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    f = inv[f]
    out = []
    for q in f:
        u = []
        for a in q:
            if not u or a != u[-1]:
                u.append(int(a))
        if len(u) > 1 and u[-1] == u[0]:
            u.pop()
        if len(u) == 3:
            u.append(u[-1])
        if len(u) == 4:
            out.append(u)
    f = np.array(out, dtype=np.int64)
    v = uniq.astype(float)
    area = panel_areas(v, f)
    keep = area > _MIN_PANEL_FRACTION * max(float(area.mean()), 1e-30)
    return v, f[keep]


def panel_normals(v: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Area vectors of the panels (normal times area, right-hand rule on the vertex order)."""
    a, b, c, d = (v[f[:, k]] for k in range(4))
    return 0.5 * np.cross(c - a, d - b)


def panel_areas(v: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Panel areas. [m2]"""
    return np.linalg.norm(panel_normals(v, f), axis=1)


def panel_centres(v: np.ndarray, f: np.ndarray) -> np.ndarray:
    """Panel centres (vertex means, a triangle's repeated vertex counted once). [m]"""
    tri = f[:, 2] == f[:, 3]
    c = v[f].mean(axis=1)
    c[tri] = v[f[tri, :3]].mean(axis=1)
    return c


def mesh_volume(v: np.ndarray, f: np.ndarray, z_surface: float | None = None) -> float:
    """Volume enclosed by the mesh and, if open, the plane z = ``z_surface``: sum (z - z0) n_z dS.

    With outward normals the result is positive. [m3]
    """
    n = panel_normals(v, f)
    c = panel_centres(v, f)
    z0 = 0.0 if z_surface is None else float(z_surface)
    return float(np.sum((c[:, 2] - z0) * n[:, 2]))


# ----------------------------------------------------------------------------------------------
# the loading at rest


@dataclass(frozen=True)
class RestState:
    """Where the hull floats: levels per station and G in the earth frame (z up from the
    surface)."""

    levels_m: np.ndarray
    draft_m: float
    trim_m: float
    x_g_m: float
    z_g_m: float
    kg_m: float
    volume_m3: float
    rho_kg_m3: float


def rest_state(ship: Ship, loading_name: str) -> RestState:
    """Rest state of a loading (balanced draft and trim, LCG = LCB). [SI]"""

    st = resolve_loading(ship, loading_name)
    up = st.upright
    x_ref = hull_reference_x(ship.hull)
    tan_trim = float(up.trim_m) / ship.lpp_m
    levels = float(up.draft_m) + (x_ref - ship.hull.x) * tan_trim
    x_g = float(st.lcg_m)
    level_g = float(up.draft_m) + (x_ref - x_g) * tan_trim
    return RestState(levels_m=levels, draft_m=float(up.draft_m), trim_m=float(up.trim_m),
                     x_g_m=x_g, z_g_m=float(st.kg_m) - level_g, kg_m=float(st.kg_m),
                     volume_m3=float(st.volume_m3), rho_kg_m3=ship.density_t_m3 * 1000.0)


def wetted_mesh(ship: Ship, loading_name: str, *, n_girth: int = DEFAULT_N_GIRTH,
                station_step: int = DEFAULT_STATION_STEP,
                half: bool = True) -> tuple[np.ndarray, np.ndarray, RestState]:
    """Wetted hull of a loading at rest in the earth frame (z up from the free surface).

    Returns ``(vertices, faces, rest)``; see :func:`hull_surface` and :class:`RestState`.
    """
    rest = rest_state(ship, loading_name)
    v, f = hull_surface(ship.hull, rest.levels_m, n_girth=n_girth, station_step=station_step,
                        half=half)
    v = v.copy()
    lev = np.interp(v[:, 0], ship.hull.x, rest.levels_m)
    v[:, 2] -= lev
    v[:, 2] = np.minimum(v[:, 2], 0.0)  # waterline points exactly on z = 0
    return v, f, rest


# ----------------------------------------------------------------------------------------------
# BEM


def _capytaine():
    try:
        import capytaine as cpt  # optional extra "bem"
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise HydrodynamicsUnavailable(
            "capytaine is not installed: pip install 'polarguide[bem]'", field="capytaine"
        ) from exc
    return cpt


def solve_radiation(vertices: np.ndarray, faces: np.ndarray,
                    rotation_centre: tuple[float, float, float], omegas_rad_s: ArrayLike, *,
                    rho_kg_m3: float = 1025.0, symmetric: bool = True,
                    dofs: Sequence[str] = DOFS, n_jobs: int = 1) -> xr.Dataset:
    """Added mass and radiation damping of a rigid body from its wetted mesh (capytaine).

    Parameters
    ----------
    vertices, faces : numpy.ndarray
        Wetted surface in the earth frame (z up from the free surface, z <= 0); the port half
        (y >= 0) when ``symmetric``. [m]
    rotation_centre : (float, float, float)
        Centre of the rotation modes. [m]
    omegas_rad_s : array_like
        Wave frequencies; ``inf`` gives the high-frequency limit (free surface phi = 0). [rad s-1]
    rho_kg_m3 : float
        Water density. [kg m-3]
    symmetric : bool
        Mirror the half mesh about y = 0 (capytaine ReflectionSymmetricMesh).
    dofs : sequence of str
        capytaine rigid-body dof names.
    n_jobs : int
        Parallel frequencies (joblib); 1 = serial.

    Returns
    -------
    xarray.Dataset
        ``added_mass`` [kg, kg m, kg m2] and ``radiation_damping`` [N s m-1, N s, N m s] over
        ``omega``, ``radiating_dof``, ``influenced_dof``.
    """
    cpt = _capytaine()

    omegas = np.atleast_1d(np.asarray(omegas_rad_s, float))
    if omegas.size == 0 or np.any(np.isnan(omegas)) or np.any(omegas <= 0):
        raise InputError("frequencies must be > 0 (inf: the high-frequency limit)", field="omegas_rad_s",
                         value=omegas.tolist())
    mesh = cpt.Mesh(vertices=np.asarray(vertices, float), faces=np.asarray(faces, np.int64),
                    name="hull")
    if symmetric:
        mesh = cpt.ReflectionSymmetricMesh(mesh, cpt.xOz_Plane, name="hull")
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(
        rotation_center=tuple(float(c) for c in rotation_centre)), name="hull")
    body = body.keep_only_dofs(list(dofs))
    test = xr.Dataset(coords={"omega": omegas, "radiating_dof": list(dofs),
                              "water_depth": [np.inf], "rho": [float(rho_kg_m3)]})

    logging.getLogger("capytaine").setLevel(logging.WARNING)
    solver = cpt.BEMSolver()
    ds = solver.fill_dataset(test, body, n_jobs=n_jobs, progress_bar=False)
    keep = ("omega", "radiating_dof", "influenced_dof")

    def _three(da):
        extra = [d for d in da.dims if d not in keep]
        da = da.isel({d: 0 for d in extra}, drop=True)
        da = da.drop_vars([c for c in da.coords if c not in keep])
        return da.transpose(*keep)

    out = xr.Dataset({"added_mass": _three(ds["added_mass"]),
                      "radiation_damping": _three(ds["radiation_damping"])})
    out = out.assign_coords(radiating_dof=[str(d) for d in out.radiating_dof.values],
                            influenced_dof=[str(d) for d in out.influenced_dof.values])
    out["added_mass"].attrs.update(units="kg, kg m or kg m2 (by dof pair)",
                                   long_name="added mass")
    out["radiation_damping"].attrs.update(units="N s m-1, N s or N m s (by dof pair)",
                                          long_name="radiation damping")
    out["omega"].attrs.update(units="rad s-1", long_name="wave frequency")
    out.attrs.update(capytaine_version=str(cpt.__version__), n_panels=int(
        mesh.nb_faces), rotation_centre_m=json.dumps([float(c) for c in rotation_centre]))
    return out


# ----------------------------------------------------------------------------------------------
# cache


def loading_slug(name: str) -> str:
    """File-name form of a loading name: lower case, runs of other characters to '-'."""
    s = re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")
    return s or "loading"


def cache_path(ship: Ship, loading_name: str,
               cache_dir: str | os.PathLike | None = None) -> Path | None:
    """``hydro_<slug>.nc`` beside the ship file, or in ``cache_dir`` (None for a ship without a
    file and no ``cache_dir``)."""
    if cache_dir is None:
        if ship.path is None:
            return None
        cache_dir = Path(ship.path).parent
    return Path(cache_dir) / f"hydro_{loading_slug(loading_name)}.nc"


def input_hash(ship: Ship, loading_name: str, *, n_girth: int, station_step: int,
               omegas: ArrayLike) -> str:
    """sha256 of what the coefficients depend on: hull stations, loading, density, mesh,
    frequencies and the cache format."""
    h = hashlib.sha256()
    hull = ship.hull
    h.update(np.asarray(hull.x, float).tobytes())
    for y, z in zip(hull.half_y, hull.half_z):
        h.update(np.asarray(y, float).tobytes())
        h.update(np.asarray(z, float).tobytes())
    ld = ship.loading(loading_name)
    vals = {"loading": [ld.name, ld.draft_m, ld.displacement_t, ld.trim_m, ld.kg_m, ld.gm_m,
                        ld.free_surface_correction_m], "density_t_m3": ship.density_t_m3,
            "lpp_m": ship.lpp_m, "n_girth": int(n_girth), "station_step": int(station_step),
            "omegas": [float(o) for o in np.unique(np.asarray(omegas, float))],
            "version": CACHE_VERSION}
    h.update(json.dumps(vals, sort_keys=True).encode())
    return h.hexdigest()


def compute_coefficients(ship: Ship, loading_name: str, *,
                         omegas_rad_s: ArrayLike = DEFAULT_OMEGAS_RAD_S,
                         n_girth: int = DEFAULT_N_GIRTH,
                         station_step: int = DEFAULT_STATION_STEP, n_jobs: int = 1) -> xr.Dataset:
    """Radiation coefficients of a loading at rest, about its G (no cache).

    Returns
    -------
    xarray.Dataset
        As :func:`solve_radiation`, with provenance attrs (``input_sha256``, ``loading``,
        ``kg_m``, ``x_g_m``, ``z_g_m``, mesh size and volume).
    """
    v, f, rest = wetted_mesh(ship, loading_name, n_girth=n_girth, station_step=station_step)
    ds = solve_radiation(v, f, (rest.x_g_m, 0.0, rest.z_g_m), omegas_rad_s,
                         rho_kg_m3=rest.rho_kg_m3, n_jobs=n_jobs)
    ds.attrs.update(
        input_sha256=input_hash(ship, loading_name, n_girth=n_girth, station_step=station_step,
                                omegas=omegas_rad_s),
        ship=ship.name, loading=loading_name, kg_m=rest.kg_m, x_g_m=rest.x_g_m,
        z_g_m=rest.z_g_m, draft_m=rest.draft_m, trim_m=rest.trim_m, rho_kg_m3=rest.rho_kg_m3,
        n_girth=int(n_girth), station_step=int(station_step),
        mesh_volume_m3=2.0 * mesh_volume(v, f), volume_m3=rest.volume_m3,
        method="capytaine BEM, linear potential flow, deep water, zero speed, no lid "
               "(irregular frequencies lie above the frequency range)",
        frame="x forward from the AP, y to port, z up from the calm surface; rotations about G")
    return ds


def _valid(ds, digest) -> bool:
    return str(ds.attrs.get("input_sha256", "")) == digest


def ensure_coefficients(ship: Ship, loading_name: str, *,
                        omegas_rad_s: ArrayLike = DEFAULT_OMEGAS_RAD_S,
                        n_girth: int = DEFAULT_N_GIRTH, station_step: int = DEFAULT_STATION_STEP,
                        n_jobs: int = 1, write: bool = True,
                        cache_dir: str | os.PathLike | None = None) -> RadiationCoefficients:
    """The coefficients of a loading: from the cache when its hash matches, else computed (and
    written beside the ship, or in ``cache_dir``, when ``write``).

    Returns
    -------
    RadiationCoefficients
    """

    digest = input_hash(ship, loading_name, n_girth=n_girth, station_step=station_step,
                        omegas=omegas_rad_s)
    path = cache_path(ship, loading_name, cache_dir)
    if path is not None and path.exists():
        with xr.open_dataset(path) as ds:
            ds = ds.load()
        if _valid(ds, digest):
            return RadiationCoefficients(ds)
    ds = compute_coefficients(ship, loading_name, omegas_rad_s=omegas_rad_s, n_girth=n_girth,
                              station_step=station_step, n_jobs=n_jobs)
    if write and path is not None:
        tmp = path.with_suffix(".nc.tmp")
        ds.to_netcdf(tmp)
        tmp.replace(path)
    return RadiationCoefficients(ds)


def cached_coefficients(ship: Ship, loading_name: str,
                        cache_dir: str | os.PathLike | None = None
                        ) -> RadiationCoefficients | None:
    """The cached coefficients of a loading if a valid cache exists (beside the ship file or in
    ``cache_dir``), else None.

    A cache whose hash differs from the ship's current stations and loading gives a
    :class:`StaleCoefficientsWarning` and None. Never runs the BEM. Valid files are remembered
    (keyed by path, modification time, size, ship hash and loading).
    """
    path = cache_path(ship, loading_name, cache_dir)
    if path is None or not path.exists():
        return None
    st = path.stat()
    key = (str(path.resolve()), st.st_mtime_ns, st.st_size, ship.sha256, loading_name)
    if key in _MEMO:
        return _MEMO[key]
    rc = _read_cache(ship, loading_name, path)
    if rc is not None:
        if len(_MEMO) > 32:
            _MEMO.clear()
        _MEMO[key] = rc
    return rc


_MEMO: dict = {}


def _read_cache(ship, loading_name, path):

    try:
        with xr.open_dataset(path) as ds:
            ds = ds.load()
    except (OSError, ValueError) as exc:
        warnings.warn(f"{path}: unreadable radiation coefficients ({exc}); not used",
                      StaleCoefficientsWarning, stacklevel=3)
        return None
    n_girth = int(ds.attrs.get("n_girth", DEFAULT_N_GIRTH))
    step = int(ds.attrs.get("station_step", DEFAULT_STATION_STEP))
    omegas = [float(o) for o in ds["omega"].values]
    try:
        digest = input_hash(ship, loading_name, n_girth=n_girth, station_step=step, omegas=omegas)
    except InputError:
        return None
    if not _valid(ds, digest):
        warnings.warn(f"{path}: radiation coefficients of other offsets or loading values; "
                      "not used (recompute: polarguide ship bem SHIP)",
                      StaleCoefficientsWarning, stacklevel=3)
        return None
    return RadiationCoefficients(ds)


# ----------------------------------------------------------------------------------------------
# use


class RadiationCoefficients:
    """Radiation coefficients of one loading over frequency, with interpolation and the shift of
    the rotation centre to another KG.

    Parameters
    ----------
    dataset : xarray.Dataset
        As written by :func:`compute_coefficients`.
    """

    def __init__(self, dataset):
        self.dataset = dataset
        self.omega = np.asarray(dataset["omega"].values, float)
        self.kg_m = float(dataset.attrs["kg_m"])
        dofs = [str(d) for d in dataset["radiating_dof"].values]
        self._i = {d.lower(): k for k, d in enumerate(dofs)}
        self._a = np.asarray(dataset["added_mass"].transpose(
            "omega", "radiating_dof", "influenced_dof").values, float)
        self._b = np.asarray(dataset["radiation_damping"].transpose(
            "omega", "radiating_dof", "influenced_dof").values, float)

    def _pair(self, arr, i, j, omega):
        om = float(omega)
        if not (self.omega[0] * (1 - 1e-9) <= om <= self.omega[-1] * (1 + 1e-9)):
            raise InputError(f"outside the computed range {self.omega[0]:g}-{self.omega[-1]:g}",
                             field="omega_rad_s", value=om)
        return float(np.interp(om, self.omega, arr[:, self._i[i], self._i[j]]))

    def _shifted(self, arr, i, j, omega, rise):
        """Coefficient about G raised by ``rise`` (z up) for the roll mode. [SI]"""
        v = self._pair(arr, i, j, omega)
        if rise == 0.0:
            return v
        s22 = self._pair(arr, "sway", "sway", omega)
        if i == "roll" and j == "roll":
            s24 = 0.5 * (self._pair(arr, "sway", "roll", omega)
                         + self._pair(arr, "roll", "sway", omega))
            return v + 2.0 * rise * s24 + rise * rise * s22
        if {i, j} == {"sway", "roll"}:
            return v + rise * s22
        if "roll" in (i, j):
            other = j if i == "roll" else i
            return v + rise * self._pair(arr, "sway", other, omega)
        return v

    def added_mass(self, i: str, j: str, omega_rad_s: float, kg_m: float | None = None) -> float:
        """``A_ij`` at a frequency (linear interpolation), rotations about G at ``kg_m``.
        [kg, kg m, kg m2]"""
        rise = 0.0 if kg_m is None else float(kg_m) - self.kg_m
        return self._shifted(self._a, i.lower(), j.lower(), omega_rad_s, rise)

    def damping(self, i: str, j: str, omega_rad_s: float, kg_m: float | None = None) -> float:
        """``B_ij`` at a frequency (linear interpolation), rotations about G at ``kg_m``.
        [N s m-1, N s, N m s]"""
        rise = 0.0 if kg_m is None else float(kg_m) - self.kg_m
        return self._shifted(self._b, i.lower(), j.lower(), omega_rad_s, rise)

    def natural_frequency(self, dof: str, inertia: float, stiffness: float,
                          kg_m: float | None = None, tol: float = 1e-6) -> float:
        """Solve ``omega^2 (inertia + A(omega)) = stiffness`` by fixed-point iteration. [rad s-1]

        Raises InputError if the frequency leaves the computed range.
        """
        if not stiffness > 0:
            raise InputError("needs a positive stiffness", field="stiffness", value=stiffness)
        om = math.sqrt(stiffness / inertia)
        om = min(max(om, self.omega[0]), self.omega[-1])
        for _ in range(100):
            new = math.sqrt(stiffness / (inertia + self.added_mass(dof, dof, om, kg_m)))
            new = min(max(new, self.omega[0]), self.omega[-1])
            if abs(new - om) < tol * om:
                return new
            om = new
        return om

    @property
    def attrs(self) -> dict:
        return dict(self.dataset.attrs)


@dataclass(frozen=True)
class RollRadiation:
    """Roll radiation terms of a loading at a GM, at its natural roll frequency.

    Attributes
    ----------
    a44_kg_m2 : float
        Added roll inertia about G. [kg m2]
    b44_nms : float
        Roll radiation (wave) damping about G, zero speed, >= 0. [N m s]
    omega_rad_s : float
        Natural roll frequency with this added inertia, omega^2 (I44 + A44(omega)) = C44. [rad s-1]
    source : str
    """

    a44_kg_m2: float
    b44_nms: float
    omega_rad_s: float
    source: str


def roll_radiation(rc: RadiationCoefficients, inertia_kg_m2: float, stiffness_nm_rad: float,
                   kg_m: float) -> RollRadiation:
    """Added inertia and radiation damping in roll at the natural roll frequency.

    The ship rolls at (about) its natural frequency in parametric roll and in the decay that the
    damping describes, so both are taken there; with GM <= 0 (no natural frequency) the lowest
    computed frequency is used.

    Parameters
    ----------
    rc : RadiationCoefficients
    inertia_kg_m2 : float
        Dry roll inertia m kxx^2. [kg m2]
    stiffness_nm_rad : float
        Roll stiffness rho g V GM. [N m rad-1]
    kg_m : float
        KG of the solid masses (the roll axis). [m]

    Returns
    -------
    RollRadiation
    """
    if stiffness_nm_rad > 0:
        om = rc.natural_frequency("roll", inertia_kg_m2, stiffness_nm_rad, kg_m=kg_m)
    else:
        om = float(rc.omega[0])
    a44 = rc.added_mass("roll", "roll", om, kg_m=kg_m)
    b44 = max(rc.damping("roll", "roll", om, kg_m=kg_m), 0.0)
    src = (f"BEM (capytaine {rc.attrs.get('capytaine_version', '?')}, "
           f"{rc.attrs.get('n_panels', '?')} panels) at omega {om:.4f} rad/s")
    return RollRadiation(a44_kg_m2=float(a44), b44_nms=float(b44), omega_rad_s=float(om),
                         source=src)


def ship_roll_radiation(ship: Ship, loading_name: str, mass_kg: float, kxx_m: float, gm_m: float,
                        kg_m: float,
                        cache_dir: str | os.PathLike | None = None) -> RollRadiation | None:
    """:func:`roll_radiation` from the loading's cached coefficients; None without a valid cache
    (the caller then keeps its assumed added inertia and Ikeda's wave damping).

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading_name : str
    mass_kg : float
        Displacement. [kg]
    kxx_m : float
        Roll radius of gyration of the ship's mass. [m]
    gm_m : float
        GM (free-surface corrected). [m]
    kg_m : float
        KG of the solid masses. [m]
    """
    rc = cached_coefficients(ship, loading_name, cache_dir)
    if rc is None:
        return None
    return roll_radiation(rc, mass_kg * kxx_m ** 2, mass_kg * G * gm_m, kg_m)
