"""The command line: JSON shapes of interfaces section 3, bad input -> one message and exit 2."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from polarguide.cli import main

DATA = Path(__file__).resolve().parent / "data"

# the command line's contract and messages
pytestmark = pytest.mark.regression


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_hydrostatics_json_contract(capsys):
    code, out, err = run(capsys, "hydrostatics", "demo", "--loading", "full load", "--heel",
                         "0,10,20", "--wave-length", "262", "--wave-height", "6", "--crest",
                         "0,0.5", "--json")
    assert code == 0
    d = json.loads(out)
    for k in ("volume_m3", "displacement_t", "draft_m", "trim_m", "lcb_m", "kb_m", "bm_m", "km_m",
              "gm_m", "gz", "waves"):
        assert k in d, k
    assert [g["heel_deg"] for g in d["gz"]] == [0.0, 10.0, 20.0]
    assert [w["crest"] for w in d["waves"]] == [0.0, 0.5]
    assert d["waves"][0]["gm_m"] > d["gm_m"] > d["waves"][1]["gm_m"]   # trough, calm, crest
    assert len(d["waves"][0]["gz"]) == 3


@pytest.mark.parametrize("argv,needle", [
    (["hydrostatics", "demo", "--loading", "heavy"], "'heavy'"),
    (["hydrostatics", "nosuchship", "--loading", "x"], "nosuchship"),
    (["hydrostatics", "demo", "--loading", "full load", "--heel", "0,abc"], "--heel"),
    (["hydrostatics", "demo", "--loading", "full load", "--wave-length", "262"], "--wave-height"),
    (["simulate", "demo", "--loading", "full load", "--speed-kn", "5", "--heading-deg", "270",
      "--hs", "5", "--tp", "12"], "--heading-deg"),
    (["simulate", "demo", "--loading", "full load", "--speed-kn", "5", "--heading-deg", "180"],
     "exactly one"),
    (["simulate", "demo", "--loading", "full load", "--forced-heave", "1"], "AMP_M,OMEGA_RAD_S"),
    (["cube", "info", "/nonexistent/cube.nc"], "not found"),
    (["cube", "build", "demo", "--grid", "/nonexistent.toml", "--out", "/tmp/x.nc"], "not found"),
    (["check", "demo", "--loading", "heavy"], "'heavy'"),
])
def test_bad_input_one_message_exit_2(capsys, argv, needle):
    code, out, err = run(capsys, *argv)
    assert code == 2
    assert out == ""
    assert needle in err
    assert "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_simulate_json_and_series_files(capsys, tmp_path):
    for suffix in (".csv", ".nc"):
        out_file = tmp_path / f"series{suffix}"
        code, out, err = run(capsys, "simulate", "demo", "--loading", "full load", "--speed-kn",
                             "5", "--heading-deg", "180", "--hs", "5", "--tp", "12", "--duration",
                             "300", "--json", "--out", str(out_file))
        assert code == 0, err
        d = json.loads(out)
        for k in ("max_roll_deg", "capsized", "time_to_capsize_s", "natural_roll_period_s",
                  "encounter_period_s", "model"):
            assert k in d, k
        assert out_file.exists()
    text = (tmp_path / "series.csv").read_text().splitlines()
    assert text[0].startswith("time_s,roll_deg")
    assert len(text) == 1 + 1201


def test_check_json_contract(capsys):
    code, out, err = run(capsys, "check", "demo", "--loading", "full load", "--no-c2", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert {"delta_gm_m", "gm_m", "ratio", "r_pr", "vulnerable"} <= set(d["level1"])
    assert {"c1", "c1_limit", "c2", "c2_limit", "vulnerable"} <= set(d["level2"])
    assert "abs" in d


def test_python_m_entry_point():
    r = subprocess.run([sys.executable, "-m", "polarguide", "--version"], capture_output=True,
                       text=True)
    assert r.returncode == 0 and "polarguide" in r.stdout


def test_every_subcommand_has_help(capsys):
    for argv in (["hydrostatics"], ["simulate"], ["cube", "build"], ["cube", "info"], ["serve"],
                 ["sheets"], ["check"], ["ship", "import-grid"]):
        with pytest.raises(SystemExit) as e:
            main(argv + ["--help"])
        assert e.value.code == 0
        assert "usage" in capsys.readouterr().out
