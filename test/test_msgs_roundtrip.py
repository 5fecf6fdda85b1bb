"""Every bifr_msgs type crosses DDS between two processes and arrives unchanged."""

from __future__ import annotations

import json
import random
from pathlib import Path
from typing import Any

import pytest
from rosidl_parser import definition

from bifr_bench.ros.messages import get_message_class
from bifr_bench.testing import ManagedProcess, executable

MSG_DIR = Path(__file__).resolve().parents[1] / 'src' / 'bifr_msgs' / 'msg'
TYPES = sorted(f'bifr_msgs/msg/{path.stem}' for path in MSG_DIR.glob('*.msg'))


def _sample(slot: Any, rng: random.Random) -> Any:
    """A random value of a rosidl slot type, exactly representable in JSON."""
    if isinstance(slot, definition.AbstractNestedType):
        size = slot.size if isinstance(slot, definition.Array) else rng.randint(0, 5)
        return [_sample(slot.value_type, rng) for _ in range(size)]
    if isinstance(slot, definition.NamespacedType):
        return _sample_message(get_message_class('/'.join(slot.namespaces + [slot.name])), rng)
    if isinstance(slot, definition.AbstractString):
        return ''.join(rng.choice('abcxyz_AB09 ') for _ in range(rng.randint(0, 12)))
    name = slot.typename
    if name == 'boolean':
        return rng.random() < 0.5
    if name in ('double', 'float'):
        value = rng.uniform(-1e3, 1e3)
        return value if name == 'double' else float(__import__('numpy').float32(value))
    if name.startswith(('int', 'uint')) or name in ('octet', 'char'):
        bits = int(''.join(c for c in name if c.isdigit()) or 8)
        low, high = (0, 2**bits - 1) if name.startswith('u') or name == 'octet' else (
            -2**(bits - 1), 2**(bits - 1) - 1)
        return rng.randint(low, high)
    raise NotImplementedError(name)


def _sample_message(message_class: type, rng: random.Random) -> dict[str, Any]:
    names = message_class.get_fields_and_field_types()
    return {name: _sample(slot, rng)
            for name, slot in zip(names, message_class.SLOT_TYPES, strict=True)}


def test_every_message_file_is_generated() -> None:
    assert len(TYPES) >= 8
    for type_name in TYPES:
        get_message_class(type_name)


@pytest.mark.parametrize('type_name', TYPES)
def test_round_trip_between_processes(type_name: str, log_dir: Path) -> None:
    values = _sample_message(get_message_class(type_name), random.Random(type_name))
    probe = executable('bifr_bench', 'msg_probe')
    topic = '/roundtrip'
    with ManagedProcess([probe, 'receive', type_name, topic, '--count', '2'],
                        log_dir / 'receive.log') as receiver:
        receiver.wait_for_output('subscribed to', timeout=20)
        with ManagedProcess([probe, 'publish', type_name, topic, json.dumps(values),
                             '--count', '2'], log_dir / 'publish.log') as publisher:
            assert publisher.wait(timeout=30) == 0, publisher.output()
        assert receiver.wait(timeout=30) == 0, receiver.output()
        lines = [line for line in receiver.output().splitlines() if line.startswith('{')]
    assert len(lines) == 2
    for line in lines:
        assert json.loads(line) == values
