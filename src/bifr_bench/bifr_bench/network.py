"""The ROS network settings a bench runs with, read from the environment and checked.

A bench spread over several computers is one ROS graph: every computer of one bench uses
the same ``ROS_DOMAIN_ID`` (and two benches in one lab different ones), and finds the
others by ``ROS_AUTOMATIC_DISCOVERY_RANGE`` and ``ROS_STATIC_PEERS`` (ROS 2 Jazzy, rcl's
discovery options; docs/network.md). bifr's scripts pass these on as the user set them;
this module only refuses values under which the bench's nodes cannot find each other, or
that rcl would silently replace. Pure Python, no ROS.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

#: The values rcl accepts for ROS_AUTOMATIC_DISCOVERY_RANGE (others: a warning, and
#: LOCALHOST is assumed).
DISCOVERY_RANGES = ('SUBNET', 'LOCALHOST', 'OFF', 'SYSTEM_DEFAULT')
#: The largest domain id whose RTPS ports (7400 + 250·d + ...) stay below 65536; ROS
#: recommends 0..101 on Linux, clear of the ephemeral ports.
MAX_DOMAIN_ID = 232


class NetworkSettingsError(ValueError):
    """A ROS network variable with a value the bench cannot run with (the message says why)."""


@dataclass(frozen=True)
class NetworkSettings:
    """The ROS network settings of this process.

    Attributes:
        domain_id: ROS_DOMAIN_ID (None: unset, rmw's default 0).
        discovery_range: ROS_AUTOMATIC_DISCOVERY_RANGE (None: unset; rcl's default is
            SUBNET, the bifr scripts' LOCALHOST).
        static_peers: the addresses of ROS_STATIC_PEERS (';'-separated).
    """

    domain_id: int | None
    discovery_range: str | None
    static_peers: tuple[str, ...]

    def describe(self) -> str:
        """One line for the operator: domain, discovery range, static peers."""
        domain = 'default (0)' if self.domain_id is None else str(self.domain_id)
        discovery = self.discovery_range or 'unset (SUBNET)'
        peers = ', '.join(self.static_peers) or 'none'
        return f'ROS domain {domain}, discovery {discovery}, static peers: {peers}'


def network_settings(environment: Mapping[str, str]) -> NetworkSettings:
    """Read and check the network variables of ``environment`` (e.g. ``os.environ``).

    Raises:
        NetworkSettingsError: ROS_DOMAIN_ID not an integer in [0, 232];
            ROS_AUTOMATIC_DISCOVERY_RANGE not one of DISCOVERY_RANGES; or OFF, under which
            no node discovers any other, even on this computer and whatever
            ROS_STATIC_PEERS says (Jazzy: static peers are used with LOCALHOST and SUBNET
            only), so a bench of several processes cannot run.
    """
    text = environment.get('ROS_DOMAIN_ID', '').strip()
    domain = None
    if text:
        if not text.isdigit() or int(text) > MAX_DOMAIN_ID:
            raise NetworkSettingsError(
                f'ROS_DOMAIN_ID = {text!r}: must be an integer in [0, {MAX_DOMAIN_ID}] '
                '(0..101 recommended on Linux)')
        domain = int(text)
    discovery = environment.get('ROS_AUTOMATIC_DISCOVERY_RANGE', '') or None
    if discovery is not None and discovery not in DISCOVERY_RANGES:
        raise NetworkSettingsError(
            f'ROS_AUTOMATIC_DISCOVERY_RANGE = {discovery!r}: must be one of '
            f'{", ".join(DISCOVERY_RANGES)}')
    if discovery == 'OFF':
        raise NetworkSettingsError(
            "ROS_AUTOMATIC_DISCOVERY_RANGE = 'OFF': the bench's nodes would not discover "
            'each other (OFF also ignores ROS_STATIC_PEERS); use LOCALHOST (this computer, '
            'plus ROS_STATIC_PEERS) or SUBNET (multicast on the LAN)')
    peers = tuple(p.strip() for p in environment.get('ROS_STATIC_PEERS', '').split(';')
                  if p.strip())
    return NetworkSettings(domain, discovery, peers)
