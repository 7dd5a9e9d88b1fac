"""Load-aware balancing across servers: the power of two choices, as the C++ client's
(client/include/aquavis/client/load_balancer.h). Each call draws two distinct servers at random
and goes to the one with the lower load as this client sees it:

    load(s) = calls in flight to s + (refusal_penalty if s refused a call less than
              refusal_memory seconds ago, else 0),

a refusal being RESOURCE_EXHAUSTED (the server's workers and queue were full); ties go to the
first draw. The other server of the pair is the call's fallback: a call refused there or that
finds it unreachable (UNAVAILABLE) goes once more to the fallback, within the same deadline.
The penalty is large for the reason the C++ header gives (a small one draws every call into a
full server that refuses at once). A server the client cannot reach (its channel in
TRANSIENT_FAILURE, `set_reachable`) carries the penalty too, as gRPC's round robin skips it.
Thread-safe; an asyncio client uses it from one thread.
"""
from __future__ import annotations

import random
import threading
import time
from typing import List, Optional, Tuple

import grpc

REFUSAL_MEMORY = 0.1  # seconds a refusal counts against its server
REFUSAL_PENALTY = 1000  # calls in flight a recent refusal counts as


def falls_back(code: Optional[grpc.StatusCode]) -> bool:
    """A call that ended with `code` goes once more to its fallback."""
    return code in (grpc.StatusCode.RESOURCE_EXHAUSTED, grpc.StatusCode.UNAVAILABLE)


class Balancer:
    """In-flight counts and recent refusals per server; `pick` chooses a call's server."""

    def __init__(self, servers: int, seed: Optional[int] = None,
                 refusal_memory: float = REFUSAL_MEMORY,
                 refusal_penalty: int = REFUSAL_PENALTY) -> None:
        if servers < 1:
            raise ValueError("servers must be >= 1, got %r" % (servers,))
        self._lock = threading.Lock()
        self._in_flight: List[int] = [0] * servers
        self._refused_at: List[Optional[float]] = [None] * servers
        self._unreachable: List[bool] = [False] * servers
        self._rng = random.Random(seed)
        self._memory = refusal_memory
        self._penalty = refusal_penalty

    def __len__(self) -> int:
        return len(self._in_flight)

    def load(self, server: int) -> int:
        """load(server) as above, now."""
        with self._lock:
            return self._load(server, time.monotonic())

    def _load(self, server: int, now: float) -> int:
        at = self._refused_at[server]
        penalized = self._unreachable[server] or (at is not None and now - at < self._memory)
        return self._in_flight[server] + (self._penalty if penalized else 0)

    def set_reachable(self, server: int, reachable: bool) -> None:
        """Whether the client can reach `server` now (its channel's state)."""
        with self._lock:
            self._unreachable[server] = not reachable

    def in_flight(self, server: int) -> int:
        """Calls to `server` begun and not yet done."""
        with self._lock:
            return self._in_flight[server]

    def pick(self) -> Tuple[int, int]:
        """(server, fallback) of the next call; the server is counted in flight until `done`."""
        with self._lock:
            n = len(self._in_flight)
            if n == 1:
                self._in_flight[0] += 1
                return 0, 0
            a, b = self._rng.sample(range(n), 2)
            now = time.monotonic()
            server, fallback = (a, b) if self._load(a, now) <= self._load(b, now) else (b, a)
            self._in_flight[server] += 1
            return server, fallback

    def begin(self, server: int) -> None:
        """Counts a call to `server` in flight (a fallback attempt)."""
        with self._lock:
            self._in_flight[server] += 1

    def done(self, server: int, code: Optional[grpc.StatusCode]) -> None:
        """The call to `server` ended with `code` (None: OK)."""
        with self._lock:
            self._in_flight[server] -= 1
            if code == grpc.StatusCode.RESOURCE_EXHAUSTED:
                self._refused_at[server] = time.monotonic()
