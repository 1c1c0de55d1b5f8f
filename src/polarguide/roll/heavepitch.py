"""Linear heave and pitch in waves, and the hull's position relative to the water surface.

The cube's model (:mod:`polarguide.roll.hproll`) rolls on hydrostatic tables over the hull's
position relative to the surface. That position is set by the wave AND by the ship's own heave
and pitch, which this module computes as the linear response to each wave component, at that
component's encounter frequency:

    [-we^2 (M + A(we)) + i we B(we) + C] X = F(k, mu),   X = (z, theta)

* ``M``: mass and pitch inertia about G; ``A, B``: heave and pitch added mass and radiation
  damping of the loading's BEM coefficients (:mod:`polarguide.hydro.bem`), each component at
  its own |we| (clipped to the computed range), couplings A35, B35 left out as in the 3-DOF;
* ``C``: hydrostatic stiffness about G from the waterplane strips of the 3-DOF model
  (``C33 = rho g sum w b``, ``C35 = rho g sum w b (x - x_G)``,
  ``C55 = rho g [sum w b (x - x_G)^2 + sum w S_w - KG V]``);
* forward speed: the heave radiation force acts on the hull's velocity relative to the water
  normal to its keel, ``w = z' - U theta`` (an advancing hull pitched bow up moves down through
  the water along its own vertical): ``-A33 w' - B33 w`` adds ``-(B33 + i we A33) U`` in the heave
  row, pitch column (the forward-speed coupling of strip theory; xdyn, which applies its
  constant added-mass and damping matrices in the body frame with surge held at U, has the
  same two terms). Measured against xdyn at H 8 m in head seas near heave resonance (Te 9-10 s,
  7-9 m/s), without them the heave range is 0.72-0.77 of xdyn's, with them 0.92-0.99;
* ``F``: the Froude-Krylov force and moment of the incident wave with its pressure decaying with
  depth (the Smith effect): per station ``rho g w_s b_s kappa_s(k) sinc(k sin(mu) b_s / 2)``,
  ``kappa_s`` the mean of ``exp(-k d(y))`` over the waterline breadth (``d``: depth of the hull
  bottom under y; :meth:`polarguide.roll.threedof_model.ThreeDofModel.smith_factors`), the sinc the
  mean of the transverse phase over the breadth. Diffraction is neglected, as in xdyn's runs of
  ``../shared/peers/xdyn-demo``.

Signs and axes as :mod:`polarguide.roll.threedof_run`: x forward from the AP, ``z`` heave of G up,
``theta`` pitch bow up. The local water level above station s's keel point moves by

    r_s = zeta_s - z + (x_G - x_s) theta,

which is fitted by weighted least squares (weights ``w_s b_s``: the fit keeps the waterplane's
linear heave force and pitch moment) with four shapes along the hull:

    r_s ~ c0 + c1 (x_s - x_ref) + c2 cos(2 pi (x_s - x_ref) / Lpp) + c3 sin(2 pi (x_s - x_ref) / Lpp)

``c0`` is the mean relative immersion [m], ``c1`` the relative trim slope (by the head positive:
the water rises forward) [-], ``c2`` Grim's effective wave (crest amidships positive) [m] and
``c3`` its antisymmetric partner (crest at the forward quarter positive) [m]. The hull motion
lies in the span of the first two shapes, so it enters ``c0, c1`` exactly; a wave of length Lpp
lies in the span of the last two. Without ``c3`` (Grim's three-shape fit) the residual of such a
wave is lost, and with it, at H 8 m in head seas, 4-5 % of the mean GZ in waves and up to 20 %
of its variation (measured against the full strip sums; the band of parametric roll then sat
0.3-0.4 s too high in Te against xdyn). Every operation is linear, so each component's complex
(c0..c3) per unit wave is summed into the FFT bins of the sea
(:func:`polarguide.sea.realisation._synthesise`): four series per sea and loading.
"""

