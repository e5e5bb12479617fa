"""Examples of the o2ca2 framework (README, "The framework in one example")."""
