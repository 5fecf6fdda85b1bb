"""The layers of the tree, checked on its import graph; the pure layers run without ROS.

The graph is read from the sources (``ast``), not by importing: every ``import`` and
``from ... import`` of every module of src/bifr_model and src/bifr_bench, at module level or
inside a function (a lazy import runs too, only later), with the parents of each module
imported (importing ``a.b.c`` runs ``a/__init__.py`` and ``a/b/__init__.py``).

The layers, lowest first (docs/architecture.md lists them with the rule each keeps): a
module imports only modules of its own layer or of a lower one, and the pure layers
(numerics, base, cores) import no ROS package at all. A second test imports every module of
the pure layers in an interpreter where no ROS package can be imported, and runs them: an
estimator over synthetic streams, the analysis and the results of the sample bags.

``python test/test_layers.py [ROOT]`` prints the figures of a tree (the upward imports,
the modules that reach rclpy, at import and at all).
"""

from __future__ import annotations

import ast
import subprocess
import sys
from collections.abc import Iterable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

PACKAGES = ('src/bifr_model/bifr_model', 'src/bifr_bench/bifr_bench')

#: The layers, lowest first: (name, module prefixes). A module belongs to the layer of its
#: longest matching prefix.
LAYERS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ('numerics', ('bifr_model',)),
    ('base', ('bifr_bench', 'bifr_bench.errors', 'bifr_bench.children', 'bifr_bench.stopping',
              'bifr_bench.config', 'bifr_bench.processes', 'bifr_bench.parameters',
              'bifr_bench.topics')),
    ('cores', ('bifr_bench.estimation', 'bifr_bench.sensors', 'bifr_bench.sources',
               'bifr_bench.analysis', 'bifr_bench.bag', 'bifr_bench.bag.errors',
               'bifr_bench.bag.records', 'bifr_bench.bag.typestore', 'bifr_bench.experiments',
               'bifr_bench.experiments.results', 'bifr_bench.message_batches',
               'bifr_bench.decoding')),
    ('ros', ('bifr_bench.ros', 'bifr_bench.nodes', 'bifr_bench.small_batches')),
    ('tools', ('bifr_bench.bag.reader', 'bifr_bench.bag.writer', 'bifr_bench.bag.recorder',
               'bifr_bench.bag.player', 'bifr_bench.bag.recover', 'bifr_bench.bag.info',
               'bifr_bench.bag.qos', 'bifr_bench.analysis.sweep', 'bifr_bench.experiments.offline',
               'bifr_bench.experiments.series', 'bifr_bench.launching', 'bifr_bench.cli',
               'bifr_bench.tools', 'bifr_bench.view', 'bifr_bench.entry',
               'bifr_bench.testing')),
)
PURE_LAYERS = ('numerics', 'base', 'cores')

#: Top-level packages that are ROS: the client library, its generated message packages and
#: the launch system. ament_index_python (where installed files are) and rosbags (bags
#: without ROS) are not.
ROS_PACKAGES = ('rclpy', 'rcl_interfaces', 'rosidl_runtime_py', 'rosidl_parser', 'rpyutils',
                'builtin_interfaces', 'std_msgs', 'std_srvs', 'geometry_msgs', 'sensor_msgs',
                'diagnostic_msgs', 'bifr_msgs', 'launch', 'launch_ros', 'rosgraph_msgs',
                'type_description_interfaces', 'service_msgs', 'unique_identifier_msgs')
#: What bifr_model (the numerics) may not import beyond ROS: the bench and the bag library.
NOT_IN_NUMERICS = ('bifr_bench', 'rosbags', 'ament_index_python')


def module_files(root: Path) -> dict[str, Path]:
    """Every module of the two packages under ``root``, by dotted name."""
    modules: dict[str, Path] = {}
    for package in PACKAGES:
        base = (root / package).parent
        for path in sorted((root / package).rglob('*.py')):
            parts = list(path.relative_to(base).with_suffix('').parts)
            if parts[-1] == '__init__':
                parts.pop()
            modules['.'.join(parts)] = path
    return modules


