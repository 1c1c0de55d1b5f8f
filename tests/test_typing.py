"""Type hints on the public functions (the package ships ``py.typed``).

Every public function of the modules below (module level, and the public methods of public
classes) annotates each parameter except ``self``/``cls`` and its return. The source is read
with :mod:`ast`, nothing is imported.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"

# Modules held to the rule, the numba kernel modules included (numba ignores the hints). Still to
# be added to this list: the package's own __init__ and __main__. The compiled kernels of the
# private module polarguide.ship._section_kernel are not public.
TYPED_MODULES = (
    "polarguide.constants",
    "polarguide.errors",
    "polarguide.files",
    "polarguide.units",
    "polarguide.risk.exposure",
    "polarguide.risk.zones",
    "polarguide.sea._kernels",
    "polarguide.sea.effective",
    "polarguide.sea.encounter",
    "polarguide.sea.periods",
    "polarguide.sea.realisation",
    "polarguide.sea.regular",
    "polarguide.sea.shortcrested",
    "polarguide.sea.synthesis",
    "polarguide.sea.spectra",
    "polarguide.ship.gridimport",
    "polarguide.ship.hull",
    "polarguide.ship.hydrostatics",
    "polarguide.ship.meshimport",
    "polarguide.ship.model",
    "polarguide.ship.sections",
    "polarguide.ship.writer",
    "polarguide.hydro.bem",
    "polarguide.hydro.damping",
    "polarguide.roll",
    "polarguide.roll.common",
    "polarguide.roll.hproll",
    "polarguide.roll.kernels",
    "polarguide.roll.kernels3dof",
    "polarguide.roll.kernels_hproll",
    "polarguide.roll.mathieu",
    "polarguide.roll.onedof",
    "polarguide.roll.onehalfdof",
    "polarguide.roll.rk4",
    "polarguide.roll.simulate",
    "polarguide.roll.threedof",
    "polarguide.roll.threedof_model",
    "polarguide.roll.threedof_run",
    "polarguide.roll.heavepitch",
    "polarguide.rules.abs_guide",
    "polarguide.rules.check",
    "polarguide.rules.circ1228",
    "polarguide.rules.sgisc",
    "polarguide.rules.stability",
    "polarguide.rules.tables",
    "polarguide.cube.build",
    "polarguide.cube.io",
    "polarguide.cube.query",
    "polarguide.guidance.advice",
    "polarguide.guidance.checks",
    "polarguide.guidance.live",
    "polarguide.guidance.loading",
    "polarguide.monitor.detector",
    "polarguide.monitor.engine",
    "polarguide.monitor.sources",
    "polarguide.monitor.spectral",
    "polarguide.voyage.assess",
    "polarguide.voyage.demo",
    "polarguide.voyage.forecast",
    "polarguide.voyage.report",
    "polarguide.voyage.route",
    "polarguide.voyage.synthetic",
    "polarguide.sheets.manual",
    "polarguide.sheets.polar",
    "polarguide.sheets.selection",
    "polarguide.sheets.style",
    "polarguide.sheets.view",
    "polarguide.cli",
    "polarguide.cli.check",
    "polarguide.cli.common",
    "polarguide.cli.cube",
    "polarguide.cli.hydrostatics",
    "polarguide.cli.monitor",
    "polarguide.cli.serve",
    "polarguide.cli.sheets",
    "polarguide.cli.ship",
    "polarguide.cli.simulate",
    "polarguide.cli.voyage",
    "polarguide.dashboard",
    "polarguide.dashboard.app",
    "polarguide.dashboard.audit",
    "polarguide.dashboard.fields",
    "polarguide.dashboard.monitor_pane",
    "polarguide.dashboard.polar",
    "polarguide.dashboard.server",
    "polarguide.dashboard.theme",
    "polarguide.dashboard.voyage_tab",
)

_FUNCS = (ast.FunctionDef, ast.AsyncFunctionDef)


def _is_static(fn: ast.FunctionDef | ast.AsyncFunctionDef) -> bool:
    return any(isinstance(d, ast.Name) and d.id == "staticmethod" for d in fn.decorator_list)


def _missing(fn: ast.FunctionDef | ast.AsyncFunctionDef, method: bool) -> list[str]:
    """Names of the parameters without an annotation, and ``return`` when that has none."""
    a = fn.args
    params = [*a.posonlyargs, *a.args]
    if method and params and not _is_static(fn) and params[0].arg in ("self", "cls"):
        params = params[1:]
    out = [p.arg for p in params if p.annotation is None]
    if a.vararg is not None and a.vararg.annotation is None:
        out.append(f"*{a.vararg.arg}")
    out += [p.arg for p in a.kwonlyargs if p.annotation is None]
    if a.kwarg is not None and a.kwarg.annotation is None:
        out.append(f"**{a.kwarg.arg}")
    if fn.returns is None:
        out.append("return")
    return out


def unannotated(source: str) -> list[str]:
    """``name: missing, ...`` of every public function of a module's source lacking a hint."""
    tree = ast.parse(source)
    found = []
    for node in tree.body:
        if isinstance(node, _FUNCS) and not node.name.startswith("_"):
            items = [(node.name, node, False)]
        elif isinstance(node, ast.ClassDef) and not node.name.startswith("_"):
            items = [(f"{node.name}.{sub.name}", sub, True) for sub in node.body
                     if isinstance(sub, _FUNCS) and not sub.name.startswith("_")]
        else:
            continue
        for name, fn, method in items:
            miss = _missing(fn, method)
            if miss:
                found.append(f"{name} (line {fn.lineno}): {', '.join(miss)}")
    return found


def _module_file(name: str) -> Path:
    base = SRC.joinpath(*name.split("."))
    return base / "__init__.py" if base.is_dir() else base.with_suffix(".py")


@pytest.mark.regression
@pytest.mark.parametrize("module", TYPED_MODULES)
def test_public_functions_have_type_hints(module):
    path = _module_file(module)
    assert path.is_file(), f"{module}: no file {path}"
    missing = unannotated(path.read_text(encoding="utf-8"))
    assert not missing, f"{module}: public functions without type hints:\n  " + "\n  ".join(
        missing)


_PROBE = '''
def public(a, b: int = 1, *rest, key=None, **options):
    return a

def hinted(a: float, *, b: str = "") -> float:
    return a

def _private(a):
    return a

class Public:
    def method(self, x):
        return x

    @property
    def value(self):
        return 1

    @staticmethod
    def static(self) -> int:
        return 0

    @classmethod
    def build(cls, y: int) -> "Public":
        return cls()

    def _helper(self, z):
        return z

class _Private:
    def method(self, x):
        return x
'''


@pytest.mark.regression
def test_missing_hints_are_detected():
    """The check can fail: a probe module without hints is reported, function by function."""
    found = unannotated(_PROBE)
    assert len(found) == 4, found
    public, method, value, static = found
    assert public.startswith("public ") and public.endswith(
        "a, *rest, key, **options, return")
    assert method.startswith("Public.method ") and method.endswith("x, return")
    assert value.startswith("Public.value ") and value.endswith(": return")
    # a static method's first parameter is an ordinary one, whatever its name
    assert static.startswith("Public.static ") and static.endswith(": self")
    assert unannotated("def f(a: int, /, b: int, *c: int, d: int, **e: int) -> None: ...\n") == []
