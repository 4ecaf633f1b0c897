"""eulerian solver (see its issue / SPEC)."""
