"""Roll driven through dynamic heave and pitch: the cube's model with heave and pitch ("hp").

Model (per case; SI)::

    (I44 + A44) phi'' + b1 phi' + b2 phi'|phi'| + b3 phi'^3 + m g GZ(phi, c(t), s(t)) = M_w(t)

    GZ0(phi, c) = [sum_s w_s S_xi,s - KG sin(phi) sum_s w_s A_s] / V0

    GZ(phi, c, s) = sqrt(1 + s^2) [GZ0(phi - atan s, c) + GZ0(phi + atan s, c)] / 2
                    - FSC sin(phi)

The restoring arm is that of the hull held at its position relative to the surface, not at a
quasi-static balance: the section areas ``A_s`` and moments ``S_xi,s`` (about the keel point, in
the heeled waterline frame, as the 3-DOF model's :func:`~polarguide.ship.sections.sectional_table`)
are taken at the local levels

    lev_s = h_eq,s(phi) + c0 + c1 (x_s - x_ref) + c2 cos(2 pi (x_s - x_ref) / Lpp)
                        + c3 sin(2 pi (x_s - x_ref) / Lpp)

* ``h_eq,s(phi)``: the calm-water free-floating levels at heel phi (volume and LCB = LCG
  restored by sinkage and trim, :func:`polarguide.ship.hydrostatics.balance`): with c = 0 the arm is
  exactly the calm-water GZ curve, so the model keeps the 1.5-DOF's still-water stability; the
  heave and trim that follow the heel are quasi-static (the roll is much slower than heave);
* ``c = (c0, c1, c2, c3)``: the wave minus the ship's LINEAR DYNAMIC heave and pitch, fitted along
  the hull (:mod:`polarguide.roll.heavepitch`): each wave component gets its own heave and pitch
  response with the BEM added mass and damping at its encounter frequency, the Smith-corrected
  Froude-Krylov force and the forward-speed term of the heave damping.

* ``s(t)``: the hull's transverse wave slope (beam and oblique seas,
  :func:`polarguide.roll.heavepitch.transverse_slope_of_shapes`): under a surface that slopes by
  s across a section, the hydrostatic moment is exactly the flat-water one at the heel relative
  to the surface, phi - atan(s), times sqrt(1 + s^2) (``validation/beam_sea_gm.py`` checks the
  identity on the demo ship's sections). The tables are read at the relative heel; the part
  odd in heel is kept (the mean of +s and -s), because the part even in heel, at first order
  the wave's slope moment, is ``M_w``'s. One slope for the whole hull per time node: the root
  mean square of the stations' slopes (weights: their share of the waterplane's transverse
  inertia, w b^3), each the mean over the waterline breadth; exact in beam seas, where the
  slope is the same at every station. Without it, the level flat across each section, the
  GZ curve's steepening with heel under the sloped surface was missing: on the demo ship in
  beam seas at T 10 s the mean GM in waves was 0.23 m low against the Froude-Krylov pressure
  to the true surface, and the 2:1 band of beam and oblique seas was misplaced against xdyn
  (``validation/results/demo/report.md``).

Against the 1.5-DOF (heave and pitch balanced quasi-statically on Grim's effective wave), the
relative immersion and trim now lag and amplify near the heave and pitch resonance, which is what
the 6-DOF code xdyn shows (the 1.5-DOF misses parametric roll at 7-12 kn in head seas,
where the encounter period is near the heave and pitch periods). Against the 3-DOF (nonlinear
heave and pitch on 91 strips), heave and pitch are linear and the roll does not feed back on them
beyond the quasi-static heel sinkage; the gain is a table lookup instead of 91 strips per stage.

Tables: ``M = sum w S_xi / V0`` and ``V = sum w A / V0`` on heel 0..90 deg (2 deg) x c0 x c1 x c2
x c3 (uniform axes below, clipped at their ends), once per loading, float32 (half the memory
traffic of the kernel), with their second differences; every GM (KG) of the loading reads the
same tables (``GZ = M - KG sin(phi) V - FSC sin(phi)``). Interpolation is linear in heel and, in
c, on the Kuhn simplex with its second-order error removed (:mod:`.kernels_hproll`): exact for
quadratics. The error against the direct strip sums at random off-node points is a test.

Disk cache: the M and V tables of a loading take 20-60 s of compiled sums, so
:func:`hproll_model` keeps them in a file (:func:`table_cache_path`: the directory of
``POLARGUIDE_CACHE_DIR``, else ``$XDG_CACHE_HOME/polarguide/hproll``, else
``~/.cache/polarguide/hproll``) with the sha256 of everything they are made from
(:func:`table_input_hash`: hull stations, the loading's volume and LCG, Lpp, the table axes, the
sectional table's steps, the polarguide version and the source of the code that makes them).
A file whose hash differs is stale: a :class:`StaleTablesWarning`, the tables made again and
the file replaced. Files are written to a temporary name and renamed (atomic on POSIX), so a
reader never sees half a file.
"""

