"""The registry of regulatory and empirical constants: one definition each, with its status.

Every value the checks, the screening and the monitor's implied GM use is registered once in
:mod:`polarguide.constants`, and every output that uses a value not verified against its text
says so.
"""

from __future__ import annotations

import ast
import html
import json
from pathlib import Path

import pytest

import polarguide
from polarguide import constants as K
from polarguide.cli import main as cli_main

PKG = Path(polarguide.__file__).resolve().parent


@pytest.mark.regression
def test_every_entry_has_a_known_status_a_source_and_a_unit():
    assert len(K.REGISTRY) >= 30
    for name, c in K.REGISTRY.items():
        assert c.name == name
        assert c.status in K.STATUS_WORDS, name
        assert c.source.strip() and c.unit.strip() and c.meaning.strip(), name
        json.dumps(c.to_dict())
    # what the registry knows to be recalled is marked so (the methods reference's tags)
    for name in ("R_PR1", "R_PR2", "C2_ROLL_THRESHOLD_DEG", "IMO_ROLL_C0", "EXPOSURE_H",
                 "CIRC1228_PARAMETRIC_RATIO", "SLOPE_EFFECTIVENESS_INTERCEPT"):
        assert K.REGISTRY[name].recalled, name
    assert not K.REGISTRY["CIRC1228_TOLERANCE"].recalled            # a stated product choice
    assert K.REGISTRY["IKEDA_SAMPLE_B44_HAT"].status == K.THIRD_PARTY


def _module_literal_assignments():
    """(module, name, value) of every assignment of a number literal in the package."""
    out = []
    for path in PKG.rglob("*.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Assign) and isinstance(node.value, ast.Constant) \
                    and isinstance(node.value.value, (int, float)):
                for t in node.targets:
                    if isinstance(t, ast.Name):
                        out.append((path.relative_to(PKG).as_posix(), t.id, node.value.value))
    return out


@pytest.mark.regression
def test_one_definition_per_registered_constant():
    """No module assigns a registered constant's name a literal of its own, and the IMO roll
    coefficient is computed by one function."""
    registered = set(K.REGISTRY)
    copies = [(m, n, v) for m, n, v in _module_literal_assignments()
              if n in registered and m != "constants.py"]
    assert copies == []
    defs = [p.relative_to(PKG).as_posix() for p in PKG.rglob("*.py")
            if "def imo_roll_coefficient(" in p.read_text(encoding="utf-8")]
    assert defs == ["hydro/damping.py"]
    # and the one scan above can fail: a copy is found where one is written
    probe = ast.parse("R_PR1 = 0.06\n")
    assert isinstance(probe.body[0].value, ast.Constant)


@pytest.mark.regression
def test_check_report_and_json_name_the_recalled_constants(capsys):
    assert cli_main(["check", "demo", "--loading", "full load", "--no-c2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    rows = {c["name"]: c for c in doc["constants"]["constants"]}
    assert rows["R_PR1"]["status"] == K.RECALLED and rows["R_PR1"]["value"] == 0.06
    assert "R_PR1" in doc["constants"]["recalled"]
    assert set(doc["constants"]["recalled"]) == {n for n, c in rows.items()
                                                 if K.REGISTRY[n].recalled}
    assert cli_main(["check", "demo", "--loading", "full load", "--no-c2"]) == 0
    text = capsys.readouterr().out
    assert "Constants not verified against their texts" in text
    assert "R_PR1 = 0.06 [-]: recalled" in text


@pytest.mark.regression
def test_screening_and_implied_gm_carry_the_status():
    from polarguide.monitor import spectral
    from polarguide.rules import circ1228

    assert "CIRC1228_PARAMETRIC_RATIO" in circ1228.STATUS_NOTE
    assert "IMO_ROLL_C0" in spectral.IMO_GM_STATUS
    # once every value is verified the notes say nothing
    assert K.recalled_note(["CIRC1228_TOLERANCE"]) == ""


@pytest.mark.regression
def test_screens_name_the_recalled_constants():
    """The bridge page's Circ.1228 screening text and the monitor readout's IMO GM say that
    their constants are recalled."""
    from polarguide.dashboard import build_dashboard
    from polarguide.dashboard.monitor_pane import MonitorPane
    from polarguide.monitor import spectral
    from polarguide.rules import circ1228

    dash = build_dashboard("demo")
    dash.update()
    assert circ1228.STATUS_NOTE in html.unescape(dash.method.object)

    class _Monitor:
        ship_data = object()                       # a ship is known: GM can be judged

    class _Hub:                                    # the readout reads the hub's status only
        error, finished, monitor = None, False, _Monitor()

    pane = MonitorPane.__new__(MonitorPane)
    pane.hub = _Hub()
    pane._record_s = lambda: 900.0
    st = {"roll_period_s": 27.5, "roll_period_sd_s": 0.4, "roll_period_quality": [],
          "gm_from_period_m": 1.5, "gm_from_period_sd_m": 0.1, "gm_imo_m": 1.42,
          "gm_imo_status": spectral.IMO_GM_STATUS, "gm_entered_m": None}
    text = pane._readout(st)
    assert "IMO rolling-period relation 1.42 m" in text and "IMO_ROLL_C0" in text
