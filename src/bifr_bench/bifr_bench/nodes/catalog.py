"""Every bench node with the parameters it declares — one list, read by the README's tables
(tools/parameter_tables.py) and the bad-input test, which checks it against what each node
really declares."""

from __future__ import annotations

from bifr_bench.nodes import bench_sim, estimator, load_cell, mocap, model, pendulum, stroboscope
from bifr_bench.ros.parameters import Parameter
from bifr_bench.ros.sensor_node import COMMON_PARAMETERS

NODES: list[tuple[str, list[Parameter]]] = [
    ('bench_sim', bench_sim.PARAMETERS),
    ('load_cell', COMMON_PARAMETERS + load_cell.PARAMETERS),
    ('pendulum', COMMON_PARAMETERS + pendulum.PARAMETERS),
    ('mocap', COMMON_PARAMETERS + mocap.PARAMETERS),
    ('stroboscope', COMMON_PARAMETERS + stroboscope.PARAMETERS),
    ('estimator', estimator.PARAMETERS + estimator.METHOD_PARAMETERS),
    ('model', model.PARAMETERS),
]
