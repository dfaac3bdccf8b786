"""The docs site's links: every mode's ``Check.evidence`` names a docs page and one of its headings, and every relative
link of README.md and of the pages under docs/ resolves to a file of the repository.

Text only (no MkDocs import): the anchors are MkDocs' default slugs (Python-Markdown's ``toc`` extension), which
``make docs`` (``mkdocs build --strict``) uses; links into ``results/`` (written by ``make reproduce``) and external
links are skipped.
"""

from __future__ import annotations

import pathlib
import re
import unicodedata

import pytest

import beamloco
from beamloco.envs.modes import MODES
from beamloco.envs.modes.spec import bench_mode

ROOT = pathlib.Path(beamloco.__file__).resolve().parent
DOCS = ROOT / "docs"
PAGES = sorted(DOCS.rglob("*.md"))
LINK = re.compile(r"\]\(\s*<?([^)\s>]+)")
"""The target of a Markdown inline link or image, ``[text](target)``, ``![alt](target "title")``, also of an image
inside a link's text."""
FENCE = re.compile(r"^(```|~~~).*?^\1", re.M | re.S)
CODE = re.compile(r"`[^`\n]*`")


def slug(heading: str) -> str:
    """MkDocs' default anchor of a heading (Python-Markdown ``toc.slugify``, separator '-'): markup dropped, ASCII,
    lower case, punctuation but '-' and '_' dropped, each run of spaces and '-' one '-'."""
    text = re.sub(r"`([^`]*)`", r"\1", heading)  # code spans keep their text
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", text)  # links keep their text
    text = re.sub(r"[*_]{1,2}([^*_]+)[*_]{1,2}", r"\1", text)  # emphasis
    text = unicodedata.normalize("NFKD", text).encode("ascii", "ignore").decode("ascii")
    text = re.sub(r"[^\w\s-]", "", text).strip().lower()
    return re.sub(r"[-\s]+", "-", text)


def headings(page: pathlib.Path) -> list[str]:
    """The ATX headings of ``page`` (``#`` ... ``######``), fenced code left out."""
    text = FENCE.sub("", page.read_text())
    return [m.group(1).strip().rstrip("#").strip() for m in re.finditer(r"^#{1,6}\s+(.+)$", text, re.M)]


def anchors(page: pathlib.Path) -> set[str]:
    """The anchors MkDocs gives ``page``'s headings (a repeated heading gets ``_1``, ``_2``, ...)."""
    seen: set[str] = set()
    for h in headings(page):
        a = base = slug(h)
        n = 0
        while a in seen:
            n += 1
            a = f"{base}_{n}"
        seen.add(a)
    return seen


def links(page: pathlib.Path) -> list[str]:
    """Every link target of ``page`` outside code (fenced blocks and code spans)."""
    text = CODE.sub("", FENCE.sub("", page.read_text()))
    return [m.group(1) for m in LINK.finditer(text)]


def test_slug_is_mkdocs_default() -> None:
    assert slug("MuJoCo against the independent reference") == "mujoco-against-the-independent-reference"
    assert slug("The section 3.1 material") == "the-section-31-material"
    assert slug("Speed against error (`bench.py`, results/x.md)") == "speed-against-error-benchpy-resultsxmd"
    assert slug("Slither's siblings") == "slithers-siblings"
    assert slug("a - b") == "a-b"


EVIDENCE = [(spec.name, c) for spec in MODES.values() for c in spec.checks if c.evidence]
UNCONVERGED = [(name, bench_mode(name)) for name in MODES if bench_mode(name).unconverged]


def test_some_checks_carry_evidence() -> None:
    assert {name for name, _ in EVIDENCE} >= {"Crawl", "Slither", "JumpForward", "HelixRoll"}


@pytest.mark.parametrize("name, evidence", [(n, c.evidence) for n, c in EVIDENCE]
                         + [(n, b.unconverged_evidence) for n, b in UNCONVERGED],
                         ids=[f"{n}-{c.metric}" for n, c in EVIDENCE] + [f"{n}-unconverged" for n, _ in UNCONVERGED])
def test_evidence_names_a_docs_page_and_one_of_its_headings(name, evidence) -> None:
    """A paper figure's evidence (``Check.evidence``) and an unconverged default's (``BenchMode.unconverged_evidence``,
    which every stated reason must have)."""
    where, _, command = (part.strip() for part in evidence.partition(";"))
    path, sep, anchor = where.partition("#")
    assert path.startswith("docs/") and path.endswith(".md") and sep and anchor, (name, evidence)
    page = ROOT / path
    assert page.is_file(), f"{name}: {path} does not exist"
    assert anchor in anchors(page), f"{name}: no heading of {path} has the anchor #{anchor}: {sorted(anchors(page))}"
    assert "README.md" not in command


@pytest.mark.parametrize("page", [ROOT / "README.md", *PAGES], ids=lambda p: p.relative_to(ROOT).as_posix())
def test_every_relative_link_resolves_to_a_file(page: pathlib.Path) -> None:
    """Links into results/ (``make reproduce`` writes it) and external links are skipped; an anchor into a Markdown
    page must be one of its headings."""
    broken = []
    for target in links(page):
        if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:, file:
            continue
        path, _, anchor = target.partition("#")
        file = (page.parent / path).resolve() if path else page
        try:
            inside = file.relative_to(ROOT).as_posix()
        except ValueError:
            broken.append(f"{target} (outside the repository)")
            continue
        if inside == "results" or inside.startswith("results/"):
            continue
        if not file.is_file():
            broken.append(f"{target} (no such file)")
        elif anchor and file.suffix == ".md" and anchor not in anchors(file):
            broken.append(f"{target} (no such heading)")
    assert not broken, f"{page.relative_to(ROOT)}: {broken}"


def test_the_site_lists_every_page_and_the_api_reference() -> None:
    """mkdocs.yml's nav names every page under docs/ (MkDocs --strict also fails on one it cannot find)."""
    config = (ROOT / "mkdocs.yml").read_text()
    for page in PAGES:
        assert page.relative_to(DOCS).as_posix() in config, f"{page.relative_to(ROOT)} is not in mkdocs.yml's nav"
    api = (DOCS / "api.md").read_text()
    for name in ("beamloco.envs.beam_env.BeamEnv", "beamloco.envs.modes.spec.ModeSpec", "beamloco.actuation",
                 "beamloco.dm", "beamloco.versions", "beamloco.envs.gait"):
        assert f"::: {name}" in api, name


def test_the_gallery_has_a_preview_of_every_registered_mode() -> None:
    gallery = (DOCS / "gallery.md").read_text()
    for name in MODES:
        assert (DOCS / "gallery" / f"{name}.webp").is_file(), f"no preview of {name}: python -m beamloco.gallery"
        assert f"(gallery/{name}.webp)" in gallery, name
