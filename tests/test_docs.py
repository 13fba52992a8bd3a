"""The repository's documents: every document cited exists, every cited section and in-page link
resolves, and the product speaks of itself only (no references to an issue tracker)."""

import re
import subprocess
from functools import cache
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SKIPPED_DIRS = {".git", ".venv", "build", "dist", "node_modules", "__pycache__", ".hypothesis", ".pytest_cache",
                ".whl", "out"}

# A document is an upper-case Markdown name (MATH.md, README.md, clients/SHM.md); lower-case ones
# (bench.md) are files the programs write.
DOCUMENT = re.compile(r"(?<![\w/.-])((?:[\w.-]+/)*[A-Z][A-Z0-9_-]*\.md)\b")
SECTION_CITATION = re.compile(r"(?<![\w/.-])((?:[\w.-]+/)*[A-Z][A-Z0-9_-]*\.md)((?:\s*(?:,|and)?\s*§[\w-]+)+)")
LINK = re.compile(r"\]\(([^)\s]+)\)")
TRACKER = re.compile(r"\b(?:issue|ticket)s?[\s#-]*\d", re.IGNORECASE)


@cache
def repository_files() -> tuple[Path, ...]:
    """Tracked and untracked, not ignored, text files; without git, a walk that skips build output."""
    try:
        listed = subprocess.run(["git", "-C", str(ROOT), "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                                capture_output=True, check=True).stdout.decode().split("\0")
        paths = [ROOT / name for name in listed if name]
    except (OSError, subprocess.CalledProcessError):
        paths = [p for p in ROOT.rglob("*")
                 if not SKIPPED_DIRS & set(p.relative_to(ROOT).parts) and not p.name.endswith(".egg-info")]
    return tuple(sorted(p for p in paths if p.is_file() and not in_virtual_environment(p) and text_of(p) is not None))


def in_virtual_environment(path: Path) -> bool:
    """Under a top-level virtual environment (.venv is ignored, but others may not be)."""
    parts = path.relative_to(ROOT).parts
    return len(parts) > 1 and (ROOT / parts[0] / "pyvenv.cfg").is_file()


@cache
def text_of(path: Path) -> str | None:
    try:
        return path.read_text(encoding="utf-8")
    except (UnicodeDecodeError, OSError):
        return None


def occurrences(pattern: re.Pattern[str]) -> list[tuple[Path, int, re.Match[str]]]:
    found = []
    for path in repository_files():
        for number, line in enumerate(text_of(path).splitlines(), 1):
            found.extend((path, number, match) for match in pattern.finditer(line))
    return found


def resolve(cited: str, citing: Path) -> Path | None:
    """A cited document, relative to the repository root or to the citing file's folder."""
    for base in (ROOT, citing.parent):
        if (base / cited).is_file():
            return base / cited
    return None


def where(path: Path, line: int) -> str:
    return f"{path.relative_to(ROOT)}:{line}"


def headings(document: Path) -> list[str]:
    return [m.group(1).strip() for m in re.finditer(r"^#+\s+(.+)$", text_of(document), re.MULTILINE)]


def anchor(heading: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces as hyphens."""
    return re.sub(r"[^\w\- ]", "", heading.lower()).replace(" ", "-")


def test_the_scan_sees_the_documents_and_the_citations():
    names = {p.relative_to(ROOT).as_posix() for p in repository_files()}
    assert {"README.md", "MATH.md", "pyproject.toml", "tests/test_docs.py"} <= names
    assert any(m.group(1) == "MATH.md" for _, _, m in occurrences(SECTION_CITATION))


def test_every_cited_document_exists():
    missing = [f"{where(path, line)} cites {m.group(1)}" for path, line, m in occurrences(DOCUMENT)
               if resolve(m.group(1), path) is None]
    assert not missing, "cited documents that are not in the repository:\n" + "\n".join(missing)


def test_every_cited_section_is_a_heading_of_its_document():
    wrong = []
    for path, line, m in occurrences(SECTION_CITATION):
        document = resolve(m.group(1), path)
        known = set(headings(document)) if document else set()
        wrong += [f"{where(path, line)} cites {m.group(1)} §{name}"
                  for name in re.findall(r"§([\w-]+)", m.group(2)) if name not in known]
    assert not wrong, "sections cited but not found among the document's headings:\n" + "\n".join(wrong)


def test_every_markdown_link_resolves():
    broken = []
    for path in repository_files():
        if path.suffix != ".md":
            continue
        anchors = {anchor(h) for h in headings(path)}
        for number, line in enumerate(text_of(path).splitlines(), 1):
            for target in LINK.findall(line):
                if re.match(r"[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
                    continue
                file_part, _, fragment = target.partition("#")
                if file_part and not (path.parent / file_part).exists():
                    broken.append(f"{where(path, number)} links to {target}")
                elif not file_part and fragment not in anchors:
                    broken.append(f"{where(path, number)} links to a heading that is not there: {target}")
    assert not broken, "broken links:\n" + "\n".join(broken)


def test_no_file_refers_to_an_issue_tracker():
    """Code, documents and the strings the programs print name a target by what it is."""
    found = [f"{where(path, line)}: {m.string.strip()[:120]}" for path, line, m in occurrences(TRACKER)]
    assert not found, "references to an issue tracker:\n" + "\n".join(found)
