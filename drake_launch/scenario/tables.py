"""CSV tables a scenario points at (wave components, elevation records, RAO tables).

Layout: UTF-8 text (a byte-order mark is allowed), comment lines start with '#', blank
lines are skipped, the first other line is the header (column names), every other line
one row with as many comma-separated values as the header. `read_numeric_table` checks
all of that and that every value it returns is a finite number, and reports the first
problem as a ScenarioError naming the file, the scenario key, the line and the column.
What the values mean (ranges, monotonic time...) is checked by each reader.
"""

from __future__ import annotations

import csv
import functools
from pathlib import Path

import numpy as np

from drake_launch.errors import ScenarioError

#: Largest table file [bytes]: an elevation record of MAX_ROWS samples is about 25 MB.
MAX_TABLE_BYTES = 64_000_000
#: Most data rows a table may have (a 1e6-sample record: 28 h at 10 Hz).
MAX_ROWS = 1_000_000


def _value_text(text: str) -> str:
    return text if len(text) <= 40 else text[:37] + "..."


def _lines(p: Path, key: str, what: str) -> list[tuple[int, str]]:
    """(line number, text) of the non-comment, non-blank lines of a table file."""
    try:
        if not p.is_file():
            raise ScenarioError(str(p), key, f"{what} not found" if not p.is_dir()
                                else f"{what} is a folder, not a file")
        size = p.stat().st_size
        if size > MAX_TABLE_BYTES:
            raise ScenarioError(str(p), key, f"{what} of {size} bytes is larger than the "
                                f"{MAX_TABLE_BYTES} bytes allowed (about {MAX_ROWS} rows)")
        raw = p.read_bytes()
    except OSError as exc:
        raise ScenarioError(str(p), key, f"cannot read the {what}: {exc.strerror or exc}") \
            from None
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ScenarioError(str(p), key, f"the {what} is not UTF-8 text (byte "
                            f"0x{raw[exc.start]:02x} at offset {exc.start}); save it as "
                            "UTF-8 CSV") from None
    if "\x00" in text:
        raise ScenarioError(str(p), key, f"the {what} holds NUL characters: not a CSV text")
    return [(i + 1, ln) for i, ln in enumerate(text.splitlines())
            if ln.strip() and not ln.lstrip().startswith("#")]


def _parse(p: Path, key: str, what: str):
    """(header names, [(line number, fields)]) with the layout checks of the module."""
    lines = _lines(p, key, what)
    if not lines:
        raise ScenarioError(str(p), key, f"the {what} is empty (no header line)")
    if len(lines) - 1 > MAX_ROWS:
        raise ScenarioError(str(p), key, f"the {what} has {len(lines) - 1} rows; at most "
                            f"{MAX_ROWS} are allowed")
    try:  # line by line: a stray quote cannot swallow the following lines
        parsed = [next(csv.reader([ln])) for _, ln in lines]
    except csv.Error as exc:
        raise ScenarioError(str(p), key, f"the {what} is not readable CSV: {exc}") from None
    header = [h.strip() for h in parsed[0]]
    line0 = lines[0][0]
    if any(not h for h in header):
        raise ScenarioError(str(p), key, f"line {line0}: the header has an empty column "
                            "name (a trailing comma?)")
    dup = sorted({h for h in header if header.count(h) > 1})
    if dup:
        raise ScenarioError(str(p), key, f"line {line0}: column {dup[0]!r} appears twice in "
                            "the header")
    rows = []
    for (line, _), fields in zip(lines[1:], parsed[1:], strict=True):
        if len(fields) != len(header):
            raise ScenarioError(str(p), key, f"line {line}: unreadable numbers: "
                                f"{len(fields)} values where the header has {len(header)} "
                                "columns")
        rows.append((line, fields))
    return header, rows


@functools.lru_cache(maxsize=16)
def _read_cached(path: str, mtime_ns: int, size: int, key: str, what: str,
                 columns: tuple[str, ...]):
    p = Path(path)
    header, rows = _parse(p, key, what)
    out = {}
    for c in columns:
        if c not in header:
            continue
        j = header.index(c)
        texts = [fields[j].strip() for _, fields in rows]
        try:
            values = np.array(texts, dtype=float)
        except ValueError:  # find the row to name (the fast conversion does not say)
            for (line, _), text in zip(rows, texts, strict=True):
                try:
                    float(text)
                except ValueError:
                    raise ScenarioError(str(p), key, f"line {line}, column {c!r}: "
                                        f"unreadable number {_value_text(text)!r}") from None
            raise ScenarioError(str(p), key, f"column {c!r}: not readable as numbers") \
                from None
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            i = int(bad[0])
            raise ScenarioError(str(p), key, f"line {rows[i][0]}, column {c!r}: {texts[i]} is "
                                "not a finite number")
        values.setflags(write=False)
        out[c] = values
    lines = np.array([line for line, _ in rows], dtype=np.int64)
    lines.setflags(write=False)
    return tuple(header), out, lines


