"""Regulatory parametric-roll checks: IMO SGISC Level 1 and Level 2 (C1, C2), ABS susceptibility.

What is computed (methods-reference sections 3.2, 4.2-4.4, 7 and 8; the provenance of every
formula and constant is stated there and repeated at each constant below):

* **SGISC Level 1** (MSC.1/Circ.1627): the amplitude of the GM variation in the standard wave
  (length L, height L S_W) from the transverse waterplane inertia at the high and low drafts
  ``d_H``, ``d_L`` (same trim), ``dGM1 = (I_H - I_L) / (2 V)``; where the hull is not wall-sided
  enough for that formula (``(V_D - V) / (A_W (D - d)) < 1``) the GM is computed in the wave
  itself, balanced in sinkage and trim at crest positions 0.1 L apart, and
  ``dGM1 = (GM_max - GM_min) / 2``. Not vulnerable if ``dGM1 / GM <= R_PR``.
* **SGISC Level 2, C1**: the 16 regular-wave cases (weights W_i, lengths lambda_i, heights H_i)
  with mean GM and GM amplitude on each wave and the speed of principal parametric resonance.
* **SGISC Level 2, C2**: the 306 sea states of IACS Rec.34; in each, Grim's effective wave of
  length L (Bretschneider spectrum in Hs, Tz) sets a regular-wave height; the 1.5-DOF roll model
  (dynamic roll on quasi-static KN tables balanced in sinkage and trim) is run at K V_S
  (K = 1, 0.866, 0.5) in head and following seas and at zero speed; C_j = 1 when the roll
  exceeds 25 deg; C2 is the average of the seven weighted sums.
* **ABS susceptibility** (ABS Guide 2004, as recalled): the damped Mathieu test at wave length
  Lpp over the speed range 0..V_S in head and following seas, with GM_m and GM_a from the GM in
  waves at a design wave height.

Several regulatory constants are known only from memory or from a third-party implementation.
Their values, sources and status live in :data:`polarguide.constants.REGISTRY` (one definition
each); the report and its JSON name every constant used that is not verified against its text.

Project choices and limits (not regulation text):

* d_full, the full-load draft of Level 1's low draft, is the deepest loading in the ship file
  (``d_full_m`` overrides it); the depth D is the moulded depth, not modified for hatch coamings.
* The C1 logic ``C_i = 0 if (GM_w > 0 and dGM/GM_w < R_PR) or V_PR > V_S`` is the physically
  consistent reading of the recalled text; the exact and/or wording is unverified. Level 2 is
  passed when C1 <= R_PR1 or C2 <= R_PR2.
* The natural roll period uses the ship file's kxx plus the added inertia of the loading's
  cached BEM coefficients at the natural roll frequency (:mod:`polarguide.hydro.bem`; without
  a valid cache, :func:`polarguide.hydro.damping.added_roll_inertia`: an assumed 20 % of the dry
  inertia), and the damping is the ship file's ``[damping]`` or the simplified Ikeda method at
  each speed (``b1 + b2 p|p|`` fitted over 2-40 deg) with its wave part from the same BEM
  coefficients; as the roll models (:func:`polarguide.roll.simulate.roll_parameters`); see
  :func:`roll_properties`.
* Hydrostatics in waves are Froude-Krylov (no Smith effect), balanced quasi-statically in sinkage
  and trim; in C2 each sea state is represented by one regular wave (the effective wave height,
  crest moving along the hull at the encounter rate), run to a steady state from 5 deg.

Units: SI inside (m, s, rad, kg); knots and degrees only in the report and the command line.
"""

from __future__ import annotations

import csv
import math
from dataclasses import asdict, dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

from polarguide.ship import hydrostatics as H
from polarguide.constants import G, KNOT, REGISTRY, const, recalled_names
from polarguide.errors import InputError

# ----------------------------------------------------------------------------------------------
# Regulatory constants: values, sources and status in polarguide.constants.REGISTRY

S_W = const("S_W")
R_PR_SHARP_BILGE = const("R_PR_SHARP_BILGE")
R_PR_BASE = const("R_PR_BASE")
R_PR_FACTOR_HIGH_CM = const("R_PR_FACTOR_HIGH_CM")
R_PR_FACTOR_LOW_CM = const("R_PR_FACTOR_LOW_CM")
R_PR_CM_HIGH = const("R_PR_CM_HIGH")
R_PR_CM_LOW = const("R_PR_CM_LOW")
R_PR_INTERP_SLOPE = const("R_PR_INTERP_SLOPE")
R_PR_INTERP_OFFSET = const("R_PR_INTERP_OFFSET")
R_PR_BILGE_KEEL_CAP = const("R_PR_BILGE_KEEL_CAP")
LEVEL1_VALIDITY_LIMIT = const("LEVEL1_VALIDITY_LIMIT")
LEVEL1_LIGHT_DRAFT_FRACTION = const("LEVEL1_LIGHT_DRAFT_FRACTION")
LEVEL1_MAX_CREST_SPACING = const("LEVEL1_MAX_CREST_SPACING")
R_PR1 = const("R_PR1")
R_PR2 = const("R_PR2")
C1_CREST_STEPS = const("C1_CREST_STEPS")
C2_ROLL_THRESHOLD_DEG = const("C2_ROLL_THRESHOLD_DEG")
C2_SPEED_FACTORS = const("C2_SPEED_FACTORS")
C2_EFFECTIVE_WAVE_FACTOR = const("C2_EFFECTIVE_WAVE_FACTOR")
C2_INITIAL_ROLL_DEG = const("C2_INITIAL_ROLL_DEG")
ABS_DESIGN_WAVE_STEEPNESS = const("ABS_DESIGN_WAVE_STEEPNESS")

# ----------------------------------------------------------------------------------------------
# Numerical settings (project choices, not regulation)

WALL_SIDED_TOL = 1e-9
"""Slack on the Level 1 validity ratio so that an exactly wall-sided hull (ratio 1 in exact
arithmetic) keeps the formula route despite rounding. [-]"""

DECK_LEVEL_OFFSET_M = 1e-6
"""Level 1 takes I_H this far below the deck when d_H reaches the depth D (the deck closes the
sections, so the waterplane exactly at D has no area). [m]"""

C2_HEEL_MAX_DEG = 60.0
"""Largest heel of the C2 KN tables; a run stops (capsized) beyond it. [deg]"""

C2_HEEL_STEP_DEG = 2.5
"""Heel step of the C2 KN tables (cubic Hermite interpolation in heel). [deg]"""

C2_CREST_NODES = 16
"""Crest positions per wavelength of the C2 KN tables (linear interpolation in phase). [-]"""

C2_HEIGHT_STEP_M = 0.5
"""Wave-height step of the C2 KN tables; each sea state's table is interpolated linearly in
height from this grid (KN changes by under 0.5 mm against the exact height on the demo ship). [m]"""