from __future__ import annotations

import functools
import hashlib
import inspect
import json
import math
import os
import re
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

import polarguide
from polarguide.errors import InputError
from polarguide.files import CACHE_FILE_MODE, atomic_write
from polarguide.roll import heavepitch
from polarguide.roll import kernels_hproll as K
from polarguide.roll.common import (
    RollResult,
    case_count,
    history_rows,
    new_history,
    per_case,
    step_counts,
)
from polarguide.roll.heavepitch import fit_shapes, heave_pitch_model
from polarguide.roll.threedof_model import build_model, resolve_radiation
from polarguide.ship import hydrostatics as H
from polarguide.ship import sections as ship_sections  # the name `sections` is a local below
from polarguide.ship.sections import section_tables

if TYPE_CHECKING:
    from polarguide.hydro.bem import RadiationCoefficients
    from polarguide.ship.model import Ship

#: Heel step of the tables; a multiple of the 3-DOF sectional table's step, so heel nodes
#: coincide with its nodes. [deg]
HEEL_STEP_DEG = 2.0
#: Largest heel of the tables (beyond: clipped, and a capsize for every loading). [deg]
HEEL_MAX_DEG = 90.0
#: Half-range and step of the mean relative immersion axis c0. [m]
C0_MAX_M, C0_STEP_M = 8.0, 0.5
#: Half-range and step of the relative trim slope axis c1. [-]
C1_MAX, C1_STEP = 0.12, 0.02
#: Half-range of the wave-shape axes c2 and c3 over Lpp (as the 1.5-DOF's amplitude axis). [-]
C2_MAX_LPP = 0.035
#: Nodes of the c2 and c3 axes. [-]
N_C2 = 25
#: Format of the table cache file (part of its hash).
TABLE_CACHE_VERSION = 1


class StaleTablesWarning(UserWarning):
    """A cached GZ table file was made from other inputs or code; the tables are made again."""


@dataclass(frozen=True, eq=False)
class HpRollModel:
    """Tables of one loading for the heave-pitch-driven roll model.

    Attributes
    ----------
    loading : str
    heave_pitch : polarguide.roll.heavepitch.HeavePitch
        The loading's linear heave-pitch model.
    volume_m3 : float
        Rest displacement volume V0. [m3]
    heel_step_rad : float
        Heel nodes ``i * heel_step_rad`` from 0. [rad]
    first, step : numpy.ndarray
        (4,) first node and step of the c0 [m], c1 [-], c2 [m], c3 [m] axes.
    mv_table : numpy.ndarray
        float32[n0, n1, n2, n3, n_heel, 2]: sum w S_xi / V0 [m] and sum w A / V0 [-].
    curv_table : numpy.ndarray
        float32[n0, n1, n2, n3, n_heel, 20]: their second differences in c
        (:func:`polarguide.roll.kernels_hproll.curvatures`; about 1 GB, so made on first use and
        left out of pickles: a Dask build sends a worker only ``mv_table``).
    """

    loading: str
    heave_pitch: object
    volume_m3: float
    heel_step_rad: float
    first: np.ndarray
    step: np.ndarray
    mv_table: np.ndarray

    @functools.cached_property
    def curv_table(self) -> np.ndarray:
        curv = np.empty(self.mv_table.shape[:-1] + (2 * K.N_CURV,), np.float32)
        # from the float32 values the kernel reads (a reference computing them from those values
        # agrees to the float32 rounding of the differences)
        K.curvatures(self.mv_table, curv)
        curv.setflags(write=False)
        return curv

    @functools.cached_property
    def upright_moment_m(self) -> float:
        """Largest |M| at heel node 0 (must be 0: GZ is odd in heel; checked once). [m]"""
        return float(np.abs(self.mv_table[..., 0, 0]).max())

    def __getstate__(self):
        state = dict(self.__dict__)
        state.pop("curv_table", None)  # made again on first use
        return state

    @property
    def shape(self) -> tuple:
        """(n0, n1, n2, n3, n_heel) of the tables."""
        return self.mv_table.shape[:-1]

    @property
    def moment_table(self) -> np.ndarray:
        """sum w S_xi / V0 [m] over (c0, c1, c2, c3, heel), float32 (a view)."""
        return self.mv_table[..., 0]

    @property
    def volume_table(self) -> np.ndarray:
        """sum w A / V0 [-] over (c0, c1, c2, c3, heel), float32 (a view)."""
        return self.mv_table[..., 1]

    @property
    def heel_axis_rad(self) -> np.ndarray:
        return self.heel_step_rad * np.arange(self.shape[-1])

    def axis(self, d: int) -> np.ndarray:
        """Nodes of coefficient axis d (0: c0 [m], 1: c1 [-], 2: c2 [m], 3: c3 [m])."""
        return self.first[d] + self.step[d] * np.arange(self.shape[d])

    def gz_table(self, kg_m: float, free_surface_correction_m: float = 0.0) -> "GzTables":
        """The GZ table of a solid KG [m] and free-surface correction [m] (a
        :class:`GzTables` of one)."""
        return GzTables(self, np.array([float(kg_m)]),
                        np.array([float(free_surface_correction_m)]))

    def gz_tables(self, kg_m: ArrayLike, free_surface_correction_m: float = 0.0) -> "GzTables":
        """The GZ tables of several solid KGs [m] with one free-surface correction [m]."""
        kg = np.atleast_1d(np.asarray(kg_m, float)).ravel()
        return GzTables(self, kg, np.full(kg.shape, float(free_surface_correction_m)))