def _imported(path: Path, name: str, is_package: bool, known: Iterable[str]
              ) -> tuple[set[str], set[str]]:
    """(every module name ``path`` imports, those imported at module level)."""
    tree = ast.parse(path.read_text(encoding='utf-8'), str(path))
    known = set(known)
    package = name if is_package else name.rpartition('.')[0]
    every: set[str] = set()
    top: set[str] = set()
    function_nodes = (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)

    def visit(node: ast.AST, in_function: bool) -> None:
        found: list[str] = []
        if isinstance(node, ast.Import):
            found = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = package.split('.')
                anchor = anchor[:len(anchor) - node.level + 1]
                module = '.'.join(anchor + ([node.module] if node.module else []))
            else:
                module = node.module or ''
            found = [module]
            # ``from a import b``: b may be a module of a.
            found += [f'{module}.{alias.name}' for alias in node.names
                      if f'{module}.{alias.name}' in known]
        for module in found:
            every.add(module)
            if not in_function:
                top.add(module)
        for child in ast.iter_child_nodes(node):
            visit(child, in_function or isinstance(node, function_nodes))

    visit(tree, False)
    return every, top


def _with_parents(names: Iterable[str]) -> set[str]:
    out: set[str] = set()
    for name in names:
        parts = name.split('.')
        out.update('.'.join(parts[:k]) for k in range(1, len(parts) + 1))
    return out


def import_graph(root: Path) -> tuple[dict[str, set[str]], dict[str, set[str]]]:
    """(every import, module-level imports) of each module: name -> imported names, each
    with its parent packages (an internal module also imports its own parents)."""
    files = module_files(root)
    every: dict[str, set[str]] = {}
    top: dict[str, set[str]] = {}
    for name, path in files.items():
        a, b = _imported(path, name, path.name == '__init__.py', files)
        own_parents = _with_parents([name]) - {name}
        every[name] = _with_parents(a) | own_parents
        top[name] = _with_parents(b) | own_parents
    return every, top


def layer_of(module: str) -> str | None:
    """The layer of an internal module (None: not one of the two packages)."""
    best: tuple[int, str] | None = None
    for layer, prefixes in LAYERS:
        for prefix in prefixes:
            if (module == prefix or module.startswith(prefix + '.')) and (
                    best is None or len(prefix) > best[0]):
                best = (len(prefix), layer)
    return best[1] if best is not None else None


def _rank(layer: str) -> int:
    return [name for name, _ in LAYERS].index(layer)


def upward_imports(graph: dict[str, set[str]]) -> list[str]:
    """Each import of a module of a higher layer, as 'module (layer) -> module (layer)'."""
    found = []
    for module, imported in sorted(graph.items()):
        own = layer_of(module)
        assert own is not None, module
        for target in sorted(imported):
            layer = layer_of(target)
            if target in graph and layer is not None and _rank(layer) > _rank(own):
                found.append(f'{module} ({own}) -> {target} ({layer})')
    return found


def forbidden_imports(graph: dict[str, set[str]]) -> list[str]:
    """Each import of ROS by a module of a pure layer (and of the bench by the numerics)."""
    found = []
    for module, imported in sorted(graph.items()):
        layer = layer_of(module)
        banned = ROS_PACKAGES + (NOT_IN_NUMERICS if layer == 'numerics' else ())
        if layer in PURE_LAYERS:
            found += [f'{module} ({layer}) -> {target}' for target in sorted(imported)
                      if target.split('.')[0] in banned]
    return found


