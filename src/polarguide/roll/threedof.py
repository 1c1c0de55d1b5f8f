"""3-DOF heave-pitch-roll in the time domain, and the calm-water forced-heave experiment.

Model
-----
Buoyancy and Froude-Krylov forces (hydrostatic pressure on the instantaneous undisturbed wave
profile, no Smith effect, as :mod:`polarguide.ship.hydrostatics`) are integrated station by station
(trapezoid weights) by interpolating a PRECOMPUTED sectional table over heel x local water level x
station, as the classic US Coast Guard following-sea capsize simulation did. Radiation is reduced
to constant added masses and linear damping (+ quadratic/cubic in roll) at one frequency per
run; diffraction is neglected.
Surge, sway and yaw are held. Equations (SI)::

    (m + A33) z''    = rho g sum_s w_s A_s - m g - b33 (z' - U th)
    (I55 + A55) th'' = rho g sum_s w_s [A_s (x_s - x_G) - th (S_w,s - A_s KG cos phi)] - b55 th'
    (I44 + A44) phi'' = -rho g sum_s w_s (S_xi,s - A_s KG sin phi) + m g FSC sin phi
                        - (b1 + b2 |phi'| + b3 phi'^2) phi'

    lev_s(t) = h0_s + zeta(x_s, t) - z + (x_G - x_s) th - KG (1 - cos phi)
    h0_s     = T0 + (x_ref - x_s) tan(trim0)

Smith correction (``run_3dof(smith=True)``, off by default): the incident-wave pressure decays
with depth, ``rho g a e^(k z)``, so the linear Froude-Krylov heave force of a section is
``rho g a kappa_s b_s`` with ``kappa_s`` the mean of ``exp(-k d(y))`` over its rest waterline
breadth ``b_s`` (``d(y)``: depth of the hull bottom under y; ``exp(-k T)`` for a box). The
hydrostatic-profile force above over-counts ``rho g sum_s w_s (1 - kappa_s) b_s zeta_s``, which
is taken off the heave force (and its moment about G off the pitch moment). The roll moment is
left on the instantaneous wave profile: the waterline geometry at the flare drives the GM
variation.

Forward-speed term of the heave damping (``run_3dof(speed_coupling=True)``, on by default): the
linear heave damping acts on the hull's vertical velocity relative to the water *in the ship's
axes*. Advancing at U with pitch th (bow up), the hull moves relative to the water with
(U, 0, z') in earth axes; along its deck normal n = (-sin th, 0, cos th) that is
``w = z' cos th - U sin th ~ z' - U th``, and the damping force is
``-b33 w = -b33 z' + b33 U th``: a heave-pitch stiffness coupling ``-b33 U`` proportional to the
speed. It is the ``U th`` part of the strip-theory relative vertical velocity of an advancing
section (Salvesen, Tuck & Faltinsen 1970: the forward-speed part ``-U B33 / omega^2`` of A35),
and what a 6-DOF code does when it applies its damping matrix to the body-frame velocities with
surge held at U (xdyn, the peer of ``validation/xdyn_compare.py``). It is physics of the advancing
pitched hull, not a tuning, hence on by default; ``speed_coupling=False`` removes it for
comparisons. U is the speed each model was built for (``build_model(speed_m_s=...)``) unless
given per case; at U = 0 the force is bit-for-bit the one without the term. Not modelled: the
added-mass counterpart ``+A33 U th'`` (B35's ``U A33``, which a body-frame code also produces),
the speed terms of the pitch equation, and the roll's cos phi in the body-frame heave velocity.

Signs and axes (interfaces section 1): x forward from the AP, z up from the keel.

* ``z`` heave: vertical displacement of G from its rest position, **up positive**. [m]
* ``th`` pitch: rotation about the transverse axis through G, **by the stern (bow up)
  positive**, the same sense as the ship file's ``trim_m``; an increment on the rest trim. [rad]
* ``phi`` roll: about the longitudinal axis through G, **starboard down positive**. [rad]
* ``A_s, S_xi,s, S_w,s``: immersed area, its horizontal moment about the section's keel point in
  the heeled frame and its earth-vertical moment, from
  :func:`polarguide.ship.hydrostatics.sectional_table` at heel ``|phi|`` and level ``lev_s``
  (``A(-phi) = A(phi)``, ``S_xi(-phi) = -S_xi(phi)``, ``S_w(-phi) = S_w(phi)``).
* ``lev_s``: height of the local surface above the keel point of station s on the earth
  vertical. The keel point rises with heave, with pitch forward of G, and by ``KG (1 - cos phi)``
  when the ship rolls about G. Pitch is small-angle (``tan th ~ th``); the moment arms in pitch
  include the vertical offset of each section's centre of buoyancy from G, so that the pitch
  stiffness is ``rho g V GML`` once heave has adjusted (heave-pitch coupling
  ``C35 = rho g Awp (x_F - x_G)`` comes out of the strips by itself).
* Roll moment about G: the buoyancy ``rho g A_s`` acts at ``xi = S_xi / A`` in the heeled
  waterline frame, G at ``KG sin phi``; with buoyancy = weight this is ``-m g GZ``,
  ``GZ = KN - KG_eff sin phi`` as in the hydrostatics module (the free-surface correction enters as
  the heeling moment ``m g FSC sin phi``).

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
wave (:func:`simulate_3dof`), where linear heave and pitch respond. The heave and pitch damping
is then the radiation damping alone (no viscous part); the roll radiation damping replaces
Ikeda's wave component. The couplings A35, B35 are computed but not used (the mass matrix stays
diagonal, as in the xdyn comparison). Without a valid cache the assumed
values below are kept (and ``damping_source`` says which were used):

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

import functools
import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from polarguide.constants import G
from polarguide.errors import InputError, StabilityWarning
from polarguide.hydro import damping as D
from polarguide.hydro.damping import added_roll_inertia
from polarguide.roll import kernels3dof as K
from polarguide.roll.common import (
    RollResult,
    case_count,
    history_rows,
    per_case,
    step_counts,
)
from polarguide.sea import realisation as realisation_mod
from polarguide.sea import regular as regular_mod
from polarguide.ship.hull import Hull
from polarguide.ship.hydrostatics import (
    full_stability_curve,
    hull_integrals,
    hull_reference_x,
    midship_coefficient,
    resolve_loading,
    sectional_table,
    station_weights,
)

if TYPE_CHECKING:
    from polarguide.hydro.bem import RadiationCoefficients
    from polarguide.roll.simulate import RollParameters
    from polarguide.sea.realisation import SeaRealisation
    from polarguide.ship.model import Ship

#: Heel step of the sectional tables (axis 0..180 deg). [deg]
HEEL_STEP_DEG = 1.0
#: Water-level step of the sectional tables. [m]
LEVEL_STEP_M = 0.5
#: Largest heel of the sectional tables (odd symmetry gives the negative side). [deg]
HEEL_MAX_DEG = 180.0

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
#: Default initial heel disturbance (methods-reference section 4.4: 5 deg). [rad]
DEFAULT_INITIAL_ROLL_RAD = math.radians(5.0)
#: A vanishing angle below this means the GZ curve has no positive part. [rad]
_MIN_VANISHING_RAD = math.radians(1.0)
#: |S_xi| at zero heel accepted as rounding for a symmetric hull, relative to the section area
#: times the breadth scale. [-]
_ZERO_HEEL_TOL = 1e-9


# ----------------------------------------------------------------------------------------------
# sectional tables


@dataclass(frozen=True, eq=False)
class SectionTables:
    """Sectional table of one hull on uniform axes, ready for the kernels.

    Attributes
    ----------
    table : numpy.ndarray
        float64[n_stations, n_heel, n_level, 3], read-only: immersed area [m2], S_xi [m3],
        S_w [m3] (see :func:`polarguide.ship.hydrostatics.sectional_table`).
    heel_step_rad : float
        Heel nodes ``i * heel_step_rad``, i = 0..n_heel-1, from 0 to 180 deg. [rad]
    level_first_m, level_step_m : float
        Level nodes ``level_first_m + j * level_step_m``; the range covers every section at
        every heel (beyond it the values are constant, so clamping is exact). [m]
    x_m, weights_m : numpy.ndarray
        Station positions from the AP and trapezoid weights. [m]
    x_ref_m : float
        Reference position of drafts (midship). [m]
    hull : Hull
    """

    table: np.ndarray
    heel_step_rad: float
    level_first_m: float
    level_step_m: float
    x_m: np.ndarray
    weights_m: np.ndarray
    x_ref_m: float
    hull: Hull

    @property
    def n_heel(self) -> int:
        return self.table.shape[1]

    @property
    def n_level(self) -> int:
        return self.table.shape[2]

    @property
    def level_axis_m(self) -> np.ndarray:
        """Level nodes. [m]"""
        return self.level_first_m + self.level_step_m * np.arange(self.n_level)

    @property
    def heel_axis_rad(self) -> np.ndarray:
        """Heel nodes. [rad]"""
        return self.heel_step_rad * np.arange(self.n_heel)


@functools.lru_cache(maxsize=4)
def section_tables(hull: Hull, heel_step_deg: float = HEEL_STEP_DEG,
                   level_step_m: float = LEVEL_STEP_M) -> SectionTables:
    """Build (once per hull, cached) the sectional table for the 3-DOF kernels.

    Heel runs 0..180 deg; the level axis is symmetric about 0 and reaches beyond the largest
    distance of any section vertex from its keel point, since a heeled section extends below its
    keel point (at 90 deg heel down to -B/2) and a capsized one down to -depth. Levels are
    multiples of ``level_step_m``, so a rest draft that is such a multiple lies on a node.

    Parameters
    ----------
    hull : Hull
    heel_step_deg : float
        Heel step; must divide 180. [deg]
    level_step_m : float
        Level step. [m]

    Returns
    -------
    SectionTables
    """
    n_heel_int = HEEL_MAX_DEG / heel_step_deg
    if not (heel_step_deg > 0 and abs(n_heel_int - round(n_heel_int)) < 1e-9):
        raise InputError("must be positive and divide 180", field="heel_step_deg",
                         value=heel_step_deg)
    if not level_step_m > 0:
        raise InputError("must be positive", field="level_step_m", value=level_step_m)
    heel_deg = heel_step_deg * np.arange(int(round(n_heel_int)) + 1)
    reach = float(np.max(np.hypot(hull.poly_y, hull.poly_z)))
    n_half = int(math.ceil(reach / level_step_m)) + 1
    levels = level_step_m * np.arange(-n_half, n_half + 1)
    raw = sectional_table(hull, heel_deg, levels)
    table = np.ascontiguousarray(raw[..., :3])
    scale = np.maximum(np.max(np.abs(table[..., 0]), axis=(1, 2)), 1e-12) * max(reach, 1.0)
    if np.max(np.abs(table[:, 0, :, 1]) / scale[:, None]) > _ZERO_HEEL_TOL:
        raise InputError("S_xi at zero heel is not zero: the hull is not symmetric",
                         field="hull", value=float(np.max(np.abs(table[:, 0, :, 1]))))
    table[:, 0, :, 1] = 0.0
    table.setflags(write=False)
    x = np.array(hull.x, dtype=np.float64)
    w = station_weights(x)
    x.setflags(write=False)
    w.setflags(write=False)
    return SectionTables(table=table, heel_step_rad=math.radians(heel_step_deg),
                         level_first_m=float(levels[0]), level_step_m=float(level_step_m),
                         x_m=x, weights_m=w, x_ref_m=float(hull_reference_x(hull)), hull=hull)


def sections_at(tables: SectionTables, heel_rad: float, level_m: ArrayLike) -> np.ndarray:
    """Bilinear interpolation of the sectional table at one heel and per-station levels.

    Plain numpy, written independently of the compiled kernel (used by the model setup and the
    scipy reference).

    Parameters
    ----------
    tables : SectionTables
    heel_rad : float
        Heel (either sign; odd symmetry for S_xi). [rad]
    level_m : array_like
        Local level above each station's keel point, shape (n_stations,). [m]

    Returns
    -------
    numpy.ndarray
        (n_stations, 3): area [m2], S_xi [m3], S_w [m3].
    """
    tab = tables.table
    n_st, n_heel, n_lev, _ = tab.shape
    xh = abs(float(heel_rad)) / tables.heel_step_rad
    i = min(int(np.floor(xh)), n_heel - 2)
    u = min(xh - i, 1.0)
    y = (np.asarray(level_m, float) - tables.level_first_m) / tables.level_step_m
    y = np.clip(y, 0.0, n_lev - 1.0)
    j = np.minimum(np.floor(y).astype(np.int64), n_lev - 2)
    v = (y - j)[:, None]
    s = np.arange(n_st)
    lo = tab[s, i, j] * (1.0 - v) + tab[s, i, j + 1] * v
    hi = tab[s, i + 1, j] * (1.0 - v) + tab[s, i + 1, j + 1] * v
    out = lo * (1.0 - u) + hi * u
    if heel_rad < 0:
        out[:, 1] = -out[:, 1]
    return out


# ----------------------------------------------------------------------------------------------
# model setup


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
        forward-speed term ``b33 U th`` of the heave damping in :func:`run_3dof`. [m s-1]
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
        moment (see :func:`run_3dof`). [m]"""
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


