"""The light result object every solver builds (`Result`), before it becomes an ``xarray.Dataset``
(`chemomech.results` holds the schema's rules and `make_result`)."""

from __future__ import annotations



import numpy as np

__all__ = ["VARIABLE_ATTRS", "Result"]

#: long names and units of the shared variables (values are dimensionless)
VARIABLE_ATTRS = {
    "tau": ("time", "tau_0 = 10 h"),
    "R0": ("material (initial) radial coordinate", "R_b0 = 2 mm"),
    "r": ("radial position", "R_b0 = 2 mm"),
    "z": ("depth coordinate (0 at the agar surface)", "R_b0 = 2 mm"),
    "x": ("x", "R_b0 = 2 mm"),
    "y": ("y", "R_b0 = 2 mm"),
    "r_b": ("biofilm radius", "R_b0 = 2 mm"),
    "v": ("radial velocity", "R_b0/tau_0 = 3.33 um/min"),
    "c": ("nutrient concentration", "c_0"),
    "c_surface": ("nutrient concentration at z = 0", "c_0"),
    "c_center": ("nutrient concentration at r = 0, z = 0", "c_0"),
    "uptake_total": ("cumulative nutrient taken up by the biofilm", "c_0 R_b0^3"),
    "growth_stretch": ("growth stretch lambda_g", "1"),
    "vertical_stretch": ("vertical stretch gamma (thickness / H)", "1"),
    "sigma_rr": ("radial Cauchy stress", "G_b = 1 kPa"),
    "sigma_tt": ("circumferential Cauchy stress", "G_b = 1 kPa"),
    "anisotropy": ("stress anisotropy alpha", "1"),
    "amplitude": ("wrinkle amplitude A~ = k_w A", "1"),
    "shape": ("wrinkle shape S~", "1"),
    "plastic_strain": ("equivalent plastic strain (eps_bar_p; e - sigma_e in deformation theory)", "G_b = 1 kPa"),
    "phase": ("diffuse interface (1 inside the biofilm)", "1"),
}


def _attr_value(v):
    if v is None:
        return "none"
    if isinstance(v, (bool, np.bool_)):
        return int(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (np.floating,)):
        return float(v)
    if isinstance(v, (int, float, str)):
        return v
    if isinstance(v, (list, tuple, np.ndarray)):
        arr = np.asarray(v)
        if arr.dtype.kind in "biuf":
            return arr
    return str(v)


class Result:
    """A solver's output: coordinates, variables and attributes, without xarray.

    The command line writes it straight to netCDF (`write_atomic`); `to_dataset`
    gives the ``xarray.Dataset`` every ``solve`` returns by default.

    Parameters
    ----------
    coords : dict
        Dimension name -> 1D array (the index coordinates, in dimension order).
    variables : dict
        Name -> ``(dims, array)`` or ``(dims, array, attrs)``.
    attrs : dict
        Global attributes.
    """

    def __init__(self, coords: dict, variables: dict, attrs: dict | None = None):
        self.coords = {k: np.asarray(v) for k, v in coords.items()}
        self.variables = {}
        for name, spec in variables.items():
            dims, arr = spec[0], np.asarray(spec[1])
            vattrs = dict(spec[2]) if len(spec) > 2 else {}
            dims = (dims,) if isinstance(dims, str) else tuple(dims)
            if arr.ndim != len(dims):
                raise ValueError(f"variable {name!r}: {arr.ndim}-dimensional data for dims {dims}")
            self.variables[name] = (dims, arr, vattrs)
        self.attrs = dict(attrs or {})
        for name, (long_name, units) in VARIABLE_ATTRS.items():
            target = self.variables[name][2] if name in self.variables else None
            if target is not None:
                target.setdefault("long_name", long_name)
                target.setdefault("units", "dimensionless, scaled by " + units)
        self.coord_attrs = {}
        for name in self.coords:
            if name in VARIABLE_ATTRS:
                long_name, units = VARIABLE_ATTRS[name]
                self.coord_attrs[name] = {"long_name": long_name, "units": "dimensionless, scaled by " + units}

    def __contains__(self, name):
        return name in self.variables or name in self.coords

    def __getitem__(self, name):
        """The array of a variable or coordinate."""
        if name in self.variables:
            return self.variables[name][1]
        return self.coords[name]

    def to_dataset(self):
        """The same content as an ``xarray.Dataset``."""
        import xarray as xr

        ds = xr.Dataset({k: (d, a, dict(at)) for k, (d, a, at) in self.variables.items()},
                        coords={k: (k, v, dict(self.coord_attrs.get(k, {}))) for k, v in self.coords.items()},
                        attrs=dict(self.attrs))
        return ds
