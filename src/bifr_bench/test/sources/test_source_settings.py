"""The instrument sources' settings are the one source of their nodes' ``daqmx_*``,
``natnet_*`` and ``serial_*`` parameters (bifr_bench.parameters, as the sensors' and the
estimator's): the parameters made from the fields give back the same settings."""

from __future__ import annotations

import pytest

from bifr_bench.parameters import from_parameters, parameters_of
from bifr_bench.sources.daqmx_acquisition import DaqmxEncoderSettings, DaqmxLoadCellSettings
from bifr_bench.sources.natnet_acquisition import NatNetSettings
from bifr_bench.sources.serial_lines import SerialEncoderSettings, SerialStroboscopeSettings

SETTINGS = [(DaqmxLoadCellSettings, 'daqmx_'), (DaqmxEncoderSettings, 'daqmx_'),
            (NatNetSettings, 'natnet_'), (SerialEncoderSettings, 'serial_'),
            (SerialStroboscopeSettings, 'serial_')]


@pytest.mark.parametrize('cls, prefix', SETTINGS, ids=lambda c: getattr(c, '__name__', c))
def test_the_parameters_give_back_the_settings(cls: type, prefix: str) -> None:
    parameters = parameters_of(cls, prefix=prefix)
    assert parameters and all(p.name.startswith(prefix) for p in parameters)
    assert from_parameters(cls, {p.name: p.default for p in parameters}, prefix) == cls()


def test_a_list_setting_is_each_instances_own() -> None:
    assert NatNetSettings().marker_ids is not NatNetSettings().marker_ids
    assert NatNetSettings().marker_ids == [1, 2, 3, 4, 5, 6]


@pytest.mark.parametrize('bad, message', [
    ({'terminal': 'diff'}, "daqmx terminal = 'diff' is not allowed: allowed one of"),
    ({'block': 0.0}, 'daqmx block = 0.0 is out of range: allowed numbers in [0.001, 10]')])
def test_a_setting_outside_its_parameters_rule_is_refused_by_the_settings(
        bad: dict[str, object], message: str) -> None:
    with pytest.raises(ValueError) as caught:
        DaqmxLoadCellSettings(**bad)
    assert str(caught.value).startswith(message)