@dataclass(frozen=True, eq=False)
class GzTables:
    """GZ tables of one loading, ``GZ = M - KG sin(phi) V - FSC sin(phi)`` for each (KG, FSC):
    the kernel combines them from the loading's M and V tables as it reads them (no table is
    stored per GM).

    Attributes
    ----------
    model : HpRollModel
    kg_m, fsc_m : numpy.ndarray
        (n_tab,) solid KG [m] and free-surface correction [m] of each table.
    """

    model: HpRollModel
    kg_m: np.ndarray
    fsc_m: np.ndarray

    def __len__(self) -> int:
        return int(self.kg_m.size)

    def values(self, k: int = 0) -> np.ndarray:
        """GZ [m] of table k at the nodes, float64 (n0, n1, n2, n3, n_heel): what the kernel
        interpolates (for references and checks)."""
        s = np.sin(self.model.heel_axis_rad)
        mt = self.model.moment_table.astype(float)
        return mt - (self.kg_m[k] * s) * self.model.volume_table - self.fsc_m[k] * s


def hproll_model(ship: Ship, loading_name: str,
                 radiation: str | RadiationCoefficients | None = "auto", *,
                 heel_step_deg: float | None = None, heel_max_deg: float | None = None,
                 cache: bool = True, cache_dir: str | os.PathLike | None = None) -> HpRollModel:
    """The tables of a loading: from this process's memory, else the disk cache, else built
    (20-60 s of compiled sums, then written to the cache).

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading_name : str
    radiation : "auto" or polarguide.hydro.bem.RadiationCoefficients
        The BEM coefficients of the heave-pitch model; "auto" reads the cache beside the ship
        file (without one the 3-DOF's assumed coefficients, said in ``heave_pitch.source``).
        The tables do not depend on them.
    heel_step_deg, heel_max_deg : float, optional
        Heel step and largest heel of the tables (default :data:`HEEL_STEP_DEG`,
        :data:`HEEL_MAX_DEG`); the step divides 1 deg or is a whole multiple of it. [deg]
    cache : bool
        Read and write the disk cache (False: build in memory only).
    cache_dir : path-like, optional
        Directory of the cache files instead of :func:`default_cache_dir`.

    Returns
    -------
    HpRollModel
    """
    step, hmax = _heel_axis(heel_step_deg, heel_max_deg)
    # keyed by the ship file's content, not the Ship object: callers that load the ship again
    # (the dashboard's live assessment, the CLI) find the tables already built
    key = (str(getattr(ship, "path", None)), getattr(ship, "sha256", id(ship)), loading_name,
           radiation if isinstance(radiation, str) or radiation is None else id(radiation),
           step, hmax)
    model = _MODELS.get(key)
    if model is None:
        model = _build_model(ship, loading_name, radiation, step, hmax, cache, cache_dir)
        if len(_MODELS) >= _MODELS_MAX:
            _MODELS.pop(next(iter(_MODELS)))
        _MODELS[key] = model
    return model


#: Built models of this process (each about 1.1 GB of tables), oldest dropped first.
_MODELS: dict = {}
_MODELS_MAX = 3


