"""House keeping (issue 12, item 6): command-line parsing lives with the command line.

No physics, regulatory or guidance module of the package imports :mod:`polarguide.cli`; only
the command line's own modules (``cli``, ``__main__`` and the ``cli_*`` helpers) may.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import polarguide

PKG = Path(polarguide.__file__).resolve().parent
CLI_SIDE = {"cli.py", "__main__.py"}


def _imports_cli(path: Path, depth: int | None = None) -> list[int]:
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    if depth is None:
        depth = len(path.relative_to(PKG).parts) - 1      # package depth of the module
    lines = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            mod = node.module or ""
            if node.level == 0:
                hit = mod == "polarguide.cli" or (mod == "polarguide" and any(
                    a.name == "cli" for a in node.names))
            else:
                up = node.level - 1                          # levels above the module's package
                hit = up == depth and (mod == "cli" or (mod == "" and any(
                    a.name == "cli" for a in node.names)))
            if hit:
                lines.append(node.lineno)
        elif isinstance(node, ast.Import):
            if any(a.name == "polarguide.cli" for a in node.names):
                lines.append(node.lineno)
    return lines


def test_no_library_module_imports_the_cli():
    offenders = {}
    for path in sorted(PKG.rglob("*.py")):
        if path.parent == PKG and (path.name in CLI_SIDE or path.name.startswith("cli_")):
            continue
        hits = _imports_cli(path)
        if hits:
            offenders[str(path.relative_to(PKG))] = hits
    assert offenders == {}, f"modules importing polarguide.cli (file: lines): {offenders}"


def test_scanner_sees_an_import_of_the_cli(tmp_path):
    # the check above must be able to fail: the scanner finds each spelling of the import
    fake = PKG / "criteria.py"
    src = fake.read_text(encoding="utf-8")
    tree_lines = _imports_cli(fake)
    assert tree_lines == []
    for text in ("from .cli import print_json\n", "from . import cli\n",
                 "import polarguide.cli\n", "from polarguide.cli import main\n"):
        probe = tmp_path / "probe.py"
        probe.write_text(src + "\n" + text, encoding="utf-8")
        assert _imports_cli(probe, depth=0), text


def test_criteria_imports_without_the_cli():
    code = ("import sys, polarguide.rules.criteria, polarguide.guidance, polarguide.sheets; "
            "sys.exit(int('polarguide.cli' in sys.modules))")
    assert subprocess.run([sys.executable, "-c", code]).returncode == 0
