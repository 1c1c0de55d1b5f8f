"""Hydrostatics of a hull on a flat sea and on a longitudinal regular wave.

Everything is computed from the section polygons by the compiled kernel in
:mod:`polarguide.ship._section_kernel`, vectorised over cases (heel x wave height x crest position x
...): immersed volume, centre of buoyancy, waterplane, KB, BM, KM, GM; the free-trim equilibrium
(sinkage and trim that carry a displacement with its LCG at a fixed heel); KN and GZ curves; the
same on a wave profile with Froude-Krylov hydrostatic pressure (no Smith effect).
The immersed-section integrals of single stations over heel x water level (the 3-DOF model's
input) and the midship-section coefficient are in :mod:`polarguide.ship.sections`.

Axes (interfaces section 1): x forward from the AP, y to port, z up from the keel; heel positive
starboard down; trim positive by the stern. KN is measured from the keel point K on the centre
plane at midship, horizontally in the heeled waterline frame, so ``GZ = KN - KG_eff sin(heel)``
with ``KG_eff = KG + free-surface correction``; the equilibrium does not depend on KG, so GZ
tables for any GM reuse one KN table.
"""

from __future__ import annotations

from dataclasses import dataclass

from typing import TYPE_CHECKING

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike

from polarguide.errors import InputError
from polarguide.ship import _section_kernel as K
from polarguide.ship.hull import Hull

if TYPE_CHECKING:
    from polarguide.ship.model import Ship

_NEWTON_MAX_ITER = 40
_VOLUME_RTOL = 1e-10


def station_weights(x: np.ndarray) -> np.ndarray:
    """Trapezoid-rule weights for integrating sectional quantities over stations at ``x``. [m]"""
    x = np.asarray(x, dtype=float)
    w = np.zeros_like(x)
    dx = np.diff(x)
    w[:-1] += dx / 2
    w[1:] += dx / 2
    return w


@dataclass(frozen=True)
class HullIntegrals:
    """Raw hull integrals of a batch of positions (arrays over cases, SI units).

    ``volume`` [m³], first moments ``mom_x`` (about the AP), ``mom_xi`` (horizontal, about K),
    ``mom_w`` (earth vertical, about K) [m⁴]; waterline integrals over the length: ``wl_len`` =
    waterplane area [m²], ``wl_x`` [m³], ``wl_xx`` [m⁴], ``wl_xi`` [m³], ``wl_xixi`` [m⁴].
    """

    volume: np.ndarray
    mom_x: np.ndarray
    mom_xx: np.ndarray
    mom_xi: np.ndarray
    mom_w: np.ndarray
    wl_len: np.ndarray
    wl_x: np.ndarray
    wl_xx: np.ndarray
    wl_xi: np.ndarray
    wl_xixi: np.ndarray
    wl_xxi: np.ndarray


def hull_integrals(hull: Hull, heel_rad: ArrayLike, level_m: ArrayLike, tan_trim: ArrayLike,
                   zeta_m: ArrayLike | None = None,
                   x_ref_m: float | None = None) -> HullIntegrals:
    """Integrate the immersed hull for many positions at once.

    Parameters
    ----------
    hull : Hull
        The hull sections.
    heel_rad : array_like
        Heel, starboard down positive. [rad]
    level_m : array_like
        Height of the calm water surface above the keel at ``x_ref_m`` (earth vertical);
        the draft when upright. [m]
    tan_trim : array_like
        Slope of the calm surface relative to the keel line, by the stern positive. [-]
    zeta_m : array_like, optional
        Surface elevation above the calm level at each station, shape (..., n_stations). [m]
    x_ref_m : float, optional
        Reference position of ``level_m``; midway between the end stations by default. [m]

    Returns
    -------
    HullIntegrals
        Arrays with the broadcast shape of the inputs.
    """
    heel, level, tt = np.broadcast_arrays(np.asarray(heel_rad, float), np.asarray(level_m, float),
                                          np.asarray(tan_trim, float))
    shape = heel.shape
    n = heel.size
    if zeta_m is None:
        zeta = np.zeros((n, hull.n_stations))
    else:
        zeta = np.broadcast_to(np.asarray(zeta_m, float), shape + (hull.n_stations,))
        zeta = np.ascontiguousarray(zeta.reshape(n, hull.n_stations))
    x_ref = hull_reference_x(hull) if x_ref_m is None else float(x_ref_m)
    out = np.empty((n, K.N_OUT))
    K.case_integrals(hull.poly_y, hull.poly_z, hull.x, station_weights(hull.x),
                     np.ascontiguousarray(heel.reshape(n)), np.ascontiguousarray(level.reshape(n)),
                     np.ascontiguousarray(tt.reshape(n)), zeta, x_ref, out)
    cols = {name: out[:, idx].reshape(shape) for name, idx in (
        ("volume", K.VOL), ("mom_x", K.MOM_X), ("mom_xx", K.MOM_XX), ("mom_xi", K.MOM_XI),
        ("mom_w", K.MOM_W), ("wl_len", K.WL_LEN), ("wl_x", K.WL_X), ("wl_xx", K.WL_XX),
        ("wl_xi", K.WL_XI), ("wl_xixi", K.WL_XIXI), ("wl_xxi", K.WL_XXI))}
    return HullIntegrals(**cols)


