"""What the regulatory checks share: the constants they use (read from
:data:`polarguide.constants.REGISTRY`, with their status there), the numerical settings (project
choices, not regulation), the loading's state and particulars, GM in waves with heave and trim
balanced, and the roll inertia, period and damping (the one place that talks to
:mod:`polarguide.hydro.damping`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from polarguide.constants import const
from polarguide.errors import InputError
from polarguide.hydro import damping as DMP  # noqa: N812
from polarguide.ship import hydrostatics as H
from polarguide.ship import sections

if TYPE_CHECKING:
    from polarguide.ship.model import Ship

__all__ = []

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


def full_load_draft(ship: Ship) -> float:
    """The deepest midship draft over the ship's loadings, taken as the full-load draft. [m]"""
    return max(H.resolve_loading(ship, ld.name).upright.draft_m for ld in ship.loadings)


def midship_coefficient(ship: Ship, draft_m: float) -> float:
    """Midship-section coefficient C_m = A_M / (B d) at a midship draft. [-]"""
    return sections.midship_coefficient(ship.hull, ship.lpp_m, ship.breadth_m, draft_m)


def bilge_keel_area(ship: Ship) -> float:
    """Total projected bilge-keel area A_k (both sides), 0 without appendages. [m²]"""
    return 0.0 if ship.appendages is None else float(ship.appendages.bilge_keel_area_total_m2)


# ----------------------------------------------------------------------------------------------
# GM in waves

def gm_on_waves(ship: Ship, state: H.LoadingState, wave_length_m: ArrayLike,
                wave_height_m: ArrayLike, n_crest: int,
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
    from polarguide.hydro.bem import (
        ship_roll_radiation,  # imported on use: capytaine is optional
    )

    if not (math.isfinite(state.gm_m) and state.gm_m > 0):
        return None
    return ship_roll_radiation(ship, state.name, mass_kg, kxx_m, state.gm_m, state.kg_m)


def natural_roll_period(ship: Ship, state: H.LoadingState) -> float:
    """Calm-water natural roll period with added inertia (:mod:`polarguide.hydro.damping`). [s]"""
    return _inertia_and_period(ship, state)[1]


def roll_properties(ship: Ship, state: H.LoadingState, speed_m_s: float = 0.0, *,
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
