"""o2ca2 transport (see docs/objects.md and docs/protocol.md)."""
