"""Constants: physical constants (SI) and the registry of regulatory and empirical constants.

Every regulatory or empirical constant the package uses is defined here once, as a
:class:`Constant` with its value, unit, source and **status**: whether the value was verified
against the text that defines it, or recalled (from memory, a third-party implementation or a
secondary source) and not yet verified. The modules read the values from here; ``polarguide
check``, the JSON outputs, the monitor's implied GM, the Circ.1228 overlay and the printed
sheets show the status of every recalled value they use (:func:`recalled_note`).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

G = 9.80665
"""Standard gravity. [m s⁻²]"""

RHO_SEAWATER = 1025.0
"""Density of sea water. [kg m⁻³]"""

NU_SEAWATER = 1.14e-6
"""Kinematic viscosity of sea water at about 15 °C (as in Kawahara et al. 2009's code). [m² s⁻¹]"""

KNOT = 1852.0 / 3600.0
"""One knot. [m s⁻¹]"""

# ----------------------------------------------------------------------------------------------
# status of a constant

VERIFIED = "verified"
"""Read in the text that defines it."""
RECALLED = "recalled"
"""From memory; not confirmed in any source at hand."""
THIRD_PARTY = "third-party"
"""Found only in a third-party implementation or paper, not in the defining text."""
CHECKED = "checked"
"""Recalled, then confirmed numerically (consistency with an independently recalled source);
not read in the defining text."""
PRODUCT = "product choice"
"""No regulatory value exists; the value is this package's choice, stated as such."""

STATUS_WORDS = {
    VERIFIED: "verified against the text",
    RECALLED: "recalled, not verified against the text",
    THIRD_PARTY: "found in a third-party implementation only, not verified against the text",
    CHECKED: "recalled and checked for consistency, not verified against the text",
    PRODUCT: "a product choice: the text gives no value",
}


@dataclass(frozen=True)
class Constant:
    """One regulatory or empirical constant with its provenance.

    Attributes
    ----------
    name : str
        The name the code uses.
    value : object
        The value (a number, a tuple of numbers or, for a table, its file under ``data/tables``).
    unit : str
        Unit in brackets form, ``"-"`` for dimensionless.
    source : str
        The text that defines it (and where the value was found).
    status : str
        One of :data:`VERIFIED`, :data:`RECALLED`, :data:`THIRD_PARTY`, :data:`CHECKED`,
        :data:`PRODUCT`.
    meaning : str
        What it is, in a line.
    """

    name: str
    value: object
    unit: str
    source: str
    status: str
    meaning: str

    @property
    def recalled(self) -> bool:
        """True when the value has not been verified against the defining text."""
        return self.status in (RECALLED, THIRD_PARTY, CHECKED)

    def to_dict(self) -> dict:
        """JSON-ready form (tuples as lists)."""
        v = list(self.value) if isinstance(self.value, tuple) else self.value
        return {"name": self.name, "value": v, "unit": self.unit, "source": self.source,
                "status": self.status, "status_words": STATUS_WORDS[self.status],
                "meaning": self.meaning}


_SGISC = "IMO MSC.1/Circ.1627 (second generation intact stability criteria), parametric roll"
_SGISC_3P = _SGISC + "; the value also appears in a third-party SGISC implementation"
_CIRC1228 = "IMO MSC.1/Circ.1228 (guidance to the master for avoiding dangerous situations)"
_IS_CODE = "IMO IS Code 2008 (MSC.267(85)), Part A, 2.3.4 (severe wind and rolling criterion)"

REGISTRY: dict[str, Constant] = {c.name: c for c in (
    # SGISC Level 1
    Constant("S_W", 0.0167, "-", _SGISC_3P, THIRD_PARTY,
             "Level 1 standard wave steepness: wave length L, height L S_W"),
    Constant("R_PR_SHARP_BILGE", 1.87, "-", _SGISC_3P, THIRD_PARTY,
             "Level 1 R_PR of a ship with a sharp bilge"),
    Constant("R_PR_BASE", 0.17, "-", _SGISC_3P, THIRD_PARTY,
             "Level 1 R_PR without bilge keels"),
    Constant("R_PR_FACTOR_HIGH_CM", 0.425, "-", _SGISC_3P, THIRD_PARTY,
             "Level 1 R_PR bilge-keel factor for C_m >= 0.96"),
    Constant("R_PR_FACTOR_LOW_CM", 0.2125, "-", _SGISC_3P, THIRD_PARTY,
             "Level 1 R_PR bilge-keel factor for C_m <= 0.94"),
    Constant("R_PR_CM_HIGH", 0.96, "-", _SGISC_3P, THIRD_PARTY,
             "upper midship-coefficient bound of the R_PR interpolation"),
    Constant("R_PR_CM_LOW", 0.94, "-", _SGISC_3P, THIRD_PARTY,
             "lower midship-coefficient bound of the R_PR interpolation"),
    Constant("R_PR_INTERP_SLOPE", 10.625, "-", _SGISC_3P, THIRD_PARTY,
             "slope of the R_PR bilge-keel factor 10.625 C_m - 9.775 between the bounds"),
    Constant("R_PR_INTERP_OFFSET", 9.775, "-", _SGISC_3P, THIRD_PARTY,
             "offset of the R_PR bilge-keel factor 10.625 C_m - 9.775 between the bounds"),
    Constant("R_PR_BILGE_KEEL_CAP", 4.0, "-", _SGISC_3P, THIRD_PARTY,
             "cap on the bilge-keel term 100 A_k / (L B) of R_PR"),
    Constant("LEVEL1_VALIDITY_LIMIT", 1.0, "-", _SGISC_3P, THIRD_PARTY,
             "the waterplane-inertia formula of Level 1 holds when (V_D - V)/(A_W (D - d)) >= this"),
    Constant("LEVEL1_LIGHT_DRAFT_FRACTION", 0.25, "-", _SGISC_3P, THIRD_PARTY,
             "Level 1 low draft d_L = d - min(d - 0.25 d_full, L S_W / 2)"),
    Constant("LEVEL1_MAX_CREST_SPACING", 0.1, "-", _SGISC, RECALLED,
             "largest crest spacing of Level 1's GM-in-waves route, as a fraction of L"),
    # SGISC Level 2
    Constant("R_PR1", 0.06, "-", _SGISC, RECALLED, "Level 2 standard of C1"),
    Constant("R_PR2", 0.025, "-", _SGISC, RECALLED, "Level 2 standard of C2"),
    Constant("C1_CREST_STEPS", 10, "-", _SGISC, RECALLED,
             "C1: crest positions per wavelength (0.1 lambda spacing)"),
    Constant("C2_ROLL_THRESHOLD_DEG", 25.0, "deg", _SGISC, RECALLED,
             "C2: a sea state counts when the maximum roll exceeds this angle"),
    Constant("C2_SPEED_FACTORS", (1.0, 0.866, 0.5), "-", _SGISC, RECALLED,
             "C2: speeds K V_S of head and following seas (zero speed added once)"),
    Constant("C2_EFFECTIVE_WAVE_FACTOR", 1.0, "-", _SGISC, RECALLED,
             "C2: multiplier on the effective wave height 4 sigma_eff (a factor such as 0.7 "
             "may stand in the text; 1.0 until it is read)"),
    Constant("C2_INITIAL_ROLL_DEG", 5.0, "deg", _SGISC, RECALLED,
             "C2: initial roll of each simulation"),
    Constant("C1_WAVE_CASES", "sgisc_pr_level2_c1_wave_cases.csv", "-", _SGISC, CHECKED,
             "C1: the 16 regular-wave cases (Tz, weight, length, height); the weights equal the "
             "column sums of the Rec.34 table below to six decimals"),
    Constant("REC34_TABLE", "iacs_rec34_north_atlantic.csv", "occurrences per 100,000",
             "IACS Recommendation No. 34, North Atlantic scatter table (also DNV-RP-C205 "
             "Table C-2)", CHECKED,
             "C2: the wave scatter table; its column sums equal the C1 weights above"),
    # ABS
    Constant("ABS_DESIGN_WAVE_STEEPNESS", 0.0167, "-",
             "ABS Guide for the Assessment of Parametric Roll Resonance (2004), Section 3; the "
             "SGISC standard steepness stands in for the Guide's design height", RECALLED,
             "ABS susceptibility: design wave height over Lpp (wave length Lpp)"),
    # IMO rolling period (monitor's implied GM, damping's speed scaling)
    Constant("IMO_ROLL_C0", 0.373, "-", _IS_CODE, RECALLED,
             "constant term of the roll coefficient C = 0.373 + 0.023 B/d - 0.043 L_wl/100"),
    Constant("IMO_ROLL_C_BD", 0.023, "-", _IS_CODE, RECALLED,
             "coefficient of B/d in the roll coefficient C"),
    Constant("IMO_ROLL_C_L", -0.043, "-", _IS_CODE, RECALLED,
             "coefficient of L_wl/100 (L_wl in m) in the roll coefficient C"),
    Constant("SLOPE_EFFECTIVENESS_INTERCEPT", 0.73, "-", _IS_CODE, RECALLED,
             "effective wave slope coefficient r = 0.73 + 0.6 OG/d of the weather criterion"),
    Constant("SLOPE_EFFECTIVENESS_OG", 0.6, "-", _IS_CODE, RECALLED,
             "coefficient of OG/d in the effective wave slope coefficient r"),
    # Circ.1228 screening
    Constant("CIRC1228_PARAMETRIC_RATIO", 0.5, "-", _CIRC1228, RECALLED,
             "parametric roll when TE is nearly equal to this times TR"),
    Constant("CIRC1228_SYNCHRONOUS_RATIO", 1.0, "-", _CIRC1228, RECALLED,
             "synchronous roll when TE is nearly equal to this times TR"),
    Constant("CIRC1228_TOLERANCE", 0.10, "-", _CIRC1228 + ": 'nearly equal' has no number there",
             PRODUCT, "relative tolerance on 'TE nearly equal to TR (or TR/2)'"),
    Constant("CIRC1228_HIGH_WAVES_TE_TW", (1.8, 3.0), "-", _CIRC1228, RECALLED,
             "successive high waves: the band of TE/TW"),
    Constant("CIRC1228_HIGH_WAVES_LENGTH_L", 0.8, "-", _CIRC1228, RECALLED,
             "successive high waves apply when the wave length exceeds this times L"),
    Constant("CIRC1228_HIGH_WAVES_HS_L", 0.04, "-", _CIRC1228, RECALLED,
             "successive high waves apply when Hs exceeds this times L"),
    Constant("CIRC1228_SURF_RIDING", 1.8, "kn m^-1/2", _CIRC1228 + " (figure 2; the axis "
             "V/sqrt(L) recalled)", RECALLED,
             "surf-riding and broaching when V cos(180 - alpha) > 1.8 sqrt(L)"),
    # exposure time of the zones
    Constant("EXPOSURE_H", 1.0, "h", "IMO MSC.1/Circ.1627, chapter 4 (operational guidance: "
             "short-term failure rates over an exposure)", RECALLED,
             "default exposure time of the zone rule"),
    # empirical: the sample case of the damping regression (a third-party port's unit-test value)
    Constant("IKEDA_SAMPLE_B44_HAT", 0.010156, "-",
             "Kawahara, Maekawa & Ikeda (STAB 2009); the value is the unit-test value of a "
             "third-party Python port of the authors' Fortran (rolldecay-estimators), "
             "reproduced by an independent implementation of the paper's formulas", THIRD_PARTY,
             "nondimensional roll damping of the sample ship L/B 6, B/d 4, Cb 0.65, Cm 0.98, "
             "OG/d -0.2, roll 10 deg, omega_hat 0.6, bilge keels 0.025 B x 0.2 L"),
)}


def const(name: str) -> Any:
    """The value of a registered constant (raises KeyError for an unknown name)."""
    return REGISTRY[name].value


def recalled_names(names: Iterable[str]) -> list[str]:
    """The names among ``names`` whose values are not verified against their texts."""
    return [n for n in names if REGISTRY[n].recalled]


def recalled_note(names: Iterable[str], what: str = "") -> str:
    """One line naming the recalled constants among ``names``, or "" when every one is verified.

    Parameters
    ----------
    names : iterable of str
        Registered constant names a result used.
    what : str, optional
        What the constants feed, e.g. ``"the implied GM"``.

    Returns
    -------
    str
    """
    rec = recalled_names(names)
    if not rec:
        return ""
    head = f"{what}: " if what else ""
    return (f"{head}uses recalled constants, not verified against their texts "
            f"({', '.join(rec)}; see the constants table)")


def registry_table() -> list[dict]:
    """Every registered constant as a JSON-ready dict, in registry order."""
    return [c.to_dict() for c in REGISTRY.values()]
