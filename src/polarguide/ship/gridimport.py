"""Import a structured hull surface grid (Tecplot POINT triples) as a ship TOML and offsets CSV.

``polarguide ship import-grid FILE... --scale LPP [--x-aft] [--deck-z M] --name NAME --out DIR``

The grid is one or more structured surface blocks of ``x y z`` points (a CFD hull grid such as the
KCS files in ``../shared/ships/kcs``). The import

1. reads the blocks (:func:`read_tecplot_points`): plain ``x y z`` lines, optionally with Tecplot
   ``TITLE``/``VARIABLES``/``ZONE I=.. J=..`` headers; without zone headers the block split comes
   from the known KCS layouts (61 x 80, or 31 x 41 then 61 x 80) or, for one block, from the
   factorisation that gives the smoothest grid, and the index order (which index runs fastest)
   is detected the same way;
2. converts to ship axes (x forward from the AP, y half-breadth >= 0, z up from the lowest point
   of the grid, which becomes the baseline), scaling by ``--scale`` (grids made dimensionless by
   Lpp: the scale is Lpp);
3. cuts the triangulated surface of all blocks at stations (denser towards the ends, covering the
   bulb ahead of the FP and the stern overhang aft of the AP) and takes at each station the outer
   envelope of all pieces, so that overlapping or abutting blocks merge into one half-section
   contour from the keel on the centre plane to the top, z non-decreasing; where no block covers
   a height (above a bulb, in a propeller aperture) the contour runs on the centre plane;
4. continues the topsides vertically from the top of the grid to the deck (``--deck-z``) at every
   station whose contour ends off the centre plane;
5. writes ``NAME_offsets.csv`` and ``NAME.toml`` atomically
   (:func:`polarguide.ship.writer.write_ship_files`: temporary files, validated with
   :func:`polarguide.load_ship` / :func:`polarguide.ship.model.read_offsets`, then ``os.replace``).

Bad input raises :class:`polarguide.errors.InputError` naming the file, the line or field and the
value.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike

from polarguide.errors import InputError
from polarguide.ship import writer
from polarguide.ship.writer import finite

__all__ = ["read_tecplot_points", "import_grid", "cut_sections", "cut_triangle_sections",
           "station_positions", "KNOWN_BLOCK_SIZES"]

KNOWN_BLOCK_SIZES: dict[int, tuple[tuple[int, int], ...]] = {
    61 * 80: ((61, 80),),
    31 * 41 + 61 * 80: ((31, 41), (61, 80)),
}
"""Point counts of header-less files with a known block layout (the KCS Tokyo 2005 grid): total
number of points -> block dimensions in file order. The index order inside each block is detected
from the data (the KCS bulb and stern blocks run 31 points fastest, 41 slow)."""

DEFAULT_STATIONS = 81
"""Default number of stations cut from the grid."""

_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eEdD][-+]?\d+)?"
_HEADER_WORDS = ("TITLE", "VARIABLES", "ZONE", "TEXT", "GEOMETRY", "DATASETAUXDATA", "VARAUXDATA",
                 "AUXDATA")
_MAX_EDGE_FRACTION = 0.25
"""A header-less block whose longest grid edge exceeds this fraction of its extent is taken to
be a wrong guess of the layout (rows wrapped at the wrong length)."""
_END_REACH = 0.05
"""The grid must reach within this fraction of Lpp of the AP and of the FP."""


# ----------------------------------------------------------------------------------------------
# reading


def _parse_zone(line: str, src: str, ln: int) -> tuple[int, int]:
    """(n_slow, n_fast) of a Tecplot ZONE header: I runs fastest, then J (K must be 1)."""
    up = line.upper()
    for pat in (r"\bF\s*=\s*\"?(\w+)", r"\bDATAPACKING\s*=\s*\"?(\w+)"):
        m = re.search(pat, up)
        if m and m.group(1) != "POINT":
            raise InputError(f"line {ln}: only POINT data packing is supported, got {m.group(1)}",
                             source=src, value=line.strip())
    dims = {}
    for key in "IJK":
        m = re.search(rf"(?<![A-Z]){key}\s*=\s*(\d+)", up)
        dims[key] = int(m.group(1)) if m else 1
    if dims["K"] != 1:
        if dims["J"] == 1:
            dims["J"], dims["K"] = dims["K"], 1
        else:
            raise InputError(f"line {ln}: a volume zone (I, J, K all > 1), not a surface",
                             source=src, value=line.strip())
    if dims["I"] < 2 or dims["J"] < 2:
        raise InputError(f"line {ln}: zone is not a surface block (I = {dims['I']}, "
                         f"J = {dims['J']}; both must be >= 2)", source=src, value=line.strip())
    return dims["J"], dims["I"]


def _edge_length(block: np.ndarray) -> float:
    """Total length of all grid edges of a block of shape (n_slow, n_fast, 3)."""
    a = np.linalg.norm(np.diff(block, axis=0), axis=-1).sum()
    b = np.linalg.norm(np.diff(block, axis=1), axis=-1).sum()
    return float(a + b)


def _best_shape(pts: np.ndarray, candidates) -> np.ndarray:
    """Reshape points into the candidate (n_slow, n_fast) with the shortest total edge length."""
    best, best_len = None, math.inf
    for ns, nf in candidates:
        if ns * nf != len(pts) or ns < 2 or nf < 2:
            continue
        g = pts.reshape(ns, nf, 3)
        length = _edge_length(g)
        if length < best_len:
            best, best_len = g, length
    return best


def _fast_parse(text: str):
    """Points of a plain file of three numbers a line, or None (then parse line by line)."""
    try:
        arr = np.array([ln.split() for ln in text.splitlines() if ln.strip()], dtype=float)
    except ValueError:
        return None
    if arr.ndim != 2 or arr.shape[1] != 3 or len(arr) == 0 or not np.isfinite(arr).all():
        return None
    return arr


def _careful_parse(text: str, src: str, zones: list) -> np.ndarray:
    """Line-by-line parse with headers and precise error messages; appends zones found."""
    pts: list[tuple[float, float, float]] = []
    in_variables = False
    for ln, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        word = re.match(r"[A-Za-z]+", line)
        if word and word.group(0).upper() in _HEADER_WORDS:
            in_variables = word.group(0).upper() == "VARIABLES"
            if word.group(0).upper() == "ZONE":
                ns, nf = _parse_zone(line, src, ln)
                zones.append((ns, nf, len(pts)))
            continue
        if in_variables and line.startswith('"'):
            continue  # VARIABLES continued on the following lines
        in_variables = False
        toks = [t for t in re.split(r"[\s,;]+", line) if t]
        if len(toks) != 3:
            raise InputError(f"line {ln}: expected three numbers 'x y z', got {len(toks)} "
                             f"value(s)", source=src, value=line)
        try:
            vals = tuple(float(t.replace("D", "E").replace("d", "e")) for t in toks)
        except ValueError:
            bad = next((t for t in toks if not re.fullmatch(_NUM, t)), line)
            raise InputError(f"line {ln}: not a number: {bad!r}", source=src, value=line) from None
        if not all(math.isfinite(v) for v in vals):
            raise InputError(f"line {ln}: non-finite value", source=src, value=line)
        pts.append(vals)
    if not pts:
        raise InputError("no grid points (expected lines of three numbers 'x y z')", source=src)
    return np.asarray(pts, dtype=float)


def read_tecplot_points(path: str | os.PathLike) -> list[np.ndarray]:
    """Read a structured surface grid of ``x y z`` triples into blocks.

    Parameters
    ----------
    path : path-like
        A text file of three numbers a line (whitespace or comma separated; Fortran ``D``
        exponents accepted), in Tecplot POINT order. Blank lines and ``#`` comments are skipped.
        Tecplot ``TITLE``, ``VARIABLES`` and ``ZONE`` headers are understood: ``ZONE I=.. J=..``
        starts a block of ``J`` rows of ``I`` points (I fastest). Without zone headers the
        block split comes from :data:`KNOWN_BLOCK_SIZES` (the KCS files: 61 x 80, or 31 x 41
        then 61 x 80) or, for a single block, from the factorisation of the point count that
        gives the smoothest grid; the index order is detected from the data.

    Returns
    -------
    list of numpy.ndarray
        One array per block, shape ``(n_outer, n_inner, 3)``, in the file's coordinates
        (``n_inner`` points run fastest in the file).

    Raises
    ------
    polarguide.errors.InputError
        Unreadable file, a malformed line (naming the line and its text), a non-finite value,
        a point count that does not match the zones or cannot be split into blocks.
    """
    src = str(path)
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8", errors="strict")
    except FileNotFoundError:
        raise InputError("grid file not found", source=src) from None
    except IsADirectoryError:
        raise InputError("is a folder, not a grid file", source=src) from None
    except UnicodeDecodeError:
        raise InputError("not a text file (not UTF-8)", source=src) from None
    except OSError as exc:
        raise InputError(f"cannot read the grid file ({exc.strerror})", source=src) from None

    zones: list[tuple[int, int, int]] = []   # (n_slow, n_fast, first point index)
    arr = _fast_parse(text)
    if arr is None:
        arr = _careful_parse(text, src, zones)
    n = len(arr)

    blocks: list[np.ndarray] = []
    if zones:
        if zones[0][2] != 0:
            raise InputError(f"{zones[0][2]} point(s) before the first ZONE header", source=src)
        for j, (ns, nf, start) in enumerate(zones):
            end = zones[j + 1][2] if j + 1 < len(zones) else n
            if end - start != ns * nf:
                raise InputError(f"zone {j + 1} declares {nf} x {ns} = {ns * nf} points but "
                                 f"holds {end - start}", source=src, value=end - start)
            blocks.append(arr[start:end].reshape(ns, nf, 3))
        return blocks
    hint = (f"a structured layout (header-less files of {', '.join(str(k) for k in sorted(KNOWN_BLOCK_SIZES))} "
            "points are read as the KCS blocks; otherwise one block); a truncated file? add "
            "Tecplot 'ZONE I=.. J=..' lines to give the layout")
    if n in KNOWN_BLOCK_SIZES:
        start = 0
        for a, b in KNOWN_BLOCK_SIZES[n]:
            blk = arr[start:start + a * b]
            blocks.append(_best_shape(blk, [(a, b), (b, a)]))
            start += a * b
    else:
        cands = [(n // f, f) for f in range(2, n // 2 + 1) if n % f == 0]
        g = _best_shape(arr, cands) if cands else None
        if g is None:
            raise InputError(f"{n} points do not form {hint}", source=src, value=n)
        blocks.append(g)
    for j, g in enumerate(blocks):
        diag = float(np.linalg.norm(g.reshape(-1, 3).max(0) - g.reshape(-1, 3).min(0)))
        edge = max(float(np.linalg.norm(np.diff(g, axis=ax), axis=-1).max()) for ax in (0, 1))
        if diag == 0 or edge > _MAX_EDGE_FRACTION * diag:
            raise InputError(f"{n} points do not form {hint}: block {j + 1} "
                             f"({g.shape[0]} x {g.shape[1]}) has grid edges of "
                             f"{edge:.3g} across an extent of {diag:.3g}", source=src, value=n)
    return blocks


# ----------------------------------------------------------------------------------------------
# geometry


def _triangles(block: np.ndarray) -> np.ndarray:
    """Two triangles per grid cell, shape (n, 3 vertices, 3 coordinates)."""
    p00, p01 = block[:-1, :-1], block[:-1, 1:]
    p10, p11 = block[1:, :-1], block[1:, 1:]
    t1 = np.stack([p00, p01, p11], axis=-2).reshape(-1, 3, 3)
    t2 = np.stack([p00, p11, p10], axis=-2).reshape(-1, 3, 3)
    return np.concatenate([t1, t2])


def _cut_triangles(tris: np.ndarray, x_cut: float) -> np.ndarray:
    """Segments (n, 2 ends, (y, z)) where the plane x = x_cut crosses the triangles."""
    d = tris[:, :, 0] - x_cut
    side = d >= 0.0
    ns = side.sum(axis=1)
    m = (ns > 0) & (ns < 3)
    if not m.any():
        return np.empty((0, 2, 2))
    t, d, side = tris[m], d[m], side[m]
    ia, ib = np.array([0, 1, 2]), np.array([1, 2, 0])
    cross = side[:, ia] != side[:, ib]                               # (n, 3 edges)
    da, db = d[:, ia], d[:, ib]
    den = np.where(cross, da - db, 1.0)
    s = np.where(cross, da / den, 0.0)[..., None]
    pa, pb = t[:, ia, 1:], t[:, ib, 1:]
    pts = pa + (pb - pa) * s                                          # (n, 3, 2)
    order = np.argsort(~cross, axis=1, kind="stable")[:, :2]           # the two crossing edges
    return np.take_along_axis(pts, order[..., None], axis=1)


def _simplify(y: np.ndarray, z: np.ndarray, tol: float) -> np.ndarray:
    """Indices kept by Douglas-Peucker simplification of the polyline (ends always kept)."""
    n = len(y)
    keep = np.zeros(n, dtype=bool)
    keep[0] = keep[-1] = True
    stack = [(0, n - 1)]
    while stack:
        a, b = stack.pop()
        if b - a < 2:
            continue
        dy, dz = y[b] - y[a], z[b] - z[a]
        ln = math.hypot(dy, dz)
        yy, zz = y[a + 1:b] - y[a], z[a + 1:b] - z[a]
        if ln > 0:
            dist = np.abs(dy * zz - dz * yy) / ln
        else:
            dist = np.hypot(yy, zz)
        j = int(np.argmax(dist))
        if dist[j] > tol:
            c = a + 1 + j
            keep[c] = True
            stack.append((a, c))
            stack.append((c, b))
    return np.nonzero(keep)[0]


def _envelope(segs: np.ndarray, tol: float, gap_tol: float):
    """Half-section contour (y, z) of the outer envelope of cut segments, keel to top.

    At every height the half-breadth is the largest of all segments spanning that height, so
    overlapping pieces (several blocks, both grid files) merge; heights no piece spans lie on the
    centre plane (y = 0), except gaps shorter than ``gap_tol``, which are bridged.
    """
    y0, z0, y1, z1 = segs[:, 0, 0], segs[:, 0, 1], segs[:, 1, 0], segs[:, 1, 1]
    swap = z1 < z0
    y0, y1 = np.where(swap, y1, y0), np.where(swap, y0, y1)
    z0, z1 = np.where(swap, z1, z0), np.where(swap, z0, z1)
    zb = np.unique(np.concatenate([z0, z1]))
    if len(zb) > 1:
        zb = zb[np.concatenate([[True], np.diff(zb) > tol])]
    if len(zb) < 2:
        return None
    keep = z1 - z0 > tol
    y0, z0, y1, z1 = y0[keep], z0[keep], y1[keep], z1[keep]
    lo, hi = zb[:-1], zb[1:]
    mid = 0.5 * (lo + hi)
    span = (z0[:, None] <= mid) & (z1[:, None] >= mid)                 # (segments, intervals)
    dz = (z1 - z0)[:, None]

    def y_at(zv):
        s = np.clip((zv[None, :] - z0[:, None]) / dz, 0.0, 1.0)
        return y0[:, None] + (y1 - y0)[:, None] * s

    ylo = np.where(span, y_at(lo), -np.inf).max(axis=0)
    yhi = np.where(span, y_at(hi), -np.inf).max(axis=0)
    covered = np.isfinite(ylo)
    if not covered.any():
        return None
    # trim uncovered intervals at the bottom and the top, bridge short gaps inside
    first, last = np.nonzero(covered)[0][[0, -1]]
    lo, hi, ylo, yhi, covered = (a[first:last + 1] for a in (lo, hi, ylo, yhi, covered))
    j = 0
    while j < len(covered):
        if covered[j]:
            j += 1
            continue
        k = j
        while not covered[k]:
            k += 1
        if hi[k - 1] - lo[j] <= gap_tol:
            ya, yb = yhi[j - 1], ylo[k]
            za, zc = lo[j], hi[k - 1]
            for m in range(j, k):
                ylo[m] = ya + (yb - ya) * (lo[m] - za) / (zc - za)
                yhi[m] = ya + (yb - ya) * (hi[m] - za) / (zc - za)
        else:
            ylo[j:k] = 0.0
            yhi[j:k] = 0.0
        j = k
    y = np.empty(2 * len(lo) + 1)
    z = np.empty_like(y)
    y[0], z[0] = 0.0, lo[0]
    y[1::2], z[1::2] = ylo, lo
    y[2::2], z[2::2] = yhi, hi
    y = np.maximum(y, 0.0)
    dup = np.concatenate([[False], (np.abs(np.diff(y)) <= tol) & (np.abs(np.diff(z)) <= tol)])
    return y[~dup], z[~dup]


def station_positions(x_min: float, x_max: float, lpp_m: float, n_stations: int) -> np.ndarray:
    """Station positions over the hull's extent, denser towards the ends. [m]

    A blend of uniform and cosine spacing over ``x_min..x_max`` (end stations just inside the
    extremes of the grid); the stations nearest the AP, midship and FP are moved onto them when
    inside the extent; rounded to 0.1 mm.
    """
    if n_stations < 5:
        raise InputError("need at least 5 stations", field="n_stations", value=n_stations)
    length = x_max - x_min
    inset = 1e-5 * length
    t = np.linspace(0.0, 1.0, n_stations)
    w = 0.35
    f = w * t + (1.0 - w) * 0.5 * (1.0 - np.cos(np.pi * t))
    xs = (x_min + inset) + (length - 2 * inset) * f
    for v in (0.0, 0.5 * lpp_m, lpp_m):          # snap the nearest station onto AP, midship, FP
        j = int(np.argmin(np.abs(xs - v)))
        if x_min + inset < v < x_max - inset and 0 < j < len(xs) - 1:
            xs[j] = v
    xs = np.round(xs, 4)
    keep = np.concatenate([[True], np.diff(xs) > 0])
    return xs[keep]


def cut_sections(blocks: Sequence[np.ndarray], stations_x: ArrayLike, deck_z_m: float,
                 tol_m: float = 1e-4, simplify_m: float = 1e-3, top_tol_m: float = 1e-3
                 ) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """Half-section contours of a surface grid (in ship axes) at the given stations.

    Parameters
    ----------
    blocks : list of numpy.ndarray
        Surface blocks in ship axes (m), each shape (n_outer, n_inner, 3).
    stations_x : array_like
        Station positions, increasing. [m]
    deck_z_m : float
        Deck height; contours ending off the centre plane are continued vertically to it. [m]
    tol_m : float
        Geometric tolerance (merging heights, duplicate points). [m]
    simplify_m : float
        Douglas-Peucker tolerance of the contour simplification. [m]
    top_tol_m : float
        A contour whose top point lies within this of the centre plane is closed there, not
        continued to the deck. [m]

    Returns
    -------
    list of (x, y, z)
        Stations (x in m, y and z arrays keel to deck) that the grid crosses; stations that cut
        no block are left out.
    """
    tris = np.concatenate([_triangles(b) for b in blocks])
    return cut_triangle_sections(tris, stations_x, deck_z_m, tol_m, simplify_m, top_tol_m)


def cut_triangle_sections(tris: np.ndarray, stations_x: ArrayLike, deck_z_m: float,
                          tol_m: float = 1e-4, simplify_m: float = 1e-3, top_tol_m: float = 1e-3,
                          *, fold_sides: bool = False
                          ) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """Half-section contours of a triangulated hull surface (in ship axes) at the stations.

    As :func:`cut_sections` (the parameters and the result), for triangles of shape
    (n, 3 vertices, 3 coordinates); ``fold_sides`` folds the cut onto y >= 0 first (a surface
    of both sides, or of the port side with negative y).
    """
    zmin, zmax = float(tris[..., 2].min()), float(tris[..., 2].max())
    gap_tol = 2.0 * max(tol_m, 1e-3 * (zmax - zmin))
    out = []
    for xs in np.asarray(stations_x, dtype=float):
        segs = _cut_triangles(tris, float(xs))
        if len(segs) == 0:
            continue
        if fold_sides:
            segs = segs.copy()
            segs[..., 0] = np.abs(segs[..., 0])
        env = _envelope(segs, tol_m, gap_tol)
        if env is None:
            continue
        y, z = env
        if simplify_m > 0 and len(y) > 2:
            idx = _simplify(y, z, simplify_m)
            y, z = y[idx], z[idx]
        if y[-1] > top_tol_m and z[-1] < deck_z_m - tol_m:
            y = np.append(y, y[-1])
            z = np.append(z, deck_z_m)
        z = np.maximum.accumulate(np.minimum(z, deck_z_m))
        if len(y) < 2:
            continue
        out.append((float(xs), y, z))
    return out


# ----------------------------------------------------------------------------------------------
# the import


def import_grid(files: Sequence[str | os.PathLike], lpp_m: float, *, name: str,
                out_dir: str | os.PathLike, x_aft: bool = False,
                deck_z_m: float | None = None, scale: float | None = None,
                x_origin: str = "midship", n_stations: int = DEFAULT_STATIONS,
                service_speed_kn: float | None = None, draft_m: float | None = None,
                kg_m: float | None = None, kxx_m: float | None = None, trim_m: float = 0.0,
                loading_name: str = "design", overwrite: bool = False,
                simplify_m: float | None = None) -> Path:
    """Turn a structured hull surface grid into ``NAME.toml`` and ``NAME_offsets.csv``.

    Parameters
    ----------
    files : sequence of path-like
        Grid files (:func:`read_tecplot_points`); all their blocks are merged.
    lpp_m : float
        Length between perpendiculars. [m] Also the scale of the grid unless ``scale`` is given
        (grids made dimensionless by Lpp, such as KCS: ``--scale 230``).
    name : str
        Ship name and file stem (letters, digits, ``.``, ``_``, ``-``).
    out_dir : path-like
        Folder to write into (created if missing).
    x_aft : bool
        The grid's x is positive aft (KCS: FP at x = -0.5, AP at +0.5 Lpp).
    deck_z_m : float, optional
        Deck height above the keel; the topsides are continued vertically from the top of the
        grid up to it. Default: the top of the grid (no continuation). [m]
    scale : float, optional
        Factor from grid units to metres; default ``lpp_m``.
    x_origin : {"midship", "ap"}
        Where the grid's x = 0 is.
    n_stations : int
        Stations cut from the grid (the nearest ones are moved onto the AP, midship and FP).
    service_speed_kn : float, optional
        Written as ``[ship] service_speed_kn``. Without it the TOML gets a commented placeholder
        and is not loadable until it is filled in (KCS design speed: 24 kn).
    draft_m, kg_m, kxx_m : float, optional
        Together: one ``[[loading]]`` (name ``loading_name``, with ``trim_m``). [m]
    overwrite : bool
        Replace existing output files; otherwise an existing ``NAME.toml`` is an error.
    simplify_m : float, optional
        Tolerance of the section contour simplification; default 1e-5 Lpp (2.3 mm for KCS). [m]

    Returns
    -------
    pathlib.Path
        The written ship TOML.

    Raises
    ------
    polarguide.errors.InputError
        Bad grid file (naming file and line), bad parameter (naming field and value), or a
        resulting ship that fails validation.
    """
    files = [Path(f) for f in (files if isinstance(files, (list, tuple)) else [files])]
    if not files:
        raise InputError("no grid files given", field="FILE")
    lpp = finite(lpp_m, "--scale/lpp_m")
    sc = lpp if scale is None else finite(scale, "scale")
    writer.check_name(name)
    if x_origin not in ("midship", "ap"):
        raise InputError("must be 'midship' or 'ap'", field="--x-origin", value=x_origin)
    writer.check_n_stations(n_stations)
    deck = finite(deck_z_m, "--deck-z", allow_none=True)
    speed = finite(service_speed_kn, "--service-speed-kn", allow_none=True)
    loading = writer.loading_options(loading_name, draft_m, kg_m, kxx_m, trim_m)

    # read and convert to ship axes
    blocks = []
    for f in files:
        for b in read_tecplot_points(f):
            g = b * sc
            xs = -g[..., 0] if x_aft else g[..., 0]
            if x_origin == "midship":
                xs = xs + 0.5 * lpp
            blocks.append(np.stack([xs, np.abs(g[..., 1]), g[..., 2]], axis=-1))
    zmin = min(float(b[..., 2].min()) for b in blocks)
    for b in blocks:
        b[..., 2] -= zmin
    ztop = max(float(b[..., 2].max()) for b in blocks)
    x_lo = min(float(b[..., 0].min()) for b in blocks)
    x_hi = max(float(b[..., 0].max()) for b in blocks)
    src = ", ".join(str(f) for f in files)
    writer.check_x_span(x_lo, x_hi, lpp, what="grid", frame="in ship axes",
                        hint="--scale, --x-aft and the x origin", source=src)
    if x_lo > _END_REACH * lpp or x_hi < (1 - _END_REACH) * lpp:
        raise InputError(f"the grid covers only x = {x_lo:.2f}..{x_hi:.2f} m in ship axes; the "
                         f"hull must reach the AP (x = 0) and the FP (x = {lpp:g} m): give all "
                         "parts of the hull (fore and aft files) and check --scale",
                         source=src, field="x", value=(round(x_lo, 3), round(x_hi, 3)))
    if ztop <= 0:
        raise InputError("the grid has no height (all z equal)", source=src, field="z",
                         value=ztop)
    if deck is None:
        deck = ztop
    elif deck < ztop - 1e-6 * sc:
        raise InputError(f"deck below the top of the grid ({ztop:.3f} m above the keel)",
                         field="--deck-z", value=deck)

    simp = 1e-5 * lpp if simplify_m is None else finite(simplify_m, "simplify_m", positive=False)
    stations = cut_sections(blocks, station_positions(x_lo, x_hi, lpp, n_stations), deck,
                            tol_m=min(1e-4, 1e-6 * lpp), simplify_m=simp,
                            top_tol_m=1e-5 * lpp)
    breadth = writer.section_breadth(stations, what="grid", source=src)

    direction = "positive aft" if x_aft else "positive forward"
    origin = "midship" if x_origin == "midship" else "the AP"
    desc = (f"Imported by polarguide ship import-grid from the structured surface grid "
            f"{', '.join(f'{f.parent.name}/{f.name}' if f.parent.name else f.name for f in files)}"
            f": scale {sc:g} m, grid x {direction} with its origin at {origin}, baseline at the "
            f"lowest grid point ({-zmin:.3f} m below the grid's z = 0); {len(stations)} stations "
            f"cut from the surface, topsides continued vertically from the top of the grid "
            f"({ztop:.3f} m above the keel) to the deck at {deck:g} m.")
    return writer.write_ship_files(out_dir, name, stations, tool="import-grid",
                                   description=desc, lpp_m=lpp, breadth_m=breadth, deck_m=deck,
                                   service_speed_kn=speed, loading=loading,
                                   overwrite=overwrite, source=src)
