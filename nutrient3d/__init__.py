"""nutrient3d solver (see its issue / SPEC)."""
