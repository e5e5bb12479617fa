"""Host settings a deployment depends on, checked by the launcher (warning) and the doctor.

A link that carries a stream (camera frames) to a host that vanished is not closed at the end of
the Zenoh lease: its sender is blocked in a TCP write until the kernel gives up retransmitting,
which with Linux's default ``net.ipv4.tcp_retries2 = 15`` takes about 15 minutes. With 2 the
kernel gives up after ≈ 1.4 s, so a lost host disappears after about ``lease_s`` + 1.5 s
(measured: 3.2 s with a 2 s lease, tests/deploy/test_multihost.py).
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["RECOMMENDED_TCP_RETRIES", "tcp_retries_problem"]

RECOMMENDED_TCP_RETRIES = 2
_MAX_TCP_RETRIES = 5  # ≈ 12 s of retransmissions
_SYSCTL = Path("/proc/sys/net/ipv4/tcp_retries2")


def tcp_retries_problem(path: Path = _SYSCTL) -> str | None:
    """A sentence saying what to change, or None when the setting is fine (or not Linux)."""
    try:
        value = int(path.read_text().strip())
    except (OSError, ValueError):
        return None
    if value <= _MAX_TCP_RETRIES:
        return None
    return (
        f"net.ipv4.tcp_retries2 = {value}: a busy link to a lost host takes minutes to drop;"
        f" run `sysctl -w net.ipv4.tcp_retries2={RECOMMENDED_TCP_RETRIES}` on every host"
    )