def _heel_axis(heel_step_deg, heel_max_deg):
    step = HEEL_STEP_DEG if heel_step_deg is None else float(heel_step_deg)
    hmax = HEEL_MAX_DEG if heel_max_deg is None else float(heel_max_deg)
    n = hmax / step if step > 0 else math.nan
    fine = 1.0 / step if step > 0 else math.nan
    if not (step > 0 and abs(n - round(n)) < 1e-9 and 0 < hmax <= 90.0
            and (abs(step - round(step)) < 1e-9 or abs(fine - round(fine)) < 1e-9)):
        raise InputError("heel step must divide the largest heel (at most 90 deg) and be a "
                         "whole multiple or divisor of 1 deg", field="heel_step_deg",
                         value=(heel_step_deg, heel_max_deg))
    return step, hmax


def default_cache_dir() -> Path:
    """Directory of the GZ table cache: ``$POLARGUIDE_CACHE_DIR``, else
    ``$XDG_CACHE_HOME/polarguide/hproll``, else ``~/.cache/polarguide/hproll``."""
    env = os.environ.get("POLARGUIDE_CACHE_DIR")
    if env:
        return Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "polarguide" / "hproll"


def _slug(text: str) -> str:

    return re.sub(r"[^a-z0-9]+", "-", str(text).lower()).strip("-") or "x"


def table_cache_path(ship: Ship, loading_name: str, cache_dir: str | os.PathLike | None = None,
                     heel_step_deg: float | None = None, heel_max_deg: float | None = None) -> Path:
    """Cache of a loading's tables: ``<path>.json`` (provenance, with the input hash) beside
    ``<path>.mv.npy`` (M, V) and ``<path>.curv.npy`` (their second differences); one per ship
    file (or ship content when it has no file), loading and heel axis, so that a changed ship
    file replaces its own stale files. Returns the common stem."""
    step, hmax = _heel_axis(heel_step_deg, heel_max_deg)
    where = str(Path(ship.path).resolve()) if getattr(ship, "path", None) else ship.sha256
    tag = hashlib.sha256(where.encode()).hexdigest()[:12]
    axis = "" if (step, hmax) == (HEEL_STEP_DEG, HEEL_MAX_DEG) else f"_heel{step:g}-{hmax:g}"
    name = f"{_slug(getattr(ship, 'name', 'ship'))[:40]}-{tag}_{_slug(loading_name)}{axis}"
    return Path(cache_dir if cache_dir is not None else default_cache_dir()) / name


def _part(stem: Path, kind: str) -> Path:
    return stem.with_name(stem.name + kind)


@functools.lru_cache(maxsize=1)
def _code_digest() -> str:
    """sha256 of the source of the functions that make the tables."""

    h = hashlib.sha256()
    for f in (K.relative_sums.py_func, K._axis_weight.py_func, K.curvatures.py_func,
              _table_values, table_axes, H.balance, ship_sections.sectional_table,
              ship_sections.section_tables, H.station_weights, H.hull_reference_x,
              heavepitch.fit_shapes):
        h.update(inspect.getsource(f).encode())
    return h.hexdigest()


def table_input_hash(ship: Ship, loading_name: str, heel_step_deg: float | None = None,
                     heel_max_deg: float | None = None) -> str:
    """sha256 of what a loading's tables are made from: the hull stations, the loading's volume
    and LCG, Lpp, the table axes, the sectional table's steps, the cache format, the polarguide
    version and the source of the table code (:func:`_code_digest`)."""

    step, hmax = _heel_axis(heel_step_deg, heel_max_deg)
    h = hashlib.sha256()
    hull = ship.hull
    h.update(np.asarray(hull.x, float).tobytes())
    for y, z in zip(hull.half_y, hull.half_z):
        h.update(np.asarray(y, float).tobytes())
        h.update(np.asarray(z, float).tobytes())
    st = H.resolve_loading(ship, loading_name)
    vals = {"volume_m3": float(st.volume_m3), "lcg_m": float(st.lcg_m),
            "lpp_m": float(ship.lpp_m), "heel": [step, hmax],
            "c0": [C0_MAX_M, C0_STEP_M], "c1": [C1_MAX, C1_STEP], "c2": [C2_MAX_LPP, N_C2],
            "sections": [ship_sections.HEEL_STEP_DEG, ship_sections.LEVEL_STEP_M],
            "format": TABLE_CACHE_VERSION, "polarguide": polarguide.__version__,
            "code": _code_digest()}
    h.update(json.dumps(vals, sort_keys=True).encode())
    return h.hexdigest()


