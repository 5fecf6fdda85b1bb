from pathlib import Path

import numpy as np
import pytest

from bifr_bench.sources.errors import LabFileError
from bifr_bench.sources.lab_files import read_encoder, read_load_cell, read_mocap, read_stroboscope

LVM = """LabVIEW Measurement\t
Writer_Version\t2
Reader_Version\t2
Separator\tTab
Decimal_Separator\t,
Multi_Headings\tNo
X_Columns\tOne
Time_Pref\tRelative
Operator\tbench
***End_of_Header***\t

Channels\t1
Samples\t3
Date\t2026/12/12
X_Dimension\tTime
X0\t0.0000000000000000E+0
Delta_X\t1.000000E-3
***End_of_Header***\t
X_Value\tLoad Cell (N)\tComment
0,000000\t0,0512
0,001000\t0,0530
0,002000\t0,0498
"""


def test_labview_file_with_decimal_comma(tmp_path: Path) -> None:
    path = tmp_path / 'thrust.lvm'
    path.write_text(LVM)
    times, force = read_load_cell(path)
    np.testing.assert_allclose(times, [0.0, 0.001, 0.002])
    np.testing.assert_allclose(force, [0.0512, 0.0530, 0.0498])


def test_plain_load_cell_table(tmp_path: Path) -> None:
    path = tmp_path / 'thrust.csv'
    path.write_text('time,force\n0.0,1.5\n0.5,2.5\n')
    times, force = read_load_cell(path)
    np.testing.assert_allclose(force, [1.5, 2.5])


def test_encoder_in_degrees(tmp_path: Path) -> None:
    path = tmp_path / 'encoder.csv'
    path.write_text('time,angle_deg\n0.0,90\n0.001,45\n')
    _, angle = read_encoder(path)
    np.testing.assert_allclose(angle, [np.pi / 2, np.pi / 4])


def test_mocap_export_in_mm_with_an_occluded_marker(tmp_path: Path) -> None:
    rows = ['time,marker_id,x_mm,y_mm,z_mm']
    for t in (0.0, 0.005):
        for marker in range(1, 7):
            if t == 0.005 and marker == 3:
                rows.append(f'{t},{marker},,,')
            else:
                rows.append(f'{t},{marker},{marker},{2 * marker},{3 * marker}')
    path = tmp_path / 'mocap.csv'
    path.write_text('\n'.join(rows) + '\n')
    times, positions, visible = read_mocap(path)
    np.testing.assert_allclose(times, [0.0, 0.005])
    assert positions.shape == (2, 6, 3)
    np.testing.assert_allclose(positions[0, 1], [0.002, 0.004, 0.006])
    assert visible[0].all() and not visible[1, 2] and visible[1, [0, 1, 3, 4, 5]].all()


def test_stroboscope_file(tmp_path: Path) -> None:
    path = tmp_path / 'strobe.csv'
    path.write_text('time,frequency\n0.0,6.01\n0.5,6.02\n')
    np.testing.assert_allclose(read_stroboscope(path)[1], [6.01, 6.02])


@pytest.mark.parametrize('content, message', [
    ('time,angle\n0.0,0.1\nabc,0.2\n', r'encoder.csv:3: .abc. is not a number'),
    ('time,angle\n0.1,0.1\n0.0,0.2\n', 'go backwards'),
    ('t,angle\n0.0,0.1\n', 'no column named time'),
    ('time,angle\n', 'no samples'),
])
def test_bad_files_name_what_is_wrong(tmp_path: Path, content: str, message: str) -> None:
    path = tmp_path / 'encoder.csv'
    path.write_text(content)
    with pytest.raises(LabFileError, match=message):
        read_encoder(path)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(LabFileError, match='cannot read'):
        read_encoder(tmp_path / 'nothing.csv')


def test_bad_marker_id(tmp_path: Path) -> None:
    path = tmp_path / 'mocap.csv'
    path.write_text('time,marker_id,x,y,z\n0.0,7,0,0,0\n')
    with pytest.raises(LabFileError, match='marker id 7 is not one of 1..6'):
        read_mocap(path)
