"""Shared fixtures of the deployment tests: free ports and process clean-up by pid."""

from __future__ import annotations

import socket
import subprocess
from collections.abc import Iterator

import pytest


def _free_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture
def free_ports() -> Iterator[object]:
    """``free_ports(n)`` → n distinct free TCP ports on 127.0.0.1."""

    def take(count: int) -> list[int]:
        ports: set[int] = set()
        while len(ports) < count:
            ports.add(_free_port())
        return sorted(ports)

    yield take


@pytest.fixture
def processes() -> Iterator[list[subprocess.Popen[bytes]]]:
    """A list to put started processes in; each is terminated, then killed, by pid at the end."""
    started: list[subprocess.Popen[bytes]] = []
    yield started
    for process in reversed(started):
        if process.poll() is None:
            process.terminate()
            try:
                process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