C2_DURATION_ROLL_PERIODS = 100.0
"""C2 simulation length in natural roll periods; the first half is the transient. [-]"""

C2_STEPS_PER_PERIOD = 60
"""C2 time step: the shorter of the roll and encounter periods over this. [-]"""

ABS_SPEED_STEP_KN = 0.5
"""Speed step of the ABS susceptibility sweep over 0..V_S. [kn]"""

ABS_CREST_STEPS = 20
"""Crest positions per wavelength for GM_m, GM_a of the ABS check. [-]"""

DAMPING_REFERENCE_ROLL_DEG = C2_ROLL_THRESHOLD_DEG
"""Roll amplitude at which amplitude-dependent (Ikeda) damping is fitted or linearised for the
Level 2 and ABS checks. [deg]"""

MATHIEU_ROLL_AMPLITUDE_DEG = 5.0
"""Roll amplitude at which the equivalent linear damping of the ABS onset test is taken. [deg]"""


# ----------------------------------------------------------------------------------------------
# Data tables

def tables_dir() -> Path:
    """Folder of the shipped reference tables (``data/tables``)."""
    from polarguide.ship.model import data_dir

    return data_dir() / "tables"


@dataclass(frozen=True)
class C1WaveCases:
    """The 16 regular-wave cases of SGISC Level 2 check C1 (arrays over cases)."""

    tz_s: np.ndarray
    weight: np.ndarray
    wave_length_m: np.ndarray
    wave_height_m: np.ndarray


@lru_cache(maxsize=1)
def c1_wave_cases() -> C1WaveCases:
    """The C1 wave cases from ``data/tables/sgisc_pr_level2_c1_wave_cases.csv``.

    Returns
    -------
    C1WaveCases
        Zero-crossing period [s], weight W_i [-], wave length lambda_i [m], height H_i [m].
    """
    path = tables_dir() / const("C1_WAVE_CASES")
    rows = _read_csv(path)
    if rows[0] != ["case", "Tz_s", "W_i", "lambda_i_m", "H_i_m"] or len(rows) != 17:
        raise InputError("expected header case,Tz_s,W_i,lambda_i_m,H_i_m and 16 cases",
                         source=str(path), value=rows[0])
    arr = _numbers(rows[1:], path)
    return C1WaveCases(tz_s=arr[:, 1], weight=arr[:, 2], wave_length_m=arr[:, 3],
                       wave_height_m=arr[:, 4])


@dataclass(frozen=True)
class ScatterTable:
    """A wave scatter table: occurrences over (Hs row, Tz column) bins."""

    hs_m: np.ndarray
    tz_s: np.ndarray
    occurrence: np.ndarray
    total: float

    @property
    def weight(self) -> np.ndarray:
        """Occurrence over the total, shape (n_hs, n_tz). [-]"""
        return self.occurrence / self.total


@lru_cache(maxsize=1)
def rec34_table() -> ScatterTable:
    """IACS Rec.34 North Atlantic scatter table (occurrences per 100 000 observations).

    Returns
    -------
    ScatterTable
        Hs bin centres 0.5..16.5 m (17), Tz bin centres 1.5..18.5 s (18), occurrences (17, 18),
        total 100 000.
    """
    path = tables_dir() / const("REC34_TABLE")
    rows = _read_csv(path)
    head = rows[0]
    body = [r for r in rows[1:] if r[0] != "ColSum"]
    if head[0] != "Hs\\Tz" or head[-1] != "RowSum" or len(body) != 17 or len(head) != 20:
        raise InputError("expected a 17 x 18 table with header Hs\\Tz,...,RowSum",
                         source=str(path), value=head[:3])
    tz = np.array([float(v) for v in head[1:-1]])
    arr = _numbers(body, path)
    return ScatterTable(hs_m=arr[:, 0], tz_s=tz, occurrence=arr[:, 1:-1], total=100_000.0)


def _read_csv(path: Path) -> list[list[str]]:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"reference table not readable ({exc.strerror})", source=str(path)) \
            from None
    return [r for r in csv.reader(text.splitlines()) if r]


def _numbers(rows, path) -> np.ndarray:
    try:
        return np.array([[float(v) for v in r] for r in rows])
    except ValueError:
        raise InputError("non-numeric cell", source=str(path)) from None


# ----------------------------------------------------------------------------------------------
# Particulars and input checks

def _check_particulars(ship) -> None:
    """Clear errors for particulars the criteria need (ships built in code skip the file checks)."""
    src = str(ship.path or ship.name)
    for name in ("lpp_m", "breadth_m", "depth_m", "service_speed_kn"):
        v = getattr(ship, name, None)
        if v is None or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
            raise InputError(f"the parametric-roll criteria need a positive finite {name}",
                             source=src, field=f"ship.{name}", value=v)
    if ship.hull is None:
        raise InputError("the ship has no hull offsets", source=src, field="hull")


def _state(ship, loading: str, gm_m: float | None = None):
    _check_particulars(ship)
    st = H.resolve_loading(ship, loading, gm_m)
    src = str(ship.path or ship.name)
    if not math.isfinite(st.gm_m):
        raise InputError("GM is not finite", source=src, field=f"loading {loading!r}",
                         value=st.gm_m)
    if st.upright.draft_m >= ship.depth_m:
        raise InputError(f"draft {st.upright.draft_m:.3f} m is not below the depth "
                         f"{ship.depth_m} m", source=src, field=f"loading {loading!r}.draft_m",
                         value=st.upright.draft_m)
    return st


def full_load_draft(ship) -> float:
    """The deepest midship draft over the ship's loadings, taken as the full-load draft. [m]"""
    return max(H.resolve_loading(ship, ld.name).upright.draft_m for ld in ship.loadings)


def midship_coefficient(ship, draft_m: float) -> float:
    """Midship-section coefficient C_m = A_M / (B d) at a midship draft. [-]"""
    return H.midship_coefficient(ship.hull, ship.lpp_m, ship.breadth_m, draft_m)


def bilge_keel_area(ship) -> float:
    """Total projected bilge-keel area A_k (both sides), 0 without appendages. [m²]"""
    return 0.0 if ship.appendages is None else float(ship.appendages.bilge_keel_area_total_m2)