from __future__ import annotations

import functools
import hashlib
import inspect
import math
import os
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from polarguide.constants import G
from polarguide.errors import InputError
from polarguide.files import CACHE_FILE_MODE, atomic_write
from polarguide.roll.threedof_model import rest_levels
from polarguide.sea import realisation
from polarguide.sea._kernels import (
    bilinear_complex,
    heave_pitch_response,
    interp_columns,
    numpy_complex_product_is_fused,
)
from polarguide.ship.sections import sections_at

if TYPE_CHECKING:
    from polarguide.hydro.bem import RadiationCoefficients
    from polarguide.roll.threedof_model import ThreeDofModel
    from polarguide.sea.realisation import SeaRealisation
    from polarguide.sea.shortcrested import ComponentSea

#: Wave-number step of the tabulated Smith factors. [rad m-1]
SMITH_K_STEP = 0.002
#: Largest wave number of the tabulated Smith factors (beyond: the last value; such waves are
#: shorter than 6 m and carry no force on a ship). [rad m-1]
SMITH_K_MAX = 1.0
#: Components per block of the exact transfer-function evaluation (bounds memory). [-]
BLOCK = 8192
#: Step and half-range of the along-hull wave-number axis of the tabulated wave integrals
#: (12 nodes per period of the integrals' oscillation, 2 pi / Lpp, for a 262 m ship). [rad m-1]
Q_STEP, Q_MAX = 0.001, 1.0
#: Step and range of the transverse wave-number axis of the tabulated wave integrals. [rad m-1]
KY_STEP, KY_MAX = 0.01, 1.0
#: Water level of a station taken for its relative position in waves with a transverse
#: component (beam and oblique seas; no effect in head and following seas):
#: "centreline" (the elevation on the centreline), "sides" (the mean of the two waterline
#: ends, ``cos(k_y b / 2)`` times it: where the hull's sides cross the surface) or "mean" (the
#: mean over the waterline breadth, ``sinc``, as the Froude-Krylov force). [-]
#: Measured against xdyn (demo ship, full load, H 8 m, 0 kn, beam seas, Tw 9.25 s; xdyn 34.5
#: deg of 2:1 roll): centreline 38.1, mean 38.3, sides 1.3 deg; so "sides" is refuted as the
#: level of the tables and the centreline is kept (``validation/results/demo/report.md``).
TRANSVERSE_LEVEL = "centreline"
TRANSVERSE_LEVELS = ("centreline", "sides", "mean")
#: Names of the relative-position coefficients, in the order of the series' last axis.
COEFFICIENTS = ("c0_m", "c1", "c2_m", "c3_m")


