"""Node parameters declared with descriptors, validated once at start-up.

rclpy's ranges are inclusive and cover numbers only; the bench also needs choices (model
"A" | "B"), arrays of a fixed length and finite values. Each parameter is declared with a
descriptor that says its meaning, unit and allowed values (visible to `ros2 param describe`),
then checked here so that a bad value — on the command line or in the configuration file's
section of the node — stops the node with one clear message naming the parameter and what is
allowed. The checks here are the only ones: rclpy's own (types, ranges) are switched off so
that they cannot answer first with a terse message. What a parameter allows is stated once,
without ROS, in :class:`bifr_bench.parameters.Parameter` (for a pure core's settings: in its
dataclass's field metadata, :func:`bifr_bench.parameters.setting`).
"""

from __future__ import annotations

import math
from typing import Any

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.exceptions import InvalidParameterTypeException, ParameterException
from rclpy.node import Node

from bifr_bench.errors import ParameterError
from bifr_bench.parameters import Parameter

__all__ = ['Parameter', 'ParameterError', 'declare_parameters', 'descriptor']


def descriptor(parameter: Parameter) -> ParameterDescriptor:
    """Return the ROS descriptor of a parameter."""
    described = ParameterDescriptor(
        name=parameter.name, read_only=parameter.read_only,
        description=f'{parameter.description} (allowed: {parameter.allowed()})')
    default = parameter.default
    if isinstance(default, float) and parameter.minimum is not None \
            and parameter.maximum is not None:
        described.floating_point_range = [FloatingPointRange(
            from_value=float(parameter.minimum), to_value=float(parameter.maximum), step=0.0)]
    elif isinstance(default, int) and not isinstance(default, bool) \
            and parameter.minimum is not None and parameter.maximum is not None:
        described.integer_range = [IntegerRange(
            from_value=int(math.ceil(parameter.minimum)), to_value=int(parameter.maximum),
            step=1)]
    return described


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
        described = descriptor(parameter)
        # The type and range are checked below, with a message that names what is allowed.
        described.floating_point_range = []
        described.integer_range = []
        described.dynamic_typing = True
        try:
            value = node.declare_parameter(parameter.name, default, described).value
        except (InvalidParameterTypeException, ParameterException, TypeError) as error:
            given = overrides.get(parameter.name)
            raise ParameterError(
                f'parameter {parameter.name!r} = '
                f'{given.value if given is not None else default!r} has the wrong type: '
                f'allowed {parameter.allowed()}') from error
        values_out[parameter.name] = parameter.coerce(value)
    return values_out
