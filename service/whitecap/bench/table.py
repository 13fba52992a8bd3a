"""Tables rendered two ways: aligned for the terminal, pipe tables for Markdown."""

import textwrap
from dataclasses import dataclass

TERMINAL_WIDTH = 100  # the terminal report's notes wrap here; its tables are built to fit


@dataclass(frozen=True)
class Table:
    title: str
    headers: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    notes: tuple[str, ...] = ()

    @property
    def numeric(self) -> tuple[bool, ...]:
        """Columns whose cells are all numbers (or "-") align right."""
        columns = zip(*self.rows) if self.rows else ((),) * len(self.headers)
        return tuple(all(_numeric(c) or c in ("-", "") for c in column) and any(map(_numeric, column))
                     for column in columns)

    def terminal(self) -> str:
        widths = [max(len(cell) for cell in column) for column in zip(self.headers, *self.rows)]
        right = self.numeric

        def line(cells: tuple[str, ...]) -> str:
            return "  ".join(c.rjust(w) if r else c.ljust(w) for c, w, r in zip(cells, widths, right)).rstrip()

        body = [line(self.headers), "  ".join("-" * w for w in widths), *(line(r) for r in self.rows)]
        notes = [textwrap.fill(note, TERMINAL_WIDTH, subsequent_indent="  ") for note in self.notes]
        return "\n".join([self.title, *body, *notes]).rstrip() + "\n"

    def markdown(self) -> str:
        def line(cells: tuple[str, ...]) -> str:
            return "| " + " | ".join(cell.replace("|", "\\|") for cell in cells) + " |"

        align = tuple("---:" if right else "---" for right in self.numeric)
        body = [line(self.headers), line(align), *(line(r) for r in self.rows)]
        notes = [f"- {note}" for note in self.notes]
        return "\n".join([f"### {self.title}", "", *body, *([""] + notes if notes else [])]) + "\n"


def _numeric(cell: str) -> bool:
    """Numbers and ranges like "1.2-3.4" or "2.0x" align right."""
    try:
        float(cell.split("–")[0].rstrip("x×%"))
    except ValueError:
        return False
    return True


def ms(value: float | None) -> str:
    """Milliseconds to three significant figures."""
    if value is None:
        return "-"
    if value >= 100:
        return f"{value:.0f}"
    return f"{value:.3g}" if value >= 1 else f"{value:.3f}"


def error_cell(value: float | None) -> str:
    """Three significant figures from 0.01 to 1000, else scientific with two."""
    if value is None:
        return "-"
    if value == 0:
        return "0"
    return f"{value:.3g}" if 0.01 <= abs(value) < 1000 else f"{value:.1e}"
