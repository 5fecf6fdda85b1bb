"""Parameters without ROS: what a setting means, its unit and which values it allows.

A :class:`Parameter` is one source of a setting's default, meaning and allowed values: the
ROS shells declare it as a node parameter (:mod:`bifr_bench.ros.parameters` adds the
descriptor), and a pure core's settings dataclass states it as its fields' metadata
(:func:`setting`), so that the node's parameters are generated from the dataclass
(:func:`parameters_of`) and the dataclass checks its values with the same rule
(:func:`check_fields`) — defaults and ranges exist once.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, TypeVar

from bifr_bench.errors import ParameterError

__all__ = ['Parameter', 'ParameterError', 'ParameterForm', 'check_fields', 'from_parameters',
           'out_of_range', 'parameters_of', 'setting']


def _type_name(default: Any) -> str:
    if isinstance(default, list):
        return f'list of {type(default[0]).__name__}'
    return type(default).__name__


@dataclass(frozen=True)
class Parameter:
    """What a parameter is and which values it allows.

    Attributes:
        name: parameter name.
        default: default value; its Python type fixes the parameter type (a list: an array
            of its first element's type).
        description: meaning, with the unit.
        minimum: lowest allowed value (numbers, and each element of a number array), or None.
            A value that must be positive states its smallest meaningful value here, so that
            1e-300 is refused like 0.
        maximum: highest allowed value (numbers, and each element of a number array), or None.
        exclusive_minimum: the minimum itself is not allowed.
        choices: the allowed values (strings), or None.
        length: the number of elements of an array parameter (None: any, at least one).
        read_only: cannot change after start-up.

    A string parameter whose default is empty may be empty (the description says what empty
    means); any other string parameter must not be.
    """

    name: str
    default: Any
    description: str
    minimum: float | None = None
    maximum: float | None = None
    exclusive_minimum: bool = False
    choices: tuple[str, ...] | None = None
    length: int | None = None
    read_only: bool = True

    def allowed(self) -> str:
        """Say in words which values are allowed."""
        if self.choices is not None:
            return 'one of ' + ', '.join(repr(c) for c in self.choices)
        if isinstance(self.default, bool):
            return 'true or false'
        if isinstance(self.default, str):
            return 'any string' if self.default == '' else 'a non-empty string'
        if self.minimum is None and self.maximum is None:
            numbers = f'{type(self.default).__name__}s' if not isinstance(self.default, list) \
                else f'{type(self.default[0]).__name__}s'
            interval = f'finite {numbers}' if 'float' in numbers else numbers
        else:
            low = '(' if self.exclusive_minimum else '['
            low += '-inf' if self.minimum is None else f'{self.minimum:g}'
            high = 'inf)' if self.maximum is None else f'{self.maximum:g}]'
            kind = 'integers' if _type_name(self.default).endswith('int') else 'numbers'
            interval = f'{kind} in {low}, {high}'
        if isinstance(self.default, list):
            count = f'{self.length}' if self.length is not None else 'one or more'
            return f'a list of {count} {interval}'
        return interval

    def _reject(self, value: Any, why: str, where: str) -> ParameterError:
        return ParameterError(f'{where}parameter {self.name!r} = {value!r} {why}: allowed '
                              f'{self.allowed()}')

    def _number(self, value: Any, kind: type, shown: Any, where: str) -> float | int:
        if isinstance(value, bool) or not isinstance(value, (int, float)) or (
                kind is int and not isinstance(value, int)):
            raise self._reject(shown, f'has the wrong type (expected {_type_name(self.default)})',
                               where)
        if kind is float:
            value = float(value)
            if not math.isfinite(value):
                raise self._reject(shown, 'is not finite', where)
        out = ((self.minimum is not None and (value < self.minimum or (
            self.exclusive_minimum and value == self.minimum)))
            or (self.maximum is not None and value > self.maximum))
        if out:
            raise self._reject(shown, 'is out of range', where)
        checked: float | int = value
        return checked

    def coerce(self, value: Any, where: str = '') -> Any:
        """Return ``value`` as the parameter's type (an int as a float, ...).

        Args:
            value: the value given (command line, configuration file).
            where: what the message starts with (e.g. the configuration file's section).

        Raises:
            ParameterError: naming the parameter, the value and what is allowed.
        """
        default = self.default
        if isinstance(default, bool):
            if not isinstance(value, bool):
                raise self._reject(value, 'has the wrong type (expected bool)', where)
            return value
        if isinstance(default, str):
            if not isinstance(value, str):
                raise self._reject(value, 'has the wrong type (expected a string)', where)
            if self.choices is not None and value not in self.choices:
                raise self._reject(value, 'is not allowed', where)
            if value == '' and default != '':
                raise self._reject(value, 'is empty', where)
            return value
        if isinstance(default, list):
            if not isinstance(value, (list, tuple)):
                raise self._reject(value, f'has the wrong type (expected '
                                   f'{_type_name(default)})', where)
            if (self.length is not None and len(value) != self.length) or not value:
                raise self._reject(list(value), f'has {len(value)} values', where)
            kind = type(default[0])
            if kind is str:
                if not all(isinstance(v, str) for v in value):
                    raise self._reject(list(value), 'has the wrong type', where)
                return list(value)
            return [self._number(v, kind, list(value), where) for v in value]
        return self._number(value, type(default), value, where)

    def check(self, value: Any) -> None:
        """Raise ParameterError naming the parameter, the value and what is allowed."""
        self.coerce(value)


#: The key of a dataclass field's metadata that holds its Parameter.
METADATA_KEY = 'bifr_parameter'
#: The key of a dataclass field's metadata that holds its ParameterForm (or None).
FORM_KEY = 'bifr_parameter_form'

T = TypeVar('T')


@dataclass(frozen=True)
class ParameterForm:
    """How a field is offered as a node parameter when the parameter is not the field as it
    is: another name, unit or shape (an angle in degrees, points flattened to one list).

    Attributes:
        name: the parameter's name.
        to_parameter: the field's value → the parameter's value.
        from_parameter: the parameter's value → the field's value.
    """

    name: str
    to_parameter: Callable[[Any], Any]
    from_parameter: Callable[[Any], Any]


def _to_parameter(value: Any, form: ParameterForm | None) -> Any:
    if form is not None:
        return form.to_parameter(value)
    # A tuple field (immutable, as a frozen dataclass wants) is an array parameter.
    return list(value) if isinstance(value, tuple) else value


def setting(default: Any, description: str, unit: str = '', *, minimum: float | None = None,
            maximum: float | None = None, exclusive_minimum: bool = False,
            choices: tuple[str, ...] | None = None, length: int | None = None,
            parameter: bool = True, form: ParameterForm | None = None) -> Any:
    """A dataclass field with its default, meaning, unit and allowed values.

    Args:
        default: the default (its type is the setting's type; a list or a tuple: an array
            parameter).
        description: the meaning, in the bench's words.
        unit: the SI unit ('' for a dimensionless number, '1' where it helps to say so).
        minimum, maximum, exclusive_minimum, choices, length: as :class:`Parameter`, of the
            parameter's value (``form``'s, if given).
        parameter: whether a node offers it as a parameter (False: it comes from elsewhere,
            e.g. the robot's configuration file).
        form: the parameter's name and conversions if it is not the field as it is.
    """
    text = f'{description}, {unit}' if unit else description
    rule = Parameter('', _to_parameter(default, form), text, minimum=minimum,
                     maximum=maximum, exclusive_minimum=exclusive_minimum, choices=choices,
                     length=length)
    metadata = {METADATA_KEY: rule, 'parameter': parameter, FORM_KEY: form}
    if isinstance(default, list):   # a mutable default: each instance its own copy
        return dataclasses.field(default_factory=lambda: list(default), metadata=metadata)
    return dataclasses.field(default=default, metadata=metadata)


def _rules(cls: type, prefix: str = '') -> list[tuple[dataclasses.Field[Any], Parameter]]:
    return [(f, dataclasses.replace(f.metadata[METADATA_KEY], name=prefix + (
        f.name if f.metadata[FORM_KEY] is None else f.metadata[FORM_KEY].name)))
            for f in dataclasses.fields(cls) if METADATA_KEY in f.metadata]


def parameters_of(cls: type, exclude: tuple[str, ...] = (), prefix: str = '') -> list[Parameter]:
    """The node parameters of a settings dataclass: each field made with ``setting(...,
    parameter=True)``, in field order, named ``prefix`` + the field's name (or the name
    its ``form`` says), e.g. ``daqmx_block`` for an instrument source's settings."""
    return [rule for f, rule in _rules(cls, prefix)
            if f.metadata['parameter'] and f.name not in exclude]


def from_parameters(cls: type[T], values: Mapping[str, Any], prefix: str = '',
                    **others: Any) -> T:
    """The settings dataclass ``cls`` made of its node parameters' (validated) values.

    Args:
        cls: a settings dataclass whose fields are made with :func:`setting`.
        values: the values by parameter name (more names are ignored).
        prefix: as :func:`parameters_of`'s.
        others: the fields that are not node parameters.

    Raises:
        whatever ``cls`` raises for a combination it refuses (ValueError).
    """
    fields: dict[str, Any] = {}
    for f, rule in _rules(cls, prefix):
        if not f.metadata['parameter']:
            continue
        value, form = values[rule.name], f.metadata[FORM_KEY]
        if form is not None:
            value = form.from_parameter(value)
        elif isinstance(f.default, tuple):
            value = tuple(value)
        fields[f.name] = value
    return cls(**fields, **others)


def out_of_range(what: str) -> Callable[[str, Any, str], Exception]:
    """The ``error`` of :func:`check_fields` for a sensor's or a source's settings: a
    ValueError ``"<what> <field> = <value> is out of range: allowed <values>"`` (``is not
    allowed`` for a string that is none of its choices)."""
    def error(name: str, value: Any, allowed: str) -> Exception:
        why = 'is not allowed' if allowed.startswith('one of') else 'is out of range'
        return ValueError(f'{what} {name} = {value!r} {why}: allowed {allowed}')
    return error


def check_fields(instance: Any, error: Callable[[str, Any, str], Exception]) -> None:
    """Check every field of ``instance`` that has a rule (``setting``) against it.

    Args:
        instance: a dataclass instance.
        error: makes the exception to raise from (name, value, allowed values in words).
    """
    for f, rule in _rules(type(instance)):
        value = getattr(instance, f.name)
        try:
            rule.check(_to_parameter(value, f.metadata[FORM_KEY]))
        except (ParameterError, TypeError, ValueError):
            raise error(f.name, value, rule.allowed()) from None