@dataclass(frozen=True)
class ForcedHeaveMathieu:
    """Linear roll stiffness over a prescribed heave cycle, as a Mathieu equation.

    ``(I44 + A44) phi'' + C44(t) phi = 0`` with ``C44(t) ~ c0 (1 + h cos(W t))``.

    Attributes
    ----------
    c44_mean_nm_rad : float
        Mean roll stiffness over the cycle, c0. [N m rad-1]
    h : float
        First-harmonic amplitude of C44 over c0 (negative: stiffest when the ship is lowest). [-]
    omega_mean_rad_s : float
        sqrt(c0 / (I44 + A44)): the roll frequency the forcing tunes to (W = 2 omega_mean);
        NaN if c0 <= 0. [rad s-1]
    """

    c44_mean_nm_rad: float
    h: float
    omega_mean_rad_s: float


def forced_heave_mathieu(model: ThreeDofModel, amplitude_m: float,
                         n_phase: int = 72) -> ForcedHeaveMathieu:
    """Mathieu parameters of the forced-heave experiment at a heave amplitude.

    Upright roll stiffness with G held ``z`` above its rest height (pitch at the rest trim):
    ``C44(z) = rho g (V KM)(T0 - z) - rho g V(T0 - z) KG - m g FSC`` from the exact hydrostatics,
    sampled over ``z = A cos(psi)``. The buoyancy changes with the draft as well as KM, so the
    variation is not just that of GM; and since C44(z) is curved, the mean stiffness (hence the
    tuning 2 omega_mean) moves with the amplitude.

    Parameters
    ----------
    model : ThreeDofModel
    amplitude_m : float
        Heave amplitude. [m]
    n_phase : int
        Samples over the cycle.

    Returns
    -------
    ForcedHeaveMathieu
    """

    psi = 2 * np.pi * np.arange(n_phase) / n_phase
    z = float(amplitude_m) * np.cos(psi)
    it = hull_integrals(model.tables.hull, 0.0, model.level0_m - z, model.tan_trim0,
                        x_ref_m=model.tables.x_ref_m)
    rho_g = model.rho_kg_m3 * G
    c44 = rho_g * (it.mom_w + it.wl_xixi - it.volume * model.kg_m) \
        - model.mass_kg * G * model.free_surface_correction_m
    c0 = float(np.mean(c44))
    c1 = float(2 * np.mean(c44 * np.cos(psi)))
    m44 = model.i44_kg_m2 + model.a44_kg_m2
    return ForcedHeaveMathieu(c44_mean_nm_rad=c0, h=c1 / c0 if c0 != 0 else math.nan,
                              omega_mean_rad_s=math.sqrt(c0 / m44) if c0 > 0 else math.nan)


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
        :func:`run_3dof`. [m s-1]
    capsize_angle_rad : float, optional
        Default capsize angle of runs with this model; min(angle of vanishing stability, 90 deg)
        of the calm-water GZ curve by default. [rad]
    tables : SectionTables, optional
        The hull's table; :func:`section_tables` (cached) by default.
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
    rc = _radiation(ship, st.name, radiation)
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


