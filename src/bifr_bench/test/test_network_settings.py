"""The ROS network variables the scripts pass on: read, described, and bad values refused."""

from __future__ import annotations

import pytest

from bifr_bench.network import NetworkSettingsError, network_settings


def test_the_users_settings_pass_on():
    settings = network_settings({'ROS_DOMAIN_ID': '42', 'ROS_AUTOMATIC_DISCOVERY_RANGE': 'SUBNET',
                                 'ROS_STATIC_PEERS': '192.168.1.20; daq-pc.lab;'})
    assert settings.domain_id == 42 and settings.discovery_range == 'SUBNET'
    assert settings.static_peers == ('192.168.1.20', 'daq-pc.lab')
    assert settings.describe() == ('ROS domain 42, discovery SUBNET, static peers: '
                                   '192.168.1.20, daq-pc.lab')
    unset = network_settings({})
    assert unset.describe() == ('ROS domain default (0), discovery unset (SUBNET), static '
                                'peers: none')


@pytest.mark.parametrize('name, value, message', [
    ('ROS_DOMAIN_ID', '233', r"ROS_DOMAIN_ID = '233': must be an integer in \[0, 232\]"),
    ('ROS_DOMAIN_ID', '-1', 'ROS_DOMAIN_ID'),
    ('ROS_DOMAIN_ID', 'seven', 'ROS_DOMAIN_ID'),
    ('ROS_AUTOMATIC_DISCOVERY_RANGE', 'localhost', 'must be one of SUBNET, LOCALHOST, OFF'),
    ('ROS_AUTOMATIC_DISCOVERY_RANGE', 'OFF', 'would not discover each other'),
])
def test_bad_values_are_one_line_naming_the_variable(name, value, message):
    with pytest.raises(NetworkSettingsError, match=message) as error:
        network_settings({name: value})
    assert '\n' not in str(error.value)


@pytest.mark.parametrize('verb', [['launch', 'bifr_bench', 'oscillatory_test.launch.xml'],
                                  ['experiments', '--models', 'A']])
def test_launch_and_the_series_refuse_discovery_off_in_one_line(verb, tmp_path):
    import os
    import subprocess

    from bifr_bench.testing import executable

    env = {**os.environ, 'ROS_AUTOMATIC_DISCOVERY_RANGE': 'OFF',
           'ROS_STATIC_PEERS': '127.0.0.1'}
    result = subprocess.run([executable('bifr_bench', 'bifr'), *verb], env=env, cwd=tmp_path,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and 'ROS_AUTOMATIC_DISCOVERY_RANGE' in lines[0], result.stderr
    assert not any(tmp_path.iterdir())   # nothing started, no output directory made
