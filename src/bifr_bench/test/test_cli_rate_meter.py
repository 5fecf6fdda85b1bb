"""`bifr topic hz`'s statistics: a rate only over fresh messages, like `ros2 topic hz`."""

from __future__ import annotations

from bifr_bench.cli.topic import RateMeter


def test_rate_is_reported_once_per_fresh_batch_of_messages() -> None:
    meter = RateMeter(window=10)
    assert meter.report() is None
    meter.tick()
    meter.tick()
    assert meter.report().startswith('average rate: ')
    # nothing new since: "no new messages", not the old rate again
    assert meter.report() is None
    meter.tick()
    assert 'window: 2' in meter.report()
