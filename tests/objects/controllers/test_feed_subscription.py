"""Feed: one subscription however many threads read it first at the same time."""

from __future__ import annotations

import threading
from typing import Any

from objects.controllers.link import Feed


class Interface:
    interface = None


def test_threads_reading_a_feed_together_subscribe_once(slow_system: Any) -> None:
    system = slow_system
    feed: Feed[Any] = Feed("localization", "state", Interface, system=system)  # type: ignore[arg-type]
    readers = [threading.Thread(target=feed.latest) for _ in range(3)]
    readers.append(threading.Thread(target=feed.wait, args=(0.1,)))
    for reader in readers:
        reader.start()
    feed.drain()
    for reader in readers:
        reader.join()
    assert system.watches == 1
    feed.close()
