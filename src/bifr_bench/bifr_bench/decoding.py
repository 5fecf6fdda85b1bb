"""Bulk decoding of serialized (CDR) messages with numpy: many messages of a type at once.

A subscription or a bag gives messages as CDR bytes; building one Python message object per
sample costs far more than the few numbers the estimator reads. Here the messages of one
type are joined into one byte buffer and every field is read for all of them at once: a
cursor holds each message's read position, and a field is one gather over the buffer. Fields
after a string or a sequence sit at offsets that differ between messages; the per-message
cursor follows them, so nothing assumes equal lengths. Strings and sequences of any length
are decoded exactly (tests compare every field with rclpy's own deserialization).

The encoding is plain little-endian CDR as Fast DDS and rosbag2 write it (encapsulation
``00 01``): primitives aligned to their size relative to the end of the 4-byte
encapsulation header, a string as uint32 length (with the terminating NUL) then the bytes,
a sequence as uint32 count then the elements (aligned to the element's size only when there
is one). Bytes after the last field are ignored: rclpy's serializer sizes its buffer by an
estimate and leaves a few padding bytes at the end.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

_CDR_LE = (0, 1)


class CdrError(ValueError):
    """Bytes that are not a well-formed little-endian CDR message of the expected type."""


@dataclass(frozen=True)
class Ragged:
    """Per-message sequences of different lengths, stored flat.

    Attributes:
        values: every message's elements, concatenated in message order.
        counts: elements of each message, shape (n,).
    """

    values: NDArray
    counts: NDArray[np.int64]

    @property
    def offsets(self) -> NDArray[np.int64]:
        """Index in ``values`` of each message's first element, shape (n + 1,)."""
        return np.concatenate([[0], np.cumsum(self.counts)])

    def row(self, index: int) -> NDArray:
        """The elements of message ``index``."""
        start = int(self.counts[:index].sum())
        return self.values[start:start + int(self.counts[index])]

    def uniform(self) -> NDArray | None:
        """The values as shape (n, k) when every message has k elements, else None."""
        counts = self.counts
        if counts.size and np.all(counts == counts[0]):
            return self.values.reshape(counts.size, int(counts[0]), *self.values.shape[1:])
        return None


