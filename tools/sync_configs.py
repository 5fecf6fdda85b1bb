"""Copy the robot, bench and aerodynamics sections of bifr_model's default configurations
into the bench's per-robot files (src/bifr_bench/config/model_{A,B}.yaml), keeping the bench
files' own header and their simulation and sensors sections.

    python tools/sync_configs.py
"""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

for model in ('A', 'B'):
    source = (ROOT / 'src/bifr_model/bifr_model/config' / f'model_{model.lower()}.yaml')
    target = ROOT / 'src/bifr_bench/config' / f'model_{model}.yaml'
    source_lines = source.read_text().splitlines(keepends=True)
    target_lines = target.read_text().splitlines(keepends=True)
    model_part = source_lines[source_lines.index('robot:\n'):]
    start = target_lines.index('robot:\n')
    end = target_lines.index(next(line for line in target_lines
                                  if line.startswith('simulation:')))
    target.write_text(''.join(target_lines[:start] + model_part + target_lines[end:]))
    print(f'synced {target.relative_to(ROOT)} from {source.relative_to(ROOT)}')
