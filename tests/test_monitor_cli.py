"""polarguide monitor on a CSV log made by the project's simulation (with sensor noise)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

# the command's output, alarm wiring and messages on the project's own simulated log
pytestmark = pytest.mark.regression


def _run(*args, timeout=240):
    return subprocess.run([sys.executable, "-m", "polarguide", "monitor", *args],
                          capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def parametric_log(tmp_path_factory):
    from support import monitor_evaluate as E
    from support import monitor_synthetic as Y
    from polarguide.ship.model import load_ship

    ship = load_ship("demo")
    rng = np.random.default_rng(4)
    for seed in range(0, 12):
        r = Y.irregular_records(ship, "full load", 1.0, 12.0, 12.0, 3.0, 0.0, [seed], 1200.0)[0]
        ep = E.episode_times(r.t_s, np.degrees(r.roll_rad), 25.0)
        if ep and ep[0] > 400:
            break
    r = r.with_noise(rng)
    p = tmp_path_factory.mktemp("log") / "motion.csv"
    rows = np.column_stack([r.t_s, np.degrees(r.roll_rad), np.degrees(r.pitch_rad), r.heave_m])
    with open(p, "w") as f:
        f.write("t_s,roll_deg,pitch_deg,heave_m\n")
        np.savetxt(f, rows, delimiter=",", fmt="%.4f")
        f.write("not,a,row\n")
    return p, ep


def test_monitor_json_rows_and_alarm_before_half_danger(parametric_log):
    path, (t_half, _) = parametric_log
    r = _run(str(path), "--ship", "demo", "--loading", "full load", "--gm", "1.0", "--json")
    assert r.returncode == 0, r.stderr
    rows = [json.loads(ln) for ln in r.stdout.splitlines()]
    assert rows and all({"t_s", "roll_deg", "pitch_deg", "roll_period_s", "gm_from_period_m",
                         "alarm"} <= set(x) for x in rows)
    on = [x["t_s"] for x in rows if x["alarm"]]
    assert on and on[0] < t_half, (on[:1], t_half)
    assert "bad_rows" in r.stderr and '"bad_rows": 1' in r.stderr


def test_monitor_text_output_without_ship(parametric_log):
    path, _ = parametric_log
    r = _run(str(path), "--every", "60")
    assert r.returncode == 0, r.stderr
    assert "T_roll" in r.stdout and len(r.stdout.splitlines()) < 40


@pytest.mark.parametrize("args,word", [
    (("missing.csv",), "not found"),
    (("udp://nohost",), "udp://HOST:PORT"),
    (("log.csv", "--ship", "demo"), "--ship"),
    (("log.csv", "--ship", "demo", "--loading", "nope"), "nope"),
])
def test_monitor_bad_input_exits_2(tmp_path, monkeypatch, capsys, args, word):
    from polarguide.cli import main

    (tmp_path / "log.csv").write_text("t_s,roll_deg,pitch_deg\n0,0,0\n")
    monkeypatch.chdir(tmp_path)
    assert main(["monitor", *args]) == 2
    err = capsys.readouterr().err
    assert word in err and "Traceback" not in err
