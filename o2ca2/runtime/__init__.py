"""o2ca2 runtime (see docs/objects.md and docs/protocol.md)."""
