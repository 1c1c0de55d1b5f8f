"""All checks of one loading together (SGISC Level 1, Level 2 C1 and C2, ABS) and their report,
with the constants used and their status.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from polarguide.constants import KNOT, REGISTRY, recalled_names
from polarguide.rules.abs_guide import ABSResult, abs_susceptibility
from polarguide.rules.sgisc import (
    C1Result,
    C2Result,
    Level1Result,
    level1,
    level2_c1,
    level2_c2,
)
from polarguide.rules.stability import R_PR2
from polarguide.ship.model import Ship, load_ship

__all__ = []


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


def check(ship: Ship | str | os.PathLike, loading: str, *, gm_m: float | None = None,
          c2: bool = True) -> CheckResult:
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


def speed_ranges(speed_kn: ArrayLike, mask: ArrayLike) -> str:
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
