"""Message classes by name, and conversion between messages and plain Python values."""

from __future__ import annotations

import importlib
from typing import Any

import numpy as np

_PRIMITIVE_TYPES = {
    'boolean', 'octet', 'char', 'float', 'double', 'long double', 'int8', 'uint8', 'int16',
    'uint16', 'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring',
}


class MessageTypeError(ValueError):
    """A message type name that does not resolve to an installed message class."""


def get_message_class(type_name: str) -> type:
    """Return the message class of a type name.

    Args:
        type_name: ``pkg/msg/Type`` or ``pkg/Type``, e.g. ``geometry_msgs/msg/WrenchStamped``.

    Raises:
        MessageTypeError: the name is malformed or its package is not installed.
    """
    parts = type_name.split('/')
    if len(parts) == 2:
        parts = [parts[0], 'msg', parts[1]]
    if len(parts) != 3 or not all(parts):
        raise MessageTypeError(
            f'message type {type_name!r} is not of the form pkg/msg/Type or pkg/Type')
    package, interface, name = parts
    try:
        module = importlib.import_module(f'{package}.{interface}')
        return getattr(module, name)
    except (ImportError, AttributeError) as error:
        raise MessageTypeError(f'message type {type_name!r} is not installed') from error


def type_name_of(message_class: type) -> str:
    """Return ``pkg/msg/Type`` for a message class."""
    package, interface = message_class.__module__.split('.')[:2]
    return f'{package}/{interface.lstrip("_")}/{message_class.__name__}'


def _is_message(value: Any) -> bool:
    return hasattr(type(value), 'get_fields_and_field_types')


def message_to_dict(message: Any) -> dict[str, Any]:
    """Convert a message to nested dicts and lists of plain Python values, in field order."""
    result: dict[str, Any] = {}
    for field in message.get_fields_and_field_types():
        result[field] = _value_to_plain(getattr(message, field))
    return result


def _value_to_plain(value: Any) -> Any:
    if _is_message(value):
        return message_to_dict(value)
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (list, tuple)) or type(value).__name__ == 'array':
        return [_value_to_plain(item) for item in value]
    if isinstance(value, bytes):
        return list(value)
    return value


def dict_to_message(values: dict[str, Any], message_class: type) -> Any:
    """Build a message of ``message_class`` from nested dicts (as ``message_to_dict`` gives).

    Fields missing from ``values`` keep their defaults.

    Raises:
        ValueError: a key that is no field of the message, or a value of the wrong type.
    """
    message = message_class()
    fields = message.get_fields_and_field_types()
    for name, value in values.items():
        if name not in fields:
            raise ValueError(
                f'{type_name_of(message_class)} has no field {name!r} '
                f'(fields: {", ".join(fields)})')
        current = getattr(message, name)
        field_type = fields[name]
        if _is_message(current):
            value = dict_to_message(value, type(current))
        elif field_type.startswith('sequence<') or field_type.endswith(']'):
            element = field_type.split('<', 1)[1].rstrip('>') if field_type.startswith(
                'sequence<') else field_type.split('[', 1)[0]
            element = element.split(',')[0]
            if element not in _PRIMITIVE_TYPES and '/' in element:
                element_class = get_message_class(element)
                value = [dict_to_message(item, element_class) for item in value]
        setattr(message, name, value)
    return message