def reaching(graph: dict[str, set[str]], package: str = 'rclpy') -> list[str]:
    """The internal modules whose imports reach ``package`` (transitively)."""
    reached: dict[str, bool] = {}

    def reaches(module: str, path: frozenset[str]) -> bool:
        if module in reached:
            return reached[module]
        result = False
        for target in graph.get(module, ()):
            if target.split('.')[0] == package:
                result = True
            elif target in graph and target not in path and reaches(target, path | {target}):
                result = True
            if result:
                break
        if not path - {module}:
            reached[module] = result
        return result

    return sorted(m for m in graph if reaches(m, frozenset({m})))


def test_no_import_runs_back_up_the_layers() -> None:
    every, _ = import_graph(ROOT)
    assert all(layer_of(m) is not None for m in every), [m for m in every if not layer_of(m)]
    assert not upward_imports(every)


def test_pure_layers_import_no_ros() -> None:
    every, _ = import_graph(ROOT)
    assert not forbidden_imports(every)
    pure = [m for m in every if layer_of(m) in PURE_LAYERS]
    assert len(pure) > 60   # the walk found the modules (the two packages' pure parts)
    assert not [m for m in reaching(every) if layer_of(m) in PURE_LAYERS]


def test_the_graph_sees_lazy_and_relative_imports(tmp_path: Path) -> None:
    """The walk itself: an import inside a function, a relative one, a parent's __init__."""
    package = tmp_path / 'src/bifr_bench/bifr_bench'
    (package / 'estimation').mkdir(parents=True)
    (tmp_path / 'src/bifr_model/bifr_model').mkdir(parents=True)
    (tmp_path / 'src/bifr_model/bifr_model/__init__.py').write_text('')
    (package / '__init__.py').write_text('')
    (package / 'estimation/__init__.py').write_text('from . import steady\n')
    (package / 'estimation/steady.py').write_text(
        'def late():\n    from bifr_bench.nodes import estimator\n')
    (package / 'nodes').mkdir()
    (package / 'nodes/__init__.py').write_text('import rclpy\n')
    (package / 'nodes/estimator.py').write_text('')
    every, top = import_graph(tmp_path)
    assert 'bifr_bench.estimation.steady' in every['bifr_bench.estimation']
    assert 'bifr_bench.nodes.estimator' in every['bifr_bench.estimation.steady']
    assert 'bifr_bench.nodes.estimator' not in top['bifr_bench.estimation.steady']
    assert upward_imports(every) == [
        'bifr_bench.estimation.steady (cores) -> bifr_bench.nodes (ros)',
        'bifr_bench.estimation.steady (cores) -> bifr_bench.nodes.estimator (ros)']
    assert reaching(every) == ['bifr_bench.estimation', 'bifr_bench.estimation.steady',
                               'bifr_bench.nodes', 'bifr_bench.nodes.estimator']
    assert reaching(top) == ['bifr_bench.nodes', 'bifr_bench.nodes.estimator']


# Runs in a fresh interpreter: a meta-path finder makes every ROS package unimportable,
# exactly as in a Python without ROS; then every module of the pure layers is imported and
# run on real data.
_SCRIPT = r"""
import importlib, sys
from pathlib import Path

BLOCKED = set(sys.argv[2].split(","))

class NoRos:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ModuleNotFoundError(f"No module named {name!r}")
        return None

sys.meta_path.insert(0, NoRos())
for name in list(sys.modules):
    if name.split(".")[0] in BLOCKED:
        del sys.modules[name]
for name in sys.argv[3].split(","):
    importlib.import_module(name)
assert not any(n.split(".")[0] in BLOCKED for n in sys.modules), "a ROS module got imported"
print("imported", len(sys.argv[3].split(",")), "modules")

# The estimator over the synthetic streams of its own tests (an oscillatory run).
root = Path(sys.argv[1])
sys.path.insert(0, str(root / "src" / "bifr_bench" / "test" / "estimation"))
from estimation_signals import collect, oscillatory_run, settings, true_mean_thrust
from bifr_bench.estimation import run_offline
run = oscillatory_run()
found = collect(run_offline(settings(), encoder=run.encoder, markers=run.markers,
                            stroboscope=run.stroboscope))
assert found.means, "no mean thrust"
assert abs(found.means[-1].thrust - true_mean_thrust(run.gamma_0)) \
    < 3 * found.means[-1].thrust_uncertainty + 1e-9, found.means[-1]
print("estimator:", len(found.cycles), "cycles")
from bifr_bench.config import bench_config_path, load_model_config
config = load_model_config(bench_config_path("A"))
assert config.robot.model == "A"

# The analysis and the results of the sample bags (rosbags' deserializers).
from bifr_bench.analysis.bagdata import read_cycles
from bifr_bench.experiments.results import read_result
cycles = read_cycles(root / "bags" / "oscillatory_A")
result = read_result(root / "bags" / "fixed_B")
assert cycles.robot_model == "A" and len(cycles.cycles) > 5, cycles
assert result.robot_model == "B" and result.thrust > 0 and result.cycle_count > 5, result
print("sample bags:", len(cycles.cycles), "steady cycles;", "T =", result.thrust, "N")
assert not any(n.split(".")[0] in BLOCKED for n in sys.modules), "a ROS module got imported"
"""