def _radiation(ship, loading_name, radiation):
    """The loading's radiation coefficients per ``build_model(radiation=...)``, or None."""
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


# ----------------------------------------------------------------------------------------------
# batched runs


@dataclass(frozen=True)
class ThreeDofResult(RollResult):
    """Outcome of a batch of 3-DOF runs: :class:`~polarguide.roll.common.RollResult` plus heave
    and pitch.

    Attributes
    ----------
    max_heave : ndarray of float, shape (n_case,)
        Largest |heave of G| at or after ``skip``. [m]
    max_pitch : ndarray of float, shape (n_case,)
        Largest |pitch increment| at or after ``skip``. [rad]
    heave_history, pitch_history : ndarray of float, shape (n_record, n_max + 1)
        Heave [m] and pitch [rad] of the recorded cases, NaN after the run stopped; ``history``
        holds the roll [rad].
    """

    max_heave: np.ndarray = None
    max_pitch: np.ndarray = None
    heave_history: np.ndarray = None
    pitch_history: np.ndarray = None


def station_elevation(realisation: SeaRealisation, tables: SectionTables) -> np.ndarray:
    """Elevation of an irregular sea at the stations, laid out for :func:`run_3dof`. [m]

    Parameters
    ----------
    realisation : polarguide.sea.realisation.SeaRealisation
        One realisation or a batch (n_case,).
    tables : SectionTables

    Returns
    -------
    numpy.ndarray
        (n_case, n_t, n_stations), samples at ``k * realisation.dt_s``.
    """
    eta = realisation_mod.elevation(realisation, tables.x_m - tables.x_ref_m)  # (..., n_st, n_t)
    eta = eta.reshape((-1,) + eta.shape[-2:])
    return np.ascontiguousarray(np.swapaxes(eta, 1, 2))


