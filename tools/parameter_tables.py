"""Print the Markdown tables of every node's parameters (for the README), from the nodes'
own declarations — so the README says what the code declares.

    source tools/env.sh && python tools/parameter_tables.py
"""

from bifr_bench.nodes import bench_sim, estimator, load_cell, mocap, model, pendulum, stroboscope
from bifr_bench.ros.sensor_node import COMMON_PARAMETERS

NODES = [
    ('bench_sim', bench_sim.PARAMETERS),
    ('load_cell', COMMON_PARAMETERS + load_cell.PARAMETERS),
    ('pendulum', COMMON_PARAMETERS + pendulum.PARAMETERS),
    ('mocap', COMMON_PARAMETERS + mocap.PARAMETERS),
    ('stroboscope', COMMON_PARAMETERS + stroboscope.PARAMETERS),
    ('estimator', estimator.PARAMETERS + estimator.METHOD_PARAMETERS),
    ('model', model.PARAMETERS),
]


def table(parameters) -> str:
    lines = ['| parameter | default | allowed | meaning |', '|---|---|---|---|']
    for p in parameters:
        default = repr(p.default) if isinstance(p.default, str) else str(p.default)
        lines.append(f'| `{p.name}` | `{default}` | {p.allowed()} | {p.description} |')
    return '\n'.join(lines)


if __name__ == '__main__':
    for name, parameters in NODES:
        print(f'#### `{name}`\n\n{table(parameters)}\n')
