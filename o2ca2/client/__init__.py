"""o2ca2 client (see docs/objects.md and docs/protocol.md)."""
