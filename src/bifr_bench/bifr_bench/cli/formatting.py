"""Messages as ``ros2 topic echo`` prints them: YAML-like blocks or CSV lines, and fields."""

from __future__ import annotations

import math
from typing import Any

import yaml

from bifr_bench.cli.errors import CliError
from bifr_bench.ros.messages import message_to_dict, type_name_of

# ros2 topic echo's default --truncate-length.
DEFAULT_TRUNCATE_LENGTH = 128


def _is_message(value: Any) -> bool:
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
        if not _is_message(value):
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


def to_plain(value: Any) -> Any:
    """A message, sequence or scalar as plain Python values."""
    if _is_message(value):
        return message_to_dict(value)
    if hasattr(value, 'tolist'):
        return value.tolist()
    if isinstance(value, (list, tuple)) or type(value).__name__ == 'array':
        return [to_plain(item) for item in value]
    return value


def _truncate(value: Any, length: int | None, no_arr: bool, no_str: bool) -> Any:
    if isinstance(value, dict):
        return {k: _truncate(v, length, no_arr, no_str) for k, v in value.items()}
    if isinstance(value, list):
        if no_arr:
            return f'<sequence type, length: {len(value)}>'
        items = [_truncate(v, length, no_arr, no_str) for v in value]
        return items[:length] + ['...'] if length is not None and len(items) > length else items
    if isinstance(value, str):
        if no_str:
            return f'<string length: {len(value)}>'
        return value[:length] + '...' if length is not None and len(value) > length else value
    return value


def to_yaml(value: Any, truncate_length: int | None = DEFAULT_TRUNCATE_LENGTH,
            no_arr: bool = False, no_str: bool = False) -> str:
    """A message (or field value) as YAML, fields in their order, long arrays truncated."""
    plain = _truncate(to_plain(value), truncate_length, no_arr, no_str)
    if not isinstance(plain, (dict, list)):
        return f'{_scalar(plain)}\n'
    return yaml.dump(plain, sort_keys=False, default_flow_style=False, allow_unicode=True,
                     width=math.inf)


def _scalar(value: Any) -> str:
    if isinstance(value, str):
        return value
    return yaml.dump(value, default_flow_style=True).removesuffix('\n...\n').strip()


def to_csv(value: Any, truncate_length: int | None = DEFAULT_TRUNCATE_LENGTH,
           no_arr: bool = False, no_str: bool = False) -> str:
    """A message (or field value) as one CSV line: every leaf value in field order."""
    plain = _truncate(to_plain(value), truncate_length, no_arr, no_str)
    return ','.join(_leaves(plain))


def _leaves(value: Any) -> list[str]:
    if isinstance(value, dict):
        return [leaf for item in value.values() for leaf in _leaves(item)]
    if isinstance(value, list):
        return [leaf for item in value for leaf in _leaves(item)]
    return [str(value)]