def r_pr(lpp_m: float, breadth_m: float, cm: float, bilge_keel_area_m2: float,
         sharp_bilge: bool = False) -> float:
    """SGISC Level 1 standard R_PR (methods-reference section 4.2).

    Parameters
    ----------
    lpp_m, breadth_m : float
        Ship length and breadth. [m]
    cm : float
        Midship-section coefficient at the loading's draft. [-]
    bilge_keel_area_m2 : float
        Total projected bilge-keel area A_k, both sides. [m²]
    sharp_bilge : bool
        Ship with a sharp bilge: R_PR = 1.87.

    Returns
    -------
    float
        ``0.17 + f(C_m) min(100 A_k / (L B), 4)``; f = 0.425 for C_m >= 0.96, 0.2125 for
        C_m <= 0.94 and linear between. [-]

    Examples
    --------
    >>> round(r_pr(262.0, 40.0, 0.98, 48.0), 4)
    0.3647
    """
    if sharp_bilge:
        return R_PR_SHARP_BILGE
    term = min(100.0 * bilge_keel_area_m2 / (lpp_m * breadth_m), R_PR_BILGE_KEEL_CAP)
    if cm >= R_PR_CM_HIGH:
        factor = R_PR_FACTOR_HIGH_CM
    elif cm <= R_PR_CM_LOW:
        factor = R_PR_FACTOR_LOW_CM
    else:
        factor = R_PR_INTERP_SLOPE * cm - R_PR_INTERP_OFFSET
    return R_PR_BASE + factor * term


def ship_r_pr(ship, draft_m: float) -> tuple[float, float]:
    """(R_PR, C_m) of a ship at a midship draft. [-]"""
    cm = midship_coefficient(ship, draft_m)
    return r_pr(ship.lpp_m, ship.breadth_m, cm, bilge_keel_area(ship), ship.sharp_bilge), cm


# ----------------------------------------------------------------------------------------------
# GM in waves

def gm_on_waves(ship, state, wave_length_m, wave_height_m, n_crest: int,
                heading_deg: float = 180.0) -> np.ndarray:
    """GM at ``n_crest`` crest positions spaced lambda / n_crest, for one or more waves. [m]

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    state : polarguide.ship.hydrostatics.LoadingState
    wave_length_m, wave_height_m : array_like
        Wave lengths and heights (same shape, one wave each). [m]
    n_crest : int
        Crest positions per wavelength, the first at the AP.

    Returns
    -------
    numpy.ndarray
        GM of shape (n_waves, n_crest), balanced in sinkage and trim. [m]
    """
    lam = np.atleast_1d(np.asarray(wave_length_m, float))
    hw = np.broadcast_to(np.asarray(wave_height_m, float), lam.shape)
    frac = np.arange(n_crest) / n_crest
    zeta = np.stack([H.wave_profile(ship.hull.x, h, la, frac * la, heading_deg)
                     for la, h in zip(lam, hw)])
    eq = H.balance(ship.hull, state.volume_m3, state.lcg_m, 0.0, zeta)
    if not eq.converged.all():
        bad = np.unique(np.nonzero(~eq.converged)[0])
        raise InputError(f"no equilibrium on the wave (length {lam[bad[0]]:.1f} m, height "
                         f"{hw[bad[0]]:.2f} m): the wave is too high for the hull",
                         source=ship.name, field="wave_height_m", value=float(hw[bad[0]]))
    return H.gm_from_integrals(eq.integrals, state.kg_eff_m)


# ----------------------------------------------------------------------------------------------
# Level 1

@dataclass(frozen=True)
class Level1Result:
    """SGISC parametric-roll Level 1 of one loading (SI lengths)."""

    delta_gm_m: float
    gm_m: float
    ratio: float
    r_pr: float
    vulnerable: bool
    method: str
    validity_ratio: float
    draft_m: float
    d_high_m: float
    d_low_m: float
    d_full_m: float
    i_high_m4: float
    i_low_m4: float
    volume_m3: float
    cm: float
    bilge_keel_area_m2: float
    wave_length_m: float
    wave_height_m: float
    gm_wave_m: list = field(default_factory=list)
    """GM at each crest position of the GM-in-waves route (empty on the formula route). [m]"""

    def to_dict(self) -> dict:
        """Plain dict of all fields (the ``level1`` object of ``polarguide check --json``)."""
        return asdict(self)


def level1(ship, loading: str, *, gm_m: float | None = None, d_full_m: float | None = None,
           method: str = "auto") -> Level1Result:
    """SGISC Level 1 vulnerability to parametric roll of one loading.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading : str
        Loading name in the ship file.
    gm_m : float, optional
        GM to use instead of the loading's (KG moved). [m]
    d_full_m : float, optional
        Full-load draft for the low draft d_L; the deepest loading of the ship by default. [m]
    method : {"auto", "formula", "waves"}
        "auto" applies the validity switch (V_D - V)/(A_W (D - d)) >= 1; the others force a
        route (for tests and comparison).

    Returns
    -------
    Level1Result
        ``delta_gm_m`` [m], calm-water ``gm_m`` [m], ``ratio = delta_gm / gm``, ``r_pr``,
        ``vulnerable = ratio > r_pr`` (also when GM <= 0), the route taken and its inputs.
    """
    if method not in ("auto", "formula", "waves"):
        raise InputError("must be 'auto', 'formula' or 'waves'", field="method", value=method)
    st = _state(ship, loading, gm_m)
    hull = ship.hull
    L, D = ship.lpp_m, ship.depth_m
    up = st.upright
    d, trim = up.draft_m, up.trim_m
    d_full = full_load_draft(ship) if d_full_m is None else float(d_full_m)
    if not math.isfinite(d_full) or d_full <= 0:
        raise InputError("must be a positive draft", field="d_full_m", value=d_full_m)
    half_wave = L * S_W / 2.0
    dd_h = min(D - d, half_wave)
    dd_l = max(min(d - LEVEL1_LIGHT_DRAFT_FRACTION * d_full, half_wave), 0.0)
    d_h, d_l = d + dd_h, d - dd_l
    # at d_H = D the waterplane is the deck itself: take the waterplane just below it
    up_h = H.upright_particulars(hull, min(d_h, D - DECK_LEVEL_OFFSET_M), trim, L)
    up_l = H.upright_particulars(hull, d_l, trim, L) if d_l > 0 else None
    i_h = up_h.i_t_m4
    i_l = up_l.i_t_m4 if up_l is not None else 0.0
    vol_d = float(H.hull_integrals(hull, 0.0, D, trim / L).volume)
    validity = (vol_d - up.volume_m3) / (up.waterplane_area_m2 * (D - d))
    use_formula = (validity >= LEVEL1_VALIDITY_LIMIT - WALL_SIDED_TOL) if method == "auto" \
        else method == "formula"
    n_crest = int(math.ceil(1.0 / LEVEL1_MAX_CREST_SPACING - 1e-9))
    hw = L * S_W
    gm_wave: list = []
    if use_formula:
        dgm = (i_h - i_l) / (2.0 * up.volume_m3)
    else:
        gmw = gm_on_waves(ship, st, L, hw, n_crest)[0]
        gm_wave = gmw.tolist()
        dgm = 0.5 * float(gmw.max() - gmw.min())
    rpr, cm = ship_r_pr(ship, d)
    gm = st.gm_m
    ratio = dgm / gm if gm > 0 else math.inf
    return Level1Result(delta_gm_m=float(dgm), gm_m=float(gm), ratio=float(ratio),
                        r_pr=float(rpr), vulnerable=bool(gm <= 0 or ratio > rpr),
                        method="formula" if use_formula else "gm_in_waves",
                        validity_ratio=float(validity), draft_m=d, d_high_m=d_h, d_low_m=d_l,
                        d_full_m=d_full, i_high_m4=i_h, i_low_m4=i_l, volume_m3=up.volume_m3,
                        cm=float(cm), bilge_keel_area_m2=bilge_keel_area(ship),
                        wave_length_m=L, wave_height_m=hw, gm_wave_m=gm_wave)


