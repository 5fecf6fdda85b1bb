import numpy as np
import pytest

from bifr_bench.sensors.load_cell import LoadCellModel, LoadCellSettings, Tare


def test_static_gain_is_one_and_offset_drift_add() -> None:
    settings = LoadCellSettings(noise=0.0, offset=0.1, drift=0.0)
    model = LoadCellModel(settings)
    times = np.arange(2000) / settings.rate
    readings = model.read(times, np.full(len(times), 0.3))
    assert readings[-1] == pytest.approx(0.4, abs=1e-9)


def test_mean_over_whole_cycles_is_preserved_and_shape_low_passed() -> None:
    settings = LoadCellSettings(noise=0.0, offset=0.0, drift=0.0)
    times = np.arange(6000) / settings.rate
    thrust = 0.2 + 0.1 * np.sin(2 * np.pi * 12 * times)
    hum = 0.02 * np.sin(2 * np.pi * 400 * times)
    readings = LoadCellModel(settings).read(times, thrust + hum)
    steady = slice(1000, 6000)   # 60 whole periods of 12 Hz
    assert np.mean(readings[steady]) == pytest.approx(0.2, rel=1e-3)
    # 400 Hz is far above the 100 Hz anti-aliasing filter: it must be mostly gone, while
    # 12 Hz passes with its amplitude nearly intact.
    without_hum = LoadCellModel(settings).read(times, thrust)
    assert np.std(readings[steady] - without_hum[steady]) < 0.02 / np.sqrt(2) / 5
    assert np.std(without_hum[steady]) == pytest.approx(0.1 / np.sqrt(2), rel=0.03)


def test_noise_is_deterministic_for_a_seed() -> None:
    times = np.arange(100) / 1000.0
    a = LoadCellModel(LoadCellSettings(), seed=3).read(times, np.zeros(100))
    b = LoadCellModel(LoadCellSettings(), seed=3).read(times, np.zeros(100))
    c = LoadCellModel(LoadCellSettings(), seed=4).read(times, np.zeros(100))
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def test_tare_zeroes_the_offset() -> None:
    tare = Tare(window=4)
    with pytest.raises(RuntimeError, match='no load-cell reading'):
        tare.tare()
    tare.add(np.array([9.0, 1.0, 1.2, 0.8, 1.0]))
    assert tare.tare() == pytest.approx(1.0)
    np.testing.assert_allclose(tare.apply(np.array([1.5])), [0.5])


@pytest.mark.parametrize('field, value', [('rate', 0.0), ('filter_cutoff', 600.0),
                                          ('mount_damping_ratio', -1.0), ('noise', -1.0)])
def test_bad_settings_name_the_field(field: str, value: float) -> None:
    with pytest.raises(ValueError, match=field):
        LoadCellSettings(**{field: value})