def hull_reference_x(hull: Hull) -> float:
    """Reference position for drafts and trims: midship, else midway between end stations. [m]"""
    if hull.x_mid_m is not None:
        return hull.x_mid_m
    return 0.5 * (hull.x[0] + hull.x[-1])


@dataclass(frozen=True)
class Equilibrium:
    """A balanced position (arrays over cases).

    Attributes
    ----------
    level_m : numpy.ndarray
        Calm-surface height above the keel at the reference x (earth vertical). [m]
    tan_trim : numpy.ndarray
        Trim slope, by the stern positive. [-]
    converged : numpy.ndarray of bool
    integrals : HullIntegrals
    """

    level_m: np.ndarray
    tan_trim: np.ndarray
    converged: np.ndarray
    integrals: HullIntegrals


def balance(hull: Hull, volume_m3: ArrayLike, lcg_m: ArrayLike, heel_rad: ArrayLike = 0.0,
            zeta_m: ArrayLike | None = None, level_guess_m: ArrayLike | None = None,
            tan_trim_guess: ArrayLike | None = None, fixed_trim: bool = False,
            x_ref_m: float | None = None) -> Equilibrium:
    """Free-trim equilibrium: sinkage and trim that carry a volume with its LCG at fixed heel.

    Newton iteration on (level, trim) with the analytic Jacobian from the waterline integrals,
    vectorised over all cases.

    Parameters
    ----------
    hull : Hull
    volume_m3 : array_like
        Displaced volume to carry. [m³]
    lcg_m : array_like
        Longitudinal centre of gravity from the AP. [m]
    heel_rad : array_like
        Fixed heel. [rad]
    zeta_m : array_like, optional
        Surface elevation at each station, shape (..., n_stations). [m]
    fixed_trim : bool
        Keep ``tan_trim_guess`` and solve for the level only (then ``lcg_m`` is ignored).

    Returns
    -------
    Equilibrium
    """
    x_ref = hull_reference_x(hull) if x_ref_m is None else float(x_ref_m)
    vol, lcg, heel = np.broadcast_arrays(np.asarray(volume_m3, float), np.asarray(lcg_m, float),
                                         np.asarray(heel_rad, float))
    shape = np.broadcast_shapes(vol.shape, () if zeta_m is None else np.shape(zeta_m)[:-1])
    vol, lcg, heel = (np.broadcast_to(a, shape).astype(float) for a in (vol, lcg, heel))
    if zeta_m is not None:
        zeta_m = np.broadcast_to(np.asarray(zeta_m, float), shape + (hull.n_stations,))
    if level_guess_m is None:
        level = np.broadcast_to(_level_guess(hull, vol), shape).astype(float)
    else:
        level = np.broadcast_to(np.asarray(level_guess_m, float), shape).astype(float)
    tt = np.zeros(shape) if tan_trim_guess is None else \
        np.broadcast_to(np.asarray(tan_trim_guess, float), shape).astype(float)
    converged = np.zeros(shape, bool)
    scale_m = np.maximum(vol * (hull.x[-1] - hull.x[0]), 1e-12)
    for _ in range(_NEWTON_MAX_ITER):
        it = hull_integrals(hull, heel, level, tt, zeta_m, x_ref)
        f1 = it.volume - vol
        f2 = it.mom_x - lcg * it.volume
        converged = (np.abs(f1) <= _VOLUME_RTOL * vol) & \
            (fixed_trim | (np.abs(f2) <= _VOLUME_RTOL * scale_m))
        if converged.all():
            break
        # d(area)/d(level) of a section is its waterline length
        a11 = it.wl_len
        a12 = x_ref * it.wl_len - it.wl_x
        a21 = it.wl_x - lcg * a11
        a22 = (x_ref * it.wl_x - it.wl_xx) - lcg * a12
        a11 = np.where(np.abs(a11) < 1e-9, 1e-9, a11)
        if fixed_trim:
            dl = -f1 / a11
            dt = np.zeros_like(dl)
        else:
            det = a11 * a22 - a12 * a21
            bad = np.abs(det) < 1e-12 * np.maximum(np.abs(a11 * a22), 1e-30)
            det = np.where(bad, 1.0, det)
            dl = np.where(bad, -f1 / a11, (-f1 * a22 + f2 * a12) / det)
            dt = np.where(bad, 0.0, (-f2 * a11 + f1 * a21) / det)
        # limit steps: a tenth of the depth in level, 0.05 in trim slope
        lim = 0.1 * hull.depth_m
        dl = np.clip(dl, -lim, lim)
        dt = np.clip(dt, -0.05, 0.05)
        level = level + np.where(converged, 0.0, dl)
        tt = tt + np.where(converged, 0.0, dt)
    it = hull_integrals(hull, heel, level, tt, zeta_m, x_ref)
    return Equilibrium(level_m=level, tan_trim=tt, converged=converged, integrals=it)


