"""Controllers: learning and control algorithms used by behaviour objects."""