def _read_tables(stem: Path, digest: str, shape: tuple):
    """(mv_table, curv_table or None) of a valid cache, memory-mapped read-only, else None (a
    stale or unreadable cache warns). Without its curvature file the tables are still used."""
    meta_path = _part(stem, ".json")
    if not meta_path.exists():
        return None
    try:
        meta = json.loads(meta_path.read_text())
        if meta.get("input_sha256") != digest:
            warnings.warn(f"{meta_path}: GZ tables of other inputs or table code; made again",
                          StaleTablesWarning, stacklevel=4)
            return None
        mv = np.asarray(np.load(_part(stem, ".mv.npy"), mmap_mode="r"))
        if mv.dtype != np.float32 or mv.shape != shape:
            raise ValueError(f"tables of shape {mv.shape} {mv.dtype}, not {shape} float32")
        curv = None
        cp = _part(stem, ".curv.npy")
        if cp.exists():
            curv = np.asarray(np.load(cp, mmap_mode="r"))
            if curv.dtype != np.float32 or curv.shape != shape[:-1] + (2 * K.N_CURV,):
                curv = None
    except (OSError, ValueError, KeyError) as exc:
        warnings.warn(f"{stem}: unreadable GZ tables ({exc}); made again", StaleTablesWarning,
                      stacklevel=4)
        return None
    return mv, curv


def _write_array(path: Path, arr: np.ndarray) -> None:
    """np.save to a temporary file in the same directory, then rename over ``path``."""
    def write(tmp):
        with open(tmp, "wb") as fh:
            np.save(fh, arr, allow_pickle=False)

    atomic_write(path, write, ".tmp", CACHE_FILE_MODE)


def _write_tables(stem: Path, mv: np.ndarray, curv: np.ndarray, meta: dict) -> None:
    """The tables, then their curvatures, then the provenance (each written to a temporary
    file and renamed): a reader that finds the provenance with the current hash finds the
    tables of that hash."""
    try:
        stem.parent.mkdir(parents=True, exist_ok=True)
        _write_array(_part(stem, ".mv.npy"), mv)
        _write_array(_part(stem, ".curv.npy"), curv)
        meta_path = _part(stem, ".json")
        atomic_write(meta_path, lambda tmp: Path(tmp).write_text(json.dumps(meta, indent=1)),
                     ".tmp", CACHE_FILE_MODE)
    except OSError as exc:
        warnings.warn(f"{stem}: GZ tables not cached ({exc})", StaleTablesWarning, stacklevel=4)


def _table_values(ship, tables, st, heel_deg, lpp_m, out):
    """Fill ``out`` (float32[n0, n1, n2, n3, n_heel, 2]) with the M and V tables at heels
    ``heel_deg`` (nodes of ``tables``' heel axis); returns the c axes."""

    heel = np.radians(heel_deg)
    eq = H.balance(ship.hull, st.volume_m3, st.lcg_m, heel, x_ref_m=tables.x_ref_m)
    if not eq.converged.all():
        raise InputError("calm-water equilibrium at heel not found for every heel",
                         source=str(getattr(ship, "path", "")), field=f"loading {st.name!r}")
    xi = tables.x_m - tables.x_ref_m
    h_eq = eq.level_m[:, None] - xi[None, :] * eq.tan_trim[:, None]
    axes = table_axes(lpp_m)
    shapes = np.ascontiguousarray(fit_shapes(xi, lpp_m)[:, 2:].T)
    idx = np.rint(np.asarray(heel_deg) / math.degrees(tables.heel_step_rad)).astype(np.int64)
    sections = np.ascontiguousarray(tables.table[:, idx])
    K.relative_sums(sections, tables.level_first_m, 1.0 / tables.level_step_m,
                    tables.weights_m, np.ascontiguousarray(h_eq), xi, shapes, *axes,
                    float(st.volume_m3), out)
    out[..., 0, 0] = 0.0  # S_xi vanishes upright on a symmetric hull (checked by section_tables)
    return axes


def table_axes(lpp_m: float) -> list:
    """The c0 [m], c1 [-], c2 [m], c3 [m] axes of the tables of a ship of length Lpp [m]."""
    c2_max = C2_MAX_LPP * lpp_m
    wave_axis = np.linspace(-c2_max, c2_max, N_C2)
    return [np.arange(-C0_MAX_M, C0_MAX_M + C0_STEP_M / 2, C0_STEP_M),
            np.arange(-C1_MAX, C1_MAX + C1_STEP / 2, C1_STEP), wave_axis, wave_axis]