def _level_guess(hull: Hull, volume):
    """Upright even-keel draft of a volume, from a coarse volume-draft table. [m]"""
    z = np.linspace(0.0, hull.depth_m * 1.2, 49)
    v = hull_integrals(hull, 0.0, z, 0.0).volume
    return np.interp(np.asarray(volume, float), v, z)


@dataclass(frozen=True)
class Upright:
    """Upright hydrostatic particulars at a draft and trim (SI lengths, m³, m²)."""

    draft_m: float
    trim_m: float
    volume_m3: float
    lcb_m: float
    kb_m: float
    bm_m: float
    bml_m: float
    km_m: float
    waterplane_area_m2: float
    lcf_m: float
    i_t_m4: float
    i_l_m4: float


def upright_particulars(hull: Hull, draft_m: float, trim_m: float = 0.0,
                        lpp_m: float | None = None, zeta_m: ArrayLike | None = None) -> Upright:
    """Upright hydrostatics at a midship draft and trim.

    Parameters
    ----------
    hull : Hull
    draft_m : float
        Draft at the reference position (midway between the end stations). [m]
    trim_m : float
        Trim by the stern over ``lpp_m``. [m]
    lpp_m : float, optional
        Length over which the trim is measured; the station extent by default. [m]

    Returns
    -------
    Upright
        Volume, LCB (from AP), KB, BM (transverse and longitudinal), KM, waterplane area, LCF and
        the waterplane second moments about its centroid.
    """
    lpp = (hull.x[-1] - hull.x[0]) if lpp_m is None else lpp_m
    it = hull_integrals(hull, 0.0, draft_m, trim_m / lpp, zeta_m)
    return _upright_from(it, draft_m, trim_m)


