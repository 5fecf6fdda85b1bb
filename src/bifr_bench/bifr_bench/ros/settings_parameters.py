"""Node parameters from a source's settings dataclass (bifr_bench.sources.settings): each
field becomes the parameter ``prefix + name``, with its description, range and choices."""

from __future__ import annotations

from typing import Any, TypeVar

from bifr_bench.ros.node_main import StartupError
from bifr_bench.ros.parameters import Parameter
from bifr_bench.sources.settings import field_metadata

T = TypeVar('T')


def settings_parameters(settings_class: type, prefix: str) -> list[Parameter]:
    """The parameters of every field of ``settings_class``, named ``prefix + field``."""
    return [Parameter(prefix + name, default, meta['description'], minimum=meta['minimum'],
                      maximum=meta['maximum'], choices=meta['choices'], length=meta['length'])
            for name, default, meta in field_metadata(settings_class)]


def settings_from(settings_class: type[T], values: dict[str, Any], prefix: str) -> T:
    """Build the settings from validated parameter values.

    Raises:
        StartupError: a combination the dataclass refuses (its one-line message).
    """
    try:
        return settings_class(**{name: values[prefix + name]
                                 for name, _, _ in field_metadata(settings_class)})
    except ValueError as error:
        raise StartupError(str(error)) from error