# ----------------------------------------------------------------------------------------------
# Roll inertia and damping: the one place that talks to polarguide.hydro.damping

@dataclass(frozen=True)
class RollProperties:
    """Roll inertia, natural period and damping of a loading at one speed (SI)."""

    inertia_kg_m2: float
    natural_period_s: float
    b1: float
    b2: float
    b3: float
    zeta: float
    source: str


def _inertia_and_period(ship, state) -> tuple[float, float, float]:
    """(I_xx + A44 [kg m²], calm-water natural roll period [s], A44 [kg m²]) of a loading."""
    from polarguide.hydro import damping as DMP  # noqa: N812

    gm = state.gm_m
    if not (math.isfinite(gm) and gm > 0):
        raise InputError("GM must be positive for a roll period and roll damping (the ship is "
                         "unstable upright)", source=str(ship.path or ship.name),
                         field=f"loading {state.name!r}.gm", value=gm)
    kxx = ship.loading(state.name).kxx_m
    mass = state.displacement_t * 1000.0
    rad = _radiation(ship, state, mass, kxx)
    a44 = float(DMP.added_roll_inertia(mass, kxx)) if rad is None else float(rad.a44_kg_m2)
    period = float(DMP.natural_roll_period(mass, gm, kxx, a44))
    return mass * kxx ** 2 + a44, period, a44


def _radiation(ship, state, mass_kg, kxx_m):
    """The loading's BEM roll radiation (added inertia, wave damping) at the state's GM, or None
    without a valid cache (then the assumed 20 % added inertia and Ikeda's wave damping)."""
    from polarguide.hydro.bem import ship_roll_radiation

    if not (math.isfinite(state.gm_m) and state.gm_m > 0):
        return None
    return ship_roll_radiation(ship, state.name, mass_kg, kxx_m, state.gm_m, state.kg_m)


def natural_roll_period(ship, state) -> float:
    """Calm-water natural roll period with added inertia (:mod:`polarguide.hydro.damping`). [s]"""
    return _inertia_and_period(ship, state)[1]


def roll_properties(ship, state, speed_m_s: float = 0.0, *,
                    roll_amplitude_rad: float = math.radians(DAMPING_REFERENCE_ROLL_DEG),
                    ) -> RollProperties:
    """Roll inertia (with added inertia), calm-water natural period and damping at a speed.

    Delegates to :mod:`polarguide.hydro.damping` (the ship file's ``[damping]`` when given, the
    simplified Ikeda method otherwise); this function only adapts its results.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    state : polarguide.ship.hydrostatics.LoadingState
    speed_m_s : float
        Ship speed. [m s⁻¹]
    roll_amplitude_rad : float
        Roll amplitude at which amplitude-dependent damping is linearised (``zeta``). [rad]

    Returns
    -------
    RollProperties
        ``inertia_kg_m2`` [kg m²], ``natural_period_s`` [s], damping moment coefficients
        ``b1`` [N m s], ``b2`` [N m s²], ``b3`` [N m s³] and the equivalent linear damping
        ratio ``zeta`` at ``roll_amplitude_rad`` [-].
    """
    from polarguide.hydro import damping as DMP  # noqa: N812

    up = state.upright
    mass = state.displacement_t * 1000.0
    kxx = ship.loading(state.name).kxx_m
    rad = _radiation(ship, state, mass, kxx)
    d = DMP.ship_roll_damping(
        ship, mass_kg=mass, kxx_m=kxx,
        draft_m=up.draft_m, cb=state.volume_m3 / (ship.lpp_m * ship.breadth_m * up.draft_m),
        cm=midship_coefficient(ship, up.draft_m), gm_m=state.gm_m, kg_m=state.kg_m,
        speed_m_s=speed_m_s, phi_a_rad=roll_amplitude_rad,
        a44_kgm2=None if rad is None else rad.a44_kg_m2,
        wave_b44_nms=None if rad is None else rad.b44_nms)
    return RollProperties(d.inertia_kgm2, d.natural_period_s, d.b1_nms, d.b2_nms2, d.b3_nms3,
                          d.zeta, d.source)


# ----------------------------------------------------------------------------------------------
# Level 2, C1

@dataclass(frozen=True)
class C1Result:
    """SGISC Level 2 check C1 of one loading: per wave case and the weighted sum."""

    c1: float
    c1_limit: float
    r_pr: float
    gm_m: float
    natural_period_s: float
    service_speed_m_s: float
    weight: np.ndarray
    wave_length_m: np.ndarray
    wave_height_m: np.ndarray
    gm_mean_m: np.ndarray
    delta_gm_m: np.ndarray
    v_pr_m_s: np.ndarray
    c_i: np.ndarray

    def to_dict(self) -> dict:
        """Plain dict of all fields, arrays as lists."""
        d = {}
        for k, v in asdict(self).items():
            d[k] = v.tolist() if isinstance(v, np.ndarray) else v
        return d


def resonance_speed(wave_length_m, gm_wave_m, gm_m: float, natural_period_s: float):
    """Speed of principal parametric resonance in a regular wave, V_PR. [m s⁻¹]

    ``V_PR = |(2 lambda / T_phi) sqrt(GM(H, lambda) / GM) - sqrt(g lambda / (2 pi))|``: the
    encounter speed that makes the encounter period half the roll period in waves, less the
    wave celerity (methods-reference section 4.3). NaN where GM in waves is not positive.

    Parameters
    ----------
    wave_length_m : array_like
        [m]
    gm_wave_m : array_like
        Mean GM on the wave. [m]
    gm_m : float
        Calm-water GM. [m]
    natural_period_s : float
        Calm-water natural roll period. [s]
    """
    lam = np.asarray(wave_length_m, float)
    gw = np.asarray(gm_wave_m, float)
    with np.errstate(invalid="ignore"):
        ratio = np.where((gw > 0) & (gm_m > 0), gw / gm_m, np.nan)
        return np.abs(2.0 * lam / natural_period_s * np.sqrt(ratio)
                      - np.sqrt(G * lam / (2.0 * np.pi)))