def _upright_from(it: HullIntegrals, draft_m, trim_m) -> Upright:
    vol = float(it.volume)
    if vol <= 0:
        raise InputError(f"no immersed volume at draft {draft_m} m", field="draft_m",
                         value=draft_m)
    awp = float(it.wl_len)
    xi_f = float(it.wl_xi) / awp
    i_t = float(it.wl_xixi) - awp * xi_f ** 2
    lcf = float(it.wl_x) / awp
    i_l = float(it.wl_xx) - awp * lcf ** 2
    kb = float(it.mom_w) / vol
    bm = i_t / vol
    return Upright(draft_m=float(draft_m), trim_m=float(trim_m), volume_m3=vol,
                   lcb_m=float(it.mom_x) / vol, kb_m=kb, bm_m=bm, bml_m=i_l / vol, km_m=kb + bm,
                   waterplane_area_m2=awp, lcf_m=lcf, i_t_m4=i_t, i_l_m4=i_l)


def gm_from_integrals(it: HullIntegrals, kg_eff_m: ArrayLike) -> np.ndarray:
    """Initial GM of upright balanced positions (flat or wavy surface), for a symmetric hull.

    At zero heel ``dKN/dheel = KB + I_T/V``: the vertical moment of the immersed volume plus the
    waterline's second moment about the centre plane, both on the actual (possibly wavy) surface.
    """
    return (it.mom_w + it.wl_xixi) / it.volume - np.asarray(kg_eff_m, float)


def kn_from_integrals(it: HullIntegrals) -> np.ndarray:
    """KN: horizontal lever of the centre of buoyancy from K in the heeled frame. [m]"""
    return it.mom_xi / it.volume


def wave_profile(x_m: ArrayLike, wave_height_m: ArrayLike, wave_length_m: float,
                 crest_x_m: ArrayLike, heading_deg: float = 180.0) -> np.ndarray:
    """Elevation of a sinusoidal regular wave along the hull. [m]

    A heading mu stretches the wave along the hull to ``wave_length / |cos mu|``.

    Parameters
    ----------
    x_m : array_like
        Station positions from the AP. [m]
    wave_height_m : array_like
        Crest-to-trough height. [m]
    wave_length_m : float
        Wave length. [m]
    crest_x_m : array_like
        Position of a crest from the AP. [m]
    heading_deg : float
        Wave heading, 180 = head seas. [deg]
    """
    cos_mu = abs(np.cos(np.deg2rad(heading_deg)))
    if cos_mu < 1e-6:
        return np.zeros(np.broadcast_shapes(np.shape(wave_height_m), np.shape(crest_x_m))
                        + np.shape(x_m))
    lam_hull = wave_length_m / cos_mu
    h = np.asarray(wave_height_m, float)[..., None]
    xc = np.asarray(crest_x_m, float)[..., None]
    return 0.5 * h * np.cos(2 * np.pi * (np.asarray(x_m, float) - xc) / lam_hull)


@dataclass(frozen=True)
class LoadingState:
    """A loading resolved against the hull: displacement, centre of gravity, upright state."""

    name: str
    volume_m3: float
    displacement_t: float
    lcg_m: float
    kg_m: float
    free_surface_correction_m: float
    gm_m: float
    upright: Upright

    @property
    def kg_eff_m(self) -> float:
        """KG raised by the free-surface correction (virtual rise). [m]"""
        return self.kg_m + self.free_surface_correction_m


def resolve_loading(ship: Ship, loading_name: str, gm_m: float | None = None) -> LoadingState:
    """Resolve a loading of a ship: volume, LCG (= LCB at the given trim), KG and GM.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading_name : str
        Name of the loading in the ship file.
    gm_m : float, optional
        Override the GM (moving KG; the free-surface correction is kept). [m]
    """
    ld = ship.loading(loading_name)
    hull = ship.hull
    tan_trim = ld.trim_m / ship.lpp_m
    rho = ship.density_t_m3
    if ld.draft_m is not None:
        it = hull_integrals(hull, 0.0, ld.draft_m, tan_trim)
        draft = ld.draft_m
    else:
        vol = ld.displacement_t / rho
        eq = balance(hull, vol, 0.0, 0.0, tan_trim_guess=tan_trim, fixed_trim=True)
        if not bool(eq.converged):
            raise InputError("displacement cannot be carried by the hull below the deck",
                             source=str(ship.path), field=f"loading {ld.name!r}.displacement_t",
                             value=ld.displacement_t)
        it = eq.integrals
        draft = float(eq.level_m)
        if draft > ship.depth_m:
            raise InputError(f"displacement gives a draft of {draft:.2f} m above the depth",
                             source=str(ship.path), field=f"loading {ld.name!r}.displacement_t",
                             value=ld.displacement_t)
    up = _upright_from(it, draft, ld.trim_m)
    fsc = ld.free_surface_correction_m
    if gm_m is not None:
        kg = up.km_m - gm_m - fsc
    elif ld.kg_m is not None:
        kg = ld.kg_m
    else:
        kg = up.km_m - ld.gm_m - fsc
    gm = up.km_m - kg - fsc
    return LoadingState(name=ld.name, volume_m3=up.volume_m3, displacement_t=up.volume_m3 * rho,
                        lcg_m=up.lcb_m, kg_m=kg, free_surface_correction_m=fsc, gm_m=gm,
                        upright=up)