@dataclass(frozen=True, eq=False)
class HeavePitch:
    """Linear heave-pitch model of one loading (SI), from its 3-DOF rest state.

    Attributes
    ----------
    x_m, weights_m, breadth_m : numpy.ndarray
        Station positions from the AP, trapezoid weights and rest waterline breadths. [m]
    x_ref_m, x_g_m, lpp_m : float
        Reference position of the fit (midship), LCG from the AP, length. [m]
    rho_kg_m3, mass_kg, i55_kg_m2 : float
        Water density, mass, dry pitch inertia about G.
    c33, c35, c55 : float
        Stiffness about G [N m-1], [N], [N m rad-1].
    smith_k : numpy.ndarray
        Wave-number nodes of ``smith_table``. [rad m-1]
    smith_table : numpy.ndarray
        Smith factor per (k node, station). [-]
    omega_bem : numpy.ndarray
        Frequencies of the BEM curves. [rad s-1]
    a33, b33, a55, b55 : numpy.ndarray
        BEM added mass and damping over ``omega_bem`` [kg, N s m-1, kg m2, N m s].
    projection : numpy.ndarray
        (4, n_stations) least-squares operator from station levels to (c0, c1, c2, c3).
    source : str
        Where the coefficients came from.
    transverse_level : str
        Station level across the breadth in the relative position (:data:`TRANSVERSE_LEVEL`).
    wave_integrals : numpy.ndarray
        complex (n_q, n_ky, 6): the Froude-Krylov force, moment and the four projections per
        unit wave, tabulated over the along-hull wave number q = s k cos(mu) (axis
        ``-Q_MAX..Q_MAX``, step ``Q_STEP``) and |k sin(mu)| (``0..KY_MAX``, step ``KY_STEP``),
        interpolated bilinearly by :func:`transfer` (its ``exact=False`` path).
    """

    x_m: np.ndarray
    weights_m: np.ndarray
    breadth_m: np.ndarray
    x_ref_m: float
    x_g_m: float
    lpp_m: float
    rho_kg_m3: float
    mass_kg: float
    i55_kg_m2: float
    c33: float
    c35: float
    c55: float
    smith_k: np.ndarray
    smith_table: np.ndarray
    omega_bem: np.ndarray
    a33: np.ndarray
    b33: np.ndarray
    a55: np.ndarray
    b55: np.ndarray
    projection: np.ndarray
    source: str
    wave_integrals: np.ndarray | None = None
    transverse_level: str = "centreline"

    def shapes(self) -> np.ndarray:
        """(n_stations, 4) the fitted shapes 1, x - x_ref, cos and sin(2 pi (x - x_ref) / Lpp)."""
        return fit_shapes(self.x_m - self.x_ref_m, self.lpp_m)

    def coefficient_columns(self, omega_e_abs: ArrayLike) -> np.ndarray:
        """(n, 4) a33, b33, a55, b55 at |we| (linear interpolation, clipped to the BEM range;
        compiled, the bits of ``np.interp``)."""
        w = np.clip(np.abs(np.atleast_1d(np.asarray(omega_e_abs, float))), self.omega_bem[0],
                    self.omega_bem[-1])
        out = np.empty((w.size, 4))
        interp_columns(w, np.asarray(self.omega_bem, float), self._bem_curves, out)
        return out

    @functools.cached_property
    def _bem_curves(self) -> np.ndarray:
        """(4, n_omega) a33, b33, a55, b55 as float64 rows (stacked once, not per call)."""
        return np.stack([self.a33, self.b33, self.a55, self.b55]).astype(float)

    def coefficients_at(self, omega_e_abs: ArrayLike) -> tuple[np.ndarray, ...]:
        """(a33, b33, a55, b55) at |we| (linear interpolation, clipped to the BEM range), each
        of the shape of ``omega_e_abs``."""
        shape = np.shape(omega_e_abs)
        return tuple(c.reshape(shape) for c in self.coefficient_columns(omega_e_abs).T)

    def smith(self, k: ArrayLike) -> np.ndarray:
        """Smith factors, shape (n, n_stations), at wave numbers ``k`` (n,). [-]"""
        u = np.clip(np.asarray(k, float) / SMITH_K_STEP, 0.0, self.smith_k.size - 1.000001)
        i = u.astype(np.int64)
        f = (u - i)[:, None]
        return self.smith_table[i] * (1.0 - f) + self.smith_table[i + 1] * f

    def natural_periods(self) -> tuple[float, float]:
        """Uncoupled heave and pitch periods with the BEM added mass (fixed point). [s]"""
        out = []
        for stiff, inertia, added in ((self.c33, self.mass_kg, self.a33),
                                      (self.c55, self.i55_kg_m2, self.a55)):
            om = math.sqrt(stiff / inertia)
            for _ in range(100):
                a = float(np.interp(np.clip(om, self.omega_bem[0], self.omega_bem[-1]),
                                    self.omega_bem, added))
                om = math.sqrt(stiff / (inertia + a))
            out.append(2 * math.pi / om)
        return out[0], out[1]


