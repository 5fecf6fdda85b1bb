"""Node parameters declared with descriptors, validated once at start-up.

rclpy's ranges are inclusive and cover numbers only; the bench also needs exclusive bounds
(a frequency must be > 0) and choices (model "A" | "B"). Each parameter is declared with a
descriptor that says its meaning, unit and allowed values (visible to `ros2 param describe`),
then checked here so that a bad value stops the node with one clear message.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.exceptions import InvalidParameterTypeException, ParameterException
from rclpy.node import Node


class ParameterError(ValueError):
    """A node parameter has a value outside what is allowed."""


@dataclass(frozen=True)
class Parameter:
    """What a parameter is and which values it allows.

    Attributes:
        name: parameter name.
        default: default value; its Python type fixes the parameter type.
        description: meaning, with the unit.
        minimum: lowest allowed value (numbers), or None.
        maximum: highest allowed value (numbers), or None.
        exclusive_minimum: the minimum itself is not allowed.
        choices: the allowed values (strings), or None.
        read_only: cannot change after start-up.
    """

    name: str
    default: Any
    description: str
    minimum: float | None = None
    maximum: float | None = None
    exclusive_minimum: bool = False
    choices: tuple[str, ...] | None = None
    read_only: bool = True

    def allowed(self) -> str:
        """Say in words which values are allowed."""
        if self.choices is not None:
            return 'one of ' + ', '.join(repr(c) for c in self.choices)
        if self.minimum is None and self.maximum is None:
            return f'any {type(self.default).__name__}'
        low = '(' if self.exclusive_minimum else '['
        low += '-inf' if self.minimum is None else f'{self.minimum:g}'
        high = 'inf)' if self.maximum is None else f'{self.maximum:g}]'
        return f'{low}, {high}'

    def check(self, value: Any) -> None:
        """Raise ParameterError naming the parameter, the value and what is allowed."""
        bad = False
        if self.choices is not None:
            bad = value not in self.choices
        elif isinstance(value, (int, float)) and not isinstance(value, bool):
            bad = (math.isnan(value)
                   or (self.minimum is not None and (value < self.minimum or (
                       self.exclusive_minimum and value == self.minimum)))
                   or (self.maximum is not None and value > self.maximum))
        if bad:
            raise ParameterError(
                f'parameter {self.name!r} = {value!r} is not allowed: {self.allowed()}')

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
                       defaults: dict[str, Any] | None = None) -> dict[str, Any]:
    """Declare ``parameters`` on ``node`` and return their validated values by name.

    Args:
        node: the node.
        parameters: what to declare.
        defaults: values that replace the declared defaults (e.g. from a config file);
            command-line overrides still win over them.

    Raises:
        ParameterError: a value of the wrong type or outside its allowed values.
    """
    values: dict[str, Any] = {}
    for parameter in parameters:
        default = (defaults or {}).get(parameter.name, parameter.default)
        if isinstance(parameter.default, float) and isinstance(default, int):
            default = float(default)
        # Ranges are checked below with exclusive bounds and a clear message; rclpy's own
        # range check would reject with a terse one first.
        descriptor = parameter.descriptor()
        descriptor.floating_point_range = []
        descriptor.integer_range = []
        # `frequency:=6` arrives as an integer: let a float parameter take it.
        descriptor.dynamic_typing = isinstance(parameter.default, float)
        try:
            value = node.declare_parameter(parameter.name, default, descriptor).value
        except (InvalidParameterTypeException, ParameterException, TypeError) as error:
            raise ParameterError(
                f'parameter {parameter.name!r} has the wrong type: expected '
                f'{type(parameter.default).__name__} ({error})') from error
        if isinstance(parameter.default, float) and isinstance(value, int) \
                and not isinstance(value, bool):
            value = float(value)
        if isinstance(parameter.default, list) and not isinstance(value, str):
            value = [float(v) if isinstance(parameter.default[0], float) else v
                     for v in value]
        if type(value) is not type(parameter.default):
            raise ParameterError(
                f'parameter {parameter.name!r} = {value!r} has the wrong type: expected '
                f'{type(parameter.default).__name__}')
        parameter.check(value)
        values[parameter.name] = value
    return values
