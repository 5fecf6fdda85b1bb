"""A service call whose lost answer cannot stall its caller.

A Fast DDS server drops its answer when its response writer has not yet matched the
client's response reader: it waits for the match as long as the writer's
``max_blocking_time`` (100 ms by default), then gives up ("failed to send response
(timeout): client will not receive response"; ros2/rmw_fastrtps#842, open). The client's
``service_is_ready()`` sees only its own half of the matching, so a call made as soon as it
says ready can wait for ever; it is most likely while a whole graph starts at once. A call
here sends its request again while no answer has come, and takes the first answer.

That is safe only for a service that a repeated request leaves as one request would: each of
the bench's is (a start or a stop of the motor that already happened succeeds with a message
saying so, a tare or a zero read again reads the same readings at rest, a stroboscope
reading entered again is the same reading).
"""

from __future__ import annotations

import time
from typing import Any

from rclpy.client import Client
from rclpy.task import Future

#: s without an answer before the request is sent again. Far above an answer's usual delay
#: (under 0.1 s from a running bench_sim; 1.3 s at most in 80 calls made as it started
#: beside the rest of the graph), so a slow server is seldom asked twice.
RESEND_PERIOD = 2.0


class ServiceCall:
    """One call of ``client``'s service, sent again every ``resend_period`` s until answered.

    Poll :meth:`done` while the client's node spins (it is the predicate of a spin loop,
    which also bounds the wait), then take :meth:`result`.
    """

    def __init__(self, client: Client, request: Any, resend_period: float = RESEND_PERIOD
                 ) -> None:
        if not resend_period > 0:
            raise ValueError(f'resend_period = {resend_period!r}: must be > 0 s')
        self.client = client
        self.request = request
        self.resend_period = resend_period
        self.futures: list[Future] = []
        self._sent = 0.0
        self._send()

    @property
    def sends(self) -> int:
        """How many times the request was sent."""
        return len(self.futures)

    def done(self) -> bool:
        """True once an answer came; sends the request again when one is overdue."""
        if any(future.done() for future in self.futures):
            return True
        if time.monotonic() - self._sent >= self.resend_period:
            self._send()
        return False

    def result(self) -> Any:
        """The first answer (the service's Response); the requests still open are dropped.

        Raises:
            RuntimeError: no answer yet (``done()`` is False).
        """
        answered = [future for future in self.futures if future.done()]
        if not answered:
            raise RuntimeError(f'{self.client.srv_name}: no answer yet')
        for future in self.futures:
            if not future.done():
                self.client.remove_pending_request(future)
        return answered[0].result()

    def _send(self) -> None:
        self.futures.append(self.client.call_async(self.request))
        self._sent = time.monotonic()