def level2_c1(ship, loading: str, *, gm_m: float | None = None, r_pr_value: float | None = None,
              natural_period_s: float | None = None) -> C1Result:
    """SGISC Level 2 check C1: weighted share of the 16 wave cases with parametric roll.

    ``C_i = 0`` when GM on the wave is positive and ``dGM / GM_wave < R_PR``, or when the
    resonance speed exceeds the service speed; otherwise ``C_i = 1``. ``C1 = sum W_i C_i``.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading : str
    gm_m : float, optional
        GM instead of the loading's. [m]
    r_pr_value : float, optional
        R_PR to use; that of Level 1 (bilge keels, C_m) by default. [-]
    natural_period_s : float, optional
        Calm-water natural roll period; from :func:`natural_roll_period` by default. [s]

    Returns
    -------
    C1Result
    """
    st = _state(ship, loading, gm_m)
    cases = c1_wave_cases()
    rpr = ship_r_pr(ship, st.upright.draft_m)[0] if r_pr_value is None else float(r_pr_value)
    t_phi = natural_roll_period(ship, st) if natural_period_s is None \
        else float(natural_period_s)
    if not (math.isfinite(t_phi) and t_phi > 0):
        raise InputError("natural roll period must be positive", field="natural_period_s",
                         value=t_phi)
    gmw = gm_on_waves(ship, st, cases.wave_length_m, cases.wave_height_m, C1_CREST_STEPS)
    gm_mean = gmw.mean(axis=1)
    dgm = 0.5 * (gmw.max(axis=1) - gmw.min(axis=1))
    v_pr = resonance_speed(cases.wave_length_m, gm_mean, st.gm_m, t_phi)
    v_s = ship.service_speed_kn * KNOT
    with np.errstate(invalid="ignore", divide="ignore"):
        small = (gm_mean > 0) & (dgm / np.where(gm_mean > 0, gm_mean, 1.0) < rpr)
    too_fast = np.where(np.isfinite(v_pr), v_pr > v_s, False)
    c_i = np.where(small | too_fast, 0.0, 1.0)
    c1 = float(np.sum(cases.weight * c_i))
    return C1Result(c1=c1, c1_limit=R_PR1, r_pr=rpr, gm_m=st.gm_m, natural_period_s=t_phi,
                    service_speed_m_s=v_s, weight=cases.weight, wave_length_m=cases.wave_length_m,
                    wave_height_m=cases.wave_height_m, gm_mean_m=gm_mean, delta_gm_m=dgm,
                    v_pr_m_s=v_pr, c_i=c_i)


# ----------------------------------------------------------------------------------------------
# Level 2, C2

def effective_wave_heights(lpp_m: float, hs_m, tz_s) -> np.ndarray:
    """Regular-wave height of Grim's effective wave for sea states (Bretschneider in Hs, Tz). [m]

    ``C2_EFFECTIVE_WAVE_FACTOR * 4 sigma_eff``, sigma_eff from
    :func:`polarguide.sea.waves.effective_wave_std` (length L, head or following seas).
    """
    from polarguide.sea import waves as W
    sig = W.effective_wave_std(lpp_m, hs_m, tz_s=tz_s, spectrum="bretschneider",
                               heading_rad=np.pi)
    return C2_EFFECTIVE_WAVE_FACTOR * 4.0 * np.asarray(sig, float)


@dataclass(frozen=True)
class C2Result:
    """SGISC Level 2 check C2 of one loading."""

    c2: float
    c2_limit: float
    threshold_deg: float
    conditions: list
    """One dict per speed/heading: label, speed_kn, heading_deg, c2 (weighted sum)."""
    hs_m: np.ndarray
    tz_s: np.ndarray
    weight: np.ndarray
    effective_wave_height_m: np.ndarray
    max_roll_deg: np.ndarray
    """Shape (7, n_hs, n_tz), NaN for cells of zero weight."""

    def to_dict(self, cells: bool = False) -> dict:
        """Summary dict; with ``cells`` also the per-sea-state heights and roll angles."""
        d = {"c2": self.c2, "c2_limit": self.c2_limit, "threshold_deg": self.threshold_deg,
             "conditions": self.conditions}
        if cells:
            d.update(hs_m=self.hs_m.tolist(), tz_s=self.tz_s.tolist(),
                     weight=self.weight.tolist(),
                     effective_wave_height_m=self.effective_wave_height_m.tolist(),
                     max_roll_deg=self.max_roll_deg.tolist())
        return d


def c2_conditions(service_speed_kn: float) -> list[tuple[str, float, float]]:
    """The seven C2 conditions: (label, speed [m s⁻¹], heading [rad]), heading pi = head seas."""
    vs = service_speed_kn * KNOT
    out = [(f"head {k:g} V_S", k * vs, math.pi) for k in C2_SPEED_FACTORS]
    out.append(("zero speed", 0.0, math.pi))
    out += [(f"following {k:g} V_S", k * vs, 0.0) for k in C2_SPEED_FACTORS]
    return out


def crest_phase_rate(lpp_m: float, speed_m_s, heading_rad):
    """Rate of the crest phase s = x_crest / L on a wave of length L, s per second. [s⁻¹]

    Head seas: crests run aft at c + V (negative rate); following seas: forward at c - V.
    """
    k = 2.0 * np.pi / lpp_m
    omega = np.sqrt(G * k)
    cos_mu = np.cos(heading_rad)
    return np.sign(cos_mu) * (omega - k * np.asarray(speed_m_s, float) * cos_mu) / (2.0 * np.pi)


def kn_wave_tables(ship, state, heel_rad, wave_height_m, crest) -> np.ndarray:
    """KN over heel x wave height x crest phase on waves of length L, balanced in sinkage and trim.

    The same quantity as :func:`polarguide.ship.hydrostatics.kn_wave_table`, balanced heel by heel
    with the previous heel's sinkage and trim as the starting point (a continuation that needs a
    few Newton steps per heel instead of many for the large heels and waves).

    Parameters
    ----------
    heel_rad : array_like
        Increasing heels from 0. [rad]
    wave_height_m : array_like
        Wave heights. [m]
    crest : array_like
        Crest positions as fractions of Lpp from the AP. [-]

    Returns
    -------
    numpy.ndarray
        KN of shape (n_heel, n_height, n_crest). [m]
    """
    L = ship.lpp_m
    hw = np.asarray(wave_height_m, float)
    xc = np.asarray(crest, float) * L
    zeta = H.wave_profile(ship.hull.x, hw[:, None], L, xc[None, :])
    heel = np.asarray(heel_rad, float)
    kn = np.empty((heel.size,) + zeta.shape[:-1])
    level = trim = None
    for i, h in enumerate(heel):
        eq = H.balance(ship.hull, state.volume_m3, state.lcg_m, h, zeta, level_guess_m=level,
                       tan_trim_guess=trim)
        if not eq.converged.all():
            j = int(np.nonzero(~eq.converged)[0].min())
            raise InputError(f"no equilibrium at heel {math.degrees(h):.1f} deg in a wave of "
                             f"height {hw[j]:.2f} m (length {L} m)", source=ship.name,
                             field="wave_height_m", value=float(hw[j]))
        level, trim = eq.level_m, eq.tan_trim
        kn[i] = H.kn_from_integrals(eq.integrals)
    return kn