def _build_model(ship, loading_name, radiation, heel_step_deg=HEEL_STEP_DEG,
                 heel_max_deg=HEEL_MAX_DEG, cache=True, cache_dir=None):

    # without a valid BEM cache beside the ship file the 3-DOF's assumed coefficients are used
    # as constant curves, and the model's ``heave_pitch.source`` says so
    rc = resolve_radiation(ship, loading_name, radiation)
    tables = section_tables(ship.hull)
    m3 = build_model(ship, loading_name, radiation=rc, tables=tables)
    hp = heave_pitch_model(m3, rc, lpp_m=ship.lpp_m, cache_dir=(
        (default_cache_dir() if cache_dir is None else cache_dir) if cache else None))
    st = H.resolve_loading(ship, loading_name)
    n_heel = int(round(heel_max_deg / heel_step_deg)) + 1
    heel_deg = heel_step_deg * np.arange(n_heel)
    axes = table_axes(ship.lpp_m)
    shape = tuple(a.size for a in axes) + (n_heel, 2)
    mv = curv = None
    if cache:
        stem = table_cache_path(ship, loading_name, cache_dir, heel_step_deg, heel_max_deg)
        digest = table_input_hash(ship, loading_name, heel_step_deg, heel_max_deg)
        got = _read_tables(stem, digest, shape)
        if got is not None:
            mv, curv = got
    if mv is None:
        if heel_step_deg < math.degrees(tables.heel_step_rad) - 1e-12:
            tables = section_tables(ship.hull, heel_step_deg=heel_step_deg)
        mv = np.empty(shape, np.float32)
        _table_values(ship, tables, st, heel_deg, ship.lpp_m, mv)
    model = HpRollModel(loading=st.name, heave_pitch=hp, volume_m3=float(st.volume_m3),
                        heel_step_rad=math.radians(heel_step_deg),
                        first=np.array([a[0] for a in axes]),
                        step=np.array([a[1] - a[0] for a in axes]), mv_table=mv)
    if curv is not None:
        object.__setattr__(model, "curv_table", curv)  # the cached_property's slot
    elif cache:
        _write_tables(stem, mv, model.curv_table,
                      {"input_sha256": digest, "ship": str(ship.name), "loading": st.name,
                       "shape": list(shape), "heel_step_deg": heel_step_deg,
                       "heel_max_deg": heel_max_deg})
    mv.setflags(write=False)
    return model


def simulate_hproll(gz_tables: GzTables, model: HpRollModel, *, inertia: ArrayLike, mass: ArrayLike,
                    capsize_angle: ArrayLike, dt: ArrayLike, duration: ArrayLike, rel: ArrayLike,
                    moment: ArrayLike | None = None, table_index: ArrayLike = 0,
                    b1: ArrayLike = 0.0, b2: ArrayLike = 0.0, b3: ArrayLike = 0.0,
                    phi_0: ArrayLike = 0.0, phi_dot_0: ArrayLike = 0.0, skip: ArrayLike = 0.0,
                    record: ArrayLike = (), parallel: bool = True) -> RollResult:
    """Run a batch of heave-pitch-driven roll cases.

    Parameters
    ----------
    gz_tables : GzTables
        The (KG, FSC) of each table, from :meth:`HpRollModel.gz_table` or ``gz_tables``.
    model : HpRollModel
        The loading's tables (those of ``gz_tables``).
    inertia, mass, capsize_angle : array_like
        Roll inertia with added inertia [kg m2], displacement mass [kg], capsize angle [rad].
    dt, duration : array_like
        Step and simulated time per case. [s]
    rel : array_like, (n_case, n_t, 4) or (n_case, n_t, 5)
        c0 [m], c1 [-], c2 [m], c3 [m] sampled at ``dt`` from t = 0, covering ``duration``,
        and optionally the hull's transverse wave slope [-]
        (:func:`polarguide.roll.heavepitch.relative_series` with ``transverse_slope=True``).
    moment : array_like, (n_case, n_t), optional
        Wave roll moment at the same samples. [N m]
    table_index : array_like of int
        Table of each case.
    b1, b2, b3 : array_like
        Roll damping [N m s], [N m s2], [N m s3].
    phi_0, phi_dot_0 : array_like
        Initial roll [rad] and rate [rad s-1].
    skip : array_like
        Time excluded from the maxima (a capsize in it still counts). [s]
    record : sequence of int
        Cases whose roll history is kept.
    parallel : bool
        prange over cases (False: one thread, for Dask workers).

    Returns
    -------
    RollResult
    """
    _checked_tables(gz_tables, model)
    rel = _checked_rel(rel)
    n = case_count(inertia=inertia, mass=mass, capsize_angle=capsize_angle, dt=dt,
                   duration=duration, table_index=table_index, b1=b1, b2=b2, b3=b3,
                   phi_0=phi_0, phi_dot_0=phi_dot_0, skip=skip)
    n = max(n, rel.shape[0])
    if rel.shape[0] != n:
        raise InputError(f"needs one series per case ({n})", field="rel", value=rel.shape[0])
    f = lambda name, v, **kw: per_case(name, v, n, **kw).reshape(n, 1)  # noqa: E731
    dt_a = per_case("dt", dt, n, positive=True)
    n_steps = step_counts(dt_a, duration, n)
    if np.any(n_steps >= rel.shape[1]):
        raise InputError("the series are shorter than the duration", field="rel",
                         value=rel.shape[1])
    ti = f("table_index", table_index, dtype=np.int64)
    if np.any(ti < 0) or np.any(ti >= len(gz_tables)):
        raise InputError("table index out of range", field="table_index", value=int(ti.max()))
    mom = _checked_moment(moment, rel, n)
    rec, rows = history_rows(record, n)
    history, history_time = new_history(rec, dt_a, n_steps)
    max_abs = np.empty((n, 1))
    capsized = np.zeros((n, 1), bool)
    t_cap = np.empty((n, 1))
    kernel = K.roll_hp_parallel if parallel else K.roll_hp_serial
    kernel(model.mv_table, model.curv_table, float(model.heel_step_rad),
           np.asarray(model.first, float), np.asarray(model.step, float), gz_tables.kg_m[ti],
           gz_tables.fsc_m[ti], np.ones((n, 1), bool), f("inertia", inertia),
           f("mass", mass), f("b1", b1), f("b2", b2), f("b3", b3), np.ones((n, 1)),
           f("phi_0", phi_0), f("phi_dot_0", phi_dot_0),
           f("capsize_angle", capsize_angle, positive=True), dt_a, n_steps,
           per_case("skip", skip, n, nonnegative=True), rel, mom, history, rows.reshape(n, 1),
           max_abs, capsized, t_cap)
    max_abs, capsized, t_cap = max_abs[:, 0], capsized[:, 0], t_cap[:, 0]
    return RollResult(max_roll=max_abs, capsized=capsized, time_to_capsize=t_cap, record=rec,
                      history=history, history_time=history_time)