def fit_shapes(xi_m: ArrayLike, lpp_m: float) -> np.ndarray:
    """(n, 4) shapes of the relative-level fit at positions ``xi_m`` from x_ref. [m, m, -, -]"""
    xi = np.asarray(xi_m, float)
    arg = 2 * np.pi * xi / float(lpp_m)
    return np.stack([np.ones_like(xi), xi, np.cos(arg), np.sin(arg)], axis=1)


def heave_pitch_model(model3: ThreeDofModel, rc: RadiationCoefficients, lpp_m: float,
                      cache_dir: str | os.PathLike | None = None,
                      transverse_level: str | None = None) -> HeavePitch:
    """Linear heave-pitch model of a loading.

    Parameters
    ----------
    model3 : polarguide.roll.threedof_model.ThreeDofModel
        The loading's 3-DOF model (rest state, sectional table, masses).
    rc : polarguide.hydro.bem.RadiationCoefficients
        The loading's BEM coefficients.
    lpp_m : float
        Length between perpendiculars (the period of the effective-wave shape). [m]
    cache_dir : path-like, optional
        Directory where the wave integrals (:func:`_wave_integrals` on the (q, ky) grid, a few
        seconds of sums) are kept as ``wave_integrals_<sha256>.npy``, named by the sha256 of
        everything they are computed from (the stations' positions, weights, breadths, Smith
        table, fit projection, density, grid and the code's source): same name, same values.
        None: computed in memory.
    transverse_level : str, optional
        :data:`TRANSVERSE_LEVEL` by default.

    Returns
    -------
    HeavePitch
    """

    t = model3.tables
    x, w, b = t.x_m, t.weights_m, np.asarray(model3.waterline_breadth_m, float)
    rho_g = model3.rho_kg_m3 * G
    sec = sections_at(t, 0.0, rest_levels(model3))
    vol = float(np.sum(w * sec[:, 0]))
    dx = x - model3.x_g_m
    c33 = rho_g * float(np.sum(w * b))
    c35 = rho_g * float(np.sum(w * b * dx))
    c55 = rho_g * (float(np.sum(w * b * dx * dx)) + float(np.sum(w * sec[:, 2]))
                   - model3.kg_m * vol)
    ks = np.arange(0.0, SMITH_K_MAX + SMITH_K_STEP / 2, SMITH_K_STEP)
    depth = np.asarray(model3.bottom_depth_m, float)
    smith = np.mean(np.exp(-ks[:, None, None] * depth[None]), axis=2)
    if rc is None:  # the 3-DOF's assumed values (half-circle strips, assumed damping), constant
        om = np.array([0.0, 1e3])
        const = {("added_mass", "heave"): model3.a33_kg, ("damping", "heave"): model3.b33,
                 ("added_mass", "pitch"): model3.a55_kg_m2, ("damping", "pitch"): model3.b55}
        curve = lambda kind, i: np.full(2, const[(kind, i)])  # noqa: E731
    else:
        om = np.asarray(rc.omega, float)
        curve = lambda kind, i: np.array([getattr(rc, kind)(i, i, o) for o in om])  # noqa: E731
    xi = x - t.x_ref_m
    lpp = float(lpp_m)
    phi = fit_shapes(xi, lpp)
    wt = w * b
    normal = phi.T @ (wt[:, None] * phi)
    projection = np.linalg.solve(normal, phi.T * wt[None, :])
    hp = HeavePitch(x_m=x, weights_m=w, breadth_m=b, x_ref_m=float(t.x_ref_m),
                      x_g_m=float(model3.x_g_m), lpp_m=lpp, rho_kg_m3=model3.rho_kg_m3,
                      mass_kg=model3.mass_kg, i55_kg_m2=model3.i55_kg_m2, c33=c33, c35=c35,
                      c55=c55, smith_k=ks, smith_table=smith, omega_bem=om,
                      a33=curve("added_mass", "heave"), b33=curve("damping", "heave"),
                      a55=curve("added_mass", "pitch"), b55=curve("damping", "pitch"),
                      projection=projection,
                      source=(f"BEM ({rc.attrs.get('source', 'capytaine')}), Smith FK"
                              if rc is not None else "ASSUMED heave/pitch added mass and "
                              "damping (no valid BEM cache beside the ship file; "
                              "polarguide ship bem SHIP), Smith FK"),
                    transverse_level=_checked_level(transverse_level))
    q = np.arange(-Q_MAX, Q_MAX + Q_STEP / 2, Q_STEP)
    ky = np.arange(0.0, KY_MAX + KY_STEP / 2, KY_STEP)
    path = None
    if cache_dir is not None:
        path = Path(cache_dir) / f"wave_integrals_{_integrals_digest(hp, q, ky)}.npy"
        if path.exists():
            try:
                ints = np.load(path, allow_pickle=False)
                if ints.shape == (q.size, ky.size, 6) and ints.dtype == complex:
                    object.__setattr__(hp, "wave_integrals", ints)
                    return hp
            except (OSError, ValueError):
                pass
    qq, yy = np.meshgrid(q, ky, indexing="ij")
    kk = np.hypot(qq, yy).ravel()
    ints = _wave_integrals(hp, kk, qq.ravel(), yy.ravel()).reshape(q.size, ky.size, 6)
    object.__setattr__(hp, "wave_integrals", ints)
    if path is not None:
        _save_atomic(path, ints)
    return hp


