"""Every bench node with the parameters it declares — one list, read by the README's tables
(tools/parameter_tables.py), the bad-input tests (which check it against what each node
really declares) and each node's start-up check of its command line. That check asks for
its own node only, so that a node imports its own module, not all seven (half of
bench_sim's start-up time, measured)."""

from __future__ import annotations

import importlib

from bifr_bench.ros.parameters import Parameter
from bifr_bench.ros.sensor_node import COMMON_PARAMETERS

NODE_NAMES = ('bench_sim', 'load_cell', 'pendulum', 'mocap', 'stroboscope', 'estimator',
              'model')
# Nodes on the sensor node base, which declares COMMON_PARAMETERS before their own.
_SENSOR_NODES = frozenset({'load_cell', 'pendulum', 'mocap', 'stroboscope'})


def node_parameters(node: str) -> list[Parameter]:
    """The parameters bench node ``node`` declares, in order (empty: not a bench node)."""
    if node not in NODE_NAMES:
        return []
    module = importlib.import_module(f'bifr_bench.nodes.{node}')
    own: list[Parameter] = list(module.PARAMETERS) + list(getattr(module, 'METHOD_PARAMETERS',
                                                                  []))
    return COMMON_PARAMETERS + own if node in _SENSOR_NODES else own


def all_node_parameters() -> list[tuple[str, list[Parameter]]]:
    """(node, its parameters) of every bench node."""
    return [(node, node_parameters(node)) for node in NODE_NAMES]
