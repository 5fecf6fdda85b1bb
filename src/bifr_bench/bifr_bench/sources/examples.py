"""Writes the small example lab files (in the formats of :mod:`bifr_bench.sources.lab_files`)
from the virtual bench, through the same sensor models the nodes use.

    python -m bifr_bench.sources.examples OUTPUT_DIR [--model A] [--seconds 1.0]

The files start after spin-up, once the pendulum vibrates about its equilibrium.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from bifr_model.bench_physics import Bench
from bifr_model.config import MODELS, default_config

from bifr_bench.sensors.encoder import quantize_angle
from bifr_bench.sensors.load_cell import LoadCellModel, LoadCellSettings
from bifr_bench.sensors.mocap import MocapModel, MocapSettings
from bifr_bench.sensors.stroboscope import read_frequency

SETTLE_SECONDS = 8.0


def write_examples(output: Path, model: str = 'A', seconds: float = 1.0, seed: int = 0) -> None:
    """Write load_cell.lvm, encoder.csv, mocap.csv and stroboscope.csv into ``output``."""
    output.mkdir(parents=True, exist_ok=True)
    config = default_config(model)
    rate = 1000.0
    settle = int(SETTLE_SECONDS * rate)
    count = int(round(seconds * rate))
    fixed = Bench(config, 'fixed', dt=1 / rate).advance(settle + count)
    pendulum = Bench(config, 'oscillatory', dt=1 / rate).advance(settle + count)
    time = np.arange(count) / rate
    keep = slice(settle, settle + count)

    force = LoadCellModel(LoadCellSettings(), seed=seed).read(fixed.time, fixed.mount_force)[keep]
    header = ['LabVIEW Measurement\t', 'Writer_Version\t2', 'Reader_Version\t2',
              'Separator\tTab', 'Decimal_Separator\t.', 'Multi_Headings\tNo',
              'X_Columns\tOne', 'Time_Pref\tRelative', 'Operator\tbifr virtual bench',
              '***End_of_Header***\t', '', 'Channels\t1', f'Samples\t{count}',
              'X_Dimension\tTime', 'X0\t0.0000000000000000E+0', f'Delta_X\t{1 / rate:E}',
              '***End_of_Header***\t', 'X_Value\tLoad Cell (N)\tComment']
    rows = [f'{t:.6f}\t{f:.6f}' for t, f in zip(time, force, strict=True)]
    (output / 'load_cell.lvm').write_text('\n'.join(header + rows) + '\n')

    angle = quantize_angle(pendulum.pendulum_angle[keep], 65536)
    (output / 'encoder.csv').write_text('time,angle\n' + ''.join(
        f'{t:.6f},{a:.9f}\n' for t, a in zip(time, angle, strict=True)))

    frames = slice(settle, settle + count, int(rate / 200))
    settings = MocapSettings(rod_marker_distances=(0.05, 0.30),
                             wing_marker_distances=(0.01, 0.08),
                             horizon_markers=((-0.10, 0.05, -0.55), (0.10, 0.05, -0.55)))
    positions, visible = MocapModel(settings, config.bench.rod_length, seed=seed).frames(
        pendulum.time[frames], pendulum.pendulum_angle[frames], pendulum.flapping_angle[frames])
    visible[len(visible) // 2, 2:4] = False      # the wing markers occluded for one frame
    lines = ['time,marker_id,x_mm,y_mm,z_mm\n']
    for t, frame, seen in zip(time[::int(rate / 200)], positions * 1e3, visible, strict=False):
        for marker in range(6):
            xyz = ',,' if not seen[marker] else ','.join(f'{c:.3f}' for c in frame[marker])
            lines.append(f'{t:.6f},{marker + 1},{xyz}\n')
    (output / 'mocap.csv').write_text(''.join(lines))

    strobe_times = np.arange(0.0, seconds, 0.5)
    (output / 'stroboscope.csv').write_text('time,frequency\n' + ''.join(
        f'{t:.3f},{read_frequency(config.bench.flapping_frequency, 0.01):.2f}\n'
        for t in strobe_times))


def main(args: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument('output', type=Path)
    parser.add_argument('--model', default='A', choices=MODELS)
    parser.add_argument('--seconds', type=float, default=1.0)
    parsed = parser.parse_args(args)
    write_examples(parsed.output, parsed.model, parsed.seconds)
    print(f'wrote the example lab files of Model {parsed.model} to {parsed.output}')
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
