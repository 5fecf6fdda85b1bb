"""A rosbag2 (format version 9) writer of raw CDR messages that keeps what it wrote safe.

rosbags writes the bag; this module adds what a recorder needs on top: clear errors for the
user, never overwriting a bag, and a periodic ``flush`` after which everything written so far
survives the recorder being killed (SIGKILL, power aside): an mcap chunk is closed and
written to the file, an sqlite3 transaction is committed. ``bifr bag recover`` turns such
a bag without ``metadata.yaml`` back into a complete one.

The flush reaches into the storage objects of rosbags 0.11 (``McapWriter.close_chunk``,
``Sqlite3Writer.conn``); the tests of the bag tools exercise it.
"""

from __future__ import annotations

import errno
import sqlite3
from collections.abc import Iterator, Sequence
from contextlib import contextmanager, suppress
from io import BytesIO
from pathlib import Path
from typing import Any

from rosbags.interfaces import Connection, ConnectionExtRosbag2, Qos
from rosbags.rosbag2 import CompressionMode, StoragePlugin, Writer, WriterError
from rosbags.rosbag2.storage_mcap import Channel, McapWriter, write_channel, write_string
from rosbags.rosbag2.storage_sqlite3 import Sqlite3Writer
from rosbags.typesys.store import Typestore

from bifr_bench.bag.errors import BagError
from bifr_bench.bag.typestore import ensure_type

STORAGES = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}


def storage_file_name(bag: Path, suffix: str) -> str:
    """The name rosbag2 gives a bag's first storage file: ``BAG_0.mcap``, ``BAG_0.db3``
    (rosbag2_cpp's SequentialWriter: ``<bag name>_<split index>``)."""
    return f'{bag.name}_0{suffix}'


class _McapStorage(McapWriter):
    """rosbags' mcap storage as rosbag2_storage_mcap (Jazzy) writes it: the file is
    ``BAG_0.mcap``, and each channel's metadata holds ``topic_type_hash`` (the RIHS01 hash)
    beside ``offered_qos_profiles``."""

    def __init__(self, path: Path, compression: Any) -> None:
        super().__init__(path, compression)
        # rosbags opened BAG.mcap and wrote only the header: give it rosbag2's name (the
        # open file follows the rename).
        renamed = path / storage_file_name(path, '.mcap')
        self.path.rename(renamed)
        self.path = renamed

    def add_connection(self, connection: Connection, offered_qos_profiles: str) -> None:
        metadata = BytesIO()
        for key, value in (('offered_qos_profiles', offered_qos_profiles),
                           ('topic_type_hash', connection.digest)):
            write_string(metadata, key)
            write_string(metadata, value)
        ext = connection.ext
        assert isinstance(ext, ConnectionExtRosbag2)
        self.channels.append(Channel(connection.id, connection.msgtype, connection.topic,
                                     ext.serialization_format, metadata.getvalue()))
        self.channel_stats[connection.id] = 0
        write_channel(self.chunk.bio, self.channels[-1], self.schemas)


class _Sqlite3Storage(Sqlite3Writer):
    """rosbags' sqlite3 storage with rosbag2's file name, ``BAG_0.db3``."""

    def __init__(self, path: Path, compression: Any) -> None:
        # As Sqlite3Writer.__init__ (rosbags 0.11), with the file named before it is opened:
        # a database renamed while open would leave its journal under the old name.
        if compression == CompressionMode.STORAGE:
            raise WriterError('SQLITE3 writer does not support storage-side compression.')
        self.path = path / storage_file_name(path, '.db3')
        self.conn = sqlite3.connect(f'file:{self.path}', uri=True)
        self.conn.executescript(self.SQLITE_SCHEMA)
        self.cursor = self.conn.cursor()


class _Rosbag2Writer(Writer):
    """rosbags' writer with the two storages above."""

    STORAGE_PLUGINS = {StoragePlugin.SQLITE3: _Sqlite3Storage, StoragePlugin.MCAP: _McapStorage}


