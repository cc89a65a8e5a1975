"""CSV tables a scenario points at (wave components, elevation records, RAO tables):
comment lines start with '#', the first other line is the header."""

from __future__ import annotations

import csv
from pathlib import Path

from drake_launch.errors import ScenarioError


def read_csv_table(path, key: str, what: str = "file"):
    """(path, rows as dicts, column names); a missing file is a ScenarioError naming the
    file and the scenario key that points at it."""
    p = Path(path)
    if not p.is_file():
        raise ScenarioError(str(p), key, f"{what} not found")
    with open(p, newline="") as f:
        lines = [ln for ln in f if ln.strip() and not ln.lstrip().startswith("#")]
    reader = csv.DictReader(lines)
    rows = list(reader)
    return p, rows, list(reader.fieldnames or [])
