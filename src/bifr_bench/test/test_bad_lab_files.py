"""Missing or malformed lab files given to a sensor node: one line naming the file and the
line (as an editor counts it), exit status 2.

One table of broken files per reader; each case starts the sensor node in this process with
``source:=csv csv_file:=FILE`` (the node's real start-up, see test_bad_node_parameters).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from test_bad_node_parameters import assert_one_line_error, start_in_process

from bifr_bench.sources.lab_files import read_load_cell, read_mocap

LVM_HEADER = ('LabVIEW Measurement\t\nDecimal_Separator\t.\n***End_of_Header***\t\n'
              'X_Value\tForce\tComment\n')
GOOD = {
    'load_cell': 'time,force\n0.0,0.1\n0.001,0.2\n',
    'pendulum': 'time,angle\n0.0,0.1\n0.001,0.2\n',
    'mocap': 'time,marker_id,x,y,z\n0.0,1,0,0,0\n0.005,1,0,0,1\n',
    'stroboscope': 'time,frequency\n0.0,6.0\n0.5,6.0\n',
}
# (why, content, what the line must say: "file:LINE" or a phrase)
CASES: list[tuple[str, str, str | None, str]] = []
for node, good in GOOD.items():
    header, first, second = good.splitlines()
    CASES += [
        (node, 'missing-file', None, 'cannot read'),
        (node, 'directory', 'DIR', 'cannot read'),
        (node, 'empty', '', 'no table'),
        (node, 'header-only', header + '\n', 'no samples'),
        (node, 'wrong-columns', 'a,b,c,d,e\n1,2,3,4,5\n', 'no column named'),
        # Blank lines do not shift the line numbers.
        (node, 'not-a-number-after-blank-lines',
         f'{header}\n\n{first}\n\n{first.replace("0.0", "abc", 1)}\n', ':5:'),
        (node, 'time-backwards', f'{header}\n{second}\n\n{first}\n', ':4:'),
        (node, 'time-missing', f'{header}\n{first}\n,{second.split(",", 1)[1]}\n', ':3:'),
        (node, 'time-nan', f'{header}\n{first}\nnan,{second.split(",", 1)[1]}\n', ':3:'),
        (node, 'time-inf', f'{header}\n{first}\ninf,{second.split(",", 1)[1]}\n', ':3:'),
    ]
CASES += [
    ('load_cell', 'lvm-bad-decimal-separator', LVM_HEADER.replace('\t.', ' ;')
     + '0.0\t0.1\t\n', ':2:'),
    ('load_cell', 'lvm-not-a-number', LVM_HEADER + '0.0\t0.1\t\n\n0.1\tx\t\n', ':7:'),
    ('load_cell', 'lvm-no-force-column', LVM_HEADER.replace('\tForce\tComment', '')
     + '0.0\n', 'no force column'),
    ('mocap', 'duplicate-marker-row',
     'time,marker_id,x,y,z\n0.0,1,0,0,0\n\n0.0,1,0,0,1\n', ':4:'),
    ('mocap', 'marker-id-out-of-range', 'time,marker_id,x,y,z\n0.0,1,0,0,0\n\n0.0,9,0,0,0\n',
     ':4:'),
    ('mocap', 'marker-id-missing', 'time,marker_id,x,y,z\n0.0,,0,0,0\n', ':2:'),
]


@pytest.mark.parametrize('node, why, content, says', CASES,
                         ids=[f'{c[0]}-{c[1]}' for c in CASES])
def test_bad_lab_file_is_refused_in_one_line(node: str, why: str, content: str | None,
                                             says: str, tmp_path: Path,
                                             capfd: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / 'export.csv'
    if content == 'DIR':
        path.mkdir()
    elif content is not None:
        path.write_text(content)
    status, _ = start_in_process(node, ('-p', 'source:=csv', '-p', f'csv_file:={path}'))
    output = capfd.readouterr().err
    assert status == 2, output
    assert_one_line_error(output, says_allowed=False)
    assert str(path) in output and says in output, output


@pytest.mark.parametrize('node', sorted(GOOD))
def test_csv_source_without_a_file_is_refused(node: str,
                                              capfd: pytest.CaptureFixture[str]) -> None:
    status, _ = start_in_process(node, ('-p', 'source:=csv'))
    output = capfd.readouterr().err
    assert status == 2, output
    assert_one_line_error(output, 'csv_file')


def test_byte_order_mark_and_hand_edited_decimal_separator_are_read(tmp_path: Path) -> None:
    path = tmp_path / 'load_cell.lvm'
    path.write_text('\ufeff' + LVM_HEADER.replace('\t.', ' ,') + '0,0\t0,5\t\n0,001\t0,25\t\n')
    times, force = read_load_cell(path)
    np.testing.assert_allclose(times, [0.0, 0.001])
    np.testing.assert_allclose(force, [0.5, 0.25])
    mocap = tmp_path / 'mocap.csv'
    mocap.write_text('\ufefftime,marker_id,x,y,z\n0.0,1,0,0,0\n')
    assert read_mocap(mocap)[2][0, 0]
