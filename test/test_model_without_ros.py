"""bifr_model imports and computes in an interpreter where no ROS package can be imported."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# Runs in a fresh interpreter: a meta-path finder makes every ROS package unimportable,
# exactly as in a Python without ROS, then every module of bifr_model is imported and
# the model evaluated.
_SCRIPT = r"""
import importlib, pkgutil, sys

BLOCKED = ("rclpy", "rcl_interfaces", "rosidl_runtime_py", "rosidl_parser", "bifr_msgs",
           "bifr_bench", "std_msgs", "geometry_msgs", "sensor_msgs", "builtin_interfaces",
           "ament_index_python", "rosbags")

class NoRos:
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in BLOCKED:
            raise ModuleNotFoundError(f"No module named {name!r}")
        return None

sys.meta_path.insert(0, NoRos())
for name in BLOCKED:
    sys.modules.pop(name, None)
sys.path.insert(0, sys.argv[1])

import bifr_model
names = [m.name for m in pkgutil.walk_packages(bifr_model.__path__, "bifr_model.")]
for name in names:
    importlib.import_module(name)
assert not any(n.split(".")[0] in BLOCKED for n in sys.modules), "a ROS module got imported"
print("imported", len(names) + 1, "modules")

# ... and the model evaluated: a cycle from the analytic kinematics, the same cycle from
# sampled φ (the model node's path), and a few steps of the virtual pendulum.
import numpy as np
from bifr_model.bench_physics import Bench
from bifr_model.config import default_config
from bifr_model.kinematics import flapping_profile
from bifr_model.prediction import model_cycle, predict_cycle, uniform_phase
for model in "AB":
    config = default_config(model)
    cycle = model_cycle(config, 64)
    phase = uniform_phase(64)
    phi = flapping_profile(config.robot).evaluate(2 * np.pi * phase)[0]
    measured = predict_cycle(config, phase, phi, 1 / config.bench.flapping_frequency,
                             0.01 * np.sin(2 * np.pi * phase))
    assert abs(measured.mean_ct0 - cycle.mean_ct0) < 1e-9 * abs(cycle.mean_ct0)
    assert measured.mean_ctv != measured.mean_ct0
    samples = Bench(config, "oscillatory").advance(50)
    assert np.all(np.isfinite(samples.thrust))
    print("model", model, "mean C_T0", cycle.mean_ct0)
assert not any(n.split(".")[0] in BLOCKED for n in sys.modules), "a ROS module got imported"
"""


def test_bifr_model_needs_no_ros() -> None:
    result = subprocess.run(
        [sys.executable, '-c', _SCRIPT, str(ROOT / 'src' / 'bifr_model')],
        capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert 'imported' in result.stdout
    assert 'model A mean C_T0' in result.stdout and 'model B mean C_T0' in result.stdout


def test_no_ros_import_in_sources() -> None:
    import ast

    offenders = []
    for path in (ROOT / 'src' / 'bifr_model').rglob('*.py'):
        tree = ast.parse(path.read_text(), str(path))
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            offenders += [f'{path.name}: {n}' for n in names
                          if n.split('.')[0] in ('rclpy', 'bifr_msgs', 'bifr_bench', 'rosbags')]
    assert not offenders
