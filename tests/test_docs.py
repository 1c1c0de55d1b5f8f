"""The documentation: no development history in the product, the site builds strictly and offline,
the generated validation pages follow the stored results, the guides quote the code's own words.
"""

from __future__ import annotations

import ast
import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]

# Words of a development diary: numbered work periods, numbered or ordinal rounds, issue numbers,
# dropped attempts, the day of writing. The bare word "session" is not one of them (Panel, Bokeh
# and pytest use it).
HISTORY = re.compile(
    r"\bsession \d+|\b(first|second|third|this|last|next|previous) r[o]und\b|\br[o]und \d+"
    r"|\bissu[e] \d+|tried and dro[p]ped|\bt[o]day\b", re.IGNORECASE)
SCANNED = ("README.md", "validation", "docs", "src", "tests", "data", "app", "benchmarks",
           "scripts")
NOT_SCANNED = {"CHANGELOG.md"}     # the changelog is history by version
BINARY_SUFFIXES = {".nc", ".png", ".pdf", ".jpg", ".jpeg", ".gif", ".svg", ".ico", ".stl", ".npz",
                   ".npy", ".nbi", ".nbc", ".pyc", ".so", ".gz", ".zip", ".woff", ".woff2"}

def _load_generator():
    spec = importlib.util.spec_from_file_location("make_docs_pages",
                                                  REPO / "scripts" / "make_docs_pages.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules.setdefault(spec.name, mod)        # dataclasses look their module up there
    spec.loader.exec_module(sys.modules[spec.name])
    return sys.modules[spec.name]

def _scanned_files():
    """Text files under SCANNED that git tracks or would track (ignored files left out)."""
    try:
        out = subprocess.run(["git", "ls-files", "--cached", "--others", "--exclude-standard",
                              "--", *SCANNED], cwd=REPO, capture_output=True, text=True,
                             check=True).stdout.splitlines()
        paths = [REPO / p for p in out]
    except (OSError, subprocess.CalledProcessError):      # not a git checkout
        paths = []
        for top in SCANNED:
            p = REPO / top
            paths += [p] if p.is_file() else [q for q in p.rglob("*") if q.is_file()
                                              and "__pycache__" not in q.parts
                                              and not any(s.endswith(".egg-info") for s in q.parts)]
    for path in sorted(set(paths)):
        rel = path.relative_to(REPO).as_posix()
        if rel in NOT_SCANNED or path.suffix.lower() in BINARY_SUFFIXES or not path.is_file():
            continue
        data = path.read_bytes()
        if b"\0" in data[:8192]:
            continue
        yield rel, data.decode("utf-8", errors="replace")

@pytest.mark.regression
def test_no_development_history_in_the_product():
    """README, docs, src, tests, data (grid files included) and app carry no diary words: history
    that matters to users is in CHANGELOG.md, by version."""
    hits = []
    for rel, text in _scanned_files():
        for n, line in enumerate(text.splitlines(), 1):
            m = HISTORY.search(line)
            if m:
                hits.append(f"{rel}:{n}: {m.group(0)!r}: {line.strip()[:120]}")
    assert not hits, (f"{len(hits)} development-history words (move them to CHANGELOG.md or say "
                      "what the thing is):\n" + "\n".join(hits))

@pytest.mark.regression
def test_history_pattern_catches_the_diary_and_spares_ordinary_words():
    """The pattern itself: it must catch each kind of diary word and not the bare 'session'."""
    # the probes are assembled here so that this file does not itself read as a diary
    words = {"s": "Session", "r": "round", "i": "issue", "d": "dropped", "t": "to" + "day"}
    for bad in ("{s} 9's rebuild", "the first {r}'s cube", "this {r}", "{r} 2", "see {i} 11",
                "Tried and {d}: prefetch", "measured {t}"):
        bad = bad.format(**words)
        assert HISTORY.search(bad), bad
    for ok in ("a Bokeh session", "pytest session fixture", "rounded once", "a round trip",
               "issues of the tracker", "the roundness"):
        assert not HISTORY.search(ok), ok

@pytest.mark.regression
def test_docs_build_strictly_offline(tmp_path):
    """`mkdocs build --strict` succeeds (every link, anchor, snippet and API directive resolves)
    and the site loads no script, style sheet or font from another host."""
    missing = [m for m in ("mkdocs", "material", "mkdocstrings", "mkdocstrings_handlers")
               if importlib.util.find_spec(m) is None]
    if missing:
        pytest.skip(f"documentation tools not installed ({', '.join(missing)}): "
                    "pip install mkdocs mkdocs-material 'mkdocstrings[python]'")
    site = tmp_path / "site"
    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-q",
                           "-f", str(REPO / "mkdocs.yml"), "-d", str(site)],
                          cwd=REPO, capture_output=True, text=True, timeout=900,
                          env={**os.environ, "NO_MKDOCS_2_WARNING": "1"})
    assert proc.returncode == 0, proc.stdout + proc.stderr
    external = re.compile(r"<(?:script|link|img)\b[^>]*\b(?:src|href)=\"(?:https?:)?//[^\"]+\"")
    loads = [f"{p.relative_to(site)}: {m.group(0)}" for p in site.rglob("*.html")
             for m in external.finditer(p.read_text(errors="replace"))]
    assert not loads, "\n".join(loads[:20])
    for page in ("master.html", "loading-office.html", "naval-architect.html", "method.html",
                 "validation/index.html", "validation/independent-checks.html",
                 "reference/interfaces.html", "reference/file-formats.html",
                 "reference/api.html", "changelog.html"):
        assert (site / page).is_file(), page