def _checked_level(level) -> str:
    level = TRANSVERSE_LEVEL if level is None else str(level)
    if level not in TRANSVERSE_LEVELS:
        raise InputError(f"must be one of {', '.join(TRANSVERSE_LEVELS)}",
                         field="transverse_level", value=level)
    return level


def _transverse_factor(level: str, ky, breadth_m):
    """(n, n_stations) factor of a component's centreline elevation giving the station level
    across the breadth (:data:`TRANSVERSE_LEVEL`)."""
    arg = np.abs(ky)[:, None] * np.asarray(breadth_m)[None, :] / 2.0
    if level == "sides":
        return np.cos(arg)
    if level == "mean":
        return np.sinc(arg / np.pi)
    return None


def _integrals_digest(hp: HeavePitch, q, ky) -> str:
    """sha256 of the inputs of :func:`_wave_integrals` on the grid (q, ky) and of its code."""
    h = hashlib.sha256()
    for a in (hp.x_m, hp.weights_m, hp.breadth_m, hp.smith_k, hp.smith_table, hp.projection,
              q, ky, [hp.x_ref_m, hp.x_g_m, hp.rho_kg_m3, G, BLOCK]):
        h.update(np.ascontiguousarray(a, float).tobytes())
    for f in (_wave_integrals, _transverse_factor, HeavePitch.smith):
        h.update(inspect.getsource(f).encode())
    h.update(hp.transverse_level.encode())
    return h.hexdigest()


def _save_atomic(path: Path, arr: np.ndarray) -> None:
    """np.save to a temporary file beside ``path``, then rename (a failure only warns)."""
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        def write(tmp):
            with open(tmp, "wb") as fh:
                np.save(fh, arr, allow_pickle=False)

        atomic_write(path, write, ".tmp", CACHE_FILE_MODE)
    except OSError as exc:
        warnings.warn(f"{path}: wave integrals not cached ({exc})", stacklevel=3)


