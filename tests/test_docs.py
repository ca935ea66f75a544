"""The documentation the code cites exists: every ``docs/…`` path named in the source, the tests
and the docs is a file of the repository, every ``docs/design.md §N`` names a section of
docs/design.md, and the case-file sketch of its §10 is a valid case."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DESIGN = ROOT / "docs" / "design.md"

#: a repository path under docs/ (a trailing full stop or quote is not part of it)
PATH = re.compile(r"docs/[A-Za-z0-9_./-]*[A-Za-z0-9_]")
#: ``docs/design.md §4``, ``docs/design.md §4, §7``, across a line break of a docstring too
SECTION = re.compile(r"docs/design\.md[\s`*]*((?:§\s*\d+(?:\s*(?:,|–|-|and)\s*(?=§))?)+)")

#: the sections the source cites by number, with a word each must speak of
SECTIONS = {
    1: "what it is for",
    2: "command line",
    3: "frames and signs",
    4: "sloshing",
    5: "vessel",
    6: "environment",
    7: "coupling",
    8: "outputs",
    9: "validation",
    10: "case files",
}


def _sources() -> list[Path]:
    """The files whose citations are checked (not this one: its patterns are not citations)."""
    files = sorted((ROOT / "slosh_cli").rglob("*.py")) + sorted((ROOT / "tests").rglob("*.py"))
    files += sorted((ROOT / "docs").glob("*.md")) + [ROOT / "README.md"]
    return [f for f in files if f.resolve() != Path(__file__).resolve()]


def _headings() -> dict[int, str]:
    return {
        int(m[1]): m[2].lower()
        for m in re.finditer(r"^## (\d+)\. (.+)$", DESIGN.read_text(), flags=re.M)
    }


def test_design_has_the_numbered_sections_the_source_cites():
    """docs/design.md has exactly §1–§10, in order, each on its subject."""
    heads = _headings()
    assert list(heads) == sorted(SECTIONS), heads
    for n, word in SECTIONS.items():
        assert word in heads[n], (n, heads[n])


def test_every_cited_docs_path_exists():
    """Every ``docs/…`` path cited in slosh_cli/ (and the tests, docs/, README) is a file or
    folder of the repository."""
    missing = []
    for f in _sources():
        for m in PATH.finditer(f.read_text()):
            if not (ROOT / m.group(0)).exists():
                missing.append(f"{f.relative_to(ROOT)}: {m.group(0)}")
    assert not missing, missing


def test_every_cited_design_section_exists():
    """Every ``docs/design.md §N`` of the source, the tests, docs/ and README names a section of
    docs/design.md; the source cites it at all (at least one citation is found)."""
    heads = _headings()
    found, bad = 0, []
    for f in _sources():
        for m in SECTION.finditer(f.read_text()):
            for n in re.findall(r"§\s*(\d+)", m.group(1)):
                found += 1
                if int(n) not in heads:
                    bad.append(f"{f.relative_to(ROOT)}: §{n}")
    assert found > 40 and not bad, (found, bad)


def test_the_case_file_sketch_is_a_valid_case(tmp_path):
    """The YAML sketch of docs/design.md §10 loads with the schema (the sketch and the code in
    step)."""
    from slosh_cli.config import load_case

    text = DESIGN.read_text()
    sec = text[text.index("## 10.") :]
    blocks = re.findall(r"```yaml\n(.*?)```", sec, flags=re.S)
    assert len(blocks) == 1
    p = tmp_path / "sketch.yaml"
    p.write_text(blocks[0])
    case = load_case(p)
    assert case.name == "baseline-rect" and case.tanks[0].geometry.type == "rectangular"
    assert case.thrusters.enabled and len(case.thrusters.units) == 2


@pytest.mark.parametrize(
    ("text", "sections"),
    [
        ("see docs/design.md §4, §7.", ["4", "7"]),
        ('"""Exact model (pure; docs/design.md\n    §4).', ["4"]),
        ("docs/design.md §2–§5 and more", ["2", "5"]),
    ],
)
def test_the_citation_pattern_reads_lists_and_line_breaks(text, sections):
    """The citations the checks above read: lists, ranges and a line break inside a docstring."""
    m = SECTION.search(text)
    assert m is not None and re.findall(r"§\s*(\d+)", m.group(1)) == sections