@pytest.mark.regression
def test_generated_validation_pages_follow_the_stored_results(tmp_path):
    """docs/validation/ equals what scripts/make_docs_pages.py makes now from validation/results/
    (rerun the script after a validation run)."""
    gen = _load_generator()
    written = gen.generate(tmp_path, with_markers=False)
    docs = REPO / "docs" / "validation"
    stale = [p.name for p in written
             if not (docs / p.name).is_file() or (docs / p.name).read_bytes() != p.read_bytes()]
    names = {p.name for p in written} | {"independent-checks.md"}
    left = sorted(p.name for p in docs.iterdir() if p.name not in names)
    assert not stale and not left, (f"out of date: {stale}, left over: {left}; run "
                                    "python scripts/make_docs_pages.py")
    # every figure shown is a stored file's, and every page names the command that makes it
    nav = (REPO / "mkdocs.yml").read_text()
    for page in gen.all_pages():
        text = (tmp_path / f"{page.name}.md").read_text()
        assert "**Made by**" in text and page.commands[0] in text, page.name
        for src in page.sources:
            assert (REPO / src).is_file(), src
        assert f"validation/{page.name}.md" in nav, f"validation/{page.name}.md not in the nav"

@pytest.mark.regression
def test_api_pages_follow_the_package_layout():
    """docs/reference/api.md and api/*.md name every public module that exists, and only those
    (rerun scripts/make_docs_pages.py --api after moving a module; add a new subpackage's page
    to the nav of mkdocs.yml)."""
    gen = _load_generator()
    ref = REPO / "docs" / "reference"
    pages = gen.api_pages()
    stale = [rel for rel, text in pages.items()
             if not (ref / rel).is_file() or (ref / rel).read_text() != text]
    extra = sorted(p.name for p in (ref / "api").glob("*.md") if f"api/{p.name}" not in pages)
    assert not stale and not extra, (f"out of date: {stale}, left over: {extra}; run "
                                     "python scripts/make_docs_pages.py --api")
    nav = (REPO / "mkdocs.yml").read_text()
    missing = [rel for rel in [*pages, "constants.md"] if f"reference/{rel}" not in nav]
    assert not missing, f"API pages missing from the nav of mkdocs.yml: {missing}"