def _wave_integrals(hp: HeavePitch, k, q, ky):
    """(F3, F5, P0, P1, P2, P3) per unit wave for wave numbers k, along-hull q, transverse ky,
    by direct sums over the stations (in blocks)."""
    xi = hp.x_m - hp.x_ref_m
    dx = hp.x_m - hp.x_g_m
    wb = hp.weights_m * hp.breadth_m
    rho_g = hp.rho_kg_m3 * G
    out = np.empty((k.size, 6), complex)
    for lo in range(0, k.size, BLOCK):
        sl = slice(lo, min(k.size, lo + BLOCK))
        phase = np.exp(-1j * q[sl, None] * xi[None, :])
        # transverse mean of the phase across each waterline (np.sinc(x) = sin(pi x)/(pi x))
        trans = np.sinc(np.abs(ky[sl, None]) * hp.breadth_m[None, :] / (2 * np.pi))
        fk = rho_g * hp.smith(k[sl]) * trans * wb[None, :] * phase
        out[sl, 0] = fk.sum(axis=1)
        out[sl, 1] = fk @ dx
        level = _transverse_factor(hp.transverse_level, ky[sl], hp.breadth_m)
        out[sl, 2:] = (phase if level is None else phase * level) @ hp.projection.T
    return out


def _interp_integrals(hp: HeavePitch, q, ky):
    """Bilinear interpolation of ``hp.wave_integrals`` at (q, |ky|) (clipped to the axes)."""
    tab = hp.wave_integrals
    out = np.empty((np.size(q), tab.shape[2]), complex)
    bilinear_complex(tab, np.ascontiguousarray(q, float), np.ascontiguousarray(ky, float),
                     -Q_MAX, Q_STEP, KY_STEP, out)
    return out


def transfer(hp: HeavePitch, k: ArrayLike, mu: ArrayLike, omega_e_abs: ArrayLike,
             speed_m_s: ArrayLike, *, speed_coupling: bool = True, sign: ArrayLike = 1.0,
             exact: bool = False) -> np.ndarray:
    """Complex responses per unit complex wave amplitude at x_ref, for each component.

    Parameters
    ----------
    hp : HeavePitch
    k, mu, omega_e_abs : array_like, (n,)
        Wave number [rad m-1], direction relative to the ship (pi = head) [rad] and |encounter
        frequency| [rad s-1] of each component.
    speed_m_s : array_like
        Ship speed, per component or one. [m s-1]
    speed_coupling : bool
        Include the forward-speed terms ``-(B33 + i we A33) U`` of the heave radiation force.
    sign : array_like
        Sign of each component's signed encounter frequency (the station phase is
        ``exp(-i sign k cos(mu) (x - x_ref))``).
    exact : bool
        Sum the wave integrals over the stations instead of interpolating their table.

    Returns
    -------
    numpy.ndarray, complex, (n, 6)
        Heave z [m], pitch theta [rad], and c0 [m], c1 [-], c2 [m], c3 [m], each per metre of
        wave amplitude, with time factor ``exp(i |we| t)``.
    """
    k = np.atleast_1d(np.asarray(k, float))
    n = k.size
    mu = np.broadcast_to(np.asarray(mu, float), (n,))
    w = np.broadcast_to(np.asarray(omega_e_abs, float), (n,))
    u = np.broadcast_to(np.asarray(speed_m_s, float), (n,))
    q = np.broadcast_to(np.asarray(sign, float), (n,)) * k * np.cos(mu)
    ky = k * np.sin(mu)
    ints = _wave_integrals(hp, k, q, ky) if exact or hp.wave_integrals is None \
        else _interp_integrals(hp, q, ky)
    # h33 = -w^2 (M + A33) + i w B33 + C33, h55 alike, h53 = C35 and, with the radiation on the
    # relative normal velocity z' - U theta (and its rate), h35 = C35 - (B33 + i w A33) U;
    # z = (F3 h55 - h35 F5) / det, theta = (h33 F5 - h53 F3) / det: compiled, with the float64
    # operations of those numpy expressions (_wave_kernels.heave_pitch_response)
    out = np.empty((n, 6), complex)
    heave_pitch_response(np.ascontiguousarray(ints), np.ascontiguousarray(w, float),
                         np.ascontiguousarray(u, float), hp.coefficient_columns(w),
                         float(hp.mass_kg),
                         float(hp.i55_kg_m2), float(hp.c33), float(hp.c35), float(hp.c55),
                         float(hp.x_g_m - hp.x_ref_m), bool(speed_coupling),
                         numpy_complex_product_is_fused(), out)
    return out


