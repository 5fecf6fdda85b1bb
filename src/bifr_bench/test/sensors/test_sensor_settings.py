"""The sensors' settings are the one source of their nodes' parameters: the parameters made
from the fields' metadata give back the same settings, and a field out of its stated range
is refused by the dataclass with the range the parameter states."""

from __future__ import annotations

import dataclasses
import re
from typing import Any

import numpy as np
import pytest

from bifr_bench.parameters import from_parameters, parameters_of
from bifr_bench.sensors.encoder import EncoderSettings
from bifr_bench.sensors.load_cell import LoadCellSettings
from bifr_bench.sensors.mocap import MocapSettings
from bifr_bench.sensors.stroboscope import StroboscopeSettings

SETTINGS = [LoadCellSettings, MocapSettings, EncoderSettings, StroboscopeSettings]


def _defaults(cls: type) -> dict[str, Any]:
    return {p.name: p.default for p in parameters_of(cls)}


@pytest.mark.parametrize('cls', SETTINGS, ids=lambda c: c.__name__)
def test_the_parameters_defaults_are_the_settings_defaults(cls: type) -> None:
    made, default = from_parameters(cls, _defaults(cls)), cls()
    for field in dataclasses.fields(cls):
        # Equal to rounding (tracker_rpy goes through degrees and back).
        np.testing.assert_allclose(np.asarray(getattr(made, field.name), dtype=float),
                                   np.asarray(getattr(default, field.name), dtype=float),
                                   rtol=1e-15, atol=0.0, err_msg=field.name)


def test_mocap_offers_two_fields_in_another_form() -> None:
    by_name = {p.name: p for p in parameters_of(MocapSettings)}
    assert 'tracker_rpy' not in by_name
    assert by_name['tracker_rpy_deg'].default == pytest.approx(
        np.rad2deg(MocapSettings().tracker_rpy).tolist())
    assert by_name['horizon_markers'].length == 6
    values = _defaults(MocapSettings) | {'horizon_markers': [0.0, 0.1, -0.5, 0.2, 0.1, -0.5],
                                         'tracker_rpy_deg': [0.0, 0.0, 90.0]}
    settings = from_parameters(MocapSettings, values)
    assert np.shape(settings.horizon_markers) == (2, 3)
    assert settings.horizon_markers[1] == pytest.approx((0.2, 0.1, -0.5))
    assert settings.tracker_rpy == pytest.approx((0.0, 0.0, np.pi / 2))


@pytest.mark.parametrize('cls', SETTINGS, ids=lambda c: c.__name__)
def test_a_field_beyond_its_parameters_range_is_refused(cls: type) -> None:
    # Every field of these settings is a parameter, in field order.
    fields = dataclasses.fields(cls)
    for field, parameter in zip(fields, parameters_of(cls), strict=True):
        default = field.default
        if isinstance(default, tuple) or parameter.maximum is None:
            continue   # arrays: each element's range is checked as the parameter's
        beyond = type(default)(parameter.maximum * 2 + 1)
        with pytest.raises(ValueError, match=re.escape(
                f'{field.name} = {beyond!r} is out of range: allowed {parameter.allowed()}')):
            cls(**{field.name: beyond})