# ----------------------------------------------------------------------------------------------
# GZ curves and GZ-in-waves tables

@dataclass(frozen=True)
class StabilityCurve:
    """KN / GZ over heel for one loading on one surface (arrays over heel).

    Attributes
    ----------
    heel_rad, kn_m, gz_m : numpy.ndarray
    level_m, tan_trim : numpy.ndarray
        Balanced sinkage (surface height above K at midship) and trim at each heel.
    deck_edge_immersion_rad : float
        First heel at which a deck edge goes under water (NaN if none in the range). [rad]
    vanishing_rad : float
        Angle of vanishing stability (NaN if GZ stays positive over the range). [rad]
    """

    heel_rad: np.ndarray
    kn_m: np.ndarray
    gz_m: np.ndarray
    level_m: np.ndarray
    tan_trim: np.ndarray
    deck_edge_immersion_rad: float
    vanishing_rad: float


def _deck_edge_margin(hull: Hull, heel, level, tan_trim, zeta=None):
    """Height of the lowest immersing deck edge above the local surface (earth vertical). [m]"""
    y_de, z_de = hull.deck_edges()
    x_ref = hull_reference_x(hull)
    heel = np.asarray(heel, float)[..., None]
    w = -y_de * np.sin(heel) + z_de * np.cos(heel)       # starboard deck edge heels down
    lev = np.asarray(level, float)[..., None] + (x_ref - hull.x) * np.asarray(tan_trim, float)[
        ..., None]
    if zeta is not None:
        lev = lev + zeta
    # a station whose contour ends on the centre plane (a bulb ahead of the FP) has no deck edge
    return np.where(y_de > 1e-6, w - lev, np.inf).min(axis=-1)


def _first_crossing(x, f, direction):
    """First x where f crosses zero going down (direction=-1) or up (+1); NaN if none."""
    for i in range(1, len(f)):
        if (direction < 0 and f[i - 1] > 0 >= f[i]) or (direction > 0 and f[i - 1] < 0 <= f[i]):
            return float(x[i - 1] + (x[i] - x[i - 1]) * f[i - 1] / (f[i - 1] - f[i]))
    return float("nan")


def stability_curve(hull: Hull, volume_m3: float, lcg_m: float, kg_eff_m: float,
                    heel_rad: ArrayLike, zeta_m: ArrayLike | None = None) -> StabilityCurve:
    """Balanced KN and GZ over heel (free trim), deck-edge immersion and vanishing angles.

    Parameters
    ----------
    hull : Hull
    volume_m3 : float
        Displaced volume. [m³]
    lcg_m : float
        Longitudinal centre of gravity from the AP. [m]
    kg_eff_m : float
        KG plus free-surface correction. [m]
    heel_rad : array_like
        Heels, increasing from 0. [rad]
    zeta_m : array_like, optional
        Surface elevation at each station (a fixed wave profile). [m]
    """
    heel = np.asarray(heel_rad, float)
    eq = balance(hull, volume_m3, lcg_m, heel, zeta_m)
    if not eq.converged.all():
        bad = np.rad2deg(heel[~eq.converged])
        raise InputError(f"no equilibrium found at heels {np.round(bad, 1).tolist()} deg "
                         "(the hull may be fully submerged)", field="heel", value=bad.tolist())
    kn = kn_from_integrals(eq.integrals)
    gz = kn - kg_eff_m * np.sin(heel)
    margin = _deck_edge_margin(hull, heel, eq.level_m, eq.tan_trim, zeta_m)
    dei = _first_crossing(heel, margin, -1)
    if margin.size and margin[0] <= 0:
        dei = 0.0
    start = int(np.argmax(gz)) if gz.size else 0
    avs = _first_crossing(heel[start:], gz[start:], -1) if gz.size else float("nan")
    return StabilityCurve(heel_rad=heel, kn_m=kn, gz_m=gz, level_m=eq.level_m,
                          tan_trim=eq.tan_trim, deck_edge_immersion_rad=dei, vanishing_rad=avs)


