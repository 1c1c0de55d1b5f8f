"""The import graph: one-way data path, no circle, Panel/Bokeh and Dask only at their edges.

The contracts live in ``pyproject.toml`` (``[tool.importlinter]``) and are checked by
import-linter, which reads every import of the package, function-local ones included.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
RUN = "import sys; from importlinter.cli import lint_imports_command; sys.exit(lint_imports_command())"


def _lint(config: Path):
    return subprocess.run([sys.executable, "-c", RUN, "--config", str(config), "--no-cache"],
                          cwd=REPO, capture_output=True, text=True, timeout=300)


@pytest.mark.regression
def test_import_contracts_hold():
    pytest.importorskip("importlinter", reason="import-linter is a test dependency")
    res = _lint(REPO / "pyproject.toml")
    assert res.returncode == 0, res.stdout + res.stderr
    assert "0 broken" in res.stdout


@pytest.mark.regression
def test_a_broken_contract_is_reported(tmp_path):
    """The check can fail: a layer order that the package contradicts (the cube reads the zone
    rule, so the zone rule cannot sit above the cube) is reported broken."""
    pytest.importorskip("importlinter", reason="import-linter is a test dependency")
    cfg = tmp_path / "contracts.toml"
    cfg.write_text('[tool.importlinter]\nroot_package = "polarguide"\n\n'
                   '[[tool.importlinter.contracts]]\nname = "upside down"\ntype = "layers"\n'
                   'layers = ["polarguide.risk", "polarguide.cube"]\n')
    res = _lint(cfg)
    assert res.returncode != 0
    assert "polarguide.cube is not allowed to import polarguide.risk" in res.stdout
