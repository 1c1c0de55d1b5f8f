"""`polarguide simulate` in irregular seas: exposure statistics, spreading, the starting heel and
a second wave system (interfaces section 7). Contract checks of the JSON and of bad input."""

from __future__ import annotations

import json

import pytest

from polarguide.cli import main

# every test here checks the command's wiring, its JSON contract and its messages
pytestmark = pytest.mark.regression

BASE = ["simulate", "demo", "--loading", "full load", "--gm", "1.0", "--speed-kn", "0",
        "--heading-deg", "180", "--hs", "9", "--tp", "14"]


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_simulate_statistics_json_contract(capsys):
    code, out, err = run(capsys, *BASE, "--realizations", "5", "--exposure-h", "0.25",
                         "--initial-roll-deg", "0", "--spreading-s", "10", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert len(d["realizations"]) == 5
    assert {"max_roll_deg", "capsized", "time_to_capsize_s"} <= set(d["realizations"][0])
    assert d["exposure_s"] == 900.0 and d["confidence"] == 0.9
    thr = [p["threshold_deg"] for p in d["p_exceed"]]
    assert thr == sorted(thr) and 25.0 in thr
    for p in d["p_exceed"]:
        n_exc = sum(r["max_roll_deg"] > p["threshold_deg"] or r["capsized"]
                    for r in d["realizations"])
        assert p["p"] == pytest.approx(n_exc / 5)
        assert p["p"] <= p["p_upper"] <= 1
    assert "statistic" in d and "exposure" in d["statistic"]
    assert d["wave_systems"][0]["spreading_s"] == 10.0
    # from rest, at 180 deg: the short-crested sea alone rolls the ship
    assert max(r["max_roll_deg"] for r in d["realizations"]) > 1.0


def test_simulate_long_crested_from_rest_stays_upright_and_heel_starts_it(capsys):
    code, out, _ = run(capsys, *BASE, "--realizations", "2", "--exposure-h", "0.1",
                       "--long-crested", "--initial-roll-deg", "0", "--json")
    assert code == 0
    assert max(r["max_roll_deg"] for r in json.loads(out)["realizations"]) < 1e-6
    code, out, _ = run(capsys, *BASE, "--realizations", "2", "--exposure-h", "0.1",
                       "--long-crested", "--initial-roll-deg", "5", "--json")
    assert max(r["max_roll_deg"] for r in json.loads(out)["realizations"]) > 1.0


def test_simulate_two_wave_systems(capsys, tmp_path):
    out_file = tmp_path / "s.csv"
    code, out, err = run(capsys, *BASE, "--realizations", "3", "--exposure-h", "0.1",
                         "--swell-hs", "3", "--swell-tp", "16", "--swell-heading-deg", "-120",
                         "--json", "--out", str(out_file))
    assert code == 0, err
    d = json.loads(out)
    assert [w["heading_deg"] for w in d["wave_systems"]] == [180.0, -120.0]
    assert out_file.read_text().splitlines()[0] == "time_s,roll_deg"


@pytest.mark.parametrize("extra,needle", [
    (["--spreading-s", "5", "--long-crested"], "--spreading-s"),
    (["--spreading-s", "-1"], "--spreading-s"),
    (["--swell-hs", "3"], "--swell-hs"),
    (["--swell-hs", "3", "--swell-tp", "15", "--swell-heading-deg", "200"],
     "--swell-heading-deg"),
    (["--realizations", "0"], "--realizations"),
    (["--exposure-h", "-1"], "--exposure-h"),
    (["--initial-roll-deg", "80"], "initial_roll_deg"),
    (["--confidence", "1.2"], "--confidence"),
])
def test_simulate_statistics_bad_input(capsys, extra, needle):
    code, out, err = run(capsys, *BASE, *extra, "--json")
    assert code == 2 and out == ""
    assert needle in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1


def test_simulate_with_the_cube_model(capsys):
    """`--model hp` (the cube's model) in irregular seas and in regular waves."""
    code, out, err = run(capsys, *BASE[:7], "5", *BASE[8:], "--realizations", "3",
                         "--exposure-h", "0.25", "--model", "hp", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["model"] == "hp" and len(d["realizations"]) == 3
    code, out, err = run(capsys, *BASE[:10], "--wave-height", "8", "--wave-period", "12",
                         "--model", "hp", "--duration", "300", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["model"] == "hp" and d["max_roll_deg"] >= 0 and "BEM" in d["radiation"]