@pytest.mark.regression
def test_constants_page_follows_the_registry():
    """docs/reference/constants.md is polarguide.constants.REGISTRY as it is now, every
    constant with its status (rerun scripts/make_docs_pages.py --api after changing one)."""
    from polarguide.constants import REGISTRY

    gen = _load_generator()
    text = (REPO / "docs" / "reference" / "constants.md").read_text()
    assert text == gen.constants_page(), "run python scripts/make_docs_pages.py --api"
    for name, c in REGISTRY.items():
        assert f"| `{name}` |" in text and c.status in text, name

def _static_marked(marker):
    """Test functions carrying ``marker`` by decorator, class or module ``pytestmark``, or a
    ``pytest.param(..., marks=...)``: read from the sources, nothing imported."""
    def names(node):
        return {n.attr for n in ast.walk(node) if isinstance(n, ast.Attribute)
                and isinstance(n.value, ast.Attribute) and n.value.attr == "mark"}

    def pytestmark(body):
        return set().union(*[names(st.value) for st in body if isinstance(st, ast.Assign)
                             and any(isinstance(t, ast.Name) and t.id == "pytestmark"
                                     for t in st.targets)] or [set()])

    found = set()
    for path in sorted((REPO / "tests").rglob("test_*.py")):
        rel = path.relative_to(REPO).as_posix()
        tree = ast.parse(path.read_text())
        mod_marks = pytestmark(tree.body)

        def visit(body, prefix, inherited):
            for node in body:
                if isinstance(node, ast.ClassDef) and node.name.startswith("Test"):
                    marks = inherited | pytestmark(node.body) | set().union(
                        *[names(d) for d in node.decorator_list] or [set()])
                    visit(node.body, f"{prefix}{node.name}::", marks)
                elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) \
                        and node.name.startswith("test"):
                    marks = inherited | set().union(*[names(d) for d in node.decorator_list]
                                                    or [set()])
                    if marker in marks:
                        found.add(f"{rel}::{prefix}{node.name}")

        visit(tree.body, "", mod_marks)
    return found

@pytest.mark.regression
def test_independent_checks_page_lists_the_marked_tests():
    """docs/validation/independent-checks.md lists exactly the tests the sources mark
    independent, regression and equivalence (rerun scripts/make_docs_pages.py after marking)."""
    page = (REPO / "docs" / "validation" / "independent-checks.md").read_text()
    sections = re.split(r"^## ", page, flags=re.M)[1:]
    gen = _load_generator()
    for marker in gen.MARKERS:
        section = next(s for s in sections if f"-m {marker}" in s.splitlines()[0])
        listed = set(re.findall(r"^\| `([^`]+)`", section, flags=re.M))
        marked = _static_marked(marker)
        assert listed == marked, (
            f"{marker}: marked but not listed {sorted(marked - listed)}; listed but not marked "
            f"{sorted(listed - marked)}; run python scripts/make_docs_pages.py")
        if not marked:
            assert "None marked." in section

@pytest.mark.regression
def test_master_guide_quotes_the_zone_rule_as_the_code_words_it():
    """The bridge guide quotes the zone rule exactly as polarguide prints it."""
    from polarguide.risk.zones import zone_definition_text

    text = (REPO / "docs" / "master.md").read_text()
    assert f"> {zone_definition_text()}\n" in text

@pytest.mark.regression
@pytest.mark.parametrize("guide", ["loading-office.md", "naval-architect.md", "master.md"])
def test_python_examples_of_the_guides_run(guide):
    """Every ``python`` block of a guide runs as written against the installed package."""
    blocks = re.findall(r"^```python\n(.*?)^```", (REPO / "docs" / guide).read_text(),
                        flags=re.M | re.S)
    for code in blocks:
        exec(compile(code, f"docs/{guide}", "exec"), {"__name__": "__docs__"})

@pytest.mark.regression
def test_readme_is_a_front_page():
    """README.md: at most about 150 lines, the two commands CI and users run, links into docs/."""
    text = (REPO / "README.md").read_text()
    assert len(text.splitlines()) <= 160
    assert "pip install -e . && polarguide serve" in text
    assert 'pip install -e ".[test]" && python -m pytest -q' in text
    for link in re.findall(r"\]\(((?:docs/|CHANGELOG)[^)#]*)", text):
        assert (REPO / link).is_file(), link
