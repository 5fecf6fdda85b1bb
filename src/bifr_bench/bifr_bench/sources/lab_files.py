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
import io
from pathlib import Path

import numpy as np

from bifr_bench.estimation.markers import MARKER_IDS
from bifr_bench.sources.errors import LabFileError


def _open_text(path: Path) -> str:
    try:
        return Path(path).read_text(encoding='utf-8', errors='replace')
    except OSError as error:
        raise LabFileError(f'{path}: cannot read ({error.strerror})') from error


def _table(path: Path, text: str, first_line: int = 1) -> tuple[list[str], list[list[str]]]:
    lines = [line for line in text.splitlines() if line.strip()]
    if not lines:
        raise LabFileError(f'{path}: no table found')
    delimiter = '\t' if '\t' in lines[0] else ','
    rows = list(csv.reader(io.StringIO('\n'.join(lines)), delimiter=delimiter))
    header = [name.strip() for name in rows[0]]
    return header, rows[1:]


def _column(path: Path, header: list[str], names: tuple[str, ...]) -> int:
    lowered = [name.lower() for name in header]
    for name in names:
        if name in lowered:
            return lowered.index(name)
    raise LabFileError(f'{path}: no column named {" or ".join(names)} '
                       f'(columns: {", ".join(header)})')


def _numbers(path: Path, rows: list[list[str]], column: int, offset: int,
             decimal: str = '.') -> np.ndarray:
    values = np.empty(len(rows))
    for k, row in enumerate(rows):
        text = row[column].strip() if column < len(row) else ''
        try:
            values[k] = float(text.replace(decimal, '.')) if text else np.nan
        except ValueError as error:
            raise LabFileError(f'{path}:{k + offset}: {text!r} is not a number') from error
    return values


def _check_times(path: Path, times: np.ndarray) -> None:
    if len(times) == 0:
        raise LabFileError(f'{path}: no samples')
    if not np.all(np.isfinite(times)):
        raise LabFileError(f'{path}: a time stamp is missing or not a number')
    if np.any(np.diff(times) < 0):
        raise LabFileError(f'{path}: time stamps go backwards (the replay needs them sorted)')


def read_load_cell(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Read a load-cell export: returns (time (n,) s, force (n,) N)."""
    path = Path(path)
    text = _open_text(path)
    decimal = '.'
    lines = text.splitlines()
    start = 0
    for k, line in enumerate(lines):
        if line.startswith('Decimal_Separator'):
            decimal = line.split('\t', 1)[1].strip() or '.'
        if line.strip() == '***End_of_Header***':
            start = k + 1
    header, rows = _table(path, '\n'.join(lines[start:]))
    time_column = _column(path, header, ('x_value', 'time'))
    force_column = next((k for k, name in enumerate(header)
                         if k != time_column and name.lower() not in ('comment', '')), None)
    if force_column is None:
        raise LabFileError(f'{path}: no force column beside the time column')
    times = _numbers(path, rows, time_column, start + 2, decimal)
    _check_times(path, times)
    return times, _numbers(path, rows, force_column, start + 2, decimal)


def read_encoder(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Read an encoder export: returns (time (n,) s, pendulum angle γ (n,) rad)."""
    path = Path(path)
    header, rows = _table(path, _open_text(path))
    times = _numbers(path, rows, _column(path, header, ('time',)), 2)
    _check_times(path, times)
    lowered = [name.lower() for name in header]
    if 'angle_deg' in lowered:
        return times, np.deg2rad(_numbers(path, rows, lowered.index('angle_deg'), 2))
    return times, _numbers(path, rows, _column(path, header, ('angle',)), 2)


def read_mocap(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Read a motion-capture export.

    Returns:
        (frame times (n,) s, positions (n, 6, 3) m with NaN where occluded,
        visible (n, 6) bool), markers ordered by id 1..6.
    """
    path = Path(path)
    header, rows = _table(path, _open_text(path))
    lowered = [name.lower() for name in header]
    scale = 1e-3 if 'x_mm' in lowered else 1.0
    axes = ('x_mm', 'y_mm', 'z_mm') if scale != 1.0 else ('x', 'y', 'z')
    times = _numbers(path, rows, _column(path, header, ('time',)), 2)
    _check_times(path, times)
    ids = _numbers(path, rows, _column(path, header, ('marker_id', 'id')), 2)
    coordinates = np.column_stack([_numbers(path, rows, _column(path, header, (axis,)), 2)
                                   for axis in axes]) * scale
    bad = ~np.isin(ids, MARKER_IDS)
    if np.any(bad):
        line = int(np.argmax(bad)) + 2
        raise LabFileError(f'{path}:{line}: marker id {ids[bad][0]:g} is not one of 1..6')
    frame_times, frame_index = np.unique(times, return_inverse=True)
    positions = np.full((len(frame_times), 6, 3), np.nan)
    positions[frame_index, ids.astype(int) - 1] = coordinates
    visible = np.all(np.isfinite(positions), axis=2)
    return frame_times, positions, visible


def read_stroboscope(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """Read stroboscope readings ``time,frequency`` (s, Hz): returns (time (n,), f (n,))."""
    path = Path(path)
    header, rows = _table(path, _open_text(path))
    times = _numbers(path, rows, _column(path, header, ('time',)), 2)
    _check_times(path, times)
    return times, _numbers(path, rows, _column(path, header, ('frequency',)), 2)
