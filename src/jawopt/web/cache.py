"""Recent design results, kept in the server's memory (never on disk).

The page asks for the same design more than once: "Design jaws", then each download
(DXF, STL, PNG, SVG) is a request that would solve the instance again — 0.2–2 s of CPU
each, queued behind other users.  The engine is deterministic (the same request gives
byte-identical results, tested), so the server keeps the last results: a repeated design
request is answered from memory, and an export of a cached design only renders the file.

Entries are keyed by a hash of the canonical JSON of what determines the result (the
instance document, the number of designs, the closure backend and the options); the cache
is bounded in bytes and drops the least recently used entry first.  It lives on the event
loop (one thread), so it needs no lock.
"""

from __future__ import annotations

import hashlib
import json
from collections import OrderedDict
from dataclasses import dataclass
from typing import Any

__all__ = ["CachedResult", "ResultCache", "instance_key", "request_key"]


def request_key(doc: dict[str, Any], top: int, closure: str, options: dict[str, Any]) -> str:
    """The cache key of a design request: equal for requests that must give equal results
    (key order and whitespace do not matter; every value does)."""
    return _digest({"instance": doc, "top": top, "closure": closure, "options": options})


def instance_key(doc: dict[str, Any]) -> str:
    """A digest of an instance document alone (as :func:`request_key` sees it): requests
    for the same instance with other options share it."""
    return _digest(doc)


def _digest(obj) -> str:
    text = json.dumps(obj, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


@dataclass(frozen=True)
class CachedResult:
    """One design request's answer: the response body (JSON bytes) and the pickled
    :class:`~jawopt.design.DesignResult` (what an export renders)."""

    response: bytes
    result: bytes

    @property
    def size(self) -> int:
        return len(self.response) + len(self.result)


class ResultCache:
    """Least-recently-used results up to ``max_bytes`` in total (0 disables the cache).

    Examples
    --------
    >>> c = ResultCache(max_bytes=10)
    >>> c.put("a", CachedResult(b"1234", b"5"))
    >>> c.get("a").response, c.get("b")
    (b'1234', None)
    >>> c.put("b", CachedResult(b"123456", b"")); c.get("a") is None  # "a" was dropped
    True
    """

    def __init__(self, max_bytes: int):
        self.max_bytes = max_bytes
        self._items: OrderedDict[str, CachedResult] = OrderedDict()
        self.bytes = 0
        self.hits = 0
        self.misses = 0

    def __len__(self) -> int:
        return len(self._items)

    def get(self, key: str) -> CachedResult | None:
        item = self._items.get(key)
        if item is None:
            self.misses += 1
            return None
        self._items.move_to_end(key)
        self.hits += 1
        return item

    def put(self, key: str, item: CachedResult) -> None:
        """Keep ``item`` in place of what ``key`` held (an item larger than the whole
        cache is not kept)."""
        old = self._items.pop(key, None)
        if old is not None:
            self.bytes -= old.size
        if item.size > self.max_bytes:
            return
        while self._items and self.bytes + item.size > self.max_bytes:
            _, dropped = self._items.popitem(last=False)
            self.bytes -= dropped.size
        self._items[key] = item
        self.bytes += item.size

    def stats(self) -> dict[str, int]:
        """Entries, bytes held, the limit, hits and misses so far."""
        return {
            "entries": len(self._items),
            "bytes": self.bytes,
            "max_bytes": self.max_bytes,
            "hits": self.hits,
            "misses": self.misses,
        }
