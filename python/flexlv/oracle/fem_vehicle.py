"""Independent finite-element model of a general vehicle (oracle for :class:`flexlv.Vehicle`).

Hermite cubic Bernoulli beam elements in SI units, sharing no code with the Rust core beyond the
energy itself:

- each segment is meshed with elements no longer than ``L / n_elements`` and cut at every point
  mass; nodes carry deflection w and slope θ;
- a joint doubles its node: the aft node of one segment and the fore node of the next are coupled
  by ½·kr·Δθ² + ½·ks·Δw² (a rigid sense shares the DOF); dashpots enter the damping matrix alike;
- a point mass adds M to w and J to θ of its node (at a joint: the nose-side node);
- consistent mass; geometric stiffness of the compression n(x)·P0 with n(x) the mass ahead of x
  over the total mass (3-point Gauss, exact for the linear n(x) inside an element); the follower
  thrust at the tail adds F[w_tail, θ_tail] = 1, so K(P0) = K0 − P0·G + P0·F;
- natural frequencies from ``scipy.linalg.eigh(K0, M)`` (the two rigid-body modes at ω = 0
  dropped); the **Sturm count** of frequencies below ω is the number of negative eigenvalues of
  K0 − ω²·M (Sylvester's law of inertia, from ``scipy.linalg.ldl``) minus the two rigid-body modes;
- the critical thrust from the elastic FE modes as the basis (a modal reduction of the FE model,
  not of the exact modes): undamped, the first P0 where a monitored μ = ω² pair turns complex
  (flutter) or a μ crosses zero (divergence); damped (modal damping ratios on the reduced modes,
  joint dashpots from the assembled damping matrix), the first P0 where a monitored eigenvalue of
  the first-order system has Re s > 0; both by a scan and bisection.

FE frequencies converge to the exact ones from above (error ∝ h⁴ in ω²).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

__all__ = ["FiniteElementVehicle", "ReducedFiniteElementVehicle"]

_GAUSS_S = 0.5 + 0.5 * np.array([-math.sqrt(0.6), 0.0, math.sqrt(0.6)])
_GAUSS_W = np.array([5.0, 8.0, 5.0]) / 18.0


def _hermite(s: float, h: float):
    """Shape functions N(s) and dN/dx at s ∈ [0, 1] for DOFs (w0, θ0, w1, θ1)."""
    n = np.array(
        [1 - 3 * s**2 + 2 * s**3, h * (s - 2 * s**2 + s**3), 3 * s**2 - 2 * s**3, h * (-(s**2) + s**3)]
    )
    dn = np.array([(-6 * s + 6 * s**2) / h, 1 - 4 * s + 3 * s**2, (6 * s - 6 * s**2) / h, -2 * s + 3 * s**2])
    return n, dn


def _element(ei: float, m: float, h: float):
    k = (ei / h**3) * np.array(
        [
            [12, 6 * h, -12, 6 * h],
            [6 * h, 4 * h * h, -6 * h, 2 * h * h],
            [-12, -6 * h, 12, -6 * h],
            [6 * h, 2 * h * h, -6 * h, 4 * h * h],
        ]
    )
    mm = (m * h / 420) * np.array(
        [
            [156, 22 * h, 54, -13 * h],
            [22 * h, 4 * h * h, 13 * h, -3 * h * h],
            [54, 13 * h, 156, -22 * h],
            [-13 * h, -3 * h * h, -22 * h, 4 * h * h],
        ]
    )
    return k, mm


@dataclass(frozen=True)
class ReducedFiniteElementVehicle:
    """The FE model reduced on its own first ``n`` elastic modes Φ (mass-normalised), SI units:
    ``q'' + C q' + (K0 + P0 (F - G)) q = Φᵀ f(t)``.

    Attributes
    ----------
    omega : ndarray
        The FE natural frequencies, rad/s (``K0 = diag(omega^2)``).
    k0, thrust, c : ndarray
        ``Φᵀ K0 Φ``, ``Φᵀ (F - G) Φ`` per newton of thrust, and
        ``C = diag(2 ζ_i ω_i) + Φᵀ C_joint Φ`` (modal damping on the reduced modes and the joint
        dashpots).
    phi : ndarray
        The modes at every FE DOF, ``(n_dofs, n)``.
    """

    omega: np.ndarray
    k0: np.ndarray
    thrust: np.ndarray
    c: np.ndarray
    phi: np.ndarray

    def state_matrix(self, p0: float) -> np.ndarray:
        """``[[0, I], [-(K0 + P0 (F - G)), -C]]`` of the state ``(q, q')``, 1/s."""
        n = self.omega.size
        a = np.zeros((2 * n, 2 * n))
        a[:n, n:] = np.eye(n)
        a[n:, :n] = -(self.k0 + p0 * self.thrust)
        a[n:, n:] = -self.c
        return a

    def state_eigenvalues(self, p0: float) -> np.ndarray:
        """Eigenvalues of :meth:`state_matrix`, 1/s, sorted by imaginary then real part."""
        s = np.linalg.eigvals(self.state_matrix(p0))
        return s[np.lexsort((s.real, s.imag))]


@dataclass(frozen=True)
class FiniteElementVehicle:
    """The FE model of ``vehicle`` (a :class:`flexlv.Vehicle`) with about ``n_elements`` elements.

    ``nodes`` holds ``(x, dof_w, dof_theta)`` of every node, nose to tail (at a joint the
    nose-side node first)."""

    k0: np.ndarray
    m: np.ndarray
    g: np.ndarray
    f: np.ndarray
    c: np.ndarray
    nodes: tuple = ()

    @classmethod
    def of(cls, vehicle, n_elements: int = 200) -> FiniteElementVehicle:
        segs, joints, pms = vehicle.segments, vehicle.joints, vehicle.point_masses
        L = sum(s.length for s in segs)
        hmax = L / n_elements
        total = sum(s.length * s.mass_per_length for s in segs) + sum(p.mass for p in pms)
        bounds = np.concatenate([[0.0], np.cumsum([s.length for s in segs])])
        # nodes: (x, dof_w, dof_t); elements: (dof4, ei, m, x0, h)
        dofs = 0

        def new() -> int:
            nonlocal dofs
            dofs += 1
            return dofs - 1

        node = (0.0, new(), new())
        nodes = [node]
        elements = []
        springs = []  # (dof_a, dof_b, k, c)
        for i, s in enumerate(segs):
            a, b = bounds[i], bounds[i + 1]
            cuts = sorted({a, b} | {p.x for p in pms if a < p.x < b})
            for x0, x1 in zip(cuts[:-1], cuts[1:]):
                ne = max(1, math.ceil((x1 - x0) / hmax - 1e-9))
                for e in range(ne):
                    xa = x0 + (x1 - x0) * e / ne
                    xb = x0 + (x1 - x0) * (e + 1) / ne
                    nxt = (xb, new(), new())
                    elements.append(
                        ((node[1], node[2], nxt[1], nxt[2]), s.ei, s.mass_per_length, xa, xb - xa)
                    )
                    nodes.append(nxt)
                    node = nxt
            if i < len(joints):
                j = joints[i]
                w = node[1] if math.isinf(j.ks) else new()
                t = node[2] if math.isinf(j.kr) else new()
                if not math.isinf(j.ks):
                    springs.append((node[1], w, j.ks, j.cs))
                if not math.isinf(j.kr):
                    springs.append((node[2], t, j.kr, j.cr))
                node = (b, w, t)
                nodes.append(node)
        n = dofs
        k0, mm, g, f, c = (np.zeros((n, n)) for _ in range(5))
        for d, ei, m, x0, h in elements:
            ke, me = _element(ei, m, h)
            ix = np.ix_(d, d)
            k0[ix] += ke
            mm[ix] += me
            # compression per newton: (mass ahead of x)/total, linear inside the element
            ahead0 = sum(
                s.mass_per_length * max(0.0, min(x0, bb) - aa)
                for s, aa, bb in zip(segs, bounds[:-1], bounds[1:])
            )
            ahead0 += sum(p.mass for p in pms if p.x <= x0 + 1e-12 * L)
            ge = np.zeros((4, 4))
            for sg, wg in zip(_GAUSS_S, _GAUSS_W):
                _, dn = _hermite(sg, h)
                ge += wg * h * (ahead0 + m * sg * h) / total * np.outer(dn, dn)
            g[ix] += ge
        for a, b, k, cc in springs:
            for M, v in ((k0, k), (c, cc)):
                M[a, a] += v
                M[b, b] += v
                M[a, b] -= v
                M[b, a] -= v
        for p in pms:
            # the node at p.x (the nose-side one at a joint: the first match)
            nd = min(nodes, key=lambda q: abs(q[0] - p.x))
            mm[nd[1], nd[1]] += p.mass
            mm[nd[2], nd[2]] += p.inertia
        tail = nodes[-1]
        f[tail[1], tail[2]] = 1.0
        return cls(k0=k0, m=mm, g=g, f=f, c=c, nodes=tuple(nodes))

    def deflection_dof(self, x: float) -> int:
        """The deflection DOF of the node at ``x`` (m; the nose-side node at a joint)."""
        for xn, w, _ in self.nodes:
            if abs(xn - x) <= 1e-9 * max(1.0, abs(x)):
                return w
        raise ValueError(f"x = {x} m is not a node of the FE mesh")

    def natural_frequencies(self, n: int = 8) -> np.ndarray:
        """The first ``n`` elastic natural frequencies, rad/s."""
        w2 = sla.eigh(self.k0, self.m, eigvals_only=True)
        return np.sqrt(np.abs(w2[2 : 2 + n]))

    def sturm_count(self, omega: float) -> int:
        """Elastic natural frequencies below ``omega`` (rad/s): negative eigenvalues of
        K0 − ω²M (LDLᵀ inertia) minus the two rigid-body modes."""
        _, d, _ = sla.ldl(self.k0 - omega**2 * self.m)
        ev = np.linalg.eigvalsh(d)
        return int(np.sum(ev < 0)) - 2

    def reduced(self, n_modes: int, damping=None) -> ReducedFiniteElementVehicle:
        """The FE model reduced on its own first ``n_modes`` elastic modes, with modal damping
        ratios ``damping`` (one, or one per mode) on them and the joint dashpots."""
        w2, v = sla.eigh(self.k0, self.m)
        phi = v[:, 2 : 2 + n_modes]
        omega = np.sqrt(np.abs(w2[2 : 2 + n_modes]))
        zeta = (
            np.zeros(n_modes) if damping is None else np.broadcast_to(np.asarray(damping, float), (n_modes,))
        )
        c = np.diag(2.0 * zeta * omega) + phi.T @ self.c @ phi
        return ReducedFiniteElementVehicle(
            omega=omega,
            k0=phi.T @ self.k0 @ phi,
            thrust=phi.T @ (self.f - self.g) @ phi,
            c=0.5 * (c + c.T),
            phi=phi,
        )

    def critical_thrust(
        self,
        n_modes: int = 12,
        n_monitor: int = 4,
        p0_max: float = 1e12,
        rel_tol: float = 1e-8,
        damping=None,
    ):
        """(thrust [N], kind) of the FE model reduced on its own first ``n_modes`` elastic modes:
        scan in P0 by ~1 % of the first mode's scale, then bisection.

        Undamped (``damping=None`` and no joint dashpot): the first P0 where a monitored
        μ = ω² pair turns complex (flutter) or a μ crosses zero (divergence). Damped (modal
        ``damping`` ratios ζ, one or one per mode, and/or joint dashpots), as the core defines it:
        the eigenvalues s of the first-order system ``[[0, I], [-K(P0), -C]]`` with
        ``C = diag(2 ζ_i ω_i) + Φᵀ C_joint Φ``; the monitored ones are those with Im s ≥ 0, the
        ``n_monitor`` smallest |s|; unstable when one has Re s > 0 (divergence if it is real,
        flutter otherwise).
        """
        r = self.reduced(n_modes, damping)
        omega, k0, gf = r.omega, r.k0, r.thrust
        damped = damping is not None or bool(np.any(self.c != 0.0))
        w1 = omega[0]
        scale = self.natural_frequencies(n_monitor + 1)[-1] ** 2

        def undamped(p):
            mu = np.linalg.eigvals(k0 + p * gf)
            mu = mu[np.lexsort((mu.imag, mu.real))][:n_monitor]
            if np.any(np.abs(mu.imag) > 1e-9 * scale):
                return "flutter"
            if np.any(mu.real < 0):
                return "divergence"
            return None

        def damped_status(p):
            s = np.linalg.eigvals(r.state_matrix(p))
            s = s[s.imag >= 0.0]
            s = s[np.argsort(np.abs(s))][:n_monitor]
            worst = s[np.argmax(s.real)]
            if worst.real <= 1e-10 * omega[n_monitor - 1]:
                return None
            return "divergence" if abs(worst.imag) <= 1e-9 * w1 else "flutter"

        status = damped_status if damped else undamped
        if status(0.0) is not None:
            raise ValueError("the reduced FE model is unstable at P0 = 0")
        step = w1**2 / max(np.max(np.abs(gf)), 1e-300) * 0.01
        p = 0.0
        while p < p0_max:
            q = p + step
            s = status(q)
            if s is not None:
                lo, hi = p, q
                while hi - lo > rel_tol * hi:
                    mid = 0.5 * (lo + hi)
                    if status(mid) is None:
                        lo = mid
                    else:
                        hi = mid
                return 0.5 * (lo + hi), status(hi)
            p = q
            step *= 1.02
        return math.inf, "none"
