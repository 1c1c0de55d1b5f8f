"""polarguide ship import-mesh: closed forms (Wigley hull, independent), the demo ship round trip
(regression against the package's own hydrostatics of the original offsets), options and errors."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from polarguide.ship import hydrostatics as H
from polarguide.errors import InputError
from polarguide.ship.meshimport import import_mesh, parse_axes
from polarguide.ship.model import read_offsets

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("validate_mesh_import",
                                               ROOT / "benchmarks" / "validate_mesh_import.py")
V = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(V)


@pytest.mark.independent
def test_wigley_closed_form(tmp_path):
    """Independent: V = 4/9 LBT, KB = 5/8 T, BM = 3 B^2/(35 T) of the Wigley formula."""
    exact, got = V.wigley_check(tmp_path)
    # the mesh's flat facets miss the curved hull by the discretisation only (measured: volume
    # -0.048 %, KB +0.003 %, BM -0.005 %); bounds 2-3 times that
    bound = {"volume_m3": 1e-3, "kb_m": 1e-4, "bm_m": 1.5e-4}
    assert set(exact) == set(bound)
    for k in exact:
        assert got[k] == pytest.approx(exact[k], rel=bound[k]), k


@pytest.mark.regression
def test_demo_round_trip(tmp_path):
    rows = V.demo_check(tmp_path, n_points=100)
    assert len(rows) == 2                       # both loadings, so the loop checks something
    # offsets -> mesh -> offsets loses the resampling only (measured: at most 0.08 %, the full
    # load's LCB); bound 2.5 times that
    for name, _, a, b in rows:
        for k in ("volume_m3", "lcb_m", "kb_m", "bm_m"):
            assert getattr(b, k) == pytest.approx(getattr(a, k), rel=2e-3), (name, k)


@pytest.mark.regression
def test_units_scale_and_axes(tmp_path):
    """A Wigley mesh in mm, with y up and x pointing aft, imports to the same hull as in m."""
    v, f = V.wigley_mesh(100.0, 10.0, 6.25, 10.0, nx=61, nz=31)
    w = np.column_stack([-v[:, 0], v[:, 2], v[:, 1]]) * 1000.0 / 2.0   # half-scale model in mm
    p = tmp_path / "w.stl"
    V.write_stl(p, w, f)
    toml = import_mesh(p, name="w", out_dir=tmp_path, units="mm", scale=2.0, axes="-x,z,y",
                       lpp_m=100.0)
    hull = read_offsets(toml.parent / "w_offsets.csv", 100.0, 10.0, 10.0)
    up = H.upright_particulars(hull, 6.25)
    # measured -0.11 % (volume) and 2e-6 (KB) off the closed forms on this coarser mesh; bounds
    # about 3 times that, tight enough that a wrong unit, scale or axis fails
    assert up.volume_m3 == pytest.approx(4 / 9 * 100 * 10 * 6.25, rel=3e-3)
    assert up.kb_m == pytest.approx(5 / 8 * 6.25, rel=1e-5)
    # the axes matter: read as x,y,z the same file is another (wrong) hull
    t2 = import_mesh(p, name="w2", out_dir=tmp_path, units="mm", scale=2.0, axes="x,y,z",
                     lpp_m=100.0, deck_z_m=10.0)
    h2 = read_offsets(t2.parent / "w2_offsets.csv", 100.0, 10.0, 20.0)
    assert H.upright_particulars(h2, 6.25).volume_m3 != pytest.approx(up.volume_m3, rel=0.05)


@pytest.mark.regression
def test_parse_axes():
    assert parse_axes("x,y,z") == ((0, 1.0), (1, 1.0), (2, 1.0))
    assert parse_axes("-x,z,+y") == ((0, -1.0), (2, 1.0), (1, 1.0))
    for bad in ("x,x,z", "x,y", "a,b,c", "xyz"):
        with pytest.raises(InputError, match="--axes"):
            parse_axes(bad)


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "polarguide", "ship", "import-mesh", *args],
                          capture_output=True, text=True, timeout=120)


@pytest.mark.regression
def test_cli_writes_files_and_bad_input_exits_2(tmp_path, capsys):
    from polarguide.cli import main

    v, f = V.wigley_mesh(nx=41, nz=21)
    p = tmp_path / "hull.stl"
    V.write_stl(p, v, f)
    r = _cli(str(p), "--name", "wig", "--out", str(tmp_path), "--lpp", "100", "--json")
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "wig.toml").exists() and (tmp_path / "wig_offsets.csv").exists()
    bad = tmp_path / "bad.stl"
    bad.write_text("solid nothing\nthis is not a facet\nendsolid\n")
    for args, word in [((str(tmp_path / "none.stl"),), "not found"),
                       ((str(p), "--axes", "x,q,z"), "--axes"),
                       ((str(p), "--scale", "-1"), "--scale"),
                       ((str(bad),), "bad.stl")]:
        capsys.readouterr()
        assert main(["ship", "import-mesh", *args, "--name", "x",
                     "--out", str(tmp_path / "o")]) == 2, args
        err = capsys.readouterr().err
        assert word in err and "Traceback" not in err, (args, err)
    with pytest.raises(SystemExit) as e:          # argparse: an unknown unit
        main(["ship", "import-mesh", str(p), "--units", "inch", "--name", "x", "--out", "o"])
    assert e.value.code == 2
