"""Bad bags and bag paths: one line naming the bag, no traceback; damaged bags salvaged.

A table of broken copies of a recorded bag (bit rot at several places, truncation with and
without its metadata.yaml, a directory that is no bag, an empty one) given to every verb that
reads bags — ``bag play``, ``report``, ``fit`` — and to ``bag recover``, which must save what
is intact into a bag that reads back completely, and never overwrite an existing path.
The verbs run in this process through ``bifr``'s own ``main``.
"""

from __future__ import annotations

import contextlib
import io
import random
import shutil
import subprocess
from pathlib import Path

import pytest
from mcap.reader import make_reader

from bifr_bench.bag.reader import checked_messages, open_bag
from bifr_bench.cli.main import main
from bifr_bench.testing import executable

ROOT = Path(__file__).resolve().parents[3]
SOURCE = ROOT / 'bags' / 'fixed_A'
ROT_BYTES = 5000
# Where the rot lands: at these fractions of the chunks that hold the estimator's cycles
# (every verb reads those, so none may miss the damage — a fraction of the whole file would
# land where it likes each time the sample bags are recorded again), and in the summary at
# the end of the file (SUMMARY).
ROT_AT = (0.2, 0.4, 0.6, 0.8, 'summary')
SUMMARY = 0.9995


def _storage(bag: Path) -> Path:
    return next(bag.glob('*.mcap'))


def _rot_offset(storage: Path, at: str, size: int) -> int:
    """Byte offset of the rot: ``at`` of the way through the cycles' chunks (their records'
    bytes laid end to end, each chunk's first 64 bytes of header kept), or in the summary."""
    if at == 'summary':
        return int(size * SUMMARY)
    with storage.open('rb') as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None
    cycles = {c.id for c in summary.channels.values() if c.topic == '/estimator/cycles'}
    spans = [(c.chunk_start_offset + 64, c.chunk_length - 64 - ROT_BYTES)
             for c in summary.chunk_indexes if cycles & set(c.message_index_offsets)]
    position = float(at) * sum(length for _, length in spans)
    for start, length in spans:
        if position < length:
            return start + int(position)
        position -= length
    raise AssertionError(f'no chunk holds the cycles at {at}')


