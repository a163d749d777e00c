"""The README's result tables against the committed outputs they quote.

A table follows a line `<!-- numbers from: FILE ... -->`; every number in its body (but the first
column, which names the row) must be, at the precision printed, a value of one of those files
(a CSV cell or a JSON leaf). A cell that states a bound (`> 60`) is not a value.
"""

import json
import re
from decimal import Decimal
from pathlib import Path

import pandas as pd
import pytest
from helpers import REPO

MARKER = re.compile(r"<!-- numbers from: (.+?) -->")
NUMBER = re.compile(r"(?<![\w.])-?\d+(?:\.\d+)?(?:e-?\d+)?(?![\w.])")


def file_values(path: Path) -> list[float]:
    if path.suffix == ".json":
        leaves, todo = [], [json.loads(path.read_text())]
        while todo:
            item = todo.pop()
            if isinstance(item, dict | list):
                todo.extend(item.values() if isinstance(item, dict) else item)
            elif isinstance(item, int | float) and not isinstance(item, bool):
                leaves.append(float(item))
        return leaves
    frame = pd.read_csv(path)
    return [float(v) for v in frame.select_dtypes("number").to_numpy().ravel()]


def resolution(token: str) -> float:
    """Half the unit of the last digit printed: 1.82e-5 -> 5e-8, 0.409 -> 5e-4."""
    exponent = Decimal(token).as_tuple().exponent
    return 0.5 * 10.0**exponent * (1 + 1e-9)


def tables() -> list[tuple[str, list[str], list[str]]]:
    """(marker, source files, body rows) of every marked table in the README."""
    lines = (REPO / "README.md").read_text().splitlines()
    found = []
    for i, line in enumerate(lines):
        if match := MARKER.search(line):
            body = []
            for row in lines[i + 1 :]:
                if not row.startswith("|"):
                    break
                body.append(row)
            found.append((line, match.group(1).split(), body[2:]))  # header, rule skipped
    return found


def test_the_readme_marks_its_result_tables():
    assert len(tables()) >= 3 and all(body for _, _, body in tables())


@pytest.mark.parametrize("marker, sources, body", tables(), ids=lambda v: str(v)[:40])
def test_every_number_of_a_result_table_is_in_its_files(marker, sources, body):
    values = [v for name in sources for v in file_values(REPO / name)]
    for row in body:
        for cell in row.strip("|").split("|")[1:]:
            if cell.strip().startswith((">", "<")):
                continue
            for token in NUMBER.findall(cell.replace("**", "")):
                target, tolerance = float(token), resolution(token)
                assert any(abs(v - target) <= tolerance for v in values), (
                    f"README: {token} in {row!r} is in none of {sources}: re-run what writes "
                    "them and update the table"
                )
