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


def cells(parameter) -> str:
    """The row's cells the code decides: name, default, allowed values."""
    default = repr(parameter.default) if isinstance(parameter.default, str) \
        else str(parameter.default)
    return f'| `{parameter.name}` | `{default}` | {parameter.allowed()} |'


def table(parameters) -> str:
    lines = ['| parameter | default | allowed | meaning |', '|---|---|---|---|']
    lines += [f'{cells(p)} {p.description} |' for p in parameters]
    return '\n'.join(lines)


if __name__ == '__main__':
    for name, parameters in NODES:
        print(f'### `{name}`\n\n{table(parameters)}\n')
