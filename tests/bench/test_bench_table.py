"""Tables for the terminal and Markdown, number formats, and the plot's Pareto front."""

from hypothesis import given, strategies as st

from whitecap.bench.plot import pareto_front
from whitecap.bench.table import Table, error_cell, ms

TABLE = Table("Title", ("name", "ms"), (("whitecap", "1.5"), ("numpy float64", "-"), ("pyfftw", "12.3")), ("a note",))


def test_terminal_table_aligns_text_left_and_numbers_right():
    lines = TABLE.terminal().splitlines()
    assert lines[0] == "Title" and lines[-1] == "a note"
    header, rule, *rows = lines[1:-1]
    assert len({len(header), len(rule)}) == 1
    assert rows[0] == "whitecap        1.5"
    assert rows[1] == "numpy float64     -"
    assert rows[2] == "pyfftw         12.3"


def test_markdown_table_is_a_pipe_table():
    text = TABLE.markdown().splitlines()
    assert text[0] == "### Title"
    assert text[2:5] == ["| name | ms |", "| --- | ---: |", "| whitecap | 1.5 |"]
    assert text[-1] == "- a note"


def test_number_formats():
    assert [ms(0.41234), ms(12.345), ms(1234.5), ms(None)] == ["0.412", "12.3", "1234", "-"]
    assert [error_cell(1.5e-7), error_cell(0.0912), error_cell(4.08), error_cell(0.0), error_cell(None)] == [
        "1.5e-07", "0.0912", "4.08", "0", "-"]


points = st.lists(st.tuples(st.floats(0.01, 1e4), st.floats(1e-9, 10.0)), min_size=1, max_size=40)


@given(points)
def test_pareto_front_holds_exactly_the_undominated_points(pts):
    front = pareto_front(pts)
    assert [x for x, _ in front] == sorted(x for x, _ in front)
    for x, y in front:  # nothing beats a front point in both coordinates
        assert not any(a <= x and b <= y and (a, b) != (x, y) for a, b in pts)
    for x, y in pts:  # and every point is matched or beaten by one on the front
        assert any(a <= x and b <= y for a, b in front)
