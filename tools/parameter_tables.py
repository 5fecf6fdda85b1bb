"""Print the Markdown tables of every node's parameters (for the README), from the nodes'
own declarations — so the README says what the code declares.

    source tools/env.sh && python tools/parameter_tables.py
"""

from bifr_bench.nodes.catalog import all_node_parameters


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
    for name, parameters in all_node_parameters():
        print(f'### `{name}`\n\n{table(parameters)}\n')
