"""Reading and writing the small CSV tables of the command line (header row, numbers)."""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .errors import InputError


def read_columns(path: str | Path, required: Sequence[Sequence[str]]
                 ) -> dict[str, NDArray[np.float64]]:
    """Read a CSV file with a header row into float columns.

    Args:
        path: the file.
        required: groups of alternatives, e.g. ``[('phase', 'time'), ('delta_v',)]``: at
            least one name of every group must be a column.

    Returns:
        every column by its (stripped) header name.

    Raises:
        InputError: unreadable file, missing column, or a cell that is not a finite number
            (the message names the row and column).
    """
    try:
        with open(path, newline='', encoding='utf-8') as handle:
            rows = [row for row in csv.reader(handle) if row and not row[0].startswith('#')]
    except OSError as exc:
        raise InputError(f'cannot read {str(path)!r}: {exc.strerror}') from None
    if len(rows) < 2:
        raise InputError(f'{path}: expected a header row and at least one data row')
    header = [name.strip() for name in rows[0]]
    for group in required:
        if not any(name in header for name in group):
            raise InputError(f'{path}: no column {" or ".join(map(repr, group))} '
                             f'(columns: {", ".join(header)})')
    data = np.empty((len(rows) - 1, len(header)))
    for i, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise InputError(f'{path}, row {i}: {len(row)} cells, the header has {len(header)}')
        for j, cell in enumerate(row):
            try:
                value = float(cell)
            except ValueError:
                value = math.nan
            if not math.isfinite(value):
                raise InputError(f'{path}, row {i}, column {header[j]!r}: {cell!r} is not a '
                                 f'finite number')
            data[i - 2, j] = value
    return {name: data[:, j].copy() for j, name in enumerate(header)}


def write_columns(path: str | Path, columns: Mapping[str, NDArray[np.float64]]) -> None:
    """Write equally long float columns as CSV with a header row (17 significant digits)."""
    names = list(columns)
    table = np.column_stack([np.asarray(columns[n], dtype=float) for n in names])
    with open(path, 'w', newline='', encoding='utf-8') as handle:
        writer = csv.writer(handle)
        writer.writerow(names)
        writer.writerows([[f'{v:.17g}' for v in row] for row in table])