def test_pure_layers_run_without_ros() -> None:
    every, _ = import_graph(ROOT)
    pure = sorted(m for m in every if layer_of(m) in PURE_LAYERS)
    result = subprocess.run(
        [sys.executable, '-c', _SCRIPT, str(ROOT), ','.join(ROS_PACKAGES), ','.join(pure)],
        capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr[-3000:]
    assert f'imported {len(pure)} modules' in result.stdout
    assert 'estimator:' in result.stdout and 'sample bags:' in result.stdout


def test_bifr_model_tests_run_without_ros_or_the_bench() -> None:
    """bifr_model's own tests pass in an interpreter that cannot import ROS or bifr_bench."""
    blocked = ','.join(ROS_PACKAGES + NOT_IN_NUMERICS)
    script = (
        'import sys\n'
        f'BLOCKED = set({blocked!r}.split(","))\n'
        'class NoRos:\n'
        '    def find_spec(self, name, path=None, target=None):\n'
        '        if name.split(".")[0] in BLOCKED:\n'
        '            raise ModuleNotFoundError(f"No module named {name!r}")\n'
        'sys.meta_path.insert(0, NoRos())\n'
        'import pytest\n'
        'code = pytest.main(["-q", "-n", "0", "-p", "no:cacheprovider", sys.argv[1]])\n'
        'assert not any(n.split(".")[0] in BLOCKED for n in sys.modules), "ROS got imported"\n'
        'sys.exit(code)\n')
    result = subprocess.run(
        [sys.executable, '-c', script, str(ROOT / 'src' / 'bifr_model' / 'test')],
        capture_output=True, text=True, timeout=900, cwd=ROOT)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    assert ' passed' in result.stdout and 'failed' not in result.stdout


def main(argv: list[str]) -> None:
    root = Path(argv[1]) if len(argv) > 1 else ROOT
    every, top = import_graph(root)
    unplaced = [m for m in every if layer_of(m) is None]
    print(f'{len(every)} modules ({len(unplaced)} in no layer)')
    for kind, found in (('upward imports', upward_imports(every)),
                        ('ROS imports of the pure layers', forbidden_imports(every))):
        print(f'{kind}: {len(found)}')
        for line in found:
            print('   ', line)
    for kind, graph in (('at import', top), ('through any import', every)):
        reached = reaching(graph)
        pure = [m for m in reached if layer_of(m) in PURE_LAYERS]
        analysis = [m for m in reached if m.startswith('bifr_bench.analysis.')]
        total = [m for m in every if m.startswith('bifr_bench.analysis.')]
        print(f'modules reaching rclpy {kind}: {len(reached)} of {len(every)} '
              f'(pure layers: {len(pure)}; analysis: {len(analysis)} of {len(total)})')


if __name__ == '__main__':
    main(sys.argv)