def prepare_3dof(models: ThreeDofModel | Sequence[ThreeDofModel], *, dt: ArrayLike,
                 duration: ArrayLike, wave_amplitude: ArrayLike = 0.0,
                 wave_number_along: ArrayLike = 0.0, omega_e: ArrayLike = 0.0,
                 crest_x0: ArrayLike = 0.0, elevation: ArrayLike | None = None,
                 elevation_dt: ArrayLike | None = None, ramp: ArrayLike = 0.0,
                 forced_heave_amplitude: ArrayLike | None = None,
                 forced_heave_omega: ArrayLike | None = None, pitch_fixed: ArrayLike = False,
                 heave_0: ArrayLike = 0.0, heave_rate_0: ArrayLike = 0.0, pitch_0: ArrayLike = 0.0,
                 pitch_rate_0: ArrayLike = 0.0, roll_0: ArrayLike = DEFAULT_INITIAL_ROLL_RAD,
                 roll_rate_0: ArrayLike = 0.0, skip: ArrayLike = 0.0,
                 capsize_angle: ArrayLike | None = None, smith: ArrayLike = False,
                 wave_number: ArrayLike | None = None, speed: ArrayLike | None = None,
                 speed_coupling: ArrayLike = True) -> dict:
    """Checked flat arrays for the 3-DOF kernel (shared with the scipy reference).

    Arguments as :func:`run_3dof`. Returns a dict with ``tables``, ``params``
    (float64[n_case, N_PARAM]), ``n_steps``, ``elevation`` and ``n_case``.
    """
    if isinstance(models, ThreeDofModel):
        models = [models]
    models = list(models)
    if not models:
        raise InputError("at least one model is needed", field="models")
    tables = models[0].tables
    if any(m.tables is not tables for m in models):
        raise InputError("all models of a batch must share one hull's tables", field="models")
    forced = forced_heave_omega is not None
    if forced != (forced_heave_amplitude is not None):
        raise InputError("give both forced_heave_amplitude and forced_heave_omega",
                         field="forced_heave_omega")
    if elevation is not None and np.any(np.asarray(wave_amplitude) != 0):
        raise InputError("give a regular wave or an elevation series, not both",
                         field="wave_amplitude", value=wave_amplitude)
    per = dict(dt=dt, duration=duration, wave_amplitude=wave_amplitude,
               wave_number_along=wave_number_along, omega_e=omega_e, crest_x0=crest_x0,
               ramp=ramp, pitch_fixed=np.asarray(pitch_fixed, float), heave_0=heave_0,
               heave_rate_0=heave_rate_0, pitch_0=pitch_0, pitch_rate_0=pitch_rate_0,
               roll_0=roll_0, roll_rate_0=roll_rate_0, skip=skip,
               elevation_dt=0.0 if elevation_dt is None else elevation_dt)
    if forced:
        per.update(forced_heave_amplitude=forced_heave_amplitude,
                   forced_heave_omega=forced_heave_omega)
    if capsize_angle is not None:
        per["capsize_angle"] = capsize_angle
    per["smith"] = np.asarray(smith, float)
    if wave_number is not None:
        per["wave_number"] = wave_number
    per["speed_coupling"] = np.asarray(speed_coupling, float)
    if speed is not None:
        per["speed"] = speed
    n_case = case_count(**per)
    if len(models) not in (1, n_case):
        if n_case == 1:
            n_case = len(models)
        else:
            raise InputError(f"{len(models)} models for {n_case} cases", field="models")
    if len(models) == 1:
        models = models * n_case
    if elevation is not None:
        elev = np.asarray(elevation, dtype=np.float64)
        if elev.ndim == 2:
            elev = elev[None]
        if elev.ndim != 3 or elev.shape[2] != tables.x_m.size or elev.shape[1] < 2:
            raise InputError(f"must have shape (n_case, n_t >= 2, n_stations={tables.x_m.size})",
                             field="elevation", value=np.shape(elevation))
        if elev.shape[0] == 1 and n_case > 1:
            elev = np.broadcast_to(elev, (n_case,) + elev.shape[1:])
        if n_case == 1 and elev.shape[0] > 1:
            n_case = elev.shape[0]
            models = models * n_case
        if elev.shape[0] != n_case:
            raise InputError(f"has {elev.shape[0]} cases, the batch {n_case}",
                             field="elevation", value=elev.shape)
        if not np.all(np.isfinite(elev)):
            raise InputError("must be finite", field="elevation")
        elev = np.ascontiguousarray(elev)
    else:
        elev = np.zeros((0, 2, tables.x_m.size))

    p = np.zeros((n_case, K.N_PARAM))
    dt_a = per_case("dt", dt, n_case, positive=True)
    p[:, K.P_DT] = dt_a
    n_steps = step_counts(dt_a, duration, n_case)
    p[:, K.P_RHO] = [m.rho_kg_m3 for m in models]
    p[:, K.P_MASS] = [m.mass_kg for m in models]
    p[:, K.P_XG] = [m.x_g_m for m in models]
    p[:, K.P_KG] = [m.kg_m for m in models]
    p[:, K.P_FSC] = [m.free_surface_correction_m for m in models]
    p[:, K.P_LEVEL0] = [m.level0_m for m in models]
    p[:, K.P_TANTRIM0] = [m.tan_trim0 for m in models]
    p[:, K.P_M33] = [m.mass_kg + m.a33_kg for m in models]
    p[:, K.P_M55] = [m.i55_kg_m2 + m.a55_kg_m2 for m in models]
    p[:, K.P_M44] = [m.i44_kg_m2 + m.a44_kg_m2 for m in models]
    p[:, K.P_B33] = [m.b33 for m in models]
    p[:, K.P_B55] = [m.b55 for m in models]
    p[:, K.P_B1] = [m.b1 for m in models]
    p[:, K.P_B2] = [m.b2 for m in models]
    p[:, K.P_B3] = [m.b3 for m in models]
    p[:, K.P_WAVE_AMP] = per_case("wave_amplitude", wave_amplitude, n_case, nonnegative=True)
    p[:, K.P_WAVE_KX] = per_case("wave_number_along", wave_number_along, n_case)
    p[:, K.P_WAVE_WE] = per_case("omega_e", omega_e, n_case)
    p[:, K.P_WAVE_X0] = per_case("crest_x0", crest_x0, n_case)
    p[:, K.P_RAMP] = per_case("ramp", ramp, n_case, nonnegative=True)
    if forced:
        p[:, K.P_HEAVE_FORCED] = 1.0
        p[:, K.P_FORCE_AMP] = per_case("forced_heave_amplitude", forced_heave_amplitude, n_case)
        p[:, K.P_FORCE_OMEGA] = per_case("forced_heave_omega", forced_heave_omega, n_case,
                                         nonnegative=True)
    p[:, K.P_PITCH_FIXED] = per_case("pitch_fixed", np.asarray(pitch_fixed, float), n_case) != 0
    p[:, K.P_Z0] = per_case("heave_0", heave_0, n_case)
    p[:, K.P_ZD0] = per_case("heave_rate_0", heave_rate_0, n_case)
    p[:, K.P_TH0] = per_case("pitch_0", pitch_0, n_case)
    p[:, K.P_THD0] = per_case("pitch_rate_0", pitch_rate_0, n_case)
    p[:, K.P_PHI0] = per_case("roll_0", roll_0, n_case)
    p[:, K.P_PHID0] = per_case("roll_rate_0", roll_rate_0, n_case)
    p[:, K.P_SKIP] = per_case("skip", skip, n_case)
    if capsize_angle is None:
        cap = np.array([m.capsize_angle_rad for m in models])
    else:
        cap = per_case("capsize_angle", capsize_angle, n_case, positive=True)
    if np.any(cap > tables.heel_axis_rad[-1] * (1 + 1e-12)):
        raise InputError("exceeds the table's largest heel (pi)", field="capsize_angle",
                         value=float(cap.max()))
    p[:, K.P_CAPSIZE] = cap
    u = per_case("speed", [m.speed_m_s for m in models] if speed is None else speed, n_case)
    coupled = per_case("speed_coupling", np.asarray(speed_coupling, float), n_case) != 0
    p[:, K.P_SPEED] = np.where(coupled, u, 0.0)
    if elev.shape[0] > 0:
        sdt = dt_a if elevation_dt is None else per_case("elevation_dt", elevation_dt, n_case,
                                                         positive=True)
        span = (elev.shape[1] - 1) * sdt
        short = span < n_steps * dt_a * (1 - 1e-9)
        if np.any(short):
            k = int(np.flatnonzero(short)[0])
            raise InputError(f"covers {span[k]:.6g} s but case {k} runs "
                             f"{n_steps[k] * dt_a[k]:.6g} s", field="elevation",
                             value=elev.shape)
        p[:, K.P_SERIES_DT] = sdt
    else:
        p[:, K.P_SERIES_DT] = 1.0
    use_smith = per_case("smith", np.asarray(smith, float), n_case) != 0
    if np.any(use_smith):
        if wave_number is None:
            if elev.shape[0] > 0:
                raise InputError("a Smith correction on an elevation series needs wave_number "
                                 "(a representative wave number)", field="wave_number")
            kk = np.abs(p[:, K.P_WAVE_KX])
        else:
            kk = per_case("wave_number", wave_number, n_case, nonnegative=True)
        smith_c = np.zeros((n_case, tables.x_m.size))
        for c in np.flatnonzero(use_smith):
            smith_c[c] = models[c].smith_coefficients(kk[c])
    else:
        smith_c = np.zeros((0, tables.x_m.size))
    return {"n_case": n_case, "tables": tables, "params": np.ascontiguousarray(p),
            "n_steps": n_steps, "elevation": elev, "smith": smith_c}