def os_error_message(error: OSError, path: Path) -> str:
    """A one-line explanation of a file-system error while writing ``path``."""
    reasons = {
        errno.ENOSPC: 'the disk is full',
        errno.EDQUOT: 'the disk quota is exhausted',
        errno.EACCES: 'permission denied',
        errno.EPERM: 'permission denied',
        errno.EROFS: 'the file system is read-only',
        errno.ENOENT: 'a parent directory does not exist',
    }
    reason = reasons.get(error.errno or 0, error.strerror or str(error))
    where = error.filename or path
    if error.errno == errno.ENOENT and Path(where).parent.is_dir():
        # The parent is there (e.g. /proc): the file system refuses to create the path.
        reason = f'{Path(where).parent} does not allow creating it ({error.strerror})'
    return f'cannot write {where}: {reason}'


@contextmanager
def _storage_errors(path: Path) -> Iterator[None]:
    """Turn the storage's file-system and database errors into a ``BagError``."""
    try:
        yield
    except OSError as error:
        raise BagError(os_error_message(error, path)) from error
    except sqlite3.Error as error:
        raise BagError(f'cannot write {path}: {error}') from error


class BagWriter:
    """Writes one new bag of raw CDR messages.

    Args:
        path: the bag directory to create; it must not exist.
        storage: ``mcap`` or ``sqlite3``.
        typestore: where message definitions and type hashes come from.

    Raises:
        BagError: the path exists, or cannot be created.
    """

    def __init__(self, path: Path, storage: str, typestore: Typestore):
        if storage not in STORAGES:
            raise BagError(f'unknown storage {storage!r} (choose from {", ".join(STORAGES)})')
        self.path = Path(path)
        self.storage = storage
        self.typestore = typestore
        if self.path.exists() or self.path.is_symlink():
            raise BagError(f'{self.path} exists already; bifr never overwrites a bag')
        self._writer = _Rosbag2Writer(self.path, version=9, storage_plugin=STORAGES[storage])
        try:
            self._writer.open()
        except WriterError as error:
            raise BagError(str(error)) from error
        except OSError as error:
            raise BagError(os_error_message(error, self.path)) from error
        self.counts: dict[str, int] = {}
        self._closed = False

    def add_topic(self, topic: str, type_name: str, offered: Sequence[Qos],
                  msgdef: str | None = None, rihs01: str | None = None) -> Connection:
        """Add a topic; its definition comes from the type store unless given."""
        if msgdef is None or rihs01 is None:
            ensure_type(self.typestore, type_name)
        with _storage_errors(self.path):
            connection = self._writer.add_connection(
                topic, type_name, typestore=self.typestore, msgdef=msgdef, rihs01=rihs01,
                offered_qos_profiles=list(offered))
        self.counts.setdefault(topic, 0)
        return connection

    def write(self, connection: Connection, timestamp: int, data: bytes | memoryview) -> None:
        """Write one serialized message received at ``timestamp`` (ns since the epoch)."""
        with _storage_errors(self.path):
            self._writer.write(connection, timestamp, data)
        self.counts[connection.topic] += 1

    def flush(self) -> None:
        """Put everything written so far on disk, recoverable after a kill."""
        storage: Any = self._writer.storage
        with _storage_errors(self.path):
            if isinstance(storage, McapWriter):
                if storage.chunk.msgs:
                    storage.close_chunk()
                storage.bio.flush()
            elif isinstance(storage, Sqlite3Writer):
                storage.conn.commit()

    @property
    def message_count(self) -> int:
        """Messages written so far, all topics."""
        return sum(self.counts.values())

    def close(self) -> None:
        """Finish the bag: index, summary and ``metadata.yaml``. Idempotent."""
        if self._closed:
            return
        self._closed = True
        try:
            with _storage_errors(self.path):
                self._writer.close()
        except BagError as error:
            with suppress(OSError, sqlite3.Error):
                self._writer.abort()
            raise BagError(f'{error}; `bifr bag recover {self.path}` saves what reached the '
                           'disk') from error
