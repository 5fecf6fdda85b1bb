"""Node parameters declared with descriptors, validated once at start-up.

rclpy's ranges are inclusive and cover numbers only; the bench also needs choices (model
"A" | "B"), arrays of a fixed length and finite values. Each parameter is declared with a
descriptor that says its meaning, unit and allowed values (visible to `ros2 param describe`),
then checked here so that a bad value — on the command line or in the configuration file's
section of the node — stops the node with one clear message naming the parameter and what is
allowed. The checks here are the only ones: rclpy's own (types, ranges) are switched off so
that they cannot answer first with a terse message.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.exceptions import InvalidParameterTypeException, ParameterException
from rclpy.node import Node

from bifr_bench.errors import ParameterError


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
        return value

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

    def descriptor(self) -> ParameterDescriptor:
        """Return the ROS descriptor of the parameter."""
        descriptor = ParameterDescriptor(
            name=self.name, read_only=self.read_only,
            description=f'{self.description} (allowed: {self.allowed()})')
        if isinstance(self.default, float) and self.minimum is not None \
                and self.maximum is not None:
            descriptor.floating_point_range = [FloatingPointRange(
                from_value=float(self.minimum), to_value=float(self.maximum), step=0.0)]
        elif isinstance(self.default, int) and not isinstance(self.default, bool) \
                and self.minimum is not None and self.maximum is not None:
            descriptor.integer_range = [IntegerRange(
                from_value=int(math.ceil(self.minimum)), to_value=int(self.maximum), step=1)]
        return descriptor


def declare_parameters(node: Node, parameters: list[Parameter],
                       defaults: dict[str, Any] | None = None,
                       section: tuple[str, dict[str, Any]] | None = None) -> dict[str, Any]:
    """Declare ``parameters`` on ``node`` and return their validated values by name.

    Args:
        node: the node.
        parameters: what to declare.
        defaults: values that replace the declared defaults (checked like the rest).
        section: (where, values): the node's section of a configuration file, e.g.
            ("config_file 'model_A.yaml': sensors.mocap", {...}); its values replace the
            defaults, a key that is none of ``parameters`` is refused. Command-line
            overrides still win over both.

    Raises:
        ParameterError: a value of the wrong type or outside its allowed values.
    """
    by_name = {p.name: p for p in parameters}
    initial = dict(defaults or {})
    if section is not None:
        where, values = section
        unknown = sorted(str(k) for k in values if k not in by_name)
        if unknown:
            raise ParameterError(f'{where}.{unknown[0]} is not a parameter of {node.get_name()} '
                                 f'(allowed keys: {", ".join(by_name)})')
        for key, value in values.items():
            initial[key] = by_name[key].coerce(value, f'{where}: ')
    values_out: dict[str, Any] = {}
    overrides = getattr(node, '_parameter_overrides', {})
    for parameter in parameters:
        default = parameter.coerce(initial[parameter.name]) if parameter.name in initial \
            else parameter.default
        descriptor = parameter.descriptor()
        # The type and range are checked below, with a message that names what is allowed.
        descriptor.floating_point_range = []
        descriptor.integer_range = []
        descriptor.dynamic_typing = True
        try:
            value = node.declare_parameter(parameter.name, default, descriptor).value
        except (InvalidParameterTypeException, ParameterException, TypeError) as error:
            given = overrides.get(parameter.name)
            raise ParameterError(
                f'parameter {parameter.name!r} = '
                f'{given.value if given is not None else default!r} has the wrong type: '
                f'allowed {parameter.allowed()}') from error
        values_out[parameter.name] = parameter.coerce(value)
    return values_out