def run_3dof(models: ThreeDofModel | Sequence[ThreeDofModel], *, dt: ArrayLike, duration: ArrayLike,
             wave_amplitude: ArrayLike = 0.0, wave_number_along: ArrayLike = 0.0,
             omega_e: ArrayLike = 0.0, crest_x0: ArrayLike = 0.0,
             elevation: ArrayLike | None = None, elevation_dt: ArrayLike | None = None,
             ramp: ArrayLike = 0.0, forced_heave_amplitude: ArrayLike | None = None,
             forced_heave_omega: ArrayLike | None = None, pitch_fixed: ArrayLike = False,
             heave_0: ArrayLike = 0.0, heave_rate_0: ArrayLike = 0.0, pitch_0: ArrayLike = 0.0,
             pitch_rate_0: ArrayLike = 0.0, roll_0: ArrayLike = DEFAULT_INITIAL_ROLL_RAD,
             roll_rate_0: ArrayLike = 0.0, skip: ArrayLike = 0.0,
             capsize_angle: ArrayLike | None = None, record: ArrayLike = (), parallel: bool = True,
             smith: ArrayLike = False, wave_number: ArrayLike | None = None,
             speed: ArrayLike | None = None, speed_coupling: ArrayLike = True) -> ThreeDofResult:
    """Simulate a batch of 3-DOF heave-pitch-roll cases with fixed-step RK4 (numba).

    Per-case arguments are scalars or 1-D arrays over cases and broadcast together. The surface
    is calm water, a regular wave ``zeta(x, t) = a cos(kx (x - x0) - we t)`` (``a > 0``) or an
    elevation series at the stations (not both).

    Parameters
    ----------
    models : ThreeDofModel or sequence of ThreeDofModel
        One model for all cases or one per case, all of the same hull (:func:`build_model`).
    dt : array_like
        Time step; at most ~1/50 of the shortest of the heave, pitch, roll and encounter
        periods. [s]
    duration : array_like
        Simulated time; round(duration / dt) steps. [s]
    wave_amplitude : array_like
        Regular wave amplitude a (half the height). [m]
    wave_number_along : array_like
        Wave number along the hull kx = k cos(mu) (negative in head seas). [rad m-1]
    omega_e : array_like
        Signed encounter frequency we = omega - k U cos(mu) (as
        :func:`polarguide.sea.encounter.encounter_frequency_signed`). [rad s-1]
    crest_x0 : array_like
        Crest position at t = 0, from the AP. [m]
    elevation : array_like, optional
        Elevation at the stations, (n_case, n_t, n_stations) or (n_t, n_stations), samples at
        ``k * elevation_dt`` covering the run (e.g. :func:`station_elevation`). [m]
    elevation_dt : array_like, optional
        Sample interval of ``elevation``; ``dt`` by default. [s]
    ramp : array_like
        The surface is raised smoothly over this time (0.5 (1 - cos(pi t / ramp))). [s]
    forced_heave_amplitude, forced_heave_omega : array_like, optional
        Prescribed heave of G, ``A cos(W t)``: the forced-heave experiment. [m], [rad s-1]
    pitch_fixed : array_like of bool
        Hold pitch at ``pitch_0``.
    heave_0, heave_rate_0, pitch_0, pitch_rate_0, roll_0, roll_rate_0 : array_like
        Initial state (heave of G up [m], pitch by the stern [rad], heel starboard down [rad] and
        their rates); ``heave_0`` is ignored with a prescribed heave.
    skip : array_like
        Transient excluded from the maxima. [s]
    capsize_angle : array_like, optional
        |roll| ending a run as a capsize; each model's ``capsize_angle_rad`` by default. [rad]
    record : sequence of int
        Cases whose histories are returned.
    parallel : bool
        numba ``prange`` over cases (True) or one thread (False); identical results.
    smith : array_like of bool
        Correct the heave force and pitch moment for the decay of the incident-wave pressure
        with depth (the Smith effect), linearly: ``- rho g sum_s w_s (1 - kappa_s) b_s zeta_s``
        (and its moment about G), with ``kappa_s`` from :meth:`ThreeDofModel.smith_factors`.
        The roll moment keeps the hydrostatic pressure on the instantaneous wave profile (the
        waterline geometry at the flare is what drives parametric roll). Off by default.
    wave_number : array_like, optional
        Wave number of the Smith factors; ``|wave_number_along|`` by default (head and
        following seas); required with an elevation series (then one representative value,
        e.g. at the peak period: an approximation). [rad m-1]
    speed : array_like, optional
        Ship speed U of the forward-speed term of the heave damping; each model's
        ``speed_m_s`` by default. [m s-1]
    speed_coupling : array_like of bool
        Apply the heave damping to the vertical velocity relative to the water in the ship's
        axes, ``-b33 (z' - U th)`` (module docstring); on by default, False gives ``-b33 z'``.

    Returns
    -------
    ThreeDofResult
    """
    args = prepare_3dof(models, dt=dt, duration=duration, wave_amplitude=wave_amplitude,
                        wave_number_along=wave_number_along, omega_e=omega_e, crest_x0=crest_x0,
                        elevation=elevation, elevation_dt=elevation_dt, ramp=ramp,
                        forced_heave_amplitude=forced_heave_amplitude,
                        forced_heave_omega=forced_heave_omega, pitch_fixed=pitch_fixed,
                        heave_0=heave_0, heave_rate_0=heave_rate_0, pitch_0=pitch_0,
                        pitch_rate_0=pitch_rate_0, roll_0=roll_0, roll_rate_0=roll_rate_0,
                        skip=skip, capsize_angle=capsize_angle, smith=smith,
                        wave_number=wave_number, speed=speed, speed_coupling=speed_coupling)
    return _run(args, record, parallel)