def broken_bag(tmp: Path, why: str) -> Path:
    """A copy of the recorded bag, broken as ``why`` says."""
    bag = tmp / why
    if why in ('not-a-bag', 'empty-directory'):
        bag.mkdir()
        if why == 'not-a-bag':
            (bag / 'notes.txt').write_text('not a bag\n')
        return bag
    shutil.copytree(SOURCE, bag)
    storage = _storage(bag)
    data = bytearray(storage.read_bytes())
    if why.startswith('rot-'):
        start = min(_rot_offset(storage, why[4:], len(data)), len(data) - ROT_BYTES - 8)
        rng = random.Random(why)
        data[start:start + ROT_BYTES] = bytes(rng.randrange(256) for _ in range(ROT_BYTES))
    elif why.startswith('truncated'):
        data = data[:len(data) // 2]
        if why == 'truncated-without-metadata':
            (bag / 'metadata.yaml').unlink()
    storage.write_bytes(bytes(data))
    return bag


DAMAGED = [f'rot-{at}' for at in ROT_AT] + ['truncated-with-metadata',
                                            'truncated-without-metadata']
NOT_BAGS = ['not-a-bag', 'empty-directory', 'missing']


def bifr(*args: str) -> tuple[int, str]:
    """Run ``bifr ARGS`` in this process: (exit status, stderr)."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        status = main(list(args))
    return status, err.getvalue()


def assert_one_line(output: str, *words: str) -> None:
    lines = [line for line in output.splitlines()
             if line.strip() and not line.startswith('[INFO]')]
    assert len(lines) == 1 and 'error: ' in lines[0] and 'Traceback' not in output, output
    for word in words:
        assert word in lines[0], (word, output)


def _verbs(bag: Path, tmp: Path) -> dict[str, list[str]]:
    return {'play': ['bag', 'play', str(bag), '-r', '1000'],
            'report': ['report', str(bag), '-o', str(tmp / 'report')],
            'fit': ['fit', str(bag), '-o', str(tmp / 'fit')]}


VERBS = ('play', 'report', 'fit')


@pytest.fixture(scope='module')
def intact_fit(tmp_path_factory: pytest.TempPathFactory) -> tuple[str, str]:
    """What ``bifr fit`` writes from the intact bag: (parameters YAML, fit CSV)."""
    tmp = tmp_path_factory.mktemp('intact')
    status, err = bifr(*_verbs(SOURCE, tmp)['fit'])
    assert status == 0, err
    return _fitted(tmp / 'fit')


def _fitted(output: Path) -> tuple[str, str]:
    """The numbers ``bifr fit`` wrote (its YAML without the comments naming paths)."""
    parameters = (output / 'model_parameters.yaml').read_text().splitlines()
    return ('\n'.join(line for line in parameters if not line.startswith('#')),
            (output / 'fit.csv').read_text())


@pytest.mark.parametrize('verb', VERBS)
@pytest.mark.parametrize('why', DAMAGED + NOT_BAGS)
def test_reading_a_bad_bag_fails_in_one_line(why: str, verb: str, tmp_path: Path,
                                             intact_fit: tuple[str, str]) -> None:
    bag = tmp_path / why if why == 'missing' else broken_bag(tmp_path, why)
    status, err = bifr(*_verbs(bag, tmp_path)[verb])
    if status == 0 and verb == 'fit' and why.startswith('rot-'):
        # The rot missed every chunk fit reads (it reads the estimator's cycles, not the
        # sensors' streams, which fill the long tare windows): then its result is the
        # intact bag's, to the byte — damage is never read silently.
        assert _fitted(tmp_path / 'fit') == intact_fit
        return
    assert status == 1, err
    assert_one_line(err, str(bag))
    if why in ('not-a-bag', 'empty-directory'):
        assert 'not a bag' in err and 'did not finish' not in err, err
    elif why != 'missing':
        assert 'bifr bag recover' in err, err


@pytest.mark.parametrize('why', [f'rot-{ROT_AT[1]}', f'rot-{ROT_AT[-1]}',
                                 'truncated-with-metadata', 'truncated-without-metadata'])
def test_recover_saves_what_is_intact_and_never_overwrites(why: str, tmp_path: Path) -> None:
    bag = broken_bag(tmp_path, why)
    output = tmp_path / 'saved'
    status, err = bifr('bag', 'recover', str(bag), '-o', str(output))
    assert status == 0, err
    # It reads back, every topic's count checked against its index (payloads were checked
    # by recover itself, each deserialized as its type).
    with open_bag(output) as reader:
        connections = list(reader.connections)
        saved = sum(1 for _ in checked_messages(output, reader, connections))
    with open_bag(SOURCE) as reader:
        recorded = sum(c.msgcount for c in reader.connections)
    assert 0.3 * recorded < saved < recorded or why == f'rot-{ROT_AT[-1]}'
    before = sorted(p.stat().st_mtime_ns for p in output.iterdir())
    status, err = bifr('bag', 'recover', str(bag), '-o', str(output))
    assert status == 1
    assert_one_line(err, 'exists already')
    assert sorted(p.stat().st_mtime_ns for p in output.iterdir()) == before


def test_recover_refuses_an_intact_bag_and_a_directory_that_is_no_bag(tmp_path: Path) -> None:
    status, err = bifr('bag', 'recover', str(SOURCE), '-o', str(tmp_path / 'copy'))
    assert status == 1 and 'nothing to recover' in err, err
    assert not (tmp_path / 'copy').exists()
    for why in ('not-a-bag', 'empty-directory'):
        status, err = bifr('bag', 'recover', str(broken_bag(tmp_path, why)))
        assert status == 1
        assert_one_line(err, why)


def test_info_of_a_directory_that_is_no_bag(tmp_path: Path) -> None:
    for why in ('not-a-bag', 'empty-directory'):
        bag = broken_bag(tmp_path, why)
        status, err = bifr('bag', 'info', str(bag))
        assert status == 1
        assert_one_line(err, 'not a bag')


@pytest.mark.parametrize('path, says', [('EXISTING', 'exists already'),
                                        ('/proc/bifr_bag', 'does not allow creating it')])
def test_record_to_a_path_that_cannot_be_a_new_bag(path: str, says: str,
                                                   tmp_path: Path) -> None:
    if path == 'EXISTING':
        target = tmp_path / 'bag'
        target.mkdir()
        (target / 'keep.txt').write_text('mine')
        path = str(target)
    result = subprocess.run([executable('bifr_bench', 'bifr'), 'bag', 'record', '-a', '-o',
                             path], capture_output=True, text=True, timeout=60)
    assert result.returncode == 1, result.stderr
    assert_one_line(result.stderr, says)
    assert 'parent directory' not in result.stderr
    if 'keep.txt' in str(list(tmp_path.rglob('*'))):
        assert (tmp_path / 'bag' / 'keep.txt').read_text() == 'mine'
        assert [p.name for p in (tmp_path / 'bag').iterdir()] == ['keep.txt']
