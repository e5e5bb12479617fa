"""URIS sensor objects (thesis §6.2, §6.3): target tracking and localization (vision computer)."""