def relative_series(hp: HeavePitch, sea: ComponentSea | SeaRealisation, *,
                    speed_coupling: bool = True, transverse_slope: bool = False) -> np.ndarray:
    """Series of (c0, c1, c2, c3) for every case of a component sea, and optionally the
    hull's transverse wave slope.

    Parameters
    ----------
    hp : HeavePitch
    sea : polarguide.sea.shortcrested.ComponentSea or polarguide.sea.realisation.SeaRealisation
    speed_coupling : bool
        As :func:`transfer`.
    transverse_slope : bool
        Append the series of :func:`transverse_slope_of_shapes` (the slope the roll model's
        tables are read at; the cube's model takes it).

    Returns
    -------
    numpy.ndarray, (n_case, n_t, 4) or (n_case, n_t, 5)
        c0 [m], c1 [-], c2 [m], c3 [m] (and the slope magnitude [-]) at the sea's samples,
        C-contiguous.
    """
    we, _, keep = sea._bins
    _, _, ph, k, s, mu = sea._active
    speed = sea.component_case_values(sea.speed_m_s)
    tf = transfer(hp, k, mu, np.abs(we[keep]), speed, speed_coupling=speed_coupling, sign=s)
    series = realisation._synthesise(sea, tf[:, 2:] * ph[:, None])  # (n_case, 4, n_t)
    if transverse_slope:
        shapes = realisation._synthesise(sea, slope_transfer(hp, k, mu, s) * ph[:, None])
        slope = transverse_slope_of_shapes(hp, np.moveaxis(shapes, -2, -1))
        series = np.concatenate([series, slope[:, None, :].astype(series.dtype)], axis=1)
    return np.ascontiguousarray(np.moveaxis(series, -2, -1))


def slope_transfer(hp: HeavePitch, k: ArrayLike, mu: ArrayLike, sign: ArrayLike = 1.0,
                   exact: bool = False) -> np.ndarray:
    """The incident wave's transverse slope along the hull fitted by the four shapes of the
    relative level, per unit complex wave amplitude, for each component.

    The slope across station s of ``a cos(q xi + k sin(mu) y - we t)`` is its y derivative on
    the centreline times ``sinc(k sin(mu) B / 2)``, the mean over the waterline breadth B (the
    plane that fits the surface across the hull): per unit amplitude ``-i sign k sin(mu)
    sinc(...) exp(-i sign q xi_s)``, projected on the shapes as the relative level is.

    Parameters
    ----------
    hp : HeavePitch
    k, mu : array_like, (n,)
        Wave number [rad m-1] and direction relative to the ship (pi = head) [rad].
    sign : array_like
        Sign of each component's signed encounter frequency (as :func:`transfer`).
    exact : bool
        Sum over the stations instead of interpolating the tabulated wave integrals.

    Returns
    -------
    numpy.ndarray, complex, (n, 4)
        Shape coefficients of the slope [rad-equivalent, -], time factor ``exp(i |we| t)``.
    """
    k = np.atleast_1d(np.asarray(k, float))
    n = k.size
    mu = np.broadcast_to(np.asarray(mu, float), (n,))
    sg = np.broadcast_to(np.asarray(sign, float), (n,))
    q = sg * k * np.cos(mu)
    ky = k * np.sin(mu)
    if exact or hp.wave_integrals is None or hp.transverse_level != "centreline":
        xi = hp.x_m - hp.x_ref_m
        proj = np.empty((n, 4), complex)
        for lo in range(0, n, BLOCK):
            sl = slice(lo, min(n, lo + BLOCK))
            proj[sl] = np.exp(-1j * q[sl, None] * xi[None, :]) @ hp.projection.T
    else:
        proj = _interp_integrals(hp, q, ky)[:, 2:]
    breadth = float(np.max(hp.breadth_m))
    across = -1j * sg * ky * np.sinc(ky * breadth / (2 * np.pi))
    return across[:, None] * proj