def read_numeric_table(path, key: str, what: str, columns, min_rows: int = 1):
    """Read the numeric ``columns`` of a CSV table (module docstring).

    Args:
        path: the CSV file.
        key: the scenario key that points at it (named in messages).
        what: what the file is ("wave component table", ...), for messages.
        columns: the column names wanted; those absent from the header are left out of the
            result (the reader decides which are required).
        min_rows: fewest data rows accepted.

    Returns:
        (path, header names, {column: (n,) float array}, (n,) line numbers of the rows):
        every returned value finite. The arrays are read-only (cached by path,
        modification time and size, so a scenario check and the Diagram read a file once).
    """
    p = Path(path)
    try:
        st = p.stat()
        stamp = (str(p.resolve()), st.st_mtime_ns, st.st_size)
    except (OSError, ValueError):
        stamp = (str(p), 0, -1)  # not there: _parse reports it
    header, values, lines = _read_cached(*stamp, key, what, tuple(columns))
    if lines.size < min_rows:
        raise ScenarioError(str(p), key, f"the {what} has {lines.size} data rows; at least "
                            f"{min_rows} needed")
    return p, list(header), dict(values), lines


class TableColumnsWarning(UserWarning):
    """A table's columns that no reader uses (a note, a unit), ignored."""


#: A column's values as periods [s], for the columns that say the same thing as period_s.
_AS_PERIOD = {"period_s": lambda v: v, "frequency_hz": lambda v: 1.0 / v,
              "frequency_rad_s": lambda v: 2 * np.pi / v}


def require_columns(p, key: str, what: str, header, needed, one_of=(), values=None,
                    lines=None):
    """Raise naming the missing columns unless ``header`` has all ``needed`` and, if
    ``one_of`` is given, one of them; return the first of ``one_of`` present.

    Several of ``one_of`` (period and frequency columns, `_AS_PERIOD`) are allowed when
    they agree on every row (relative 1e-6; ``values`` and ``lines`` from
    `read_numeric_table`), else refused naming the line. A column no reader knows is
    refused when it is close to a known name (difflib, ratio >= 0.8: a misspelt column
    would be ignored), else ignored with a TableColumnsWarning (a note, a unit column)."""
    import difflib
    import warnings

    missing = [c for c in needed if c not in header]
    present = [c for c in one_of if c in header]
    if one_of and not present:
        missing.append(" or ".join(one_of))
    if missing:
        raise ScenarioError(str(p), key, f"the {what} lacks the columns "
                            f"{', '.join(missing)}; found: {', '.join(header) or 'none'}")
    if len(present) > 1:
        if values is None or not all(c in _AS_PERIOD for c in present):
            raise ScenarioError(str(p), key, f"the {what} has the columns "
                                f"{', '.join(present)}: give one of {', '.join(one_of)}")
        T0 = _AS_PERIOD[present[0]](values[present[0]])
        for c in present[1:]:
            with np.errstate(divide="ignore"):
                T = _AS_PERIOD[c](values[c])
            bad = np.flatnonzero(~(np.abs(T - T0) <= 1e-6 * np.abs(T0)))
            if bad.size:
                i = int(bad[0])
                raise ScenarioError(str(p), key, f"line {int(lines[i])}: {present[0]} = "
                                    f"{values[present[0]][i]:.6g} and {c} = {values[c][i]:.6g} "
                                    f"disagree (periods {T0[i]:.6g} s and {T[i]:.6g} s); "
                                    "give one of them, or make them agree")
    known = (*needed, *one_of)
    unknown = [c for c in header if c not in known]
    for c in unknown:
        close = difflib.get_close_matches(c, known, n=1, cutoff=0.8)
        if close:
            raise ScenarioError(str(p), key, f"the {what} has the column {c!r}: is it "
                                f"{close[0]!r} misspelt? known columns: {', '.join(known)}")
    if unknown:
        warnings.warn(TableColumnsWarning(
            f"{p}: the {what} ({key}) has columns no reader uses, ignored: "
            f"{', '.join(unknown)}"), stacklevel=1)  # one location: shown once
    return present[0] if present else None


def check_range(p, key: str, what: str, lines, name: str, values, lo: float, hi: float,
                why: str, lo_open: bool = False, unit: str = ""):
    """Raise naming the first row of ``values`` outside [lo, hi] (or (lo, hi])."""
    bad = (values < lo) | (values > hi) | ((values == lo) if lo_open else False)
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        left = "(" if lo_open else "["
        u = f" {unit}" if unit else ""
        raise ScenarioError(str(p), key, f"line {int(lines[i])}, column {name!r}: "
                            f"{values[i]:.6g} is outside {left}{lo:g}, {hi:g}]{u} ({why})")


def read_csv_table(path, key: str, what: str = "file"):
    """(path, rows as dicts of strings, column names), with the layout checks of
    `read_numeric_table` (encoding, header, row lengths)."""
    p = Path(path)
    header, rows = _parse(p, key, what)
    return p, [dict(zip(header, fields, strict=True)) for _, fields in rows], header
