"""`biofilm run eulerian`: the phase-field Eulerian solver on a fixed py-pde grid.

Only numpy is imported at module level so that ``biofilm --help`` stays fast.
"""

from __future__ import annotations

__all__ = ["add_arguments", "run"]


def add_arguments(parser) -> None:
    """Solver options of ``biofilm run eulerian`` (common options are added by the CLI)."""
    parser.add_argument("--grid", choices=("polar", "cartesian"), default="polar",
                        help="axisymmetric PolarSymGrid or 2D CartesianGrid (no symmetry assumed)")
    parser.add_argument("--cells", type=int, default=None, metavar="N",
                        help="cells across the domain radius (polar; default dr = 0.02) or per side "
                             "(cartesian; default dx = 0.08)")
    parser.add_argument("--interface-width", type=float, default=None, metavar="EPS",
                        help="lab-frame width eps of the diffuse interface (default 2 dr polar, 1.6 dx cartesian)")
    parser.add_argument("--domain", type=float, default=None, metavar="L",
                        help="domain radius (half side for cartesian); default: expected r_b(tau_end) "
                             "plus room for the interface")
    parser.add_argument("--method", choices=("LSODA", "BDF", "Radau", "explicit", "runge-kutta"), default=None,
                        help="time integrator (default LSODA polar, runge-kutta cartesian)")
    parser.add_argument("--dt", type=float, default=None, help="fixed step for --method explicit")
    parser.add_argument("--uniform-growth", action="store_true", help="k_g = 1 everywhere (SI III)")
    parser.add_argument("--rtol", type=float, default=1e-5, help="relative tolerance of the integrator")


def run(args):
    """Run one scene from parsed arguments and return the result Dataset."""
    from chemomech import ModelParameters

    from .solver import solve

    params = ModelParameters(friction=20.0 if args.friction is None else args.friction,
                             uniform_growth=bool(args.uniform_growth))
    method = args.method or ("LSODA" if args.grid == "polar" else "runge-kutta")
    return solve(params, tau_end=3.0 if args.tau_end is None else args.tau_end,
                 save_every=0.1 if args.save_every is None else args.save_every,
                 grid=args.grid, cells=args.cells, interface_width=args.interface_width,
                 domain=args.domain, method=method, dt=args.dt, rtol=args.rtol,
                 progress=not args.no_progress)
