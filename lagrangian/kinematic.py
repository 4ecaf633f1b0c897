r"""Kinematic (friction-free) flat model, docs/model.md section 4: J_e = 1, gamma = 1, no force balance.

State per node i (interleaved): ``y[2i] = lambda_g,i``, ``y[2i+1] = c_i`` (c_{N-1} = 1 held).
The position follows from the area law, integrated exactly for the P1
interpolant of lambda_g^2 (the same hat weights as the lumped mass):

.. math::

    \frac{r_i^2}{2} = \int_0^{R_i} \lambda_g^2 R\,dR,\qquad
    v_i = \frac{1}{r_i}\int_0^{R_i} k_a(c)\,\lambda_g^2 R\,dR,\quad k_a = 2 k_g,

so v is the exact time derivative of r at the nodes (d lambda_g^2/dtau = k_a lambda_g^2).
In current coordinates this is d r_b/dtau = (1/r_b) int_0^{r_b} k_a r dr (docs/model.md section 5).
Nutrient, with J = lambda_g^2 (J_e = 1):

.. math::

    \partial_\tau c|_{R_0} - \frac{c' v}{F_{rr}} = \frac{1}{J R_0}\Big(\frac{D r c'}{F_{rr}}\Big)' - Q_0\phi(c),

which is dc/dtau = D lap c - Q_0 phi(c) on r < r_b(tau), c(r_b) = 1 (model A of docs/model.md section 5).
"""

from __future__ import annotations

import numpy as np

from .model import BandBuilder, add_nutrient_jacobian, nutrient_rate

__all__ = ["KinematicModel"]


class KinematicModel:
    """Right-hand side, banded Jacobian and fields of the kinematic model."""

    nvar = 2
    kl = ku = 2

    def __init__(self, mesh, params, growth_law):
        self.mesh, self.p, self.law = mesh, params, growth_law
        self.N = mesh.n
        self.n = 2 * self.N
        self.D = params.diffusivity
        self.Q0 = params.uptake_rate
        self._ab_shape = (2 * self.kl + self.ku + 1, self.n)
        self.held = np.array([self.n - 1])  # unknowns fixed by Dirichlet data

    def initial_state(self):
        return np.ones(self.n)

    def split(self, y):
        return y[0::2], y[1::2]

    def area_integral(self, q):
        """int_0^{R_i} q R dR for the P1 interpolant of nodal q (exact), at every node."""
        m = self.mesh
        out = np.zeros(self.N)
        out[1:] = np.cumsum(q[:-1] * m.w_left + q[1:] * m.w_right)
        return out

    def position_velocity(self, lam, c):
        L = lam**2
        r = np.sqrt(2.0 * self.area_integral(L))
        flux = self.area_integral(self.law.areal_rate(c) * L)
        v = np.zeros(self.N)
        v[1:] = flux[1:] / r[1:]
        return r, v

    def _terms(self, lam, c):
        m = self.mesh
        r, v = self.position_velocity(lam, c)
        Frr = np.diff(r) / m.h
        rm = 0.5 * (r[:-1] + r[1:])
        K = self.D * rm / (Frr * m.h)
        adv = 0.25 * rm * (v[:-1] + v[1:])
        cmass = lam**2 * m.weight
        upt = self.Q0 * cmass
        return r, v, K, adv, cmass, upt

    def rhs(self, y):
        lam, c = self.split(y)
        r, v, K, adv, cmass, upt = self._terms(lam, c)
        f = np.empty(self.n)
        f[0::2] = self.law.rate(c) * lam
        f[1::2] = nutrient_rate(c, K, adv, cmass, upt, self.p.half_rate)
        return f

    @staticmethod
    def _add(ab, rows, cols, vals):
        ab.add(rows, cols, vals)

    def jac(self, y):
        lam, c = self.split(y)
        r, v, K, adv, cmass, upt = self._terms(lam, c)
        ab = BandBuilder(self.n, self.kl, self.ku)
        idx = np.arange(self.N)
        self._add(ab, 2 * idx, 2 * idx, self.law.rate(c))
        self._add(ab, 2 * idx, 2 * idx + 1, self.law.rate_derivative(c) * lam)
        add_nutrient_jacobian(self._add, ab, c, K, adv, cmass, upt, self.p.half_rate, 2, 1)
        ab = ab.array()
        row = 2 * (self.N - 1) + 1
        cols = np.arange(max(0, row - self.ku), min(self.n, row + self.kl + 1))
        ab[self.kl + self.ku + row - cols, cols] = 0.0
        return ab

    def check(self, y):
        lam, _ = self.split(y)
        return "growth stretch not positive" if np.any(lam <= 0) else None

    def fields(self, y):
        lam, c = self.split(y)
        r, v = self.position_velocity(lam, c)
        z = np.zeros(self.N)
        return dict(r=r, v=v, c=c.copy(), growth_stretch=lam.copy(), vertical_stretch=np.ones(self.N),
                    sigma_rr=z, sigma_tt=z.copy(), anisotropy=z.copy())