def level2_c2(ship, loading: str, *, gm_m: float | None = None, cells=None,
              conditions=None, duration_roll_periods: float = C2_DURATION_ROLL_PERIODS,
              parallel: bool = True) -> C2Result:
    """SGISC Level 2 check C2: probability-weighted share of sea states with roll above 25 deg.

    For each non-empty cell of IACS Rec.34 (Hs, Tz), Grim's effective wave of length L gives a
    regular-wave height; the 1.5-DOF roll model (KN tables over heel x crest position, balanced
    in sinkage and trim) runs from a 5 deg initial roll for ``duration_roll_periods`` natural
    periods at each condition of :func:`c2_conditions`; a cell counts when the largest roll in
    the second half exceeds ``min(25 deg, angle of vanishing stability)``.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading : str
    gm_m : float, optional
        GM instead of the loading's. [m]
    cells : array_like of bool, optional
        Mask (17, 18) of the cells to simulate (tests); all non-zero cells by default. Cells
        left out count as C_j = 0.
    conditions : sequence of int, optional
        Indices into :func:`c2_conditions` to run (tests); all seven by default. C2 is then
        the mean over those run.
    duration_roll_periods : float
        Simulated time in natural roll periods. [-]
    parallel : bool
        numba threads over cases.

    Returns
    -------
    C2Result
    """
    from polarguide.roll import simulate_15dof

    st = _state(ship, loading, gm_m)
    L = ship.lpp_m
    tab = rec34_table()
    w = tab.weight
    mask = tab.occurrence > 0
    if cells is not None:
        mask = mask & np.asarray(cells, bool)
    conds = c2_conditions(ship.service_speed_kn)
    if conditions is not None:
        conds = [conds[i] for i in conditions]
    hs_grid, tz_grid = np.meshgrid(tab.hs_m, tab.tz_s, indexing="ij")
    h_eff = np.full(w.shape, np.nan)
    h_eff[mask] = effective_wave_heights(L, hs_grid[mask], tz_grid[mask])
    # threshold: 25 deg, or the angle of vanishing stability if smaller
    curve = H.full_stability_curve(ship.hull, st.volume_m3, st.lcg_m, st.kg_eff_m, 1.0)
    thr = math.radians(C2_ROLL_THRESHOLD_DEG)
    if math.isfinite(curve.vanishing_rad):
        thr = min(thr, curve.vanishing_rad)
    # KN tables on a height grid, interpolated to each cell's height
    heel_deg = np.arange(0.0, C2_HEEL_MAX_DEG + C2_HEEL_STEP_DEG / 2, C2_HEEL_STEP_DEG)
    crest = np.arange(C2_CREST_NODES) / C2_CREST_NODES
    hj = h_eff[mask]
    n_h = int(math.ceil((hj.max() if hj.size else 0.0) / C2_HEIGHT_STEP_M)) + 2
    h_grid = np.arange(n_h) * C2_HEIGHT_STEP_M
    kn = kn_wave_tables(ship, st, np.radians(heel_deg), h_grid, crest)
    pos = hj / C2_HEIGHT_STEP_M
    i0 = np.clip(np.floor(pos).astype(int), 0, n_h - 2)
    fw = (pos - i0)[:, None, None]
    kn_h = np.moveaxis(kn, 1, 0)                                      # (n_h, n_heel, n_crest)
    tables = (1.0 - fw) * kn_h[i0] + fw * kn_h[i0 + 1]               # (n_cells, n_heel, n_crest)
    tables[:, 0, :] = 0.0

    n_cell = hj.size
    mass = st.displacement_t * 1000.0
    speeds = sorted({round(v, 12) for _, v, _ in conds})
    props = {v: roll_properties(ship, st, v) for v in speeds}
    t_phi = props[speeds[0]].natural_period_s
    cols = {k: [] for k in ("ti", "inertia", "b1", "b2", "b3", "dt", "rate")}
    for _, v, mu in conds:
        p = props[round(v, 12)]
        rate = float(crest_phase_rate(L, v, mu))
        t_e = 1.0 / abs(rate) if rate != 0 else math.inf
        dt = min(p.natural_period_s, t_e) / C2_STEPS_PER_PERIOD
        cols["ti"].append(np.arange(n_cell))
        for k, val in (("inertia", p.inertia_kg_m2), ("b1", p.b1), ("b2", p.b2), ("b3", p.b3),
                       ("dt", dt), ("rate", rate)):
            cols[k].append(np.full(n_cell, val))
    cat = {k: np.concatenate(v) if v else np.zeros(0) for k, v in cols.items()}
    duration = duration_roll_periods * t_phi
    heel_max = math.radians(heel_deg[-1])
    if n_cell and conds:
        res = simulate_15dof(
            tables, np.radians(heel_deg), crest, inertia=cat["inertia"], mass=mass,
            kg_eff=st.kg_eff_m, capsize_angle=heel_max, dt=cat["dt"], duration=duration,
            table_index=cat["ti"].astype(np.int64), b1=cat["b1"], b2=cat["b2"], b3=cat["b3"],
            phi_0=math.radians(C2_INITIAL_ROLL_DEG), skip=0.5 * duration,
            crest_phase_rate=cat["rate"], parallel=parallel)
        max_roll = res.max_roll.reshape(len(conds), n_cell)
    else:
        max_roll = np.zeros((len(conds), n_cell))
    roll_grid = np.full((len(conds),) + w.shape, np.nan)
    out_conds = []
    sums = []
    for ci, (label, v, mu) in enumerate(conds):
        roll_grid[ci][mask] = np.degrees(max_roll[ci])
        c_j = (max_roll[ci] > thr).astype(float)
        s = float(np.sum(w[mask] * c_j))
        sums.append(s)
        out_conds.append({"label": label, "speed_kn": v / KNOT,
                          "heading_deg": math.degrees(mu), "c2": s,
                          "cells_exceeding": int(c_j.sum())})
    c2 = float(np.mean(sums)) if sums else 0.0
    return C2Result(c2=c2, c2_limit=R_PR2, threshold_deg=math.degrees(thr), conditions=out_conds,
                    hs_m=tab.hs_m, tz_s=tab.tz_s, weight=w, effective_wave_height_m=h_eff,
                    max_roll_deg=roll_grid)


# ----------------------------------------------------------------------------------------------
# ABS susceptibility