class CdrBatch:
    """A cursor over n CDR messages of one type, reading one field of all of them at once.

    Args:
        messages: the serialized messages (bytes-like).
        type_name: for error messages.

    Raises:
        CdrError: a message shorter than its header or not little-endian CDR.
    """

    def __init__(self, messages: Sequence[bytes | bytearray | memoryview], type_name: str):
        self.type_name = type_name
        self.size = len(messages)
        lengths = np.fromiter((len(m) for m in messages), dtype=np.int64, count=self.size)
        self.flat = np.frombuffer(b''.join(messages), dtype=np.uint8)
        start = np.zeros(self.size, dtype=np.int64)
        np.cumsum(lengths[:-1], out=start[1:])
        self.end = start + lengths
        short = np.flatnonzero(lengths < 4)
        if short.size:
            self._fail(int(short[0]), 'is shorter than its 4-byte encapsulation header')
        bad = np.flatnonzero((self.flat[start] != _CDR_LE[0])
                             | (self.flat[start + 1] != _CDR_LE[1]))
        if bad.size:
            self._fail(int(bad[0]), 'is not little-endian CDR (encapsulation 00 01)')
        # Alignment is relative to the end of the encapsulation header.
        self.origin = start + 4
        self.position = self.origin.copy()
        self.all = np.arange(self.size)

    def _fail(self, index: int, what: str) -> None:
        raise CdrError(f'{self.type_name} message {index} of the batch {what}')

    def _take(self, rows: NDArray[np.int64], size: int, dtype: str) -> NDArray:
        """Read one primitive of ``size`` bytes (aligned to ``size``) from ``rows``."""
        position = self.position[rows]
        position += (-(position - self.origin[rows])) % size
        over = np.flatnonzero(position + size > self.end[rows])
        if over.size:
            self._fail(int(rows[over[0]]), 'ends inside a field (truncated)')
        data = self.flat[position[:, None] + np.arange(size)]
        self.position[rows] = position + size
        return np.ascontiguousarray(data).view(dtype).reshape(rows.size)

    def float64(self, rows: NDArray[np.int64] | None = None) -> NDArray[np.float64]:
        """float64 of every message (or of ``rows``)."""
        return self._take(self.all if rows is None else rows, 8, '<f8')

    def int32(self, rows: NDArray[np.int64] | None = None) -> NDArray[np.int32]:
        return self._take(self.all if rows is None else rows, 4, '<i4')

    def uint32(self, rows: NDArray[np.int64] | None = None) -> NDArray[np.uint32]:
        return self._take(self.all if rows is None else rows, 4, '<u4')

    def uint8(self, rows: NDArray[np.int64] | None = None) -> NDArray[np.uint8]:
        return self._take(self.all if rows is None else rows, 1, 'u1')

    def boolean(self, rows: NDArray[np.int64] | None = None) -> NDArray[np.bool_]:
        return self.uint8(rows) != 0

    def string(self, rows: NDArray[np.int64] | None = None) -> NDArray[np.object_]:
        """UTF-8 string of every message (or of ``rows``), as an object array of str."""
        rows = self.all if rows is None else rows
        lengths = self.uint32(rows).astype(np.int64)    # with the terminating NUL
        position = self.position[rows]
        bad = np.flatnonzero((lengths < 1) | (position + lengths > self.end[rows]))
        if bad.size:
            self._fail(int(rows[bad[0]]), 'has a string longer than the message or without '
                       'its terminating NUL')
        out = np.empty(rows.size, dtype=object)
        # Equal lengths are read as one block; each distinct text is decoded once.
        for length in np.unique(lengths):
            where = np.flatnonzero(lengths == length)
            block = np.ascontiguousarray(
                self.flat[position[where, None] + np.arange(int(length) - 1)])
            texts, inverse = np.unique(block.view(f'S{max(int(length) - 1, 1)}').ravel()
                                       if length > 1 else np.zeros(where.size, dtype='S1'),
                                       return_inverse=True)
            decoded = np.array([self._text(rows[where[0]], t if length > 1 else b'')
                                for t in texts], dtype=object)
            out[where] = decoded[inverse.ravel()]
        self.position[rows] = position + lengths
        return out

    def _text(self, row: int, raw: bytes) -> str:
        # numpy's S dtype strips trailing NULs; a string holds none before its terminator.
        try:
            return raw.decode('utf-8')
        except UnicodeDecodeError:
            self._fail(int(row), 'has a string that is not UTF-8')
            raise

    def float64_sequence(self, rows: NDArray[np.int64] | None = None) -> Ragged:
        """float64[] of every message (or of ``rows``)."""
        rows = self.all if rows is None else rows
        counts = self.uint32(rows).astype(np.int64)
        position = self.position[rows]
        nonempty = counts > 0
        position[nonempty] += (-(position[nonempty] - self.origin[rows][nonempty])) % 8
        over = np.flatnonzero(position + 8 * counts > self.end[rows])
        if over.size:
            self._fail(int(rows[over[0]]), 'has a sequence longer than the message')
        first = np.repeat(position - 8 * (np.cumsum(counts) - counts), counts)
        index = first + 8 * np.arange(int(counts.sum()))
        data = self.flat[index[:, None] + np.arange(8)]
        self.position[rows] = position + 8 * counts
        return Ragged(np.ascontiguousarray(data).view('<f8').ravel(), counts)

    def skip_float64_sequence(self) -> NDArray[np.int64]:
        """Step over a float64[] of every message without reading it; return the counts."""
        counts = self.uint32().astype(np.int64)
        position = self.position
        nonempty = counts > 0
        position[nonempty] += (-(position[nonempty] - self.origin[nonempty])) % 8
        position += 8 * counts
        over = np.flatnonzero(position > self.end)
        if over.size:
            self._fail(int(over[0]), 'has a sequence longer than the message')
        return counts

    def string_sequence(self, rows: NDArray[np.int64] | None = None) -> Ragged:
        """string[] of every message (or of ``rows``); values: an object array of str."""
        rows = self.all if rows is None else rows
        counts = self.uint32(rows).astype(np.int64)
        values = np.empty(int(counts.sum()), dtype=object)
        slot = np.cumsum(counts) - counts
        for k in range(int(counts.max(initial=0))):
            has = np.flatnonzero(counts > k)
            values[slot[has] + k] = self.string(rows[has])
        return Ragged(values, counts)

    def sequence_counts(self, rows: NDArray[np.int64] | None = None) -> NDArray[np.int64]:
        """The uint32 count of a sequence whose elements the caller reads."""
        return self.uint32(self.all if rows is None else rows).astype(np.int64)