def _checked_tables(gz_tables, model: HpRollModel) -> None:
    if not isinstance(gz_tables, GzTables) or gz_tables.model is not model:
        raise InputError("must be the GzTables of the model given (HpRollModel.gz_table(s))",
                         field="gz_tables", value=type(gz_tables).__name__)
    if not (np.all(np.isfinite(gz_tables.kg_m)) and np.all(np.isfinite(gz_tables.fsc_m))):
        raise InputError("KG and free-surface correction must be finite", field="gz_tables",
                         value=f"{gz_tables.kg_m}, {gz_tables.fsc_m}")
    if model.upright_moment_m != 0.0:
        # the kernel takes GZ = 0 upright (odd in heel) without reading the tables there
        raise InputError("the moment table must vanish upright (heel node 0)",
                         field="mv_table", value=model.upright_moment_m)


def _series_array(x) -> np.ndarray:
    """C-contiguous float64, or float32 as given (the cube's single-precision series: the
    kernel reads them as they are instead of a float64 copy)."""
    x = np.asarray(x)
    return np.ascontiguousarray(x, dtype=np.float32 if x.dtype == np.float32 else np.float64)


def _checked_rel(rel) -> np.ndarray:
    rel = _series_array(rel)
    if rel.ndim != 3 or rel.shape[2] not in (K.N_COEF, K.N_COEF + 1):
        raise InputError(f"must have shape (n_case, n_t, {K.N_COEF}) or (n_case, n_t, "
                         f"{K.N_COEF + 1}) with the transverse slope", field="rel",
                         value=rel.shape)
    if rel.shape[2] > K.N_COEF and not np.all(np.isfinite(rel[:, :, K.N_COEF])):
        raise InputError("the transverse slope must be finite", field="rel")
    return rel


def _checked_moment(moment, rel: np.ndarray, n: int) -> np.ndarray:
    if moment is None:
        return np.zeros((0, 2))
    mom = _series_array(moment)
    if mom.ndim != 2 or mom.shape[0] != n or mom.shape[1] < rel.shape[1]:
        raise InputError("must have shape (n_case, n_t) like rel", field="moment",
                         value=mom.shape)
    return mom


