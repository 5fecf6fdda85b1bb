import numpy as np
import pytest

from bifr_bench.sensors.encoder import quantize_angle
from bifr_bench.sensors.stroboscope import read_frequency


def test_quantization_error_is_within_half_a_count() -> None:
    angles = np.linspace(-1, 1, 10001)
    step = 2 * np.pi / 4096
    quantized = quantize_angle(angles, 4096)
    assert np.max(np.abs(quantized - angles)) <= step / 2 + 1e-15
    np.testing.assert_allclose(np.round(quantized / step), quantized / step, atol=1e-9)


def test_stroboscope_rounds_to_its_resolution() -> None:
    assert read_frequency(6.0371, 0.01) == pytest.approx(6.04)
    with pytest.raises(ValueError, match='resolution'):
        read_frequency(6.0, 0.0)
