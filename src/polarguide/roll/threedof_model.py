"""Set-up of the 3-DOF heave-pitch-roll model of one loading: rest state, masses, stiffnesses,
damping and the default capsize angle.

:func:`build_model` gives a :class:`ThreeDofModel`, the input of the time-domain runs of
:mod:`polarguide.roll.threedof_run` (whose docstring holds the equations of motion, signs and
axes). The buoyancy and Froude-Krylov forces come from the hull's sectional table
(:func:`polarguide.ship.sections.section_tables`), shared by every loading of the hull.

Rest state: the balanced draft ``T0`` and trim of :func:`~polarguide.ship.hydrostatics.resolve_loading`
(``LCG = LCB``). The model mass and LCG are then taken as ``rho`` times the volume and the LCB
integrated from the *interpolated* tables at that position (they differ from the exact
hydrostatics by the interpolation error: 0 when the rest levels lie on table nodes, ~5e-5 of
the volume otherwise with the default 0.5 m level step), so that z = th = phi = 0 is an exact equilibrium
of the discrete model and a calm-water run does not drift.

Added masses and radiation damping
----------------------------------
By default (``build_model(radiation="auto")``) they come from the loading's BEM coefficients
cached beside the ship file (:mod:`polarguide.hydro.bem`, capytaine, zero speed), constant
during a run: A44 at the natural roll frequency (solved with A44(omega)); A33, B33 and A55, B55
at the uncoupled heave and pitch natural frequencies, or at the encounter frequency of a regular
wave (:func:`polarguide.roll.threedof.simulate_3dof`), where linear heave and pitch respond. The
heave and pitch damping is then the radiation damping alone (no viscous part); the roll
radiation damping replaces Ikeda's wave component. The couplings A35, B35 are computed but not
used (the mass matrix stays diagonal, as in the xdyn comparison). Without a valid cache the
assumed values below are kept (and ``damping_source`` says which were used):

* ``A33 = C_A33 sum_s w_s rho pi b_s^2 / 8``, ``b_s`` the sectional waterline breadth at rest:
  the 2-D high-frequency added mass of a half-immersed circle of radius R = b/2 heaving at the
  free surface, ``rho pi R^2 / 2`` per unit length (half that of the deeply submerged circle;
  the half circle is the Lewis-form (Lewis 1929) section with coefficient 1, as tabulated in
  seakeeping texts such as Journée & Massie, Offshore Hydromechanics).
  ``C_A33 = ADDED_MASS_COEFFICIENT`` = 1: no Lewis correction for the actual section shape, no
  frequency dependence and no 3-D end correction (which would lower it).
* ``A55 = C_A33 sum_s w_s rho pi b_s^2 / 8 (x_s - x_G)^2`` (strip theory, same sections).
* ``A44``: given by the caller or :func:`polarguide.hydro.damping.added_roll_inertia` with
  ``ADDED_ROLL_INERTIA_FRACTION * I44`` — an engineering assumption (10-25 % of the dry inertia
  is usually quoted for monohulls), not a computed value; the same as the 1.5-DOF model.

Damping
-------
Heave and pitch: linear, ``b = 2 zeta sqrt(C M)`` with the named ratios below (order of magnitude
of the radiation damping of a ship near its heave/pitch resonance; strip theory would give them
properly). Roll: the caller's ``roll_zeta`` or ``b1, b2, b3``, else
:func:`polarguide.hydro.damping.ship_roll_damping` (ship file ``[damping]``, else simplified Ikeda),
the same source as the 1.5-DOF model.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from polarguide.constants import G
from polarguide.errors import InputError, StabilityWarning
from polarguide.hydro import damping as D
from polarguide.hydro.damping import added_roll_inertia
from polarguide.ship.hydrostatics import full_stability_curve, resolve_loading
from polarguide.ship.sections import (
    HEEL_MAX_DEG,
    SectionTables,
    midship_coefficient,
    section_tables,
    sectional_table,
    sections_at,
)

if TYPE_CHECKING:
    from polarguide.hydro.bem import RadiationCoefficients
    from polarguide.ship.model import Ship

#: Multiplier on the half-circle sectional heave added mass rho pi b^2 / 8. [-]
ADDED_MASS_COEFFICIENT = 1.0
#: Added roll inertia as a fraction of the dry roll inertia m kxx^2 when not given. [-]
ADDED_ROLL_INERTIA_FRACTION = 0.20
#: Pitch radius of gyration over Lpp when the loading has no ``kyy_m``. [-]
PITCH_GYRADIUS_FRACTION_LPP = 0.25
#: Linear heave damping over critical. [-]
HEAVE_DAMPING_RATIO = 0.20
#: Linear pitch damping over critical. [-]
PITCH_DAMPING_RATIO = 0.20
#: Linear roll damping over critical at GM <= 0 (where Ikeda's method has no natural
#: frequency) when neither the caller nor the ship file gives a ratio. [-]
DEFAULT_ROLL_DAMPING_RATIO = 0.03
#: Capsize angle when the loading has no angle of vanishing stability below it. [rad]
CAPSIZE_ANGLE_MAX_RAD = math.pi / 2
#: A vanishing angle below this means the GZ curve has no positive part. [rad]
_MIN_VANISHING_RAD = math.radians(1.0)


@dataclass(frozen=True, eq=False)
class ThreeDofModel:
    """Masses, stiffnesses, damping and rest state of one loading for the 3-DOF kernels (SI).

    Attributes
    ----------
    tables : SectionTables
        The hull's sectional table (shared by every loading of the hull).
    loading : str
    rho_kg_m3 : float
        Water density. [kg m-3]
    mass_kg : float
        Model mass, rho times the interpolated rest volume. [kg]
    volume_m3 : float
        Exact rest volume from the hydrostatics. [m3]
    table_volume_error : float
        (interpolated - exact) / exact rest volume. [-]
    x_g_m, kg_m, free_surface_correction_m : float
        LCG from the AP (= interpolated LCB), KG and FSC. [m]
    level0_m, tan_trim0 : float
        Rest draft at ``tables.x_ref_m`` [m] and rest trim slope, by the stern positive [-].
    gm_m : float
        Calm-water GM of the loading (KM - KG - FSC, exact hydrostatics). [m]
    gml_m : float
        Longitudinal GM, KB + BML - KG. [m]
    waterplane_area_m2, lcf_m : float
        Rest waterplane area [m2] and LCF from the AP [m].
    i44_kg_m2, a44_kg_m2, i55_kg_m2, a55_kg_m2 : float
        Dry and added inertias in roll and pitch. [kg m2]
    a33_kg : float
        Heave added mass. [kg]
    c33_n_m, c44_nm_rad, c55_nm_rad : float
        Hydrostatic stiffnesses rho g Awp [N m-1], rho g V GM and rho g V GML [N m rad-1].
    c35_n : float
        Heave-pitch coupling rho g Awp (x_F - x_G) about G. [N]
    b33, b55 : float
        Linear heave [N s m-1] and pitch [N m s] damping.
    b1, b2, b3 : float
        Roll damping b1 p + b2 p|p| + b3 p^3: [N m s], [N m s2], [N m s3].
    damping_source : str
        Where the roll damping came from.
    capsize_angle_rad : float
        Default capsize angle: the calm-water angle of vanishing stability, at most 90 deg. [rad]
    waterline_breadth_m, bottom_depth_m : numpy.ndarray or None
        Rest waterline breadth per station and the hull bottom's depth across it (Smith factors).
    speed_m_s : float
        Ship speed the model was built for: Ikeda's forward-speed terms and, by default, the
        forward-speed term ``b33 U th`` of the heave damping in :func:`~polarguide.roll.threedof_run.run_3dof`. [m s-1]
    """

    tables: SectionTables
    loading: str
    rho_kg_m3: float
    mass_kg: float
    volume_m3: float
    table_volume_error: float
    x_g_m: float
    kg_m: float
    free_surface_correction_m: float
    level0_m: float
    tan_trim0: float
    gm_m: float
    gml_m: float
    waterplane_area_m2: float
    lcf_m: float
    i44_kg_m2: float
    a44_kg_m2: float
    i55_kg_m2: float
    a55_kg_m2: float
    a33_kg: float
    c33_n_m: float
    c44_nm_rad: float
    c55_nm_rad: float
    c35_n: float
    b33: float
    b55: float
    b1: float
    b2: float
    b3: float
    damping_source: str
    capsize_angle_rad: float
    waterline_breadth_m: np.ndarray | None = None
    bottom_depth_m: np.ndarray | None = None
    speed_m_s: float = 0.0

    def smith_factors(self, wave_number_rad_m: float) -> np.ndarray:
        """Smith factor of every station, kappa_s = mean over the rest waterline breadth of
        exp(-k d(y)), d(y) the depth of the hull bottom under the point y. [-]

        The linear Froude-Krylov heave force of a section in a wave ``a cos(...)`` is
        ``rho g a kappa_s b_s`` (the pressure ``rho g a e^(k z)`` on the hull, projected on the
        waterplane); a wall-sided box section has ``kappa = exp(-k T)``.
        """
        if self.bottom_depth_m is None:
            raise InputError("the model has no bottom profiles", field="smith")
        return np.mean(np.exp(-abs(float(wave_number_rad_m)) * self.bottom_depth_m), axis=1)

    def smith_coefficients(self, wave_number_rad_m: float) -> np.ndarray:
        """``c_s = w_s (1 - kappa_s) b_s`` of the Smith correction of the heave force and pitch
        moment (see :func:`~polarguide.roll.threedof_run.run_3dof`). [m]"""
        return (self.tables.weights_m * (1.0 - self.smith_factors(wave_number_rad_m))
                * self.waterline_breadth_m)

    @property
    def heave_period_s(self) -> float:
        """Uncoupled heave period 2 pi sqrt((m + A33) / C33). [s]"""
        return 2 * math.pi * math.sqrt((self.mass_kg + self.a33_kg) / self.c33_n_m)

    @property
    def pitch_period_s(self) -> float:
        """Uncoupled pitch period 2 pi sqrt((I55 + A55) / C55), C55 = rho g V GML. [s]"""
        return 2 * math.pi * math.sqrt((self.i55_kg_m2 + self.a55_kg_m2) / self.c55_nm_rad)

    @property
    def roll_period_s(self) -> float:
        """Natural roll period 2 pi sqrt((I44 + A44) / (rho g V GM)); inf for GM <= 0. [s]"""
        if self.c44_nm_rad <= 0:
            return math.inf
        return 2 * math.pi * math.sqrt((self.i44_kg_m2 + self.a44_kg_m2) / self.c44_nm_rad)

    @property
    def roll_omega_rad_s(self) -> float:
        """Natural roll frequency. [rad s-1]"""
        return 2 * math.pi / self.roll_period_s

    def coupled_heave_pitch_periods(self) -> tuple[float, float]:
        """Natural periods of the coupled heave-pitch system about G (heave-like first). [s]

        Stiffness about G: ``[[C33, C35], [C35, C55 + C35^2 / C33]]`` (the pitch stiffness
        about G exceeds rho g V GML by rho g Awp (x_F - x_G)^2); masses diagonal.
        """
        c = np.array([[self.c33_n_m, self.c35_n],
                      [self.c35_n, self.c55_nm_rad + self.c35_n ** 2 / self.c33_n_m]])
        m = np.diag([self.mass_kg + self.a33_kg, self.i55_kg_m2 + self.a55_kg_m2])
        msq = np.diag(1 / np.sqrt(np.diag(m)))
        lam, vec = np.linalg.eigh(msq @ c @ msq)
        periods = 2 * np.pi / np.sqrt(lam)
        heave_like = np.argmax(np.abs(vec[0]))
        return float(periods[heave_like]), float(periods[1 - heave_like])


def rest_levels(model: ThreeDofModel) -> np.ndarray:
    """Rest water level above the keel point of every station, h0_s. [m]"""
    t = model.tables
    return model.level0_m + (t.x_ref_m - t.x_m) * model.tan_trim0


def build_model(ship: Ship, loading_name: str, gm_m: float | None = None, *,
                a44_kg_m2: float | None = None, roll_zeta: float | None = None,
                b1: float | None = None, b2: float | None = None, b3: float | None = None,
                heave_zeta: float | None = None, pitch_zeta: float | None = None,
                speed_m_s: float = 0.0, capsize_angle_rad: float | None = None,
                tables: SectionTables | None = None,
                radiation: str | RadiationCoefficients | None = "auto",
                radiation_omega_rad_s: float | None = None) -> ThreeDofModel:
    """Set up the 3-DOF model of one loading: rest state, masses, stiffnesses, damping.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading_name : str
        Loading of the ship file.
    gm_m : float, optional
        GM to use instead of the loading's (KG moved, free-surface correction kept). [m]
    a44_kg_m2 : float, optional
        Added roll inertia; by default the BEM value at the natural roll frequency (see
        ``radiation``), else :func:`polarguide.hydro.damping.added_roll_inertia` (0.20 m kxx^2). [kg m2]
    roll_zeta : float, optional
        Linear roll damping over critical at the calm-water natural frequency. [-]
    b1, b2, b3 : float, optional
        Roll damping coefficients [N m s], [N m s2], [N m s3] (instead of ``roll_zeta``).
        Without either: :func:`polarguide.hydro.damping.ship_roll_damping` (the ship file's
        ``[damping]``, else the simplified Ikeda method at ``speed_m_s``), as the 1.5-DOF model;
        at GM <= 0 ``DEFAULT_ROLL_DAMPING_RATIO`` (or the file's zeta) applied to |GM|.
    heave_zeta, pitch_zeta : float, optional
        Linear heave and pitch damping over critical [-]; by default the BEM radiation damping
        (see ``radiation``), else ``HEAVE_DAMPING_RATIO`` / ``PITCH_DAMPING_RATIO``.
    speed_m_s : float
        Ship speed: the forward-speed terms of the Ikeda damping, and kept as the model's
        ``speed_m_s``, the default speed of the heave-damping term ``b33 U th`` of
        :func:`~polarguide.roll.threedof_run.run_3dof`. [m s-1]
    capsize_angle_rad : float, optional
        Default capsize angle of runs with this model; min(angle of vanishing stability, 90 deg)
        of the calm-water GZ curve by default. [rad]
    tables : SectionTables, optional
        The hull's table; :func:`polarguide.ship.sections.section_tables` (cached) by default.
    radiation : {"auto", None} or polarguide.hydro.bem.RadiationCoefficients
        Radiation coefficients of the loading: ``"auto"`` reads the cache beside the ship file
        (:func:`polarguide.hydro.bem.cached_coefficients`; never runs the BEM), None keeps the
        assumed values (half-circle strips, 20 % added roll inertia, assumed heave/pitch damping),
        as do "auto" without a valid cache. With coefficients: A44 and the roll radiation
        damping at the natural roll frequency (the latter replaces Ikeda's wave part unless the
        ship file or the caller gives the roll damping); A33, B33 and A55, B55 at
        ``radiation_omega_rad_s`` or, by default, at the uncoupled heave and pitch natural
        frequencies (solved with the frequency-dependent added mass).
    radiation_omega_rad_s : float, optional
        Frequency of the heave and pitch coefficients, e.g. the encounter frequency of a regular
        wave (where linear heave and pitch respond). [rad s-1]

    Returns
    -------
    ThreeDofModel
    """
    hull = ship.hull
    tables = section_tables(hull) if tables is None else tables
    if tables.hull is not hull:
        raise InputError("tables belong to another hull", field="tables")
    st = resolve_loading(ship, loading_name, gm_m)
    ld = ship.loading(loading_name)
    up = st.upright
    rho = ship.density_t_m3 * 1000.0
    level0 = float(up.draft_m)
    tan_trim0 = float(up.trim_m) / ship.lpp_m
    x = tables.x_m
    w = tables.weights_m
    h0 = level0 + (tables.x_ref_m - x) * tan_trim0
    sec = sections_at(tables, 0.0, h0)
    vol_tab = float(np.sum(w * sec[:, 0]))
    if vol_tab <= 0:
        raise InputError("no immersed volume at the rest draft", field="draft_m", value=level0)
    x_g = float(np.sum(w * sec[:, 0] * x) / vol_tab)
    mass = rho * vol_tab
    # waterline breadth of every station at its rest level (exact, diagonal of the table call)
    breadth = sectional_table(hull, [0.0], h0)[np.arange(hull.n_stations), 0,
                                               np.arange(hull.n_stations), 3]
    a33_x = ADDED_MASS_COEFFICIENT * rho * math.pi * breadth ** 2 / 8.0
    a33 = float(np.sum(w * a33_x))
    a55 = float(np.sum(w * a33_x * (x - x_g) ** 2))
    i44 = mass * ld.kxx_m ** 2
    kyy = ld.kyy_m if ld.kyy_m is not None else PITCH_GYRADIUS_FRACTION_LPP * ship.lpp_m
    i55 = mass * kyy ** 2
    rc = resolve_radiation(ship, st.name, radiation)
    awp = float(up.waterplane_area_m2)
    gml = up.kb_m + up.bml_m - st.kg_m
    c33 = rho * G * awp
    c55 = rho * G * st.volume_m3 * gml
    c44 = rho * G * st.volume_m3 * st.gm_m
    rad_b33 = rad_b55 = rad_b44 = None
    added_source = "half-circle strips, 20 % added roll inertia, assumed heave/pitch damping"
    if rc is not None:
        from polarguide.hydro.bem import (
            roll_radiation,  # imported on use: capytaine is optional
        )

        if c55 <= 0:
            raise InputError("longitudinal GM is not positive", field="kg_m", value=st.kg_m)
        if radiation_omega_rad_s is None:
            om3 = rc.natural_frequency("heave", mass, c33)
            om5 = rc.natural_frequency("pitch", i55, c55)
        else:
            om3 = om5 = float(np.clip(abs(float(radiation_omega_rad_s)), rc.omega[0],
                                      rc.omega[-1]))
        a33 = rc.added_mass("heave", "heave", om3)
        a55 = rc.added_mass("pitch", "pitch", om5)
        rad_b33 = max(rc.damping("heave", "heave", om3), 0.0)
        rad_b55 = max(rc.damping("pitch", "pitch", om5), 0.0)
        rr = roll_radiation(rc, i44, c44, st.kg_m)
        rad_b44 = rr.b44_nms
        if a44_kg_m2 is None:
            a44_kg_m2 = rr.a44_kg_m2
        added_source = (f"{rr.source.split(' at omega')[0]}: A44, B44 at {rr.omega_rad_s:.3f}, "
                        f"A33, B33 at {om3:.3f}, A55, B55 at {om5:.3f} rad/s")
    if a44_kg_m2 is None:

        a44 = float(added_roll_inertia(mass, ld.kxx_m, fraction=ADDED_ROLL_INERTIA_FRACTION))
    else:
        a44 = float(a44_kg_m2)
        if not (math.isfinite(a44) and a44 >= 0):
            raise InputError("must be finite and >= 0", field="a44_kg_m2", value=a44_kg_m2)
    c35 = rho * G * awp * (up.lcf_m - x_g)
    if c55 <= 0:
        raise InputError("longitudinal GM is not positive", field="kg_m", value=st.kg_m)
    m33 = mass + a33
    m55 = i55 + a55
    m44 = i44 + a44
    for name, zeta in (("heave_zeta", heave_zeta), ("pitch_zeta", pitch_zeta)):
        if zeta is not None and not (math.isfinite(zeta) and zeta >= 0):
            raise InputError("must be finite and >= 0", field=name, value=zeta)
    if heave_zeta is None and rad_b33 is not None:
        b33 = rad_b33
    else:
        b33 = 2.0 * (HEAVE_DAMPING_RATIO if heave_zeta is None else heave_zeta) \
            * math.sqrt(c33 * m33)
    if pitch_zeta is None and rad_b55 is not None:
        b55 = rad_b55
    else:
        b55 = 2.0 * (PITCH_DAMPING_RATIO if pitch_zeta is None else pitch_zeta) \
            * math.sqrt(c55 * m55)
    rb1, rb2, rb3, damping_source = _roll_damping(ship, st, roll_zeta, b1, b2, b3, c44, m44,
                                                  mass, ld.kxx_m, speed_m_s, a44, rad_b44)
    damping_source = f"{damping_source}; radiation: {added_source}"
    if capsize_angle_rad is None:
        capsize_angle_rad = _default_capsize_angle(hull, st)
    elif not (0 < capsize_angle_rad <= math.radians(HEEL_MAX_DEG)):
        raise InputError("must be in (0, pi]", field="capsize_angle_rad",
                         value=capsize_angle_rad)
    wl_b, depth = _bottom_profiles(hull, h0)
    return ThreeDofModel(
        waterline_breadth_m=wl_b, bottom_depth_m=depth,
        tables=tables, loading=st.name, rho_kg_m3=rho, mass_kg=mass, volume_m3=st.volume_m3,
        table_volume_error=vol_tab / st.volume_m3 - 1.0, x_g_m=x_g, kg_m=st.kg_m,
        free_surface_correction_m=st.free_surface_correction_m, level0_m=level0,
        tan_trim0=tan_trim0, gm_m=st.gm_m, gml_m=gml, waterplane_area_m2=awp, lcf_m=up.lcf_m,
        i44_kg_m2=i44, a44_kg_m2=a44, i55_kg_m2=i55, a55_kg_m2=a55, a33_kg=a33, c33_n_m=c33,
        c44_nm_rad=c44, c55_nm_rad=c55, c35_n=c35, b33=b33, b55=b55, b1=rb1, b2=rb2, b3=rb3,
        damping_source=damping_source, capsize_angle_rad=float(capsize_angle_rad),
        speed_m_s=float(speed_m_s))


#: Points across the waterline half-breadth of the Smith factors.
_N_SMITH_Y = 32


def _bottom_profiles(hull, levels):
    """Rest waterline breadth [m] and the depth of the hull bottom below the waterline at
    ``_N_SMITH_Y`` points across the half-breadth (midpoints) of every station [m]."""
    n = hull.n_stations
    breadth = np.zeros(n)
    depth = np.zeros((n, _N_SMITH_Y))
    for s in range(n):
        y = np.asarray(hull.half_y[s], float)
        z = np.asarray(hull.half_z[s], float)
        if y[0] > 0.0:
            y = np.concatenate([[0.0], y])
            z = np.concatenate([[z[0]], z])
        lev = float(levels[s])
        if z[0] >= lev:
            continue
        k = np.flatnonzero(z >= lev)
        if k.size:
            j = int(k[0])
            t = (lev - z[j - 1]) / (z[j] - z[j - 1])
            y = np.concatenate([y[:j], [y[j - 1] + t * (y[j] - y[j - 1])]])
            z = np.concatenate([z[:j], [lev]])
        half = float(y[-1])
        if half <= 0.0:
            continue
        breadth[s] = 2.0 * half
        # the bottom under a point y: the contour where its half-breadth first reaches y
        yr = np.maximum.accumulate(y)
        yq = (np.arange(_N_SMITH_Y) + 0.5) / _N_SMITH_Y * half
        j = np.clip(np.searchsorted(yr, yq, side="left"), 1, yr.size - 1)
        span = np.maximum(yr[j] - yr[j - 1], 1e-12)
        t = np.clip((yq - yr[j - 1]) / span, 0.0, 1.0)
        zb = z[j - 1] + t * (z[j] - z[j - 1])
        zb = np.where(yq <= yr[0], z[0], zb)
        depth[s] = lev - zb
    breadth.setflags(write=False)
    depth.setflags(write=False)
    return breadth, depth


def resolve_radiation(ship: Ship, loading_name: str,
                      radiation: str | RadiationCoefficients | None) -> RadiationCoefficients | None:
    """The loading's radiation coefficients per ``build_model(radiation=...)``, or None.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading_name : str
    radiation : {"auto", None} or polarguide.hydro.bem.RadiationCoefficients
        ``"auto"``: the BEM cache beside the ship file (None without a valid one; the BEM is
        never run); None: none; coefficients: returned as given.

    Returns
    -------
    polarguide.hydro.bem.RadiationCoefficients or None
    """
    if radiation is None:
        return None
    if isinstance(radiation, str):
        if radiation != "auto":
            raise InputError("must be 'auto', None or RadiationCoefficients", field="radiation",
                             value=radiation)
        from polarguide.hydro.bem import (
            cached_coefficients,  # imported on use: capytaine is optional
        )

        return cached_coefficients(ship, loading_name)
    return radiation


def _roll_damping(ship, st, roll_zeta, b1, b2, b3, c44, m44, mass, kxx, speed_m_s,
                  a44=None, wave_b44=None):
    """(b1, b2, b3, source) of the roll damping; see :func:`build_model`."""
    given_b = any(v is not None for v in (b1, b2, b3))
    if roll_zeta is not None and given_b:
        raise InputError("give roll_zeta or b1/b2/b3, not both", field="roll_zeta",
                         value=roll_zeta)
    if given_b:
        out = tuple(0.0 if v is None else float(v) for v in (b1, b2, b3))
        for name, v in zip(("b1", "b2", "b3"), out):
            if not (math.isfinite(v) and v >= 0):
                raise InputError("must be finite and >= 0", field=name, value=v)
        return out + ("caller b1/b2/b3",)
    if roll_zeta is not None:
        zeta = float(roll_zeta)
        if not (math.isfinite(zeta) and zeta >= 0):
            raise InputError("must be finite and >= 0", field="roll_zeta", value=roll_zeta)
        source = "caller zeta"
    elif c44 > 0:

        up = st.upright
        d = D.ship_roll_damping(
            ship, mass_kg=mass, kxx_m=kxx, draft_m=up.draft_m,
            cb=st.volume_m3 / (ship.lpp_m * ship.breadth_m * up.draft_m),
            cm=midship_coefficient(ship.hull, ship.lpp_m, ship.breadth_m, up.draft_m),
            gm_m=st.gm_m, kg_m=st.kg_m, speed_m_s=speed_m_s, a44_kgm2=a44,
            wave_b44_nms=wave_b44)
        if d.source == "ship file zeta":
            # the ship file's zeta at this model's natural frequency and inertia
            return 2.0 * float(ship.damping.zeta) * math.sqrt(c44 * m44), 0.0, 0.0, d.source
        return d.b1_nms, d.b2_nms2, d.b3_nms3, d.source
    else:
        zeta = DEFAULT_ROLL_DAMPING_RATIO
        if ship.damping is not None and ship.damping.zeta is not None:
            zeta = float(ship.damping.zeta)
        source = f"zeta {zeta:g} on |GM| (GM <= 0)"
    if c44 <= 0 and zeta > 0:
        warnings.warn("GM <= 0: the roll damping ratio is applied to |GM|", StabilityWarning,
                      stacklevel=3)
    return 2.0 * zeta * math.sqrt(abs(c44) * m44), 0.0, 0.0, source


def _default_capsize_angle(hull, st) -> float:
    try:
        curve = full_stability_curve(hull, st.volume_m3, st.lcg_m, st.kg_eff_m, step_deg=1.0)
    except InputError:
        return CAPSIZE_ANGLE_MAX_RAD
    avs = curve.vanishing_rad
    if not math.isfinite(avs) or avs < _MIN_VANISHING_RAD:
        # no positive righting lever at all (GZ < 0 from the upright): nothing to vanish
        return CAPSIZE_ANGLE_MAX_RAD
    return float(min(avs, CAPSIZE_ANGLE_MAX_RAD))