def slope_gram(hp: HeavePitch) -> np.ndarray:
    """(4, 4) Gram matrix of the level's shapes over the stations, each station weighted by its
    share of the waterplane's transverse inertia (``w b^3``). [-, m, ...]"""
    shapes = hp.shapes()
    wb3 = hp.weights_m * np.asarray(hp.breadth_m, float) ** 3
    return (shapes * (wb3 / wb3.sum())[:, None]).T @ shapes


def transverse_slope_of_shapes(hp: HeavePitch, coefficients: np.ndarray) -> np.ndarray:
    """Magnitude of the hull's transverse slope from its shape coefficients: the root mean
    square of the stations' slopes, weighted by :func:`slope_gram`. [-]

    Parameters
    ----------
    hp : HeavePitch
    coefficients : numpy.ndarray, (..., 4)
        Real shape coefficients of the slope (from :func:`slope_transfer`).

    Returns
    -------
    numpy.ndarray, (...)
    """
    e = np.asarray(coefficients, float)
    gram = slope_gram(hp)
    return np.sqrt(np.maximum(np.einsum("...j,jk,...k->...", e, gram, e), 0.0))


def regular_transverse_slope(hp: HeavePitch, height_m: float, length_m: float,
                             speed_m_s: float, heading_rad: float, time_s: ArrayLike, *,
                             crest_x0_m: float | None = None) -> np.ndarray:
    """Series of the hull's transverse slope magnitude in a regular wave, as
    :func:`relative_series` appends it (the wave of :func:`regular_relative_series`). [-]"""
    k = 2 * np.pi / float(length_m)
    omega = math.sqrt(G * k)
    we = omega - k * float(speed_m_s) * math.cos(heading_rad)
    s = 1.0 if we >= 0 else -1.0
    x0 = hp.x_ref_m if crest_x0_m is None else float(crest_x0_m)
    tf = slope_transfer(hp, [k], [heading_rad], s, exact=True)[0]
    q = k * math.cos(heading_rad)
    ph = 0.5 * float(height_m) * np.exp(1j * s * q * (x0 - hp.x_ref_m))
    t = np.asarray(time_s, float)
    e = np.real(tf[None, :] * ph * np.exp(1j * abs(we) * t)[:, None])
    return transverse_slope_of_shapes(hp, e)


def regular_relative_series(hp: HeavePitch, height_m: float, length_m: float, speed_m_s: float,
                            heading_rad: float, time_s: ArrayLike, *, speed_coupling: bool = True,
                            crest_x0_m: float | None = None) -> np.ndarray:
    """(z, theta, c0, c1, c2, c3) series in a regular wave (steady linear response).

    The elevation is ``a cos(k cos(mu) (x - x0) - we t)`` with ``x0`` the crest position at
    t = 0 (default: x_ref), we signed; returns an array (n_t, 6) [m, rad, m, -, m, m].
    """
    k = 2 * np.pi / float(length_m)
    omega = math.sqrt(G * k)
    we = omega - k * float(speed_m_s) * math.cos(heading_rad)
    s = 1.0 if we >= 0 else -1.0
    x0 = hp.x_ref_m if crest_x0_m is None else float(crest_x0_m)
    tf = transfer(hp, [k], [heading_rad], [abs(we)], speed_m_s, speed_coupling=speed_coupling,
                  sign=s, exact=True)[0]
    # a cos(q (xi - xi0) - we t) = Re(a e^{i s q xi0} e^{-i s q xi} e^{i |we| t})
    q = k * math.cos(heading_rad)
    ph = 0.5 * float(height_m) * np.exp(1j * s * q * (x0 - hp.x_ref_m))
    t = np.asarray(time_s, float)
    return np.real(tf[None, :] * ph * np.exp(1j * abs(we) * t)[:, None])
