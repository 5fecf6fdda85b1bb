"""Rewrite a bag without the graph's housekeeping topics (/rosout, /parameter_events).

    source tools/env.sh && python tools/strip_bag.py BAG [TOPIC ...]

The sample bags in bags/ are shared: the log lines and parameter values of those topics name
the paths of the machine that recorded them. Everything else is copied as recorded (raw
CDR, timestamps, definitions, type hashes, offered QoS) into a new bag, which then replaces
BAG. Default topics: /rosout /parameter_events.
"""

from __future__ import annotations

import shutil
import sys
import tempfile
from pathlib import Path

from bifr_bench.bag.reader import open_bag
from bifr_bench.bag.typestore import bench_typestore
from bifr_bench.bag.writer import BagWriter


def strip(bag: Path, drop: set[str]) -> None:
    """Replace ``bag`` by a copy without the topics ``drop``."""
    # rosbags names the storage file after the bag directory: write under the same name.
    output = Path(tempfile.mkdtemp(dir=bag.parent)) / bag.name
    storage = 'mcap' if any(p.suffix == '.mcap' for p in bag.iterdir()) else 'sqlite3'
    with open_bag(bag) as reader:
        writer = BagWriter(output, storage, bench_typestore())
        kept = [c for c in reader.connections if c.topic not in drop]
        connections = {c.id: writer.add_topic(c.topic, c.msgtype, c.ext.offered_qos_profiles,
                                              msgdef=c.msgdef.data or None,
                                              rihs01=c.digest or None)
                       for c in kept}
        for connection, timestamp, data in reader.messages(connections=kept):
            writer.write(connections[connection.id], timestamp, data)
        writer.close()
    shutil.rmtree(bag)
    output.rename(bag)
    output.parent.rmdir()
    print(f'{bag}: kept {len(kept)} topics, dropped {", ".join(sorted(drop))}')


if __name__ == '__main__':
    topics = set(sys.argv[2:]) or {'/rosout', '/parameter_events'}
    strip(Path(sys.argv[1]), topics)
