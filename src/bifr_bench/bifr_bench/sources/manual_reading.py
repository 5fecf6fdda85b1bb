"""The stroboscope read by the operator (``source:=manual``): the last reading entered,
published at the node's rate. Pure: no ROS.

The stroboscope's display is read by eye once the flashes freeze the wings; the reading
holds until the operator enters another. Each publication is stamped when it is published
(the reading is the frequency now, as far as anyone knows); the time the reading was
entered and its age are in the diagnostics.
"""

from __future__ import annotations

import math

# The fastest flapping bifr's robots reach is far below this; a larger entry is a typo.
MAX_FREQUENCY = 1000.0


class ManualReading:
    """The operator's last reading.

    Args:
        resolution: the display's step, Hz (> 0).
    """

    def __init__(self, resolution: float):
        self.resolution = resolution
        self.frequency: float | None = None
        self.entered_at: float | None = None
        self.entries = 0

    def enter(self, frequency: float, now: float) -> str:
        """Take a reading (Hz) entered at ``now`` (s); return what is published now.

        Raises:
            ValueError: not a frequency in (0, 1000] Hz (one line).
        """
        if not (math.isfinite(frequency) and 0 < frequency <= MAX_FREQUENCY):
            raise ValueError(f'stroboscope reading {frequency!r} Hz refused: allowed '
                             f'(0, {MAX_FREQUENCY:g}] Hz')
        self.frequency = round(frequency / self.resolution) * self.resolution
        self.entered_at = now
        self.entries += 1
        return f'publishing f = {self.frequency:.6g} Hz (display step {self.resolution:g} Hz)'