def _run(args, record, parallel) -> ThreeDofResult:
    n_case = args["n_case"]
    t = args["tables"]
    params = args["params"]
    n_steps = args["n_steps"]
    rec, rows = history_rows(record, n_case)
    n_max = int(n_steps.max())
    history = np.full((rec.size, 3, n_max + 1), np.nan)
    maxima = np.zeros((n_case, K.N_MAX))
    capsized = np.zeros(n_case, dtype=np.bool_)
    t_cap = np.full(n_case, np.nan)
    kernel = K.run_3dof_parallel if parallel else K.run_3dof_serial
    kernel(t.table, t.x_m, t.weights_m, t.x_ref_m, t.heel_step_rad, t.level_first_m,
           t.level_step_m, params, n_steps, args["elevation"], history, rows, maxima, capsized,
           t_cap, args["smith"])
    time = params[rec, K.P_DT][:, None] * np.arange(n_max + 1)[None, :]
    return ThreeDofResult(max_roll=maxima[:, K.MAX_ROLL], capsized=capsized,
                          time_to_capsize=t_cap, record=rec, history=history[:, 2],
                          history_time=time, max_heave=maxima[:, K.MAX_HEAVE],
                          max_pitch=maxima[:, K.MAX_PITCH], heave_history=history[:, 0],
                          pitch_history=history[:, 1])


# ----------------------------------------------------------------------------------------------
# the cube's call pattern

#: Time step of :func:`run_irregular` by default, the cube's 1.5-DOF step. [s]
IRREGULAR_DT_S = 0.25
#: Initial heel of irregular-sea runs, as the 1.5-DOF cube runs. [deg]
INITIAL_ROLL_IRREGULAR_DEG = 1.0


