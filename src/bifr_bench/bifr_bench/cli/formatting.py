"""Messages as ``ros2 topic echo`` prints them: YAML blocks or CSV lines, and fields.

The rules are rosidl_runtime_py's (``rosidl_runtime_py/convert.py``, 0.13, Jazzy:
``message_to_yaml``, ``message_to_csv``, ``message_to_ordereddict``), which ros2topic's echo
calls; rosidl_runtime_py has no wheel, so bifr follows them here, rule by rule:

* YAML: fields in ``.msg`` order; ``bytes`` (a ``byte`` field, or an element of ``byte[]``)
  become a string of ``chr`` of each byte (``level: "\\x03"``); numpy numbers their Python
  value; strings, byte strings and arrays longer than ``truncate_length`` are cut and end in
  ``'...'``; ``--no-str`` puts ``<string length: <N>>``, ``--no-arr`` ``<array type:
  T[N]>``, ``<sequence type: T[M], length: L>`` or ``<sequence type: T, length: L>`` in place
  of a message's string or array field (not of arrays inside arrays).
* CSV: every field in order, joined by ``,``; an array contributes its elements (none for an
  empty array, so that its column stays, empty), cut with a final ``...`` element; scalars are
  ``str(value)`` (``True``, ``b'\\x03'``).
* ``--field`` selecting a non-message value prints ``str(value)`` (``echo.py``'s
  ``print(submsg, end='\\n---\\n')``), a message field as a message.
"""

from __future__ import annotations

import array
import math
from collections.abc import Sized
from typing import Any

import numpy
import yaml
from rosidl_parser import definition

from bifr_bench.cli.errors import CliError
from bifr_bench.ros.messages import type_name_of

# ros2 topic echo's default --truncate-length.
DEFAULT_TRUNCATE_LENGTH = 128

_ARRAYS = (list, tuple, array.array, numpy.ndarray)


def is_message(value: Any) -> bool:
    """Whether ``value`` is a ROS message (echo.py tests ``hasattr(msg, '__slots__')``)."""
    return hasattr(type(value), 'get_fields_and_field_types')


def check_field(message_class: type, field: str) -> None:
    """Check that ``field`` (``a.b.c``) names a field of ``message_class``.

    Raises:
        CliError: naming the part that is no field and the fields available there.
    """
    select_field(message_class(), field)


def select_field(message: Any, field: str) -> Any:
    """The value of ``field`` (``wrench.force.x``) in ``message``.

    Raises:
        CliError: a part of the path is no field; the error names the available fields.
    """
    value = message
    walked: list[str] = []
    for part in field.split('.'):
        if not is_message(value):
            raise CliError(f"cannot select '{part}' in {'.'.join(walked)}: it is a "
                           f'{type(value).__name__}, not a message')
        fields = list(type(value).get_fields_and_field_types())
        if part not in fields:
            where = '.'.join(walked) or type_name_of(type(message))
            raise CliError(f"invalid field '{field}': {where} has no field '{part}' "
                           f'(fields: {", ".join(fields)})')
        value = getattr(value, part)
        walked.append(part)
    return value


def _type_name(value_type: Any) -> str:
    if isinstance(value_type, definition.BasicType):
        return value_type.typename
    if isinstance(value_type, definition.AbstractString):
        return 'string'
    if isinstance(value_type, definition.AbstractWString):
        return 'wstring'
    if isinstance(value_type, definition.NamedType):
        return value_type.name
    if isinstance(value_type, definition.NamespacedType):
        return '/'.join(value_type.namespaced_name())
    return 'unknown'


def array_placeholder(value: Sized, field_type: Any) -> str:
    """What ``--no-arr`` prints in place of an array field, with its element type."""
    element = _type_name(field_type.value_type)
    if isinstance(field_type, definition.Array):
        return f'<array type: {element}[{field_type.size}]>'
    if isinstance(field_type, definition.BoundedSequence):
        return f'<sequence type: {element}[{field_type.maximum_size}], length: {len(value)}>'
    if isinstance(field_type, definition.UnboundedSequence):
        return f'<sequence type: {element}, length: {len(value)}>'
    return 'unknown'


def _fields(message: Any) -> list[tuple[str, Any, Any]]:
    names = type(message).get_fields_and_field_types().keys()
    return [(name, getattr(message, name), slot)
            for name, slot in zip(names, type(message).SLOT_TYPES, strict=True)]


def to_ordered(message: Any, length: int | None = None, no_arr: bool = False,
               no_str: bool = False) -> dict[str, Any]:
    """A message as a dict in field order, by rosidl_runtime_py's message_to_ordereddict."""
    return {name: _convert(value, slot, length, no_arr, no_str)
            for name, value, slot in _fields(message)}


def _convert(value: Any, field_type: Any, length: int | None, no_arr: bool,
             no_str: bool) -> Any:
    if isinstance(value, bytes):
        cut = length is not None and len(value) > length
        text = ''.join(chr(c) for c in (value[:length] if cut else value))
        return text + '...' if cut else text
    if isinstance(value, str):
        if no_str:
            return f'<string length: <{len(value)}>>'
        return value[:length] + '...' if length is not None and len(value) > length else value
    if isinstance(value, _ARRAYS):
        if no_arr and field_type is not None:
            return array_placeholder(value, field_type)
        items = list(value)
        cut = length is not None and len(items) > length
        converted = [_convert(v, None, length, no_arr, no_str)
                     for v in (items[:length] if cut else items)]
        return converted + ['...'] if cut else converted
    if isinstance(value, numpy.number):
        return value.item()
    if isinstance(value, (bool, float, int)):
        return value
    return to_ordered(value, length, no_arr, no_str)


def to_yaml(value: Any, truncate_length: int | None = DEFAULT_TRUNCATE_LENGTH,
            no_arr: bool = False, no_str: bool = False) -> str:
    """A message as ros2 topic echo prints it (without the ``---``).

    A value that is no message prints as ``str(value)`` and a newline, as echo.py does for
    a ``--field`` that selects a scalar or an array.
    """
    if not is_message(value):
        return f'{value}\n'
    return yaml.dump(to_ordered(value, truncate_length, no_arr, no_str), sort_keys=False,
                     allow_unicode=True, width=math.inf, default_flow_style=False)


def to_csv(value: Any, truncate_length: int | None = DEFAULT_TRUNCATE_LENGTH,
           no_arr: bool = False, no_str: bool = False) -> str:
    """A message as one CSV line, by rosidl_runtime_py's message_to_csv."""
    if not is_message(value):
        return str(value)
    return ','.join(_csv(item, slot, truncate_length, no_arr, no_str)
                    for _, item, slot in _fields(value))


def _csv(value: Any, field_type: Any, length: int | None, no_arr: bool, no_str: bool) -> str:
    if isinstance(value, _ARRAYS):
        if no_arr and field_type is not None:
            return array_placeholder(value, field_type)
        parts: list[str] = []
        for i, item in enumerate(value):
            if length is not None and i >= length:
                parts.append('...')
                break
            parts.append(_csv(item, None, length, no_arr, no_str))
        return ','.join(parts)
    if isinstance(value, (bool, bytes, float, int, str, numpy.number)):
        if no_str and isinstance(value, str):
            return f'<string length: <{len(value)}>>'
        if isinstance(value, (bytes, str)) and length is not None and len(value) > length:
            value = (value[:length] + b'...' if isinstance(value, bytes)
                     else value[:length] + '...')
        return str(value)
    return to_csv(value, length, no_arr, no_str)