def simulate_hproll_members(gz_tables: GzTables, model: HpRollModel, *, active: ArrayLike,
                            table_index: ArrayLike, inertia: ArrayLike, mass: ArrayLike,
                            capsize_angle: ArrayLike, b1: ArrayLike, b2: ArrayLike, b3: ArrayLike,
                            dt: ArrayLike, duration: ArrayLike, rel: ArrayLike,
                            moment: ArrayLike | None = None, moment_scale: ArrayLike = 1.0,
                            phi_0: ArrayLike = 0.0, phi_dot_0: ArrayLike = 0.0,
                            skip: ArrayLike = 0.0,
                            parallel: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Run several members (GMs of one loading) on each sea's series, in lockstep.

    Member g of sea c is the case :func:`simulate_hproll` would run with the per-case values
    ``[c, g]`` and the moment ``moment_scale[c, g] * moment[c]``: the same bits (tested), for
    less work, since the simplex of each time node is found once for all members.

    Parameters
    ----------
    gz_tables : GzTables
        The (KG, FSC) of each table (:meth:`HpRollModel.gz_tables`).
    model : HpRollModel
    active : array_like of bool, (n_case, n_member)
        Members to run; the others come out NaN (max roll, time to capsize) and False.
    table_index : array_like of int, (n_case, n_member)
    inertia, mass, capsize_angle, b1, b2, b3 : array_like, (n_case, n_member)
        As :func:`simulate_hproll`: [kg m2], [kg], [rad], [N m s], [N m s2], [N m s3].
    dt, duration, skip : array_like, (n_case,) or scalar
        Step, simulated time and time excluded from the maxima, per sea. [s]
    rel : array_like, (n_case, n_t, 4)
        As :func:`simulate_hproll`.
    moment : array_like, (n_case, n_t), optional
        Moment series of each sea. [N m] (or any unit that ``moment_scale`` turns into N m)
    moment_scale : array_like, (n_case, n_member)
        Factor of each member's moment. [-]
    phi_0, phi_dot_0 : array_like, (n_case, n_member)
        Initial roll [rad] and rate [rad s-1].
    parallel : bool
        prange over seas (False: one thread, for Dask workers).

    Returns
    -------
    max_roll : numpy.ndarray, (n_case, n_member)
        Largest |roll| after ``skip``. [rad]
    capsized : numpy.ndarray of bool, (n_case, n_member)
    time_to_capsize : numpy.ndarray, (n_case, n_member)
        [s], NaN where no capsize.
    """
    _checked_tables(gz_tables, model)
    rel = _checked_rel(rel)
    act = np.asarray(active, dtype=bool)
    if act.ndim != 2 or act.shape[0] != rel.shape[0]:
        raise InputError(f"must have shape (n_case={rel.shape[0]}, n_member)", field="active",
                         value=act.shape)
    n, n_member = act.shape

    def member(name, v, dtype=np.float64, positive=False):
        arr = np.array(np.broadcast_to(np.asarray(v, dtype=dtype), (n, n_member)), order="C")
        if dtype is np.float64:
            bad = ~np.isfinite(arr) | ((arr <= 0) if positive else False)
            if np.any(bad & act):
                raise InputError("must be finite" + (" and positive" if positive else ""),
                                 field=name, value=float(arr[bad & act][0]))
        return arr

    ti = member("table_index", table_index, dtype=np.int64)
    if np.any(act & ((ti < 0) | (ti >= len(gz_tables)))):
        raise InputError("table index out of range", field="table_index", value=int(ti.max()))
    ti = np.where(act, ti, 0)
    dt_a = per_case("dt", dt, n, positive=True)
    n_steps = step_counts(dt_a, duration, n)
    if np.any(n_steps >= rel.shape[1]):
        raise InputError("the series are shorter than the duration", field="rel",
                         value=rel.shape[1])
    mom = _checked_moment(moment, rel, n)
    max_abs = np.full((n, n_member), np.nan)
    capsized = np.zeros((n, n_member), bool)
    t_cap = np.full((n, n_member), np.nan)
    kernel = K.roll_hp_parallel if parallel else K.roll_hp_serial
    kernel(model.mv_table, model.curv_table, float(model.heel_step_rad),
           np.asarray(model.first, float), np.asarray(model.step, float),
           np.ascontiguousarray(gz_tables.kg_m[ti]), np.ascontiguousarray(gz_tables.fsc_m[ti]),
           np.ascontiguousarray(act),
           member("inertia", inertia, positive=True), member("mass", mass, positive=True),
           member("b1", b1), member("b2", b2), member("b3", b3),
           member("moment_scale", moment_scale), member("phi_0", phi_0),
           member("phi_dot_0", phi_dot_0), member("capsize_angle", capsize_angle, positive=True),
           dt_a, n_steps, per_case("skip", skip, n, nonnegative=True), rel, mom,
           np.empty((0, 1)), np.full((n, n_member), -1, np.int64), max_abs, capsized, t_cap)
    return max_abs, capsized, t_cap