def run_irregular(models: Sequence[ThreeDofModel], params: Sequence[RollParameters],
                  table_index: ArrayLike, elevation: ArrayLike, duration_s: float,
                  dt_s: float = IRREGULAR_DT_S, record: ArrayLike = (), parallel: bool = True,
                  initial_roll_deg: float = INITIAL_ROLL_IRREGULAR_DEG, smith: ArrayLike = False,
                  wave_number: ArrayLike | None = None, speed_m_s: ArrayLike | None = None,
                  speed_coupling: ArrayLike = True) -> ThreeDofResult:
    """A batch of 3-DOF irregular-sea runs with the call pattern of
    :func:`polarguide.roll.simulate.run_irregular` (the cube's 1.5-DOF batch).

    Parameters
    ----------
    models : sequence of ThreeDofModel
        One per loading, all of one hull (:func:`build_model`, any GM: each case's GM enters
        through ``params``).
    params : sequence of polarguide.roll.simulate.RollParameters
        One per case (:func:`polarguide.roll.simulate.roll_parameters`): GM (as KG_eff), total roll
        inertia (dry + added), roll damping b1, b2, b3 and capsize angle.
    table_index : array_like of int
        Loading of each case (index into ``models``).
    elevation : numpy.ndarray
        Surface elevation at the hull stations, (n_case, n_t, n_stations) at ``dt_s``
        (:func:`station_elevation` of the realisations). [m]
    duration_s : float
        Simulated time. [s]
    dt_s : float
        Time step (and sample interval of ``elevation``). [s]
    record : sequence of int
        Cases whose histories are returned.
    parallel : bool
        numba ``prange`` over cases.
    initial_roll_deg : float
        Initial heel. [deg]
    smith, wave_number : optional
        Smith correction of the heave force and pitch moment at one representative wave number
        per case (e.g. at the peak period), as :func:`run_3dof`.
    speed_m_s : array_like, optional
        Ship speed of each case for the forward-speed term of the heave damping; the models'
        ``speed_m_s`` by default. [m s-1]
    speed_coupling : array_like of bool
        That term on (default) or off, as :func:`run_3dof`.

    Returns
    -------
    ThreeDofResult
        A :class:`polarguide.roll.common.RollResult` with heave and pitch.
    """
    models = [models] if isinstance(models, ThreeDofModel) else list(models)
    params = list(params)
    ti = np.asarray(table_index, dtype=np.int64).reshape(-1)
    if ti.size != len(params):
        raise InputError(f"{ti.size} loadings for {len(params)} cases", field="table_index",
                         value=ti.size)
    if ti.size and (ti.min() < 0 or ti.max() >= len(models)):
        raise InputError(f"must index the {len(models)} models", field="table_index",
                         value=int(ti.max()))
    per_case = [models[i] for i in ti]
    args = prepare_3dof(per_case, dt=dt_s, duration=duration_s, elevation=elevation,
                        elevation_dt=dt_s, roll_0=math.radians(initial_roll_deg),
                        capsize_angle=[min(p.capsize_angle_rad, math.pi) for p in params],
                        smith=smith, wave_number=wave_number, speed=speed_m_s,
                        speed_coupling=speed_coupling)
    p = args["params"]
    p[:, K.P_KG] = [q.kg_eff_m - m.free_surface_correction_m for q, m in zip(params, per_case)]
    p[:, K.P_M44] = [q.inertia_kg_m2 for q in params]
    p[:, K.P_B1] = [q.b1 for q in params]
    p[:, K.P_B2] = [q.b2 for q in params]
    p[:, K.P_B3] = [q.b3 for q in params]
    return _run(args, record, parallel)


# ----------------------------------------------------------------------------------------------
# simple front ends for the CLI


def _series_dict(res: ThreeDofResult, model: ThreeDofModel) -> dict:
    valid = np.isfinite(res.history[0])
    n = int(np.count_nonzero(valid))
    capsized = bool(res.capsized[0])
    return {
        "time_s": res.history_time[0, :n].copy(),
        "roll_rad": res.history[0, :n].copy(),
        "heave_m": res.heave_history[0, :n].copy(),
        "pitch_rad": res.pitch_history[0, :n].copy(),
        "max_roll_rad": float(res.max_roll[0]),
        "max_heave_m": float(res.max_heave[0]),
        "max_pitch_rad": float(res.max_pitch[0]),
        "capsized": capsized,
        "time_to_capsize_s": float(res.time_to_capsize[0]) if capsized else None,
        "natural_roll_period_s": model.roll_period_s,
        "natural_heave_period_s": model.heave_period_s,
        "natural_pitch_period_s": model.pitch_period_s,
        "gm_m": model.gm_m,
        "capsize_angle_rad": model.capsize_angle_rad,
        "damping_source": model.damping_source,
        "model": "3dof",
    }


