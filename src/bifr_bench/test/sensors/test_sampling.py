import numpy as np
import pytest

from bifr_bench.sensors.sampling import TruthSampler


def test_equal_rates_reproduce_the_truth_across_batches() -> None:
    sampler = TruthSampler(1000.0)
    times = 5.0 + np.arange(30) / 1000.0
    values = np.sin(times)
    out_t, out_v = [], []
    for batch in range(3):
        t, v = sampler.sample(times[batch * 10:(batch + 1) * 10],
                              values[batch * 10:(batch + 1) * 10])
        out_t.append(t)
        out_v.append(v[:, 0])
    np.testing.assert_allclose(np.concatenate(out_t), times, rtol=0, atol=1e-12)
    np.testing.assert_allclose(np.concatenate(out_v), values, rtol=0, atol=1e-12)


def test_lower_rate_interpolates_between_batches() -> None:
    sampler = TruthSampler(200.0)
    times = np.arange(100) / 1000.0
    ramp = 2.0 * times
    got = [sampler.sample(times[k:k + 7], ramp[k:k + 7]) for k in range(0, 100, 7)]
    t = np.concatenate([g[0] for g in got])
    v = np.concatenate([g[1][:, 0] for g in got])
    np.testing.assert_allclose(t, np.arange(20) / 200.0, atol=1e-12)
    np.testing.assert_allclose(v, 2.0 * t, atol=1e-12)


def test_rejects_a_non_positive_rate() -> None:
    with pytest.raises(ValueError, match='rate'):
        TruthSampler(0.0)
