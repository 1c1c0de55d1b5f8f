"""Roll damping: simplified Ikeda method with speed corrections, equivalent linear damping, roll period.

Simplified Ikeda method: Y. Kawahara, K. Maekawa, Y. Ikeda, "A simple prediction formula of roll
damping of conventional cargo ships on the basis of Ikeda's method and its limitation", STAB 2009,
pp. 387-398 (methods-reference §9).  Components are nondimensional,
``B44_hat = B44 / (rho Vol B^2) * sqrt(B / (2 g))`` with ``Vol = Cb L B d``.

Conventions: SI units; ``og_m`` is the distance from the calm waterline down to the roll axis (the
centre of gravity), **positive downwards**, so ``og_m = draft - KG`` and a container ship with its CG
above the waterline has ``og_m < 0``.  Roll amplitudes are in radians at this interface (the paper's
bilge-keel regression works in degrees; the conversion is internal).
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import nnls

from polarguide.constants import G, NU_SEAWATER, RHO_SEAWATER, const
from polarguide.errors import InputError, ValidityRangeWarning

if TYPE_CHECKING:
    from polarguide.ship.model import Ship

__all__ = [
    "IKEDA_VALIDITY", "check_ikeda_validity", "IkedaDamping", "ikeda_damping",
    "friction_hat", "wave_hat", "eddy_hat", "bilge_keel_hat",
    "friction_speed_factor", "wave_speed_factor", "eddy_speed_factor", "lift_hat", "lift_kappa",
    "b44_from_hat", "b44_hat_from_b44", "zeta_from_b44_hat", "zeta_from_b44",
    "equivalent_linear_b44", "fit_damping_coefficients",
    "added_roll_inertia", "imo_roll_coefficient", "imo_roll_period", "natural_roll_period",
    "RollDampingEstimate", "roll_damping_from_particulars",
]

IKEDA_VALIDITY = {
    "cb": (0.5, 0.85),
    "b_over_d": (2.5, 4.5),
    "og_over_d": (-1.5, 0.2),
    "cm": (0.9, 0.99),
    "bbk_over_b": (0.01, 0.06),
    "lbk_over_l": (0.05, 0.4),
    "omega_hat": (-np.inf, 1.0),
}
"""Ranges of the regression formulas (Kawahara et al. 2009, eqs. 24, 31, 38; methods-reference §1)."""


def check_ikeda_validity(*, cb: ArrayLike, b_over_d: ArrayLike, og_over_d: ArrayLike,
                         cm: ArrayLike, omega_hat: ArrayLike, bbk_over_b: ArrayLike | None = None,
                         lbk_over_l: ArrayLike | None = None, stacklevel: int = 2) -> list[str]:
    """Warn (:class:`~polarguide.errors.ValidityRangeWarning`) for every parameter outside its range.

    Parameters
    ----------
    cb, b_over_d, og_over_d, cm, omega_hat : array_like
        Block coefficient, breadth/draft, OG/draft (OG positive down), midship coefficient and
        nondimensional roll frequency ``omega sqrt(B/(2g))``. [-]
    bbk_over_b, lbk_over_l : array_like, optional
        Bilge-keel breadth/B and length/L; not checked when None (no bilge keels). [-]
    stacklevel : int
        Passed to :func:`warnings.warn`.

    Returns
    -------
    list of str
        Names of the parameters outside their range.
    """
    values = {"cb": cb, "b_over_d": b_over_d, "og_over_d": og_over_d, "cm": cm, "omega_hat": omega_hat,
              "bbk_over_b": bbk_over_b, "lbk_over_l": lbk_over_l}
    out = []
    for name, value in values.items():
        if value is None:
            continue
        v = np.asarray(value, dtype=float)
        lo, hi = IKEDA_VALIDITY[name]
        bad = (v < lo - 1e-9) | (v > hi + 1e-9)
        if np.any(bad):
            shown = f"{float(v):.4g}" if v.ndim == 0 else f"{v[bad].min():.4g}..{v[bad].max():.4g}"
            rng = f"<= {hi:g}" if np.isinf(lo) else f"{lo:g}..{hi:g}"
            warnings.warn(f"simplified Ikeda damping: {name} = {shown} is outside the range {rng} "
                          f"of Kawahara et al. (2009)", ValidityRangeWarning, stacklevel=stacklevel + 1)
            out.append(name)
    return out


# ------------------------------------------------------------------------------------------------
# zero-speed components (methods-reference §9.2 - 9.5)
def _omega_hat(omega, breadth):
    return omega * np.sqrt(breadth / (2.0 * G))


def _hat_factor(lpp, breadth, draft, cb):
    """1/(rho Vol B^2) * sqrt(B/2g) without rho (it cancels in every component)."""
    return np.sqrt(breadth / (2.0 * G)) / (cb * lpp * breadth * draft * breadth**2)


def friction_hat(lpp_m: ArrayLike, breadth_m: ArrayLike, draft_m: ArrayLike, cb: ArrayLike,
                 og_m: ArrayLike, phi_a_rad: ArrayLike, omega_rad_s: ArrayLike,
                 nu: float = NU_SEAWATER) -> np.ndarray:
    """Frictional component (Kato), ``B_F_hat`` at zero speed (eqs. 20-23). [-]

    Parameters
    ----------
    lpp_m, breadth_m, draft_m : array_like
        Length, breadth, draft. [m]
    cb : array_like
        Block coefficient. [-]
    og_m : array_like
        Waterline to roll axis, positive down. [m]
    phi_a_rad : array_like
        Roll amplitude. [rad]
    omega_rad_s : array_like
        Roll frequency. [rad s⁻¹]
    nu : float
        Kinematic viscosity. [m² s⁻¹]
    """
    lpp, b, d, cb, og, phi, om = (np.asarray(a, dtype=float)
                                  for a in (lpp_m, breadth_m, draft_m, cb, og_m, phi_a_rad, omega_rad_s))
    r_f = ((0.887 + 0.145 * cb) * (1.7 * d + cb * b) - 2.0 * og) / np.pi
    s_f = lpp * (1.75 * d + cb * b)
    period = 2.0 * np.pi / om
    c_f = 1.328 * (3.22 * r_f**2 * phi**2 / (period * nu)) ** -0.5
    b_f = 4.0 / (3.0 * np.pi) * s_f * r_f**3 * phi * om * c_f  # without rho
    return b_f * _hat_factor(lpp, b, d, cb)


def wave_hat(b_over_d: ArrayLike, cb: ArrayLike, cm: ArrayLike, og_over_d: ArrayLike,
             omega_hat: ArrayLike) -> np.ndarray:
    """Wave component ``B_W_hat`` at zero speed (eq. 24). [-]

    Parameters
    ----------
    b_over_d, cb, cm, og_over_d, omega_hat : array_like
        Breadth/draft, block and midship coefficients, OG/draft (positive down), ``omega sqrt(B/2g)``. [-]
    """
    x1, x2, x3 = (np.asarray(a, dtype=float) for a in (b_over_d, cb, cm))
    x4 = 1.0 - np.asarray(og_over_d, dtype=float)
    x5 = np.asarray(omega_hat, dtype=float)
    a111 = -0.002222 * x1**3 + 0.040871 * x1**2 - 0.286866 * x1 + 0.599424
    a112 = 0.010185 * x1**3 - 0.161176 * x1**2 + 0.904989 * x1 - 1.641389
    a113 = -0.015422 * x1**3 + 0.220371 * x1**2 - 1.084987 * x1 + 1.834167
    a121 = -0.0628667 * x1**4 + 0.4989259 * x1**3 + 0.52735 * x1**2 - 10.7918672 * x1 + 16.616327
    a122 = 0.1140667 * x1**4 - 0.8108963 * x1**3 - 2.2186833 * x1**2 + 25.1269741 * x1 - 37.7729778
    a123 = -0.0589333 * x1**4 + 0.2639704 * x1**3 + 3.1949667 * x1**2 - 21.8126569 * x1 + 31.4113508
    a124 = 0.0107667 * x1**4 + 0.0018704 * x1**3 - 1.2494083 * x1**2 + 6.9427931 * x1 - 10.2018992
    a131 = 0.192207 * x1**3 - 2.787462 * x1**2 + 12.507855 * x1 - 14.764856
    a132 = -0.350563 * x1**3 + 5.222348 * x1**2 - 23.974852 * x1 + 29.007851
    a133 = 0.237096 * x1**3 - 3.535062 * x1**2 + 16.368376 * x1 - 20.539908
    a134 = -0.067119 * x1**3 + 0.966362 * x1**2 - 4.407535 * x1 + 5.894703
    a11 = a111 * x2**2 + a112 * x2 + a113
    a12 = a121 * x2**3 + a122 * x2**2 + a123 * x2 + a124
    a13 = a131 * x2**3 + a132 * x2**2 + a133 * x2 + a134
    aa111 = 17.945 * x1**3 - 166.294 * x1**2 + 489.799 * x1 - 493.142
    aa112 = -25.507 * x1**3 + 236.275 * x1**2 - 698.683 * x1 + 701.494
    aa113 = 9.077 * x1**3 - 84.332 * x1**2 + 249.983 * x1 - 250.787
    aa121 = -16.872 * x1**3 + 156.399 * x1**2 - 460.689 * x1 + 463.848
    aa122 = 24.015 * x1**3 - 222.507 * x1**2 + 658.027 * x1 - 660.665
    aa123 = -8.56 * x1**3 + 79.549 * x1**2 - 235.827 * x1 + 236.579
    aa11 = aa111 * x2**2 + aa112 * x2 + aa113
    aa12 = aa121 * x2**2 + aa122 * x2 + aa123
    aa1 = (aa11 * x3 + aa12) * (1.0 - x4) + 1.0
    a1 = (a11 * x4**2 + a12 * x4 + a13) * aa1
    a2 = -1.402 * x4**3 + 7.189 * x4**2 - 10.993 * x4 + 9.45
    a31 = (-7686.0287 * x2**6 + 30131.5678 * x2**5 - 49048.9664 * x2**4 + 42480.7709 * x2**3
           - 20665.147 * x2**2 + 5355.2035 * x2 - 577.8827)
    a32 = (61639.9103 * x2**6 - 241201.0598 * x2**5 + 392579.5937 * x2**4 - 340629.4699 * x2**3
           + 166348.6917 * x2**2 - 43358.7938 * x2 + 4714.7918)
    a33 = (-130677.4903 * x2**6 + 507996.2604 * x2**5 - 826728.7127 * x2**4 + 722677.104 * x2**3
           - 358360.7392 * x2**2 + 95501.4948 * x2 - 10682.8619)
    a34 = (-110034.6584 * x2**6 + 446051.22 * x2**5 - 724186.4643 * x2**4 + 599411.9264 * x2**3
           - 264294.7189 * x2**2 + 58039.7328 * x2 - 4774.6414)
    a35 = (709672.0656 * x2**6 - 2803850.2395 * x2**5 + 4553780.5017 * x2**4 - 3888378.9905 * x2**3
           + 1839829.259 * x2**2 - 457313.6939 * x2 + 46600.823)
    a36 = (-822735.9289 * x2**6 + 3238899.7308 * x2**5 - 5256636.5472 * x2**4 + 4500543.147 * x2**3
           - 2143487.3508 * x2**2 + 538548.1194 * x2 - 55751.1528)
    a37 = (299122.8727 * x2**6 - 1175773.1606 * x2**5 + 1907356.1357 * x2**4 - 1634256.8172 * x2**3
           + 780020.9393 * x2**2 - 196679.7143 * x2 + 20467.0904)
    aa311 = ((-17.102 * x2**3 + 41.495 * x2**2 - 33.234 * x2 + 8.8007) * x4
             + 36.566 * x2**3 - 89.203 * x2**2 + 71.8 * x2 - 18.108)
    aa31 = (-0.3767 * x1**3 + 3.39 * x1**2 - 10.356 * x1 + 11.588) * aa311
    aa32 = -0.0727 * x1**2 + 0.7 * x1 - 1.2818
    x6 = x4 - aa32
    aa3 = aa31 * (-1.05584 * x6**9 + 12.688 * x6**8 - 63.70534 * x6**7 + 172.84571 * x6**6
                  - 274.05701 * x6**5 + 257.68705 * x6**4 - 141.40915 * x6**3 + 44.13177 * x6**2
                  - 7.1654 * x6 - 0.0495 * x1**2 + 0.4518 * x1 - 0.61655)
    a3 = (a31 * x4**6 + a32 * x4**5 + a33 * x4**4 + a34 * x4**3 + a35 * x4**2 + a36 * x4 + a37
          + aa3)
    return a1 / x5 * np.exp(-a2 * (np.log(x5) - a3) ** 2 / 1.44)


def eddy_hat(b_over_d: ArrayLike, cb: ArrayLike, cm: ArrayLike, og_over_d: ArrayLike,
             omega_hat: ArrayLike, phi_a_rad: ArrayLike) -> np.ndarray:
    """Eddy-making component ``B_E_hat`` at zero speed (eq. 31). [-]

    Parameters
    ----------
    b_over_d, cb, cm, og_over_d, omega_hat : array_like
        As in :func:`wave_hat` (here x4 = OG/d itself). [-]
    phi_a_rad : array_like
        Roll amplitude. [rad]
    """
    x1, x2, x3, x4 = (np.asarray(a, dtype=float) for a in (b_over_d, cb, cm, og_over_d))
    a_e = ((-0.0182 * x2 + 0.0155) * (x1 - 1.8) ** 3 - 79.414 * x2**4 + 215.695 * x2**3
           - 215.883 * x2**2 + 93.894 * x2 - 14.848)
    b_e1 = ((-0.2 * x1 + 1.6) * (3.98 * x2 - 5.1525) * x4
            * ((0.9717 * x2**2 - 1.55 * x2 + 0.723) * x4 + (0.04567 * x2 + 0.9408)))
    b_e2 = (0.25 * x4 + 0.95) * x4 - 219.2 * x2**3 + 443.7 * x2**2 - 283.3 * x2 + 59.6
    b_e3 = (46.5 - 15.0 * x1) * x2 + 11.2 * x1 - 28.6
    c_r = a_e * np.exp(b_e1 + b_e2 * x3**b_e3)
    return 4.0 * np.asarray(omega_hat) * np.asarray(phi_a_rad) / (3.0 * np.pi * x2 * x1**3) * c_r


def bilge_keel_hat(b_over_d: ArrayLike, cb: ArrayLike, cm: ArrayLike, og_over_d: ArrayLike,
                   omega_hat: ArrayLike, phi_a_rad: ArrayLike, bbk_over_b: ArrayLike,
                   lbk_over_l: ArrayLike) -> np.ndarray:
    """Bilge-keel component ``B_BK_hat`` (eq. 38); 0 without bilge keels. [-]

    Parameters
    ----------
    b_over_d, cb, cm, og_over_d, omega_hat : array_like
        As in :func:`eddy_hat`. [-]
    phi_a_rad : array_like
        Roll amplitude (the regression uses degrees; converted here). [rad]
    bbk_over_b, lbk_over_l : array_like
        Bilge-keel breadth / B and length (each side) / L. [-]
    """
    x1, x2, x3, x4, x5, x7, x8 = (np.asarray(a, dtype=float) for a in
                                  (b_over_d, cb, cm, og_over_d, omega_hat, bbk_over_b, lbk_over_l))
    x6 = np.degrees(np.asarray(phi_a_rad, dtype=float))
    f1 = (-0.3651 * x2 + 0.3907) * (x1 - 2.83) ** 2 - 2.21 * x2 + 2.632
    f2 = 0.00255 * x6**2 + 0.122 * x6 + 0.4794
    f3 = (-0.8913 * x7**2 - 0.0733 * x7) * x8**2 + (5.2857 * x7**2 - 0.01185 * x7 + 0.00189) * x8
    b1 = (5.0 * x7 + 0.3 * x1 - 0.2 * x8 + 0.00125 * x6**2 - 0.0425 * x6 - 1.86) * x4
    b2 = -15.0 * x7 + 1.2 * x2 - 0.1 * x1 - 0.0657 * x4**2 + 0.0586 * x4 + 1.6164
    b3 = 2.5 * x4 + 15.75
    out = f1 * f2 * f3 * np.exp(b1 + b2 * x3**b3) * x5
    return np.where((x7 > 0) & (x8 > 0), out, 0.0)  # f3(0) != 0 would leave damping without keels


# ------------------------------------------------------------------------------------------------
# forward speed (methods-reference §9.7)
def friction_speed_factor(omega_rad_s: ArrayLike, speed_m_s: ArrayLike,
                          lpp_m: ArrayLike) -> np.ndarray:
    """``B_F(V)/B_F0 = 1 + 4.1 V/(omega L)`` (Ikeda). [-]"""
    return 1.0 + 4.1 * np.asarray(speed_m_s, float) / (np.asarray(omega_rad_s, float) * lpp_m)


def wave_speed_factor(omega_rad_s: ArrayLike, speed_m_s: ArrayLike, draft_m: ArrayLike, *,
                      form: str = "ikeda", ratio_max: float | None = None) -> np.ndarray:
    """Speed factor of the wave component, ``B_W(V)/B_W0``.

    With ``Omega = omega V/g``, ``zeta_d = omega^2 d/g``, ``A1 = 1 + zeta_d^-1.2 exp(-2 zeta_d)``,
    ``A2 = 0.5 + zeta_d^-1 exp(-2 zeta_d)``:

    * ``form="ikeda"`` (default): ``0.5 [(A2 + 1) + (A2 - 1) tanh(20(Omega - 0.3))
      + (2 A1 - A2 - 1) exp(-150 (Omega - 0.25)^2)]``, which is 1 at low speed, about A1 at
      Omega = 0.25 and tends to A2 at high speed (Ikeda's wave-damping speed correction as given in
      ITTC 7.5-02-07-04.5, as recalled; not read in a primary source here).
    * ``form="port"``: the variant of methods-reference §9.7 and the rolldecay-estimators port, with
      ``(A1 + 1)`` in place of the first ``(A2 + 1)``; it does *not* tend to 1 as V -> 0 (e.g. 1.4 for
      the Kawahara sample), so it would make damping jump between V = 0 and a crawl.

    At V = 0 the factor is exactly 1 in both forms (the zero-speed value is reproduced).

    Parameters
    ----------
    omega_rad_s : array_like
        Roll frequency. [rad s⁻¹]
    speed_m_s : array_like
        Ship speed. [m s⁻¹]
    draft_m : array_like
        Draft. [m]
    form : {"ikeda", "port"}
        Which formula, see above.
    ratio_max : float, optional
        Cap on the factor; the port uses 12 (its own pragmatic limit, not Ikeda's).  None = no cap.
    """
    om = np.asarray(omega_rad_s, dtype=float)
    v = np.asarray(speed_m_s, dtype=float)
    big_omega = om * v / G
    zd = om**2 * np.asarray(draft_m, dtype=float) / G
    a1 = 1.0 + zd**-1.2 * np.exp(-2.0 * zd)
    a2 = 0.5 + zd**-1.0 * np.exp(-2.0 * zd)
    if form == "ikeda":
        first = a2 + 1.0
    elif form == "port":
        first = a1 + 1.0
    else:
        raise InputError("must be 'ikeda' or 'port'", field="form", value=form)
    ratio = 0.5 * (first + (a2 - 1.0) * np.tanh(20.0 * (big_omega - 0.3))
                   + (2.0 * a1 - a2 - 1.0) * np.exp(-150.0 * (big_omega - 0.25) ** 2))
    if ratio_max is not None:
        ratio = np.minimum(ratio, ratio_max)
    return np.where(v > 0, ratio, 1.0)


def eddy_speed_factor(omega_rad_s: ArrayLike, speed_m_s: ArrayLike,
                      lpp_m: ArrayLike) -> np.ndarray:
    """``B_E(V)/B_E0 = (0.04 K)^2 / (1 + (0.04 K)^2)``, ``K = omega L / V`` (Ikeda); 1 at V = 0. [-]"""
    v = np.asarray(speed_m_s, dtype=float)
    kk = 0.04 * np.asarray(omega_rad_s, dtype=float) * lpp_m / np.where(v > 0, v, 1.0)
    return np.where(v > 0, kk**2 / (1.0 + kk**2), 1.0)


def lift_kappa(cm: ArrayLike, form: str = "ikeda") -> np.ndarray:
    """Coefficient kappa of the hull-lift slope ``k_N``. [-]

    ``"ikeda"``: Ikeda's steps, 0 for Cm <= 0.92, 0.1 for 0.92 < Cm <= 0.97, 0.3 above (the original
    gives 0.3 for 0.97 < Cm <= 0.99; kept at 0.3 beyond).  ``"polynomial"``: the port's smooth fit
    ``106 (Cm - 0.91)^2 - 700 (Cm - 0.91)^3``.
    """
    cm = np.asarray(cm, dtype=float)
    if form == "ikeda":
        return np.where(cm <= 0.92, 0.0, np.where(cm <= 0.97, 0.1, 0.3))
    if form == "polynomial":
        return 106.0 * (cm - 0.91) ** 2 - 700.0 * (cm - 0.91) ** 3
    raise InputError("must be 'ikeda' or 'polynomial'", field="kappa", value=form)


def lift_hat(lpp_m: ArrayLike, breadth_m: ArrayLike, draft_m: ArrayLike, cb: ArrayLike,
             cm: ArrayLike, og_m: ArrayLike, speed_m_s: ArrayLike,
             kappa: str = "ikeda") -> np.ndarray:
    """Hull-lift component ``B_L_hat`` (Ikeda), zero at V = 0. [-]

    ``B_L = (rho/2) V L d k_N l_o l_R [1 - 1.4 OG/l_R + 0.7 OG^2/(l_o l_R)]`` with ``l_o = 0.3 d``,
    ``l_R = 0.5 d``, ``k_N = 2 pi d/L + kappa (4.1 B/L - 0.045)`` and OG positive downwards: lowering the
    roll axis towards the lift centre shortens the lever and lowers the damping.

    Parameters
    ----------
    lpp_m, breadth_m, draft_m : array_like
        Length, breadth, draft. [m]
    cb, cm : array_like
        Block and midship coefficients. [-]
    og_m : array_like
        Waterline to roll axis, positive down. [m]
    speed_m_s : array_like
        Ship speed. [m s⁻¹]
    kappa : {"ikeda", "polynomial"}
        See :func:`lift_kappa`.
    """
    lpp, b, d, og, v = (np.asarray(a, dtype=float) for a in (lpp_m, breadth_m, draft_m, og_m, speed_m_s))
    l_o, l_r = 0.3 * d, 0.5 * d
    k_n = 2.0 * np.pi * d / lpp + lift_kappa(cm, kappa) * (4.1 * b / lpp - 0.045)
    b_l = 0.5 * v * lpp * d * k_n * l_o * l_r * (1.0 - 1.4 * og / l_r + 0.7 * og**2 / (l_o * l_r))
    return b_l * _hat_factor(lpp, b, d, np.asarray(cb, dtype=float))


# ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class IkedaDamping:
    """Components of the simplified Ikeda roll damping, nondimensional ``B_hat`` [-].

    ``b44`` is their sum; ``omega_hat`` the nondimensional roll frequency ``omega sqrt(B/(2g))``.
    """

    friction: np.ndarray
    wave: np.ndarray
    eddy: np.ndarray
    bilge_keel: np.ndarray
    lift: np.ndarray
    omega_hat: np.ndarray

    @property
    def b44(self) -> np.ndarray:
        """Total ``B44_hat``. [-]"""
        return self.friction + self.wave + self.eddy + self.bilge_keel + self.lift


def ikeda_damping(lpp_m: ArrayLike, breadth_m: ArrayLike, draft_m: ArrayLike, cb: ArrayLike,
                  cm: ArrayLike, og_m: ArrayLike, phi_a_rad: ArrayLike, omega_rad_s: ArrayLike,
                  bk_breadth_m: ArrayLike = 0.0, bk_length_m: ArrayLike = 0.0,
                  speed_m_s: ArrayLike = 0.0, *, kappa: str = "ikeda", wave_form: str = "ikeda",
                  wave_ratio_max: float | None = None, wave_hat_max: float | None = None,
                  nu: float = NU_SEAWATER, check: bool = True) -> IkedaDamping:
    """Simplified Ikeda roll damping (Kawahara, Maekawa & Ikeda 2009) with Ikeda's speed corrections.

    Zero speed: B_F (Kato), B_W (eq. 24), B_E (eq. 31), B_BK (eq. 38), exactly as in methods-reference
    §9.2-9.5.  Forward speed (§9.7): B_F times ``1 + 4.1 V/(omega L)``, B_W times
    :func:`wave_speed_factor`, B_E times ``(0.04K)^2/(1 + (0.04K)^2)``, hull lift B_L added
    (:func:`lift_hat`); B_BK is speed-independent.

    Parameters
    ----------
    lpp_m, breadth_m, draft_m : array_like
        Length between perpendiculars, breadth, draft. [m]
    cb, cm : array_like
        Block and midship-section coefficients. [-]
    og_m : array_like
        Waterline to roll axis (CG), positive down: ``draft - KG``. [m]
    phi_a_rad : array_like
        Roll amplitude. [rad]
    omega_rad_s : array_like
        Roll frequency (the natural frequency for an equivalent linear value). [rad s⁻¹]
    bk_breadth_m, bk_length_m : array_like
        Bilge-keel breadth and length (each side); 0 = none. [m]
    speed_m_s : array_like
        Ship speed. [m s⁻¹]
    kappa : {"ikeda", "polynomial"}
        Hull-lift kappa (:func:`lift_kappa`).
    wave_form : {"ikeda", "port"}
        Wave speed factor (:func:`wave_speed_factor`).
    wave_ratio_max, wave_hat_max : float, optional
        The rolldecay-estimators port's own caps (12 and 0.005) on ``B_W(V)/B_W0`` and on B_W_hat at
        speed; off by default because they are not Ikeda's.
    nu : float
        Kinematic viscosity. [m² s⁻¹]
    check : bool
        Warn (ValidityRangeWarning) when the hull lies outside the regression ranges.

    Returns
    -------
    IkedaDamping
        Nondimensional components.
    """
    lpp, b, d, cb_, cm_, og, phi, om, bkb, bkl, v = (
        np.asarray(a, dtype=float) for a in (lpp_m, breadth_m, draft_m, cb, cm, og_m, phi_a_rad,
                                             omega_rad_s, bk_breadth_m, bk_length_m, speed_m_s))
    bd, ogd, wh = b / d, og / d, _omega_hat(om, b)
    has_bk = bool(np.any((bkb > 0) & (bkl > 0)))
    if check:
        check_ikeda_validity(cb=cb_, b_over_d=bd, og_over_d=ogd, cm=cm_, omega_hat=wh,
                             bbk_over_b=bkb / b if has_bk else None,
                             lbk_over_l=bkl / lpp if has_bk else None, stacklevel=2)
    bf = friction_hat(lpp, b, d, cb_, og, phi, om, nu) * friction_speed_factor(om, v, lpp)
    bw = wave_hat(bd, cb_, cm_, ogd, wh) * wave_speed_factor(om, v, d, form=wave_form,
                                                             ratio_max=wave_ratio_max)
    if wave_hat_max is not None:
        bw = np.where(v > 0, np.minimum(bw, wave_hat_max), bw)
    be = eddy_hat(bd, cb_, cm_, ogd, wh, phi) * eddy_speed_factor(om, v, lpp)
    bbk = bilge_keel_hat(bd, cb_, cm_, ogd, wh, phi, bkb / b, bkl / lpp)
    bl = lift_hat(lpp, b, d, cb_, cm_, og, v, kappa)
    return IkedaDamping(friction=bf, wave=bw, eddy=be, bilge_keel=bbk, lift=bl, omega_hat=wh)


# ------------------------------------------------------------------------------------------------
# conversions
def b44_from_hat(b44_hat: ArrayLike, volume_m3: ArrayLike, breadth_m: ArrayLike,
                 rho: float = RHO_SEAWATER) -> np.ndarray:
    """Dimensional damping ``B44 = B44_hat rho Vol B^2 sqrt(2g/B)``. [N m s]

    For Ikeda values use ``Vol = Cb L B d``, the volume the regression was made with.
    """
    b = np.asarray(breadth_m, dtype=float)
    return np.asarray(b44_hat) * rho * np.asarray(volume_m3) * b**2 * np.sqrt(2.0 * G / b)


def b44_hat_from_b44(b44_nms: ArrayLike, volume_m3: ArrayLike, breadth_m: ArrayLike,
                     rho: float = RHO_SEAWATER) -> np.ndarray:
    """Nondimensional ``B44_hat = B44 / (rho Vol B^2) sqrt(B/(2g))`` of a dimensional damping. [-]"""
    b = np.asarray(breadth_m, dtype=float)
    return np.asarray(b44_nms) / (rho * np.asarray(volume_m3) * b**2) * np.sqrt(b / (2.0 * G))


def zeta_from_b44_hat(b44_hat: ArrayLike, breadth_m: ArrayLike, gm_m: ArrayLike,
                      omega0_rad_s: ArrayLike) -> np.ndarray:
    """Equivalent linear damping ratio ``zeta = B44_hat B omega_hat_0 / GM`` (methods-reference §9.1).

    Follows from ``zeta = B44/(2 (Ixx + A44) omega0)`` with ``(Ixx + A44) omega0^2 = rho g Vol GM``,
    so it holds only if ``omega0`` is the natural frequency of that GM and inertia.

    Parameters
    ----------
    b44_hat : array_like
        Nondimensional damping. [-]
    breadth_m : array_like
        Breadth. [m]
    gm_m : array_like
        Metacentric height. [m]
    omega0_rad_s : array_like
        Natural roll frequency. [rad s⁻¹]

    Returns
    -------
    numpy.ndarray
        Damping ratio. [-]
    """
    b = np.asarray(breadth_m, dtype=float)
    return np.asarray(b44_hat) * b * _omega_hat(np.asarray(omega0_rad_s, float), b) / np.asarray(gm_m)


def zeta_from_b44(b44_nms: ArrayLike, inertia_kgm2: ArrayLike,
                  omega0_rad_s: ArrayLike) -> np.ndarray:
    """Damping ratio ``zeta = B44 / (2 I omega0)``, I = Ixx + A44 (virtual inertia). [-]"""
    return np.asarray(b44_nms) / (2.0 * np.asarray(inertia_kgm2) * np.asarray(omega0_rad_s))


def equivalent_linear_b44(omega_rad_s: ArrayLike, phi_a_rad: ArrayLike, b1_nms: ArrayLike = 0.0,
                          b2_nms2: ArrayLike = 0.0, b3_nms3: ArrayLike = 0.0) -> np.ndarray:
    """Equivalent linear damping of ``b1 p + b2 p|p| + b3 p^3`` in harmonic roll (energy balance).

    ``B_eq = b1 + (8/(3 pi)) b2 omega phi_a + (3/4) b3 omega^2 phi_a^2`` dissipates per cycle what the
    nonlinear moment dissipates in ``phi = phi_a sin(omega t)``.

    Parameters
    ----------
    omega_rad_s : array_like
        Roll frequency. [rad s⁻¹]
    phi_a_rad : array_like
        Roll amplitude. [rad]
    b1_nms, b2_nms2, b3_nms3 : array_like
        Linear [N m s], quadratic [N m s²] and cubic [N m s³] coefficients.

    Returns
    -------
    numpy.ndarray
        Equivalent linear damping. [N m s]
    """
    a = np.asarray(omega_rad_s, float) * np.asarray(phi_a_rad, float)  # roll-rate amplitude
    return b1_nms + 8.0 / (3.0 * np.pi) * b2_nms2 * a + 0.75 * b3_nms3 * a**2


def fit_damping_coefficients(phi_a_rad: ArrayLike, b_eq_nms: ArrayLike, omega_rad_s: float,
                             cubic: bool = False) -> tuple[float, ...]:
    """Fit ``b1 (+ b2 p|p|) (+ b3 p^3)`` to an amplitude-dependent equivalent damping.

    Non-negative least squares of :func:`equivalent_linear_b44` on ``(phi_a, B_eq)`` pairs (e.g.
    2..40 deg); columns are scaled so the three orders of magnitude do not spoil the conditioning.

    Parameters
    ----------
    phi_a_rad : array_like, (n,)
        Roll amplitudes. [rad]
    b_eq_nms : array_like, (n,)
        Equivalent linear damping at each amplitude. [N m s]
    omega_rad_s : float
        Roll frequency of the equivalence. [rad s⁻¹]
    cubic : bool
        Fit ``b1, b2, b3`` instead of ``b1, b2``.

    Returns
    -------
    tuple of float
        ``(b1_nms, b2_nms2)`` or ``(b1_nms, b2_nms2, b3_nms3)``.
    """
    a = float(omega_rad_s) * np.asarray(phi_a_rad, dtype=float)
    y = np.asarray(b_eq_nms, dtype=float)
    cols = [np.ones_like(a), 8.0 / (3.0 * np.pi) * a] + ([0.75 * a**2] if cubic else [])
    m = np.stack(cols, axis=1)
    scale = np.abs(m).max(axis=0)
    ys = np.abs(y).max() or 1.0
    coef, _ = nnls(m / scale, y / ys)
    return tuple(float(c) for c in coef * ys / scale)


# ------------------------------------------------------------------------------------------------
# inertia and roll period
def imo_roll_coefficient(breadth_m: ArrayLike, draft_m: ArrayLike,
                         lwl_m: ArrayLike) -> np.ndarray:
    """IMO roll-period coefficient ``C = 0.373 + 0.023 B/d - 0.043 Lwl/100`` (Lwl in m). [-]

    IS Code 2008 (MSC.267(85)), Part A, 2.3.4; the three numbers are
    ``IMO_ROLL_C0``, ``IMO_ROLL_C_BD`` and ``IMO_ROLL_C_L`` of
    :data:`polarguide.constants.REGISTRY` (recalled, not verified against the text).
    """
    return (const("IMO_ROLL_C0") + const("IMO_ROLL_C_BD") * np.asarray(breadth_m)
            / np.asarray(draft_m) + const("IMO_ROLL_C_L") * np.asarray(lwl_m) / 100.0)


def imo_roll_period(breadth_m: ArrayLike, draft_m: ArrayLike, lwl_m: ArrayLike,
                    gm_m: ArrayLike) -> np.ndarray:
    """Roll period of the IMO weather criterion, ``T = 2 C B / sqrt(GM)``. [s]

    IS Code 2008 (MSC.267(85)), Part A, 2.3.4; C from :func:`imo_roll_coefficient`.  An empirical fit
    for general cargo ships: it implies a virtual roll radius of gyration of about ``C B`` (0.33-0.36 B),
    below the dry 0.38-0.40 B typical of loaded container ships, so it runs short for them.
    """
    c = imo_roll_coefficient(breadth_m, draft_m, lwl_m)
    return 2.0 * c * np.asarray(breadth_m) / np.sqrt(np.asarray(gm_m, dtype=float))


def added_roll_inertia(displacement_kg: ArrayLike, kxx_m: ArrayLike, *, method: str = "fraction",
                       fraction: float = 0.2, breadth_m: ArrayLike | None = None,
                       draft_m: ArrayLike | None = None,
                       lwl_m: ArrayLike | None = None) -> np.ndarray:
    """Estimate of the added (hydrodynamic) roll moment of inertia A44. [kg m²]

    ``method="fraction"`` (default): ``A44 = fraction * Delta * kxx^2``, a fixed share of the dry
    inertia.  The default 0.20 is an engineering assumption within the 10-25 % usually quoted for
    conventional monohulls at roll frequencies; it is *not* taken from a regulation, and a measured or
    computed value should replace it when available.

    ``method="imo"``: the inertia implied by the IMO weather-criterion roll period (IS Code 2008,
    Part A, 2.3.4): ``T = 2 C B/sqrt(GM)`` equals ``2 pi k_v/sqrt(g GM)`` for a virtual radius of
    gyration ``k_v = C B sqrt(g)/pi``, so ``A44 = Delta (k_v^2 - kxx^2)``.  Where the dry kxx exceeds
    k_v (typical of container ships) this is negative; it is then set to 0 with a ValidityRangeWarning.

    Parameters
    ----------
    displacement_kg : array_like
        Mass displacement. [kg]
    kxx_m : array_like
        Roll radius of gyration of the ship's mass. [m]
    method : {"fraction", "imo"}
        See above.
    fraction : float
        A44 / Ixx for ``method="fraction"``. [-]
    breadth_m, draft_m, lwl_m : array_like
        Breadth, draft and waterline length, for ``method="imo"``. [m]

    Returns
    -------
    numpy.ndarray
        Added roll inertia. [kg m²]
    """
    mass = np.asarray(displacement_kg, dtype=float)
    kxx = np.asarray(kxx_m, dtype=float)
    if method == "fraction":
        return fraction * mass * kxx**2
    if method == "imo":
        if breadth_m is None or draft_m is None or lwl_m is None:
            raise InputError("method 'imo' needs breadth_m, draft_m and lwl_m", field="method",
                             value=method)
        k_v = imo_roll_coefficient(breadth_m, draft_m, lwl_m) * np.asarray(breadth_m) * np.sqrt(G) / np.pi
        a44 = mass * (k_v**2 - kxx**2)
        if np.any(a44 < 0):
            warnings.warn(f"IMO roll coefficient implies a virtual radius of gyration "
                          f"{np.min(k_v):.3g} m below kxx = {np.max(kxx):.3g} m; added inertia set to 0",
                          ValidityRangeWarning, stacklevel=2)
        return np.maximum(a44, 0.0)
    raise InputError("must be 'fraction' or 'imo'", field="method", value=method)


def natural_roll_period(displacement_kg: ArrayLike, gm_m: ArrayLike, kxx_m: ArrayLike,
                        a44_kgm2: ArrayLike = 0.0) -> np.ndarray:
    """Undamped small-angle natural roll period ``T = 2 pi sqrt((Delta kxx^2 + A44) / (Delta g GM))``. [s]

    Parameters
    ----------
    displacement_kg : array_like
        Mass displacement. [kg]
    gm_m : array_like
        Metacentric height (corrected for free surfaces); inf is returned for GM <= 0. [m]
    kxx_m : array_like
        Roll radius of gyration of the ship's mass. [m]
    a44_kgm2 : array_like
        Added roll inertia. [kg m²]
    """
    mass = np.asarray(displacement_kg, dtype=float)
    gm = np.asarray(gm_m, dtype=float)
    inertia = mass * np.asarray(kxx_m, dtype=float) ** 2 + np.asarray(a44_kgm2, dtype=float)
    stiff = mass * G * np.where(gm > 0, gm, 1.0)
    return np.where(gm > 0, 2.0 * np.pi * np.sqrt(inertia / stiff), np.inf)


# ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class RollDampingEstimate:
    """Roll damping of a loading estimated by the simplified Ikeda method (no [damping] table).

    Attributes
    ----------
    zeta : float
        Equivalent linear damping ratio at the natural frequency and the given amplitude. [-]
    b1_nms, b2_nms2 : float
        Coefficients of ``b1 p + b2 p|p|`` fitted over the amplitude range. [N m s], [N m s²]
    b44_nms : float
        Equivalent linear damping at the given amplitude. [N m s]
    b44_hat : float
        The same, nondimensional. [-]
    components : IkedaDamping
        Its components at the given amplitude.
    omega0_rad_s, natural_period_s : float
        Natural roll frequency [rad s⁻¹] and period [s], with added inertia.
    a44_kgm2, inertia_kgm2 : float
        Added and total (dry + added) roll inertia. [kg m²]
    phi_a_rad : float
        Amplitude of ``zeta``. [rad]
    """

    zeta: float
    b1_nms: float
    b2_nms2: float
    b44_nms: float
    b44_hat: float
    components: IkedaDamping
    omega0_rad_s: float
    natural_period_s: float
    a44_kgm2: float
    inertia_kgm2: float
    phi_a_rad: float


_PARTICULARS_REQUIRED = ("lpp_m", "breadth_m", "draft_m", "cb", "cm", "gm_m", "kxx_m")
_PARTICULARS_OPTIONAL = ("kg_m", "og_m", "displacement_kg", "displacement_t", "bilge_keel_length_m",
                         "bilge_keel_breadth_m", "speed_m_s", "a44_kgm2", "wave_b44_nms")


def roll_damping_from_particulars(particulars: Mapping, phi_a_rad: float | None = None, *,
                                  fit_amplitudes_rad: ArrayLike | None = None,
                                  a44_fraction: float = 0.2, check: bool = True,
                                  **ikeda_options: Any) -> RollDampingEstimate:
    """Equivalent linear zeta and ``b1, b2`` of a loading from its particulars (simplified Ikeda).

    The roll frequency is the natural one, ``omega0 = 2 pi / T``, with A44 given or estimated by
    :func:`added_roll_inertia` (fraction of the dry inertia).  Ikeda's B44 is made dimensional with
    ``Vol = Cb L B d`` (the volume its regression used); the roll inertia uses the displacement.

    Parameters
    ----------
    particulars : Mapping
        Keys: ``lpp_m, breadth_m, draft_m, cb, cm, gm_m, kxx_m`` (required); ``kg_m`` or ``og_m``
        (OG positive down = draft - KG; one required); ``displacement_kg`` or ``displacement_t``
        (default ``rho Cb L B d``); ``bilge_keel_length_m``, ``bilge_keel_breadth_m`` (each side,
        default 0); ``speed_m_s`` (default 0); ``a44_kgm2`` (default estimated);
        ``wave_b44_nms``: the zero-speed wave (radiation) damping at the natural frequency from a
        potential-flow code [N m s], which replaces Ikeda's B_W0 (eq. 24) and keeps his speed
        factor, so the wave part is counted once.
    phi_a_rad : float, optional
        Roll amplitude of ``zeta``; default 10 deg. [rad]
    fit_amplitudes_rad : array_like, optional
        Amplitudes of the ``b1, b2`` fit; default 20 values from 2 to 40 deg. [rad]
    a44_fraction : float
        A44 / Ixx when ``a44_kgm2`` is not given. [-]
    check : bool
        Warn once when the hull lies outside the Ikeda regression ranges.
    **ikeda_options
        Passed to :func:`ikeda_damping` (kappa, wave_form, wave_ratio_max, wave_hat_max, nu).

    Returns
    -------
    RollDampingEstimate
    """
    phi_a_rad = np.radians(10.0) if phi_a_rad is None else phi_a_rad
    if fit_amplitudes_rad is None:
        fit_amplitudes_rad = np.radians(np.linspace(2.0, 40.0, 20))
    p = dict(particulars)
    unknown = set(p) - set(_PARTICULARS_REQUIRED) - set(_PARTICULARS_OPTIONAL)
    if unknown:
        raise InputError(f"unknown key(s) {sorted(unknown)}", field="particulars", value=sorted(unknown))
    for key in _PARTICULARS_REQUIRED:
        if key not in p:
            raise InputError("missing", field=key, value=None)
        if not np.isfinite(float(p[key])) or (key != "gm_m" and float(p[key]) <= 0):
            raise InputError("must be finite and > 0", field=key, value=p[key])
    lpp, b, d, cb, cm = (float(p[k]) for k in ("lpp_m", "breadth_m", "draft_m", "cb", "cm"))
    gm, kxx = float(p["gm_m"]), float(p["kxx_m"])
    if gm <= 0:
        raise InputError("must be > 0 for a roll period and an equivalent damping", field="gm_m", value=gm)
    if ("og_m" in p) == ("kg_m" in p):
        raise InputError("give exactly one of kg_m and og_m", field="kg_m/og_m",
                         value=(p.get("kg_m"), p.get("og_m")))
    og = float(p["og_m"]) if "og_m" in p else d - float(p["kg_m"])
    vol_ikeda = cb * lpp * b * d
    if "displacement_kg" in p and "displacement_t" in p:
        raise InputError("give at most one of displacement_kg and displacement_t",
                         field="displacement_kg/displacement_t", value=None)
    mass = (float(p["displacement_kg"]) if "displacement_kg" in p
            else 1000.0 * float(p["displacement_t"]) if "displacement_t" in p
            else RHO_SEAWATER * vol_ikeda)
    a44 = (float(p["a44_kgm2"]) if "a44_kgm2" in p
           else float(added_roll_inertia(mass, kxx, fraction=a44_fraction)))
    inertia = mass * kxx**2 + a44
    period = float(natural_roll_period(mass, gm, kxx, a44))
    omega0 = 2.0 * np.pi / period
    bkl = float(p.get("bilge_keel_length_m", 0.0))
    bkb = float(p.get("bilge_keel_breadth_m", 0.0))
    speed = float(p.get("speed_m_s", 0.0))
    amps = np.append(np.asarray(fit_amplitudes_rad, dtype=float), float(phi_a_rad))
    comp = ikeda_damping(lpp, b, d, cb, cm, og, amps, omega0, bkb, bkl, speed, check=check,
                         **ikeda_options)
    if "wave_b44_nms" in p:
        bw0 = float(p["wave_b44_nms"])
        if not (np.isfinite(bw0) and bw0 >= 0):
            raise InputError("must be finite and >= 0", field="wave_b44_nms", value=bw0)
        factor = wave_speed_factor(omega0, speed, d, form=ikeda_options.get("wave_form", "ikeda"),
                                   ratio_max=ikeda_options.get("wave_ratio_max"))
        bw_hat = np.full_like(np.asarray(comp.wave, float), bw0 / b44_from_hat(1.0, vol_ikeda, b)
                              * float(factor))
        comp = dataclasses.replace(comp, wave=bw_hat)
    b_eq = b44_from_hat(comp.b44, vol_ikeda, b)
    b1, b2 = fit_damping_coefficients(amps[:-1], b_eq[:-1], omega0)
    at = IkedaDamping(**{f: np.asarray(getattr(comp, f))[..., -1] if np.ndim(getattr(comp, f))
                         else getattr(comp, f) for f in comp.__dataclass_fields__})
    b44 = float(b_eq[-1])
    return RollDampingEstimate(
        zeta=float(zeta_from_b44(b44, inertia, omega0)), b1_nms=b1, b2_nms2=b2, b44_nms=b44,
        b44_hat=float(comp.b44[-1]), components=at, omega0_rad_s=omega0, natural_period_s=period,
        a44_kgm2=a44, inertia_kgm2=inertia, phi_a_rad=float(phi_a_rad))


# ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ShipRollDamping:
    """Roll inertia and damping of a loaded ship at a GM and speed, as the roll models use them.

    Attributes
    ----------
    inertia_kgm2, a44_kgm2 : float
        Total (dry + added) and added roll inertia. [kg m²]
    natural_period_s : float
        Calm-water natural roll period. [s]
    b1_nms, b2_nms2, b3_nms3 : float
        Damping moment b1 p + b2 p|p| + b3 p^3. [N m s], [N m s²], [N m s³]
    zeta : float
        Equivalent linear damping ratio at ``phi_a_rad``. [-]
    source : str
        Where the damping came from.
    """

    inertia_kgm2: float
    a44_kgm2: float
    natural_period_s: float
    b1_nms: float
    b2_nms2: float
    b3_nms3: float
    zeta: float
    source: str


def ship_roll_damping(ship: Ship, *, mass_kg: float, kxx_m: float, draft_m: float, cb: float,
                      cm: float, gm_m: float, kg_m: float, speed_m_s: float = 0.0,
                      phi_a_rad: float = np.radians(10.0), a44_kgm2: float | None = None,
                      wave_b44_nms: float | None = None) -> ShipRollDamping:
    """Damping of a ship: its file's ``[damping]`` table, else the simplified Ikeda method.

    The one place where the roll models and the regulatory checks turn a ship file into roll
    inertia and damping coefficients.

    Parameters
    ----------
    ship : polarguide.ship.model.Ship
    mass_kg : float
        Displacement. [kg]
    kxx_m : float
        Roll radius of gyration of the ship's mass. [m]
    draft_m, cb, cm : float
        Midship draft [m], block and midship coefficients [-].
    gm_m : float
        Metacentric height (free-surface corrected). [m]
    kg_m : float
        KG of the solid masses (the roll axis for Ikeda's OG). [m]
    speed_m_s : float
        Ship speed. [m s⁻¹]
    phi_a_rad : float
        Amplitude at which ``zeta`` is quoted. [rad]
    a44_kgm2 : float, optional
        Added roll inertia (e.g. from :mod:`polarguide.hydro.bem`); the assumed
        :func:`added_roll_inertia` fraction otherwise. [kg m²]
    wave_b44_nms : float, optional
        Zero-speed roll radiation damping at the natural frequency (potential flow); replaces
        Ikeda's wave component (see :func:`roll_damping_from_particulars`). Not used when the
        ship file gives the damping. [N m s]

    Returns
    -------
    ShipRollDamping
    """
    a44 = float(added_roll_inertia(mass_kg, kxx_m)) if a44_kgm2 is None else float(a44_kgm2)
    inertia = mass_kg * kxx_m ** 2 + a44
    period = float(natural_roll_period(mass_kg, gm_m, kxx_m, a44))
    omega0 = 2.0 * np.pi / period
    dm = ship.damping
    if dm is not None and dm.zeta is not None:
        b1 = 2.0 * dm.zeta * omega0 * inertia
        return ShipRollDamping(inertia, a44, period, b1, 0.0, 0.0, float(dm.zeta),
                               "ship file zeta")
    if dm is not None:
        b1, b2, b3 = (float(v or 0.0) for v in (dm.b1_nms, dm.b2_nms2, dm.b3_nms3))
        b_eq = equivalent_linear_b44(omega0, phi_a_rad, b1, b2, b3)
        return ShipRollDamping(inertia, a44, period, b1, b2, b3,
                               float(zeta_from_b44(b_eq, inertia, omega0)), "ship file b1/b2/b3")
    app = ship.appendages
    est = roll_damping_from_particulars({
        "lpp_m": ship.lpp_m, "breadth_m": ship.breadth_m, "draft_m": draft_m, "cb": cb,
        "cm": cm, "gm_m": gm_m, "kxx_m": kxx_m, "kg_m": kg_m, "displacement_kg": mass_kg,
        "a44_kgm2": a44, "speed_m_s": float(speed_m_s),
        "bilge_keel_length_m": 0.0 if app is None else app.bilge_keel_length_m,
        "bilge_keel_breadth_m": 0.0 if app is None else app.bilge_keel_breadth_m,
        **({} if wave_b44_nms is None else {"wave_b44_nms": float(wave_b44_nms)})}, phi_a_rad)
    source = "simplified Ikeda (Kawahara et al. 2009), b1 + b2 fit over 2-40 deg"
    if wave_b44_nms is not None:
        source += "; wave part from the BEM radiation damping"
    return ShipRollDamping(float(est.inertia_kgm2), a44, float(est.natural_period_s),
                           float(est.b1_nms), float(est.b2_nms2), 0.0, float(est.zeta), source)
