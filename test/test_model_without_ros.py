"""bifr_model imports and computes in an interpreter where no ROS package can be imported."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from test_layers import NOT_IN_NUMERICS, ROS_PACKAGES

ROOT = Path(__file__).resolve().parents[1]

# Runs in a fresh interpreter: a meta-path finder makes every ROS package unimportable,
# exactly as in a Python without ROS, then every module of bifr_model is imported and
# the model evaluated.
_SCRIPT = r"""
import importlib, pkgutil, sys

BLOCKED = sys.argv[2].split(",")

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
        [sys.executable, '-c', _SCRIPT, str(ROOT / 'src' / 'bifr_model'),
         ','.join(ROS_PACKAGES + NOT_IN_NUMERICS)],
        capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert 'imported' in result.stdout
    assert 'model A mean C_T0' in result.stdout and 'model B mean C_T0' in result.stdout