def simulate_3dof(ship: Ship, loading_name: str, gm_m: float | None = None, *,
                  wave_height_m: float = 0.0, wave_length_m: float | None = None,
                  wave_period_s: float | None = None, hs_m: float | None = None,
                  tp_s: float | None = None, seed: int = 1, speed_m_s: float = 0.0,
                  heading_rad: float = math.pi, duration_s: float = 1200.0, dt_s: float = 0.1,
                  initial_roll_rad: float = DEFAULT_INITIAL_ROLL_RAD, skip_s: float = 0.0,
                  ramp_s: float = 0.0, crest_x0_m: float = 0.0, model_kwargs: dict | None = None,
                  smith: bool = True, speed_coupling: bool = True) -> dict:
    """One 3-DOF run in a regular wave, an irregular sea or calm water.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading_name : str
    gm_m : float, optional
        GM instead of the loading's. [m]
    wave_height_m : float
        Regular wave height, crest to trough (0 = calm water). [m]
    wave_length_m, wave_period_s : float, optional
        Regular wave length [m] or period [s] (one of them with a wave height > 0).
    hs_m, tp_s : float, optional
        Irregular long-crested JONSWAP sea instead: significant height [m], peak period [s].
    seed : int
        Seed of the irregular realisation.
    speed_m_s : float
        Ship speed. [m s-1]
    heading_rad : float
        Wave heading, 0 = following, pi = head seas. The model sees only the profile along the
        centreline (no beam-sea roll moment): meant for head and following seas. [rad]
    duration_s, dt_s : float
        Simulated time and time step. [s]
    initial_roll_rad : float
        Initial heel disturbance. [rad]
    skip_s : float
        Transient excluded from the maxima. [s]
    ramp_s : float
        Smooth ramp-up of the waves. [s]
    crest_x0_m : float
        Regular wave crest position at t = 0, from the AP. [m]
    model_kwargs : dict, optional
        Passed to :func:`build_model` (damping, added inertia, capsize angle, radiation);
        ``speed_m_s`` is passed as well unless given here, and in a regular wave
        ``radiation_omega_rad_s`` = |encounter frequency| (heave and pitch coefficients there).
    smith : bool
        Smith correction of the heave force and pitch moment (:func:`run_3dof`), on by default
        here (the front end of ``polarguide simulate --model 3dof``: with it the 3-DOF finds
        xdyn's parametric-roll band, README "Validation against xdyn"); in an irregular sea at
        the wave number of the peak period.
    speed_coupling : bool
        The forward-speed term ``b33 U th`` of the heave damping at ``speed_m_s``
        (:func:`run_3dof`), on by default.

    Returns
    -------
    dict
        ``time_s``, ``roll_rad``, ``heave_m``, ``pitch_rad`` (arrays, up to the capsize),
        ``max_roll_rad``, ``max_heave_m``, ``max_pitch_rad``, ``capsized``,
        ``time_to_capsize_s`` (None if not capsized), ``natural_roll_period_s``,
        ``natural_heave_period_s``, ``natural_pitch_period_s``, ``encounter_period_s``
        (None in calm water), ``gm_m``, ``capsize_angle_rad``, ``damping_source``, ``model``,
        ``smith``, ``speed_coupling``.
    """
    mkw = {"speed_m_s": speed_m_s, **(model_kwargs or {})}
    kw = dict(dt=dt_s, duration=duration_s, roll_0=initial_roll_rad, skip=skip_s, ramp=ramp_s)
    te = None
    rw = None
    if hs_m is None and wave_height_m > 0:
        rw = regular_mod.regular_wave(wave_height_m, speed_m_s, heading_rad, length_m=wave_length_m,
                                period_s=wave_period_s, crest_x0_m=crest_x0_m)
        # linear heave and pitch respond at the encounter frequency of a regular wave
        mkw.setdefault("radiation_omega_rad_s", abs(rw.omega_e_signed))
    model = build_model(ship, loading_name, gm_m, **mkw)
    if hs_m is not None:
        if tp_s is None:
            raise InputError("an irregular sea needs tp_s", field="tp_s")
        real = realisation_mod.irregular_sea(hs_m, tp_s, speed_m_s, heading_rad, duration_s, dt_s, seed)
        kw.update(elevation=station_elevation(real, model.tables), elevation_dt=dt_s)
        if smith:
            kw.update(wave_number=(2 * math.pi / tp_s) ** 2 / G)
    elif rw is not None:
        kw.update(wave_amplitude=rw.height_m / 2, wave_number_along=rw.k * math.cos(heading_rad),
                  omega_e=rw.omega_e_signed, crest_x0=crest_x0_m)
        te = rw.encounter_period_s
    res = run_3dof(model, record=[0], smith=smith, speed=speed_m_s,
                   speed_coupling=speed_coupling, **kw)
    out = _series_dict(res, model)
    out["encounter_period_s"] = te
    out["smith"] = bool(smith)
    out["speed_coupling"] = bool(speed_coupling)
    return out


def simulate_forced_heave(ship: Ship, loading_name: str, gm_m: float | None = None, *,
                          amplitude_m: float, omega_rad_s: float, duration_s: float = 1200.0,
                          dt_s: float = 0.1, initial_roll_rad: float = DEFAULT_INITIAL_ROLL_RAD,
                          pitch_free: bool = False, skip_s: float = 0.0,
                          model_kwargs: dict | None = None) -> dict:
    """The calm-water forced-heave experiment (interfaces section 3).

    The ship is held at zero speed in calm water, its heave (of G) prescribed as
    ``amplitude_m * cos(omega_rad_s * t)``, pitch held at the rest trim (unless
    ``pitch_free``) and roll free: at ``omega ~ 2 omega_phi`` the draft-dependent GM excites
    parametric roll.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading_name : str
    gm_m : float, optional
        GM instead of the loading's. [m]
    amplitude_m : float
        Heave amplitude (up at t = 0). [m]
    omega_rad_s : float
        Heave frequency. [rad s-1]
    duration_s, dt_s : float
        Simulated time and time step. [s]
    initial_roll_rad : float
        Initial heel disturbance. [rad]
    pitch_free : bool
        Let pitch respond instead of holding it.
    skip_s : float
        Transient excluded from the maxima. [s]
    model_kwargs : dict, optional
        Passed to :func:`build_model`.

    Returns
    -------
    dict
        As :func:`simulate_3dof`, with ``encounter_period_s`` = the forcing period.
    """
    if not (math.isfinite(amplitude_m) and math.isfinite(omega_rad_s) and omega_rad_s >= 0):
        raise InputError("needs a finite amplitude and a finite frequency >= 0",
                         field="forced_heave", value=(amplitude_m, omega_rad_s))
    model = build_model(ship, loading_name, gm_m, **(model_kwargs or {}))
    res = run_3dof(model, dt=dt_s, duration=duration_s, forced_heave_amplitude=amplitude_m,
                   forced_heave_omega=omega_rad_s, pitch_fixed=not pitch_free,
                   roll_0=initial_roll_rad, skip=skip_s, record=[0], speed=0.0)
    out = _series_dict(res, model)
    out["encounter_period_s"] = 2 * math.pi / omega_rad_s if omega_rad_s > 0 else None
    return out
