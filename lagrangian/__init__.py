"""lagrangian solver (see its issue / SPEC)."""