@dataclass(frozen=True)
class ABSResult:
    """ABS susceptibility (damped Mathieu test at wave length Lpp) of one loading."""

    susceptible: bool
    wave_length_m: float
    wave_height_m: float
    gm_m: float
    gm_mean_m: float
    gm_amplitude_m: float
    h: float
    natural_period_s: float
    speed_kn: np.ndarray
    zeta: np.ndarray
    frequency_ratio_head: np.ndarray
    frequency_ratio_following: np.ndarray
    unstable_head: np.ndarray
    unstable_following: np.ndarray

    def to_dict(self) -> dict:
        """Summary dict (the ``abs`` object of ``polarguide check --json``), speeds in knots."""
        v = self.speed_kn
        return {
            "susceptible": self.susceptible, "wave_length_m": self.wave_length_m,
            "wave_height_m": self.wave_height_m, "gm_m": self.gm_m,
            "gm_mean_m": self.gm_mean_m, "gm_amplitude_m": self.gm_amplitude_m,
            "h": self.h, "natural_period_s": self.natural_period_s,
            "zeta_min": float(np.min(self.zeta)), "zeta_max": float(np.max(self.zeta)),
            "unstable_speeds_kn": {"head": v[self.unstable_head].tolist(),
                                   "following": v[self.unstable_following].tolist()},
            "speed_step_kn": ABS_SPEED_STEP_KN,
        }


def abs_susceptibility(ship, loading: str, *, gm_m: float | None = None,
                       wave_height_m: float | None = None) -> ABSResult:
    """ABS susceptibility criterion: damped Mathieu instability at wave length Lpp.

    GM_m (mean) and GM_a (half the range) of the GM on the wave over crest positions give
    ``h = GM_a / GM_m`` and ``w_m = w_phi sqrt(GM_m / GM)``; for speeds 0..V_S (step
    ``ABS_SPEED_STEP_KN``) in head and following seas the encounter frequency and the damping
    at that speed enter :func:`polarguide.roll.mathieu_unstable`. Susceptible if unstable at
    any speed, or if GM_m <= 0.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    loading : str
    gm_m : float, optional
        GM instead of the loading's. [m]
    wave_height_m : float, optional
        Design wave height; ``ABS_DESIGN_WAVE_STEEPNESS * Lpp`` by default. [m]

    Returns
    -------
    ABSResult
    """
    from polarguide.roll import mathieu_unstable
    from polarguide.sea.waves import encounter_frequency

    st = _state(ship, loading, gm_m)
    L = ship.lpp_m
    hw = ABS_DESIGN_WAVE_STEEPNESS * L if wave_height_m is None else float(wave_height_m)
    gmw = gm_on_waves(ship, st, L, hw, ABS_CREST_STEPS)[0]
    gm_mean = float(gmw.mean())
    gm_amp = 0.5 * float(gmw.max() - gmw.min())
    n_v = int(math.floor(ship.service_speed_kn / ABS_SPEED_STEP_KN + 1e-9)) + 1
    v_kn = np.arange(n_v) * ABS_SPEED_STEP_KN
    if v_kn[-1] < ship.service_speed_kn - 1e-9:
        v_kn = np.append(v_kn, ship.service_speed_kn)
    v = v_kn * KNOT
    amp = math.radians(MATHIEU_ROLL_AMPLITUDE_DEG)
    props = [roll_properties(ship, st, float(s), roll_amplitude_rad=amp) for s in v]
    zeta = np.array([p.zeta for p in props])
    t_phi = props[0].natural_period_s
    omega = math.sqrt(G * 2.0 * math.pi / L)
    we_head = encounter_frequency(omega, v, math.pi)
    we_foll = encounter_frequency(omega, v, 0.0)
    if gm_mean <= 0 or st.gm_m <= 0:
        nan = np.full(v.size, np.nan)
        true = np.ones(v.size, bool)
        return ABSResult(True, L, hw, st.gm_m, gm_mean, gm_amp, math.inf, t_phi, v_kn, zeta,
                         nan, nan, true, true)
    w_m = 2.0 * math.pi / t_phi * math.sqrt(gm_mean / st.gm_m)
    h = gm_amp / gm_mean
    r_head = we_head / w_m
    r_foll = we_foll / w_m
    # encounter frequency 0 (riding the wave): no parametric excitation, stable if GM_min > 0
    ok = r_foll > 1e-6
    u_head = np.asarray(mathieu_unstable(r_head, h, zeta), bool)
    u_foll = np.zeros(v.size, bool)
    if ok.any():
        u_foll[ok] = np.asarray(mathieu_unstable(r_foll[ok], h, zeta[ok]), bool)
    u_foll[~ok] = gmw.min() <= 0
    return ABSResult(bool(u_head.any() or u_foll.any()), L, hw, st.gm_m, gm_mean, gm_amp, h,
                     t_phi, v_kn, zeta, r_head, r_foll, u_head, u_foll)


# ----------------------------------------------------------------------------------------------
# All checks together

@dataclass(frozen=True)
class CheckResult:
    """All parametric-roll checks of one loading."""

    ship: str
    loading: str
    level1: Level1Result
    c1: C1Result
    c2: C2Result | None
    abs: ABSResult

    @property
    def level2_vulnerable(self) -> bool | None:
        """Vulnerable at Level 2 unless C1 <= R_PR1 or C2 <= R_PR2 (None if C2 was skipped and
        C1 fails). RECALLED, UNVERIFIED: check the and/or against MSC.1/Circ.1627."""
        if self.c1.c1 <= self.c1.c1_limit:
            return False
        if self.c2 is None:
            return None
        return not self.c2.c2 <= self.c2.c2_limit

    def to_dict(self) -> dict:
        """The JSON object of ``polarguide check --json`` (interfaces section 3)."""
        l1 = self.level1.to_dict()
        c1 = self.c1.to_dict()
        return {
            "ship": self.ship, "loading": self.loading,
            "level1": l1,
            "level2": {
                "c1": self.c1.c1, "c1_limit": self.c1.c1_limit,
                "c2": None if self.c2 is None else self.c2.c2,
                "c2_limit": R_PR2, "vulnerable": self.level2_vulnerable,
                "r_pr": self.c1.r_pr, "natural_roll_period_s": self.c1.natural_period_s,
                "c1_cases": [{"wave_length_m": lam, "wave_height_m": hh, "weight": ww,
                              "gm_mean_m": gm, "delta_gm_m": dg, "v_pr_kn": (vp / KNOT
                                                                            if vp == vp else None),
                              "c_i": ci}
                             for lam, hh, ww, gm, dg, vp, ci in zip(
                                 c1["wave_length_m"], c1["wave_height_m"], c1["weight"],
                                 c1["gm_mean_m"], c1["delta_gm_m"], c1["v_pr_m_s"], c1["c_i"])],
                "c2_conditions": None if self.c2 is None else self.c2.conditions,
                "c2_threshold_deg": None if self.c2 is None else self.c2.threshold_deg,
            },
            "abs": self.abs.to_dict(),
            "constants": constants_dict(),
        }