def full_stability_curve(hull: Hull, volume_m3: float, lcg_m: float, kg_eff_m: float,
                         step_deg: float = 1.0,
                         zeta_m: ArrayLike | None = None) -> StabilityCurve:
    """GZ from 0 to 90 deg, continued to 180 deg when GZ is still positive at 90 deg."""
    heel = np.deg2rad(np.arange(0.0, 90.0 + step_deg / 2, step_deg))
    c = stability_curve(hull, volume_m3, lcg_m, kg_eff_m, heel, zeta_m)
    if np.isnan(c.vanishing_rad) and c.gz_m[-1] > 0:
        heel = np.deg2rad(np.arange(0.0, 180.0 + step_deg / 2, step_deg))
        c = stability_curve(hull, volume_m3, lcg_m, kg_eff_m, heel, zeta_m)
    return c


def gm_in_waves(hull: Hull, volume_m3: float, lcg_m: float, kg_eff_m: float,
                wave_height_m: ArrayLike, wave_length_m: float, crest_x_m: ArrayLike,
                heading_deg: float = 180.0) -> np.ndarray:
    """Upright GM on a regular wave for crest positions (balanced in sinkage and trim). [m]

    Parameters
    ----------
    wave_height_m : array_like
        Wave heights (broadcast against ``crest_x_m``). [m]
    wave_length_m : float
        Wave length. [m]
    crest_x_m : array_like
        Crest positions from the AP. [m]

    Returns
    -------
    numpy.ndarray
        GM at each (height, crest) of the broadcast shape. [m]
    """
    zeta = wave_profile(hull.x, wave_height_m, wave_length_m, crest_x_m, heading_deg)
    eq = balance(hull, volume_m3, lcg_m, 0.0, zeta)
    return gm_from_integrals(eq.integrals, kg_eff_m)


