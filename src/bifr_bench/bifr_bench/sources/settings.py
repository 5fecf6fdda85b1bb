"""Settings of the instrument sources as dataclasses whose fields carry their metadata.

Each field's ``metadata`` says what a node parameter needs: ``description`` (with the
unit), ``unit``, ``minimum``/``maximum`` (numbers, inclusive) or ``choices`` (strings),
``length`` (arrays). :func:`field_metadata` reads it; the node shells turn it into their
parameters (bifr_bench.ros.settings_parameters), so a setting is described once.
"""

from __future__ import annotations

import dataclasses
from dataclasses import field
from typing import Any


def setting(default: Any, description: str, unit: str = '', minimum: float | None = None,
            maximum: float | None = None, choices: tuple[str, ...] | None = None,
            length: int | None = None) -> Any:
    """A dataclass field with the metadata of a source setting."""
    metadata = {'description': description, 'unit': unit, 'minimum': minimum,
                'maximum': maximum, 'choices': choices, 'length': length}
    if isinstance(default, list):
        return field(default_factory=lambda: list(default), metadata=metadata)
    return field(default=default, metadata=metadata)


def field_metadata(settings_class: type) -> list[tuple[str, Any, dict[str, Any]]]:
    """(name, default, metadata) of every field of a settings dataclass, in order."""
    out = []
    for f in dataclasses.fields(settings_class):
        if f.default is not dataclasses.MISSING:
            default = f.default
        elif f.default_factory is not dataclasses.MISSING:
            default = f.default_factory()
        else:
            raise TypeError(f'{settings_class.__name__}.{f.name} has no default')
        out.append((f.name, default, dict(f.metadata)))
    return out


def check_ranges(settings: Any, what: str) -> None:
    """Check every field against its metadata's range and choices.

    Raises:
        ValueError: one line naming ``what``, the field, the value and what is allowed.
    """
    for name, _, meta in field_metadata(type(settings)):
        value = getattr(settings, name)
        values = value if isinstance(value, (list, tuple)) else [value]
        if meta['length'] is not None and len(values) != meta['length']:
            raise ValueError(f'{what} {name} = {value!r} has {len(values)} values: allowed '
                             f'{meta["length"]}')
        for v in values:
            if meta['choices'] is not None and v not in meta['choices']:
                raise ValueError(f'{what} {name} = {value!r} is not allowed: allowed one of '
                                 f'{", ".join(map(repr, meta["choices"]))}')
            low, high = meta['minimum'], meta['maximum']
            if (low is not None and v < low) or (high is not None and v > high):
                raise ValueError(f'{what} {name} = {value!r} is out of range: allowed '
                                 f'[{low:g}, {high:g}] {meta["unit"]}'.rstrip())
