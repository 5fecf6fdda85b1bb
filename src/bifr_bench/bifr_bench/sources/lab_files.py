"""Readers of the lab's exports: LabVIEW load-cell files, encoder files, mocap exports.

Formats (README, "Lab files"):

* **Load cell** — a LabVIEW measurement file (``.lvm``): header blocks, each closed by a
  line ``***End_of_Header***``, then a tab-separated table whose first line names the
  channels (``X_Value`` is the time in s) and whose first force column is in N. The
  header's ``Decimal_Separator`` is honoured. A plain table with a ``time,force`` header
  (comma or tab separated) is accepted too.
* **Encoder** — ``time,angle`` (s, rad) or ``time,angle_deg`` (s, degrees).
* **Motion capture** — one row per marker and frame: ``time,marker_id,x,y,z`` (s, m) or
  ``time,marker_id,x_mm,y_mm,z_mm``; an occluded marker has empty or NaN coordinates, or no
  row at all in that frame.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from bifr_bench.estimation.markers import MARKER_IDS
from bifr_bench.sources.errors import LabFileError


def _open_text(path: Path) -> str:
    try:
        # utf-8-sig: a byte-order mark (as spreadsheet programs write) is not part of the header.
        return Path(path).read_text(encoding='utf-8-sig', errors='replace')
    except OSError as error:
        raise LabFileError(f'{path}: cannot read ({error.strerror})') from error


class _Table:
    """The header and rows of a table, each row with its line number in the file."""

    def __init__(self, path: Path, lines: list[str], first_line: int = 1):
        numbered = [(first_line + k, line) for k, line in enumerate(lines) if line.strip()]
        if not numbered:
            raise LabFileError(f'{path}: no table found')
        delimiter = '\t' if '\t' in numbered[0][1] else ','
        rows = list(csv.reader([line for _, line in numbered], delimiter=delimiter))
        self.path = path
        self.header = [name.strip() for name in rows[0]]
        self.rows = rows[1:]
        self.line_numbers = [number for number, _ in numbered[1:]]

    def column(self, names: tuple[str, ...]) -> int:
        lowered = [name.lower() for name in self.header]
        for name in names:
            if name in lowered:
                return lowered.index(name)
        raise LabFileError(f'{self.path}: no column named {" or ".join(names)} '
                           f'(columns: {", ".join(self.header)})')

    def numbers(self, column: int, decimal: str = '.', required: bool = False) -> np.ndarray:
        """The column as floats (empty or missing cells: NaN, unless ``required``)."""
        values = np.empty(len(self.rows))
        for k, row in enumerate(self.rows):
            text = row[column].strip() if column < len(row) else ''
            if not text and required:
                raise LabFileError(f'{self.path}:{self.line_numbers[k]}: no value in column '
                                   f'{self.header[column]!r}')
            try:
                values[k] = float(text.replace(decimal, '.')) if text else np.nan
            except ValueError as error:
                raise LabFileError(f'{self.path}:{self.line_numbers[k]}: {text!r} is not a '
                                   f'number') from error
        return values

    def times(self, column: int, decimal: str = '.', sorted_: bool = True) -> np.ndarray:
        """The time column (s): every row has a finite one, not decreasing."""
        times = self.numbers(column, decimal, required=True)
        if len(times) == 0:
            raise LabFileError(f'{self.path}: no samples')
        bad = ~np.isfinite(times)
        if np.any(bad):
            raise LabFileError(f'{self.path}:{self.line_numbers[int(np.argmax(bad))]}: the time '
                               f'is not a finite number')
        back = np.diff(times) < 0
        if sorted_ and np.any(back):
            raise LabFileError(f'{self.path}:{self.line_numbers[int(np.argmax(back)) + 1]}: '
                               f'time stamps go backwards (the replay needs them sorted)')
        return times


DECIMAL_SEPARATORS = ('.', ',')


def read_load_cell(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Read a load-cell export: returns (time (n,) s, force (n,) N)."""
    path = Path(path)
    lines = _open_text(path).splitlines()
    decimal = '.'
    start = 0
    for k, line in enumerate(lines):
        if line.startswith('Decimal_Separator'):
            # LabVIEW writes a tab after the key; a file edited by hand may have spaces.
            decimal = line[len('Decimal_Separator'):].strip() or '.'
            if decimal not in DECIMAL_SEPARATORS:
                raise LabFileError(f'{path}:{k + 1}: Decimal_Separator {decimal!r} is not '
                                   f'allowed (allowed: {", ".join(DECIMAL_SEPARATORS)})')
        if line.strip() == '***End_of_Header***':
            start = k + 1
    table = _Table(path, lines[start:], first_line=start + 1)
    time_column = table.column(('x_value', 'time'))
    force_column = next((k for k, name in enumerate(table.header)
                         if k != time_column and name.lower() not in ('comment', '')), None)
    if force_column is None:
        raise LabFileError(f'{path}: no force column beside the time column')
    times = table.times(time_column, decimal)
    return times, table.numbers(force_column, decimal)


def read_encoder(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Read an encoder export: returns (time (n,) s, pendulum angle γ (n,) rad)."""
    path = Path(path)
    table = _Table(path, _open_text(path).splitlines())
    times = table.times(table.column(('time',)))
    lowered = [name.lower() for name in table.header]
    if 'angle_deg' in lowered:
        return times, np.deg2rad(table.numbers(lowered.index('angle_deg')))
    return times, table.numbers(table.column(('angle',)))


def read_mocap(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Read a motion-capture export.

    Returns:
        (frame times (n,) s, positions (n, 6, 3) m with NaN where occluded,
        visible (n, 6) bool), markers ordered by id 1..6.
    """
    path = Path(path)
    table = _Table(path, _open_text(path).splitlines())
    lowered = [name.lower() for name in table.header]
    scale = 1e-3 if 'x_mm' in lowered else 1.0
    axes = ('x_mm', 'y_mm', 'z_mm') if scale != 1.0 else ('x', 'y', 'z')
    times = table.times(table.column(('time',)))
    ids = table.numbers(table.column(('marker_id', 'id')), required=True)
    coordinates = np.column_stack([table.numbers(table.column((axis,)))
                                   for axis in axes]) * scale
    bad = ~np.isin(ids, MARKER_IDS)
    if np.any(bad):
        line = table.line_numbers[int(np.argmax(bad))]
        raise LabFileError(f'{path}:{line}: marker id {ids[bad][0]:g} is not one of 1..6')
    frame_times, frame_index = np.unique(times, return_inverse=True)
    # A marker seen twice in one frame: which row is right cannot be known.
    slots = frame_index * len(MARKER_IDS) + ids.astype(int) - 1
    _, first, counts = np.unique(slots, return_index=True, return_counts=True)
    if np.any(counts > 1):
        rows = np.flatnonzero(slots == slots[first[np.argmax(counts > 1)]])
        raise LabFileError(
            f'{path}:{table.line_numbers[rows[1]]}: marker {ids[rows[1]]:g} at time '
            f'{times[rows[1]]:g} s appears again (first on line {table.line_numbers[rows[0]]}; '
            f'allowed: one row per marker and frame)')
    positions = np.full((len(frame_times), 6, 3), np.nan)
    positions[frame_index, ids.astype(int) - 1] = coordinates
    visible = np.all(np.isfinite(positions), axis=2)
    return frame_times, positions, visible


def read_stroboscope(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Read stroboscope readings ``time,frequency`` (s, Hz): returns (time (n,), f (n,))."""
    path = Path(path)
    table = _Table(path, _open_text(path).splitlines())
    times = table.times(table.column(('time',)))
    return times, table.numbers(table.column(('frequency',)))
