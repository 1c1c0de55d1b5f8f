"""Bias of the hp model's GZ tables over a regular-wave cycle (polarguide.roll.hproll).

**Independent check** (the reference is the direct strip sum, written here in numpy, not the
package's kernel). The cube's model "hp" reads its restoring arm from tables over the
relative-position coefficients c0..c3 and heel. Over a regular-wave cycle the GZ surface is
strongly convex in the relative trim c1 (GM 2.155 / 1.504 / 1.763 m at c1 = -0.04 / 0 / +0.04
through the cycle's mean point) and the c1 axis is coarse (step 0.02), so plain linear (Kuhn
simplex) interpolation between the nodes raised the mean GM over the cycle by 2.1 % and moved the
parametric-roll band low in Te (H 4.367 m, dt 0.5 s: lower edge 12.38 s against 12.86 s with the
direct sums and 12.90 s in xdyn; ``validation/hp_table_bias.py``). The model removes the
simplex's second-order error (``kernels_hproll``: exact for quadratics); measured on the xdyn
comparison's ship: mean GM 1.6841 m against 1.6847 m from the direct sums (-0.03 %;
plain simplex +2.06 %), band edge 12.84 s. Here, on the package's demo ship ("full load" moved to
GM 1.50 m, free-surface correction in KG, its own BEM cache), the bias measures -0.034 % (table 1.6876 m,
direct sums 1.6882 m, plain simplex 1.7229 m); the test bounds the relative bias of the mean GM at
0.1 %, three times that, and checks that the plain simplex (``second_order=False``) shows the bias the
correction removes (more than 1.5 %, so the check is not vacuous).

The direct sum: the 3-DOF's sectional table summed over the 91 stations at the levels
``h_eq,s(phi) + c0 + c1 xi + c2 cos + c3 sin`` (per-station ``np.interp`` over the level axis),
``GZ = (sum w S_xi - KG sin(phi) sum w A) / V0 - FSC sin(phi)``. GM = GZ(2 deg) / sin(2 deg), at a
node of the table's heel axis, so only the interpolation in c counts.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import polarguide
from polarguide.ship import hydrostatics as H
from polarguide.roll.heavepitch import fit_shapes, regular_relative_series
from polarguide.roll import hproll
from support.roll_reference_hproll import simplex_gz
from polarguide.ship.sections import section_tables

#: Heel at which GM is read (a node of the table's heel axis). [deg]
HEEL_DEG = 2.0
#: GM of the case (the xdyn comparison's loading "fair": KG with no free-surface correction). [m]
GM_M = 1.50
#: Encounter period [s]; phases per cycle [-].
TE_S, N_PHASE = 12.5, 48


@pytest.fixture(scope="module")
def ship():
    return polarguide.load_ship("demo")


def _direct_gz(ship, c, kg_m):
    """GZ [m] at HEEL_DEG from the sectional table summed over the stations at the relative
    levels of the coefficients ``c`` (n, 4) [m, -, m, m]; no free-surface correction."""
    tabs = section_tables(ship.hull)
    st = H.resolve_loading(ship, "full load")
    heel = math.radians(HEEL_DEG)
    i = int(round(heel / tabs.heel_step_rad))
    assert abs(i * tabs.heel_step_rad - heel) < 1e-12  # a node of the sectional table too
    eq = H.balance(ship.hull, st.volume_m3, st.lcg_m, heel, x_ref_m=tabs.x_ref_m)
    xi = tabs.x_m - tabs.x_ref_m
    levels = float(eq.level_m) - xi * float(eq.tan_trim) + c @ fit_shapes(xi, ship.lpp_m).T
    axis = tabs.level_first_m + tabs.level_step_m * np.arange(tabs.table.shape[2])
    area = np.empty_like(levels)
    moment = np.empty_like(levels)
    for s in range(xi.size):
        area[:, s] = np.interp(levels[:, s], axis, tabs.table[s, i, :, 0])
        moment[:, s] = np.interp(levels[:, s], axis, tabs.table[s, i, :, 1])
    w = tabs.weights_m
    return (moment @ w - kg_m * math.sin(heel) * (area @ w)) / st.volume_m3


@pytest.mark.independent
def test_mean_gm_over_a_wave_cycle_table_against_direct_sums(ship):
    """The table's mean GM over the cycle within 0.1 % of the direct sums' (measured -0.034 %;
    plain simplex: more than 1.5 % high, measured +2.06 %)."""
    model = hproll.hproll_model(ship, "full load")
    st = H.resolve_loading(ship, "full load", gm_m=GM_M)
    kg = st.kg_eff_m  # GM 1.50 m with the correction in KG, as the xdyn comparison's "fair"
    lpp = ship.lpp_m
    k = 2 * math.pi / lpp
    # head seas: we = omega + k U (the speed of validation/xdyn_compare.speed_for_te, g 9.81)
    speed = (2 * math.pi / TE_S - math.sqrt(9.81 * k)) / k
    t = TE_S * np.arange(N_PHASE) / N_PHASE
    c = regular_relative_series(model.heave_pitch, round(lpp / 60, 3), lpp, speed, math.pi,
                                t)[:, 2:]
    sn = math.sin(math.radians(HEEL_DEG))
    values = model.gz_table(kg, 0.0).values()
    heel = np.full(N_PHASE, math.radians(HEEL_DEG))
    table = simplex_gz(values, model.first, model.step, model.heel_step_rad, c, heel) / sn
    plain = simplex_gz(values, model.first, model.step, model.heel_step_rad, c, heel,
                       second_order=False) / sn
    direct = _direct_gz(ship, c, kg) / sn

    # the reference is the tables' own sum: equal at a node (c = 0, the calm-water GM)
    at_node = simplex_gz(values, model.first, model.step, model.heel_step_rad,
                         np.zeros((1, 4)), [math.radians(HEEL_DEG)])[0] / sn
    assert abs(at_node - _direct_gz(ship, np.zeros((1, 4)), kg)[0] / sn) < 1e-3
    assert abs(at_node - GM_M) < 0.02
    # the cycle reaches across several c1 nodes and modulates GM strongly (not a vacuous check)
    assert np.ptp(c[:, 1]) > 2 * model.step[1]
    assert np.ptp(direct) > 0.5
    # the measured direct figure (regression: 1.6882 m), then the bound on the known bias
    assert abs(direct.mean() - 1.6882) < 0.002, direct.mean()
    bias = table.mean() / direct.mean() - 1.0
    print(f"mean GM: table {table.mean():.4f}, plain {plain.mean():.4f}, direct "
          f"{direct.mean():.4f} m; bias {100 * bias:+.3f} %")
    assert plain.mean() / direct.mean() - 1.0 > 0.015, (plain.mean(), direct.mean())
    assert abs(bias) < 0.001, (table.mean(), direct.mean(), bias)
