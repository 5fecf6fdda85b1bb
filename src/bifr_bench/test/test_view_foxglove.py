"""`bifr view` serves the graph to Foxglove: a real WebSocket client (the `websockets`
library, not the server's code) connects with Foxglove's subprotocol, finds the topic in the
server's `advertise`, subscribes, and decodes the CDR payload with rosbags' type store from
the advertised ros2msg schema; the value equals what `bifr echo` prints.

Protocol: the Foxglove WebSocket protocol (subprotocol `foxglove.sdk.v1` of Foxglove SDK
0.30, the successor of `foxglove.websocket.v1`; github.com/foxglove/ws-protocol spec):
JSON `serverInfo` / `advertise {channels: [{id, topic, encoding, schemaName, schema,
schemaEncoding}]}`, client `subscribe {subscriptions: [{id, channelId}]}`, binary
`0x01 | uint32 subscription id | uint64 log time | payload`.
"""

from __future__ import annotations

import json
import math
import re
import struct
import subprocess
import time
from pathlib import Path

from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from websockets.sync.client import connect

from bifr_bench.ros.messages import get_message_class
from bifr_bench.testing import ManagedProcess, executable

BIFR = executable('bifr_bench', 'bifr')
TOPIC, TYPE = '/load_cell/wrench', 'geometry_msgs/msg/WrenchStamped'
VALUES = '{header: {frame_id: lc}, wrench: {force: {x: 0.5, z: -2.25}}}'
SEPARATOR = '=' * 80 + '\n'


def schema_types(name: str, schema: str) -> dict:
    """rosbags types from a concatenated ros2msg schema (rosbag2's mcap form)."""
    parts = schema.split(SEPARATOR)
    types = dict(get_types_from_msg(parts[0], name))
    for part in parts[1:]:
        header, _, body = part.partition('\n')
        types.update(get_types_from_msg(body, header.removeprefix('MSG: ').strip()))
    return types


def test_a_websocket_client_gets_the_topic_as_echo_shows_it(log_dir: Path) -> None:
    with ManagedProcess([BIFR, 'topic', 'pub', TOPIC, TYPE, VALUES, '-r', '20'],
                        log_dir / 'pub.log'), \
            ManagedProcess([BIFR, 'view', '--port', '0', TOPIC], log_dir / 'view.log') as view:
        port = int(view.wait_for_output(r'ws://127\.0\.0\.1:(\d+)', timeout=60).group(1))
        with connect(f'ws://127.0.0.1:{port}', subprotocols=['foxglove.sdk.v1'],
                     open_timeout=30) as client:
            assert client.subprotocol == 'foxglove.sdk.v1'
            channels: dict[str, dict] = {}
            while TOPIC not in channels:  # the view advertises the topic once discovered
                frame = client.recv(timeout=60)
                if isinstance(frame, str) and json.loads(frame)['op'] == 'advertise':
                    channels.update({c['topic']: c for c in json.loads(frame)['channels']})
            channel = channels[TOPIC]
            assert (channel['encoding'], channel['schemaName'], channel['schemaEncoding']) == \
                ('cdr', TYPE, 'ros2msg')
            # A subscription sent right after the advertisement can reach the SDK's server
            # before it knows the channel ("attempted to subscribe to unknown channel", seen
            # once in a loaded run): subscribe again, as a client would, until data comes.
            deadline, subscribed = time.monotonic() + 60, -math.inf
            while True:
                assert time.monotonic() < deadline, 'no message on the subscribed channel'
                if time.monotonic() - subscribed > 5:
                    client.send(json.dumps({'op': 'subscribe', 'subscriptions': [
                        {'id': 3, 'channelId': channel['id']}]}))
                    subscribed = time.monotonic()
                try:
                    frame = client.recv(timeout=1)
                except TimeoutError:
                    continue
                if isinstance(frame, bytes):
                    break
        opcode, subscription, log_time = struct.unpack_from('<BIQ', frame)
        assert (opcode, subscription) == (0x01, 3) and log_time > 0
        # decode with the schema the server advertised, in a store that starts without it
        store = get_typestore(Stores.EMPTY)
        store.register(schema_types(TYPE, channel['schema']))
        message = store.deserialize_cdr(frame[13:], TYPE)
        echoed = subprocess.run([BIFR, 'echo', TOPIC, '--once', '--field', 'wrench.force'],
                                capture_output=True, text=True, timeout=60)
        assert echoed.returncode == 0, echoed.stderr
        assert echoed.stdout == 'x: 0.5\ny: 0.0\nz: -2.25\n---\n'
        force = message.wrench.force
        assert f'x: {force.x}\ny: {force.y}\nz: {force.z}\n---\n' == echoed.stdout
        assert message.header.frame_id == 'lc'
        assert view.stop() == 0
    assert re.search(r"Subscribed to topic '/load_cell/wrench'", view.output())


# The message type of each topic the layout plots (the bench's topic names).
PLOTTED_TYPES = {'/estimator/mean_thrust': 'bifr_msgs/msg/MeanThrust',
                 '/estimator/cycles': 'bifr_msgs/msg/CycleKinematics',
                 '/load_cell/wrench': 'geometry_msgs/msg/WrenchStamped'}


def test_the_layout_plots_existing_fields_of_the_bench_topics() -> None:
    """docs/foxglove_layout.json plots C_T, T̄, Δv, φ and the load cell, each path a field
    of a message the bench publishes (Foxglove message paths: /topic.a.b, [:] for arrays).

    The layout is Foxglove Studio's (studio-base: ``PanelsState`` with ``configById`` and a
    react-mosaic ``layout`` tree; the Plot panel's ``PlotConfig``: ``paths`` of ``{value,
    enabled, timestampMethod, label}``, ``xAxisVal`` timestamp|index|custom|currentCustom,
    ``xAxisPath``)."""
    layout = json.loads((Path(__file__).resolve().parents[3] / 'docs' /
                         'foxglove_layout.json').read_text())
    paths = [p['value'] for panel in layout['configById'].values()
             for p in [*panel['paths'], *([panel['xAxisPath']] if 'xAxisPath' in panel else [])]]
    fields = set()
    for path in paths:
        topic, field = re.fullmatch(r'(/[\w/]+)\.([\w.]+)(?:\[:\])?', path).group(1, 2)
        message_class = get_message_class(PLOTTED_TYPES[topic])
        value = message_class()
        for part in field.split('.'):
            assert part in type(value).get_fields_and_field_types(), path
            value = getattr(value, part)
        fields.add(field)
    assert {'thrust_coefficient', 'thrust', 'delta_v', 'flapping_angle',
            'wrench.force.z'} <= fields
    panels = set(layout['configById'])

    def leaves(node: object) -> set[str]:
        return {node} if isinstance(node, str) else leaves(node['first']) | leaves(node['second'])
    assert leaves(layout['layout']) == panels
