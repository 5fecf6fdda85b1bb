"""Draws docs/figures/vibration_compliant_{A,B}.png: Δv/V_ref at the robot beside r·φ̇/V_ref
over one steady cycle of the compliant presets, from the physics core (no bags, no ROS).

    source tools/env.sh && python tools/vibration_figures.py
"""

from pathlib import Path

import numpy as np
from bifr_model.bench_physics import pendulum_cycle
from bifr_model.config import default_config
from bifr_model.kinematics import flapping_profile, flapping_state
from bifr_model.normalization import reference_speed

from bifr_bench.analysis.figures import save_png, vibration_figure
from bifr_bench.analysis.robots import PAPER_STATIONS

ROOT = Path(__file__).resolve().parents[1]

for model, stations in PAPER_STATIONS.items():
    config = default_config(model)
    f = config.bench.flapping_frequency
    cycle = pendulum_cycle(config)
    rate = flapping_state(flapping_profile(config.robot), 2 * np.pi * cycle.phase,
                          2 * np.pi * f)[1]
    figure = vibration_figure(model, cycle.phase, cycle.delta_v, rate, stations,
                              config.robot.wing_length, reference_speed(config.robot, f), f)
    path = ROOT / 'docs' / 'figures' / f'vibration_compliant_{model}.png'
    save_png(figure, path)
    print(f'wrote {path.relative_to(ROOT)}')