USED_CONSTANTS = (
    "S_W", "R_PR_SHARP_BILGE", "R_PR_BASE", "R_PR_FACTOR_HIGH_CM", "R_PR_FACTOR_LOW_CM",
    "R_PR_CM_HIGH", "R_PR_CM_LOW", "R_PR_INTERP_SLOPE", "R_PR_INTERP_OFFSET",
    "R_PR_BILGE_KEEL_CAP", "LEVEL1_VALIDITY_LIMIT", "LEVEL1_LIGHT_DRAFT_FRACTION",
    "LEVEL1_MAX_CREST_SPACING", "R_PR1", "R_PR2", "C1_CREST_STEPS", "C2_ROLL_THRESHOLD_DEG",
    "C2_SPEED_FACTORS", "C2_EFFECTIVE_WAVE_FACTOR", "C2_INITIAL_ROLL_DEG", "C1_WAVE_CASES",
    "REC34_TABLE", "ABS_DESIGN_WAVE_STEEPNESS")
"""The registered constants the checks use (:data:`polarguide.constants.REGISTRY`)."""


def constants_dict() -> dict:
    """The constants the checks use, each with value, source and status (for the JSON)."""
    return {"constants": [REGISTRY[n].to_dict() for n in USED_CONSTANTS],
            "recalled": recalled_names(USED_CONSTANTS)}


def check(ship, loading: str, *, gm_m: float | None = None, c2: bool = True) -> CheckResult:
    """Run SGISC Level 1, Level 2 (C1, C2) and the ABS susceptibility check on one loading.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship or str or os.PathLike
        A loaded ship, a ship file or a shipped ship's name.
    loading : str
    gm_m : float, optional
        GM instead of the loading's. [m]
    c2 : bool
        Run C2 (the expensive part); ``False`` leaves it out.

    Returns
    -------
    CheckResult
    """
    if not hasattr(ship, "hull"):
        from polarguide.ship.model import load_ship

        ship = load_ship(ship)
    l1 = level1(ship, loading, gm_m=gm_m)
    r1 = level2_c1(ship, loading, gm_m=gm_m)
    r2 = level2_c2(ship, loading, gm_m=gm_m) if c2 else None
    ab = abs_susceptibility(ship, loading, gm_m=gm_m)
    return CheckResult(ship=ship.name, loading=loading, level1=l1, c1=r1, c2=r2, abs=ab)


# ----------------------------------------------------------------------------------------------
# Command line

def format_report(res: CheckResult) -> str:
    """A readable report of :func:`check` (knots and degrees)."""
    l1, c1, c2, ab = res.level1, res.c1, res.c2, res.abs
    yes = {True: "VULNERABLE", False: "not vulnerable", None: "undecided (C2 not run)"}
    lines = [f"Parametric roll checks: {res.ship}, loading {res.loading!r}", "",
             "IMO SGISC (MSC.1/Circ.1627) Level 1",
             f"  GM (calm water, corrected)       {l1.gm_m:9.3f} m",
             f"  delta GM1                        {l1.delta_gm_m:9.3f} m   "
             f"({'waterplane inertia at d_H, d_L' if l1.method == 'formula' else 'GM in waves'};"
             f" validity ratio {l1.validity_ratio:.3f})",
             f"  d_H / d / d_L                    {l1.d_high_m:.3f} / {l1.draft_m:.3f} / "
             f"{l1.d_low_m:.3f} m",
             f"  delta GM1 / GM                   {l1.ratio:9.4f}",
             f"  R_PR (C_m {l1.cm:.3f}, A_k {l1.bilge_keel_area_m2:.1f} m2)  {l1.r_pr:9.4f}",
             f"  Level 1: {yes[l1.vulnerable]}", "",
             "IMO SGISC Level 2",
             f"  natural roll period T_phi        {c1.natural_period_s:9.2f} s",
             f"  C1 = {c1.c1:.4f}  (standard <= {c1.c1_limit})",
             "     lambda [m]  H [m]    W_i     GM_w [m]  dGM [m]  V_PR [kn]  C_i"]
    for lam, hh, ww, gm, dg, vp, ci in zip(c1.wave_length_m, c1.wave_height_m, c1.weight,
                                           c1.gm_mean_m, c1.delta_gm_m, c1.v_pr_m_s, c1.c_i):
        vps = f"{vp / KNOT:9.2f}" if np.isfinite(vp) else "      n/a"
        lines.append(f"     {lam:9.1f} {hh:6.2f} {ww:9.6f} {gm:9.3f} {dg:8.3f} {vps}  {ci:3.0f}")
    if c2 is None:
        lines.append("  C2 not run")
    else:
        lines.append(f"  C2 = {c2.c2:.4f}  (standard <= {c2.c2_limit}; roll threshold "
                     f"{c2.threshold_deg:.1f} deg)")
        for c in c2.conditions:
            lines.append(f"     {c['label']:22s} {c['speed_kn']:6.2f} kn  C2 {c['c2']:.4f}  "
                         f"({c['cells_exceeding']} sea states above threshold)")
    lines.append(f"  Level 2: {yes[res.level2_vulnerable]}")
    lines += ["", "ABS susceptibility (damped Mathieu, wave length Lpp)",
              f"  wave height {ab.wave_height_m:.2f} m: GM_m {ab.gm_mean_m:.3f} m, GM_a "
              f"{ab.gm_amplitude_m:.3f} m, h = {ab.h:.3f}; damping ratio "
              f"{np.min(ab.zeta):.4f}..{np.max(ab.zeta):.4f}"]
    for name, mask in (("head", ab.unstable_head), ("following", ab.unstable_following)):
        lines.append(f"  unstable speeds, {name} seas: {speed_ranges(ab.speed_kn, mask)}")
    lines.append(f"  ABS: {'SUSCEPTIBLE' if ab.susceptible else 'not susceptible'}")
    rec = recalled_names(USED_CONSTANTS)
    if rec:
        lines += ["", f"Constants not verified against their texts ({len(rec)} of "
                  f"{len(USED_CONSTANTS)} used): check them against MSC.1/Circ.1627 and the ABS "
                  f"Guide before relying on a verdict."]
        for n in rec:
            c = REGISTRY[n]
            v = ", ".join(f"{x:g}" for x in c.value) if isinstance(c.value, tuple) else c.value
            lines.append(f"  {n} = {v} [{c.unit}]: {c.status}; {c.meaning}")
    return "\n".join(lines)


def speed_ranges(speed_kn, mask) -> str:
    """Contiguous runs of flagged speeds as text, e.g. ``"4.5..19.0, 24.0 kn"`` (``"none"``)."""
    v = np.asarray(speed_kn, float)
    m = np.asarray(mask, bool)
    runs, start = [], None
    for i in range(v.size + 1):
        on = i < v.size and m[i]
        if on and start is None:
            start = i
        elif not on and start is not None:
            a, b = v[start], v[i - 1]
            runs.append(f"{a:.1f}" if start == i - 1 else f"{a:.1f}..{b:.1f}")
            start = None
    return ", ".join(runs) + " kn" if runs else "none"