def kn_wave_table(hull: Hull, volume_m3: float, lcg_m: float, heel_deg: ArrayLike,
                  wave_height_m: ArrayLike, crest: ArrayLike, wave_length_m: float, lpp_m: float,
                  heading_deg: float = 180.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """KN over heel x wave height x crest position, balanced in sinkage and trim.

    Parameters
    ----------
    heel_deg : array_like
        Heels. [deg]
    wave_height_m : array_like
        Wave heights (0 gives the calm-water curve). [m]
    crest : array_like
        Crest positions as fractions of Lpp from the AP. [-]
    wave_length_m : float
        Wave length. [m]
    lpp_m : float
        Length between perpendiculars. [m]

    Returns
    -------
    kn : numpy.ndarray
        KN of shape (n_heel, n_height, n_crest). [m]
    converged : numpy.ndarray of bool
        Same shape.
    gm_wave_kb_bm : numpy.ndarray
        KB + BM (KM) on the wave at zero heel, shape (n_height, n_crest). [m]
    """
    heel = np.deg2rad(np.asarray(heel_deg, float))[:, None, None]
    h = np.asarray(wave_height_m, float)[None, :, None]
    xc = (np.asarray(crest, float) * lpp_m)[None, None, :]
    zeta = wave_profile(hull.x, h, wave_length_m, xc, heading_deg)
    zeta = np.broadcast_to(zeta, heel.shape[:1] + zeta.shape[1:])
    eq = balance(hull, volume_m3, lcg_m, np.broadcast_to(heel, zeta.shape[:-1]), zeta)
    kn = kn_from_integrals(eq.integrals)
    km = gm_from_integrals(balance(hull, volume_m3, lcg_m, 0.0, zeta[0]).integrals, 0.0)
    return kn, eq.converged, km


def gz_wave_table(ship: Ship, loading_name: str, heel_deg: ArrayLike, wave_height_m: ArrayLike,
                  crest: ArrayLike, wave_length_m: float | None = None,
                  heading_deg: float = 180.0, gm_m: float | None = None) -> xr.DataArray:
    """GZ over heel x wave height x crest position for one loading, as an xarray DataArray.

    The geometry is balanced once (KN, independent of KG); ``GZ = KN - KG_eff sin(heel)``, so a
    table for another GM is :func:`regz` of this one, without redoing the hydrostatics.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading_name : str
    heel_deg : array_like
        Heels. [deg]
    wave_height_m : array_like
        Wave heights, crest to trough. [m]
    crest : array_like
        Crest positions as fractions of Lpp from the AP. [-]
    wave_length_m : float, optional
        Wave length; Lpp by default. [m]
    heading_deg : float
        Wave heading (stretches the wave along the hull). [deg]
    gm_m : float, optional
        GM to use instead of the loading's. [m]

    Returns
    -------
    xarray.DataArray
        ``gz_m`` with dims (heel_deg, wave_height_m, crest); coordinate-free extras in attrs and
        the KN table as the ``kn_m`` coordinate.
    """

    st = resolve_loading(ship, loading_name, gm_m)
    lam = ship.lpp_m if wave_length_m is None else float(wave_length_m)
    heel_deg = np.asarray(heel_deg, float)
    kn, conv, km = kn_wave_table(ship.hull, st.volume_m3, st.lcg_m, heel_deg, wave_height_m,
                                 crest, lam, ship.lpp_m, heading_deg)
    if not conv.all():
        raise InputError(f"{int((~conv).sum())} positions found no equilibrium (waves too high "
                         "for the hull?)", source=ship.name, field="wave_height_m",
                         value=float(np.max(wave_height_m)))
    dims = ("heel_deg", "wave_height_m", "crest")
    coords = {
        "heel_deg": ("heel_deg", heel_deg, {"units": "degree", "long_name": "heel angle"}),
        "wave_height_m": ("wave_height_m", np.asarray(wave_height_m, float),
                          {"units": "m", "long_name": "regular wave height, crest to trough"}),
        "crest": ("crest", np.asarray(crest, float),
                  {"units": "1", "long_name": "crest position as a fraction of Lpp from the AP"}),
        "kn_m": (dims, kn, {"units": "m", "long_name": "KN, balanced in sinkage and trim"}),
        "gm_wave_m": (dims[1:], km - st.kg_eff_m, {"units": "m", "long_name": "GM on the wave"}),
    }
    gz = kn - st.kg_eff_m * np.sin(np.deg2rad(heel_deg))[:, None, None]
    return xr.DataArray(gz, dims=dims, coords=coords, name="gz_m", attrs={
        "units": "m", "long_name": "righting lever GZ on a regular wave",
        "ship": ship.name, "loading": st.name, "kg_eff_m": st.kg_eff_m, "gm_m": st.gm_m,
        "volume_m3": st.volume_m3, "lcg_m": st.lcg_m, "wave_length_m": lam,
        "heading_deg": float(heading_deg), "pressure": "Froude-Krylov hydrostatic, no Smith effect",
    })


def regz(table: xr.DataArray, gm_m: float) -> xr.DataArray:
    """The same GZ table for another GM (KG moved), from its KN coordinate. [m]"""
    kg_eff = table.attrs["kg_eff_m"] + (table.attrs["gm_m"] - gm_m)
    gz = table["kn_m"] - kg_eff * np.sin(np.deg2rad(table["heel_deg"]))
    out = table.copy(data=gz.transpose(*table.dims).values)
    out.attrs.update(kg_eff_m=kg_eff, gm_m=gm_m)
    out["gm_wave_m"] = table["gm_wave_m"] + (gm_m - table.attrs["gm_m"])
    return out
