"""Independent finite-element model of a vehicle under a follower thrust (the oracle).

The same energy as the Ritz model of the structural core (docs/theory.md §1–3, paper Eq. 7–9 and
12), discretised with Hermite cubic Bernoulli beam elements instead of exact mode shapes, so that
it shares no code and no formula with the core beyond the energy itself. It takes any
:class:`flexlv.Vehicle` (:class:`FiniteElementVehicle`); the paper's jointed beam is its preset
(:class:`FiniteElementBeam`, the non-dimensional vehicle L = EI = m = 1).

- **Mesh.** Every segment is cut at the point masses inside it; each piece gets elements no
  longer than ``L / n_elements`` (at least one), so that there is a node at every joint and at
  every point mass. Nodes carry deflection w and slope θ. A joint doubles its node: the aft node of
  one segment and the fore node of the next, coupled by ½·kr·Δθ² + ½·ks·Δw² (a rigid sense shares
  the DOF); dashpots cr, cs enter the damping matrix alike. A point mass adds M̄ to w and J̄ to θ of
  its node (at a joint: the nose-side node).
- **Timoshenko segments** (``shear_stiffness``, ``rotary_inertia``): the interdependent
  interpolation element (exact static shapes, cubic w and quadratic ψ coupled through
  Φ = 12EI/(κGA h²)), its closed-form bending-and-shear stiffness, the consistent mass of ρA on w
  and ρI on ψ, and the geometric stiffness on the centreline slope w′; nodes carry (w, ψ), a joint's
  kr and a point mass's inertia act on ψ, the follower on ψ at the tail.
- **Matrices** (non-dimensional with the vehicle's references L, EI_ref, m_ref; SI on output):
  consistent mass; geometric stiffness of the compression n(x)·P0 with n(x) the mass ahead of x
  over the total mass (3-point Gauss, exact for the linear n(x) in an element, degree 5); the
  follower thrust at the tail does the virtual work δW = −P0·y′(L)·δy(L), a single entry
  F[w_tail, θ_tail] = 1, so that K(P0) = K0 − P0·G + P0·F as in the Ritz convention.
- **Chain coordinates.** The problem is solved in coordinates y where the stiffness is exactly
  block diagonal: the nose's (w, θ) (the rigid motion), each element's deformation relative to
  the rigid motion of its fore node (δw = w_b − w_a − h·θ_a, δθ = θ_b − θ_a, stiffness
  EI/h³·[[12, −6h], [−6h, 4h²]]), each joint spring's deformation (Δw, Δθ). In nodal DOFs a
  short element (a point mass 1 mm from a joint: EI/h³ ~ 1e9 EI/L³) costs digits like
  ε·EI/(h³·ω²) in every factorisation — the rigid motions cancel in its huge entries; in y its
  stiffness meets nothing in a subtraction and costs none, nor does a soft or stiff joint. The
  map q = T·y is a congruence: spectra and Sturm counts are unchanged.
- **Elastic problem.** The two rigid-body modes are exact null vectors of K0 (y = e₁, e₂); like
  the Ritz model, the elastic problem is the Galerkin projection onto their mass-orthogonal
  complement, in the shift-invert form of Cholesky K0 + M = C·Cᵀ: S = C⁻¹MC⁻ᵀ, E = C⁻¹(F − G)C⁻ᵀ,
  D = C⁻¹·Cd·C⁻ᵀ (the dashpots), all of norm O(1), the low modes the largest eigenvalues of S.
- **Critical thrust.** :meth:`FiniteElementVehicle.critical_force` on the whole model (undamped:
  a scan of a stability margin, Brent's method and bisection); :meth:`critical_thrust` on the FE
  model reduced on its own first elastic modes, undamped or damped (modal ratios and the joint
  dashpots: the first-order eigenproblem, as the core).

FE eigenvalues converge to the exact ones from above like h⁴ (λ⁴ = ω² error ∝ h⁴);
:meth:`FiniteElementBeam.natural_frequencies` can Richardson-extrapolate two meshes.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from flexlv import _core
from flexlv._core import ConvergenceError
from flexlv._validate import count, quote, real

__all__ = [
    "FiniteElementBeam",
    "FiniteElementCritical",
    "FiniteElementVehicle",
    "ReducedFiniteElementVehicle",
    "MAX_ELEMENTS",
    "MIN_ELEMENTS",
    "MAX_SWEEP_STEPS",
]

_BOUNDARIES = ("free-free", "clamped-free")
_AXIAL_LOADS = ("inertial", "uniform")
#: Fewest elements of a mesh (``n_elements``); every piece gets at least one anyway.
MIN_ELEMENTS = 2
#: Most elements of a mesh (the matrices are dense).
MAX_ELEMENTS = 1000
#: Most steps of the sweep of :meth:`FiniteElementVehicle.critical_force` (``p0_max / p0_step``).
MAX_SWEEP_STEPS = 4_000
#: Most bisection steps of the final bracket (far more than rel_tol >= 1e-12 needs).
_MAX_BISECTIONS = 200

# 3-point Gauss–Legendre on [0, 1]: exact for polynomials of degree ≤ 5.
_GAUSS_S = 0.5 + 0.5 * np.array([-math.sqrt(0.6), 0.0, math.sqrt(0.6)])
_GAUSS_W = np.array([5.0, 8.0, 5.0]) / 18.0


def _element_matrices(e: float, mu: float, h: float):
    """Stiffness and consistent mass of a Hermite cubic element, DOFs (w1, θ1, w2, θ2)."""
    k = (e / h**3) * np.array(
        [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, 4.0 * h * h, -6.0 * h, 2.0 * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, 2.0 * h * h, -6.0 * h, 4.0 * h * h],
        ]
    )
    m = (mu * h / 420.0) * np.array(
        [
            [156.0, 22.0 * h, 54.0, -13.0 * h],
            [22.0 * h, 4.0 * h * h, 13.0 * h, -3.0 * h * h],
            [54.0, 13.0 * h, 156.0, -22.0 * h],
            [-13.0 * h, -3.0 * h * h, -22.0 * h, 4.0 * h * h],
        ]
    )
    return k, m


_GAUSS4_T, _GAUSS4_W = np.polynomial.legendre.leggauss(4)


def _timoshenko_shapes(xi: np.ndarray, h: float, phi: float):
    """The interdependent-interpolation Timoshenko element (exact static shapes; Φ = 12EI/(κGA h²)):
    w = N·q (cubic) and ψ = P·q (quadratic) at local coordinates ξ ∈ [0, 1], DOFs (w1, ψ1, w2, ψ2);
    Φ = 0 gives the Hermite cubics and ψ = w′."""
    c = 1.0 / (1.0 + phi)
    x2, x3 = xi * xi, xi**3
    n = c * np.stack(
        [
            1.0 - 3.0 * x2 + 2.0 * x3 + phi * (1.0 - xi),
            h * (xi - 2.0 * x2 + x3 + 0.5 * phi * (xi - x2)),
            3.0 * x2 - 2.0 * x3 + phi * xi,
            h * (-x2 + x3 + 0.5 * phi * (x2 - xi)),
        ],
        axis=1,
    )
    dn = (c / h) * np.stack(
        [
            -6.0 * xi + 6.0 * x2 - phi,
            h * (1.0 - 4.0 * xi + 3.0 * x2 + 0.5 * phi * (1.0 - 2.0 * xi)),
            6.0 * xi - 6.0 * x2 + phi,
            h * (-2.0 * xi + 3.0 * x2 + 0.5 * phi * (2.0 * xi - 1.0)),
        ],
        axis=1,
    )
    p = c * np.stack(
        [
            6.0 / h * (x2 - xi),
            1.0 - 4.0 * xi + 3.0 * x2 + phi * (1.0 - xi),
            6.0 / h * (xi - x2),
            -2.0 * xi + 3.0 * x2 + phi * xi,
        ],
        axis=1,
    )
    return n, dn, p


def _timoshenko_slopes(xi: np.ndarray, h: float, phi: float) -> np.ndarray:
    """The centreline slopes w′ of the Timoshenko element's shapes (:func:`_timoshenko_shapes`)."""
    return _timoshenko_shapes(xi, h, phi)[1]


def _timoshenko_element(e: float, mu: float, h: float, gamma: float, rot: float):
    """Stiffness (closed form, bending and shear) and consistent mass (ρA on w, ρI on ψ, by
    4-point Gauss, exact for the degree-6 integrand) of the Timoshenko element."""
    phi = 12.0 * e * gamma / (h * h)
    k = (e / ((1.0 + phi) * h**3)) * np.array(
        [
            [12.0, 6.0 * h, -12.0, 6.0 * h],
            [6.0 * h, (4.0 + phi) * h * h, -6.0 * h, (2.0 - phi) * h * h],
            [-12.0, -6.0 * h, 12.0, -6.0 * h],
            [6.0 * h, (2.0 - phi) * h * h, -6.0 * h, (4.0 + phi) * h * h],
        ]
    )
    xi = 0.5 + 0.5 * _GAUSS4_T
    wq = 0.5 * h * _GAUSS4_W
    n, _, p = _timoshenko_shapes(xi, h, phi)
    m = (n.T * (wq * mu)) @ n + (p.T * (wq * rot)) @ p
    return k, m, phi


def _hermite_slopes(s: np.ndarray, h: float) -> np.ndarray:
    """dN/dx of the four Hermite cubics at local coordinates s ∈ [0, 1] (shape (len(s), 4))."""
    return np.stack(
        [
            (-6.0 * s + 6.0 * s * s) / h,
            1.0 - 4.0 * s + 3.0 * s * s,
            (6.0 * s - 6.0 * s * s) / h,
            -2.0 * s + 3.0 * s * s,
        ],
        axis=1,
    )


def _element_geometric(x0: float, h: float, profile, slopes=None) -> np.ndarray:
    """∫ p(x)·N′ᵀN′ dx over one element with p linear in x (exact by 3-point Gauss); N′ the
    centreline slopes w′ of the element's shapes (Hermite unless ``slopes`` is given)."""
    dn = (slopes or _hermite_slopes)(_GAUSS_S, h)
    p = profile(x0 + h * _GAUSS_S)
    return (dn.T * (h * _GAUSS_W * p)) @ dn


@dataclass(frozen=True)
class FiniteElementCritical:
    """Critical follower thrust of the finite-element model (non-dimensional).

    Attributes
    ----------
    p0 : float
        Critical thrust in units of EI_ref/L² (``inf`` for kind ``"none"``).
    kind : str
        ``"flutter"``, ``"divergence"`` or ``"none"`` (stable up to ``p0_max``).
    modes : tuple of int
        The 1-based modes that meet (flutter), ``(k, k)`` for divergence of mode k, ``(0, 0)``
        for none.
    frequency : float
        ω̄ = ω/ω1(0) at P0cr (0 for divergence and none).
    p0_max : float
        The searched range was 0 ≤ P0 ≤ ``p0_max``.
    """

    p0: float
    kind: str
    modes: tuple[int, int]
    frequency: float
    p0_max: float = _core.DEFAULT_P0_MAX

    def __repr__(self) -> str:
        return (
            f"FiniteElementCritical(p0={quote(self.p0)}, kind={self.kind!r}, "
            f"modes={self.modes}, frequency={quote(self.frequency)})"
        )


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
        The modes at every FE DOF, ``(n_dofs, n)`` (deflection DOFs in 1/sqrt(kg), slopes in
        1/(sqrt(kg) m)).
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


class FiniteElementVehicle:
    """Hermite-cubic finite-element model of a :class:`flexlv.Vehicle` (an independent oracle).

    Parameters
    ----------
    vehicle : flexlv.Vehicle
        Any vehicle (segments, joints with springs and dashpots, point masses).
    n_elements : int, optional
        About this many elements over the length (default 200): each piece between segment ends
        and point masses gets elements no longer than ``L / n_elements``, at least one. An
        integer (an integral float is accepted) with ``MIN_ELEMENTS <= n_elements <=
        MAX_ELEMENTS`` (2 and 1000).
    boundary : {"free-free", "clamped-free"}, optional
        ``"free-free"`` (the launch vehicle, default) or ``"clamped-free"`` (nose clamped).
    axial_load : {"inertial", "uniform"}, optional
        Compression per unit thrust: ``"inertial"`` = mass ahead of x over the total mass (the
        thrust accelerating the vehicle, default) or ``"uniform"`` = 1 (Beck's column).

    Notes
    -----
    ``mass``, ``k0``, ``g``, ``f``, ``c`` and :meth:`stiffness` are the assembled matrices on all
    nodal DOFs in SI (rigid-body modes included; clamped DOFs removed); ``nodes`` holds
    ``(x [m], dof_w, dof_theta)`` of every node, nose to tail (at a joint the nose-side node
    first). The spectra are those of the elastic problem (module documentation).
    """

    def __init__(
        self,
        vehicle,
        n_elements: int = 200,
        *,
        boundary: str = "free-free",
        axial_load: str = "inertial",
        _pieces_elements=None,
    ) -> None:
        from flexlv.dynamics.vehicle import Vehicle

        if not isinstance(vehicle, Vehicle):
            raise TypeError(f"vehicle must be a flexlv.Vehicle, got {type(vehicle).__name__}")
        self.vehicle = vehicle
        self.n_elements = count("n_elements", n_elements, MIN_ELEMENTS, MAX_ELEMENTS)
        if not isinstance(boundary, str) or boundary not in _BOUNDARIES:
            raise ValueError(f"boundary must be one of {_BOUNDARIES}, got {boundary!r}")
        if not isinstance(axial_load, str) or axial_load not in _AXIAL_LOADS:
            raise ValueError(f"axial_load must be one of {_AXIAL_LOADS}, got {axial_load!r}")
        self.boundary = boundary
        self.axial_load = axial_load
        self._assemble(_pieces_elements)
        self._elastic: tuple | None = None
        self._omega2: np.ndarray | None = None

    @classmethod
    def of(cls, vehicle, n_elements: int = 200, **kwargs) -> FiniteElementVehicle:
        """The FE model of ``vehicle`` (as the constructor)."""
        return cls(vehicle, n_elements, **kwargs)

    # ------------------------------------------------------------------ assembly
    def _assemble(self, pieces_elements) -> None:
        v = self.vehicle
        L, ei_ref, m_ref = v.length, v.ei_ref, v.mass_per_length
        segs, joints, pms = v.segments, v.joints, v.point_masses
        self._scales = (L, ei_ref, m_ref, v.time_scale)
        hmax = 1.0 / self.n_elements
        bounds = np.concatenate([[0.0], np.cumsum([s.length for s in segs])]) / L
        bounds[-1] = 1.0
        xm = [p.x / L for p in pms]
        total = sum(s.length * s.mass_per_length for s in segs) / (m_ref * L) + sum(p.mass for p in pms) / (
            m_ref * L
        )
        # the mesh: (x0, h, e, mu) per element, and the chain links in order
        elements: list[tuple[float, float, float, float, float, float]] = []
        links: list[tuple] = []  # ("element", index) or ("joint", kr, ks, cr, cs)
        piece = 0
        tau = v.time_scale
        for i, s in enumerate(segs):
            a, b = bounds[i], bounds[i + 1]
            cuts = sorted({a, b} | {x for x in xm if a + 1e-12 < x < b - 1e-12})
            e, mu = s.ei / ei_ref, s.mass_per_length / m_ref
            # Timoshenko: shear compliance γ = EI_ref/(κGA L²), rotary inertia ρI/(m_ref L²)
            kga = getattr(s, "shear_stiffness", None)
            gam = 0.0 if kga is None else ei_ref / (kga * L * L)
            rot = getattr(s, "rotary_inertia", 0.0) / (m_ref * L * L)
            for x0, x1 in zip(cuts[:-1], cuts[1:]):
                if pieces_elements is not None:
                    ne = int(pieces_elements[piece])
                else:
                    ne = max(1, math.ceil((x1 - x0) / hmax - 1e-9))
                piece += 1
                for k in range(ne):
                    xa = x0 + (x1 - x0) * k / ne
                    xb = x0 + (x1 - x0) * (k + 1) / ne
                    links.append(("element", len(elements)))
                    elements.append((xa, xb - xa, e, mu, gam, rot))
            if i < len(joints):
                j = joints[i]
                links.append(
                    (
                        "joint",
                        j.kr * L / ei_ref,
                        j.ks * L**3 / ei_ref,
                        j.cr * L / (ei_ref * tau),
                        j.cs * L**3 / (ei_ref * tau),
                    )
                )
        # nodal DOFs (a rigid sense shares its DOF) and the chain coordinates y, walking the chain
        nodes = [(0.0, 0, 1)]
        n_q = 2
        n_y = 2
        rows_t: dict[int, dict[int, float]] = {0: {0: 1.0}, 1: {1: 1.0}}
        k_y_diag: list[tuple[int, np.ndarray | float]] = []  # (first y index, block)
        springs: list[tuple[int, int, float, float]] = []  # nodal (a, b, k, c)
        joint_y: list[tuple[int, float]] = []  # (y index, dashpot) of each spring deformation
        elem_dofs = []
        cur_w, cur_t = 0, 1
        x_cur = 0.0
        for link in links:
            if link[0] == "element":
                x0, h, e, mu, gam, rot = elements[link[1]]
                w_b, t_b = n_q, n_q + 1
                n_q += 2
                dw, dt = n_y, n_y + 1
                n_y += 2
                tw, tt = rows_t[cur_w], rows_t[cur_t]
                row_w = dict(tw)
                for yk, c in tt.items():
                    row_w[yk] = row_w.get(yk, 0.0) + h * c
                row_w[dw] = row_w.get(dw, 0.0) + 1.0
                row_t = dict(tt)
                row_t[dt] = row_t.get(dt, 0.0) + 1.0
                rows_t[w_b], rows_t[t_b] = row_w, row_t
                if gam == 0.0 and rot == 0.0:
                    k_y_diag.append((dw, (e / h**3) * np.array([[12.0, -6.0 * h], [-6.0 * h, 4.0 * h * h]])))
                else:
                    # the rigid motion is strain-free for a Timoshenko element too: its relative
                    # stiffness is the aft block of the element's
                    phi = 12.0 * e * gam / (h * h)
                    k_y_diag.append(
                        (
                            dw,
                            (e / ((1.0 + phi) * h**3))
                            * np.array([[12.0, -6.0 * h], [-6.0 * h, (4.0 + phi) * h * h]]),
                        )
                    )
                elem_dofs.append((cur_w, cur_t, w_b, t_b))
                cur_w, cur_t = w_b, t_b
                x_cur = x0 + h
                nodes.append((x_cur, w_b, t_b))
            else:
                _, kr, ks, cr, cs = link
                new_w, new_t = cur_w, cur_t
                for sense, k, c in (("w", ks, cs), ("t", kr, cr)):
                    if math.isinf(k):
                        continue
                    fore = cur_w if sense == "w" else cur_t
                    q = n_q
                    n_q += 1
                    yi = n_y
                    n_y += 1
                    row = dict(rows_t[fore])
                    row[yi] = row.get(yi, 0.0) - 1.0  # aft = fore − Δ
                    rows_t[q] = row
                    k_y_diag.append((yi, float(k)))
                    springs.append((fore, q, float(k), float(c)))
                    joint_y.append((yi, float(c)))
                    if sense == "w":
                        new_w = q
                    else:
                        new_t = q
                cur_w, cur_t = new_w, new_t
                nodes.append((x_cur, cur_w, cur_t))
        t = np.zeros((n_q, n_y))
        for qi, row in rows_t.items():
            for yi, c in row.items():
                t[qi, yi] = c
        # nodal matrices (non-dimensional)
        mm, kk, gg, ff, cc = (np.zeros((n_q, n_q)) for _ in range(5))
        uniform = self.axial_load == "uniform"
        pm_x = [(p.x / L, p.mass / (m_ref * L)) for p in pms]
        for p in pms:
            xp = p.x / L
            nd = min(nodes, key=lambda q: abs(q[0] - xp))  # the first (nose-side) node there
            mm[nd[1], nd[1]] += p.mass / (m_ref * L)
            mm[nd[2], nd[2]] += p.inertia / (m_ref * L**3)
        distributed = 0.0  # distributed mass ahead of the current element's fore end
        for (x0, h, e, mu, gam, rot), dofs in zip(elements, elem_dofs):
            slopes: Callable[[np.ndarray, float], np.ndarray]
            if gam == 0.0 and rot == 0.0:
                ke, me = _element_matrices(e, mu, h)
                slopes = _hermite_slopes
            else:
                ke, me, phi = _timoshenko_element(e, mu, h, gam, rot)
                slopes = functools.partial(_timoshenko_slopes, phi=phi)
            ix = np.ix_(dofs, dofs)
            kk[ix] += ke
            mm[ix] += me
            # compression per unit thrust: the mass ahead of x over the total (linear in the
            # element; a point mass at the element's fore end, a joint's included, is ahead)
            a0 = distributed + sum(mp for xp, mp in pm_x if xp <= x0 + 1e-12)
            if uniform:
                gg[ix] += _element_geometric(x0, h, np.ones_like, slopes)
            else:
                gg[ix] += _element_geometric(
                    x0, h, lambda x, a0=a0, x0=x0, mu=mu: (a0 + mu * (x - x0)) / total, slopes
                )
            distributed += mu * h
        for qa, qb, k_spring, c_spring in springs:
            for mat, val in ((kk, k_spring), (cc, c_spring)):
                mat[qa, qa] += val
                mat[qb, qb] += val
                mat[qa, qb] -= val
                mat[qb, qa] -= val
        tail = nodes[-1]
        ff[tail[1], tail[2]] = 1.0
        # y forms: stiffness block diagonal, assembled directly
        k_y = np.zeros((n_y, n_y))
        for i0, blk in k_y_diag:
            if isinstance(blk, float):
                k_y[i0, i0] = blk
            else:
                k_y[i0 : i0 + 2, i0 : i0 + 2] = blk
        c_y = np.zeros((n_y, n_y))
        for yi, c in joint_y:
            c_y[yi, yi] = c
        m_y, g_y, f_y = (t.T @ a @ t for a in (mm, gg, ff))
        rigid_y = np.zeros((n_y, 2))
        rigid_y[0, 0] = rigid_y[1, 1] = 1.0
        # order y as (element and joint deformations, rigid motion): the factorisation meets
        # the rigid motion last
        order = np.r_[np.arange(2, n_y), 0, 1]
        keep_q = np.arange(n_q)
        if self.boundary == "clamped-free":
            order = order[:-2]
            rigid_y = np.zeros((n_y, 0))
            keep_q = np.arange(2, n_q)
        sel = np.ix_(order, order)
        self._solve_form = (
            0.5 * (m_y + m_y.T)[sel],
            k_y[sel],
            0.5 * (g_y + g_y.T)[sel],
            f_y[sel],
            c_y[sel],
            rigid_y[order],
        )
        self._t = t[np.ix_(keep_q, order)]
        q_sel = np.ix_(keep_q, keep_q)
        self._nodal = (mm[q_sel], kk[q_sel], gg[q_sel], ff[q_sel], cc[q_sel])
        rigid = np.zeros((n_q, 2))
        for x, w, th in nodes:
            rigid[w, 0] = 1.0
            rigid[w, 1] = x
            rigid[th, 1] = 1.0
        self._rigid = rigid[keep_q] if self.boundary == "free-free" else np.zeros((keep_q.size, 0))
        shift = 2 if self.boundary == "clamped-free" else 0
        self.nodes = tuple((x * L, w - shift, th - shift) for x, w, th in nodes if w >= shift)

    def _elastic_problem(self):
        """Shift-invert form of the elastic problem (built once): S_e, E_e, D_e and the map back.

        With K0 + M = C·Cᵀ and u = Cᵀ·v, the problem K(P0)·v = μ·M·v reads
        (I + P0·E)·u = (μ + 1)·S·u with S = C⁻¹·M·C⁻ᵀ, E = C⁻¹·(F − G)·C⁻ᵀ. The rigid-body modes
        are exact eigenvectors Cᵀ·R of S (ν = 1); the elastic problem is the Galerkin projection
        onto the orthogonal complement P of Cᵀ·R: S_e = PᵀSP, E_e = PᵀEP, D_e = PᵀDP.
        """
        if self._elastic is None:
            m_t, k_t, g_t, f_t, c_t, rigid_t = self._solve_form
            chol = sla.cholesky(k_t + m_t, lower=True)

            def congruence(a):
                t = sla.solve_triangular(chol, a, lower=True)
                return sla.solve_triangular(chol, t.T, lower=True).T

            s_mat = congruence(m_t)
            e_mat = congruence(f_t - g_t)
            d_mat = congruence(c_t)
            p = np.eye(k_t.shape[0])
            if rigid_t.shape[1]:
                q, _ = np.linalg.qr(chol.T @ rigid_t, mode="complete")
                p = q[:, rigid_t.shape[1] :]
                s_mat, e_mat, d_mat = (p.T @ a @ p for a in (s_mat, e_mat, d_mat))
            self._elastic = (0.5 * (s_mat + s_mat.T), e_mat, 0.5 * (d_mat + d_mat.T), chol, p)
        return self._elastic

    # ------------------------------------------------------------------ matrices (SI)
    def _si(self, a: np.ndarray, energy: float) -> np.ndarray:
        """A nodal matrix in SI: deflection DOFs scaled by 1/L, times the energy unit."""
        L = self._scales[0]
        d = np.ones(a.shape[0])
        for _, w, _ in self.nodes:
            d[w] = 1.0 / L
        return (d[:, None] * a * d[None, :]) * energy

    @property
    def n_dof(self) -> int:
        """Number of nodal degrees of freedom."""
        return self._nodal[0].shape[0]

    @property
    def n_elastic(self) -> int:
        """Number of elastic eigenvalues of the model (DOFs minus rigid-body modes)."""
        return self.n_dof - self._rigid.shape[1]

    @property
    def m(self) -> np.ndarray:
        """Consistent mass matrix with the point masses, SI (kg, kg m, kg m^2)."""
        L, _, m_ref, _ = self._scales
        return self._si(self._nodal[0], m_ref * L**3)

    @property
    def k0(self) -> np.ndarray:
        """Elastic stiffness with the joint springs, SI."""
        L, ei_ref, _, _ = self._scales
        return self._si(self._nodal[1], ei_ref / L)

    @property
    def g(self) -> np.ndarray:
        """Geometric stiffness per newton of thrust, SI (symmetric)."""
        return self._si(self._nodal[2], self._scales[0])

    @property
    def f(self) -> np.ndarray:
        """Follower-thrust matrix per newton: 1 at (row w_tail, column θ_tail)."""
        return self._si(self._nodal[3], self._scales[0])

    @property
    def c(self) -> np.ndarray:
        """Damping matrix of the joint dashpots, SI."""
        L, ei_ref, _, tau = self._scales
        return self._si(self._nodal[4], ei_ref * tau / L)

    @property
    def rigid_body_modes(self) -> np.ndarray:
        """Rigid-body modes (n_dof × 2: translation, rotation about the nose; n_dof × 0 when
        clamped), in the non-dimensional DOFs (w/L, θ)."""
        return self._rigid.copy()

    def deflection_dof(self, x: float) -> int:
        """The deflection DOF of the node at ``x`` (m; the nose-side node at a joint)."""
        x = real("x", x)
        for xn, w, _ in self.nodes:
            if abs(xn - x) <= 1e-9 * max(1.0, abs(x)):
                return w
        raise ValueError(f"x = {quote(x)} m is not a node of the FE mesh")

    # ------------------------------------------------------------------ spectra
    def _eigenvalues_sym(self, n: int) -> np.ndarray:
        """Lowest n elastic ω̄² at P0 = 0 (cached): ν = 1/(ω̄² + 1), the largest eigenvalues of S_e."""
        if self._omega2 is None or self._omega2.size < n:
            s_mat = self._elastic_problem()[0]
            m = s_mat.shape[0]
            nu = sla.eigh(s_mat, eigvals_only=True, subset_by_index=[m - n, m - 1])
            self._omega2 = 1.0 / nu[::-1] - 1.0
        omega2: np.ndarray = self._omega2
        return omega2[:n]

    def natural_frequencies(self, n: int = 8) -> np.ndarray:
        """The first ``n`` elastic natural frequencies, rad/s (``1 <= n <= n_elastic``)."""
        n = count("n", n, 1, self.n_elastic)
        return np.sqrt(self._eigenvalues_sym(n)) / self._scales[3]

    def _count_below(self, w2: float) -> int:
        """Elastic eigenvalues with ω̄² < w2: LDLᵀ inertia of K0 − w2·M (Sylvester)."""
        m_t, k_t = self._solve_form[0], self._solve_form[1]  # a congruence: same inertia
        _, d, _ = sla.ldl(k_t - w2 * m_t, lower=True)
        negatives = 0
        i, n = 0, d.shape[0]
        while i < n:
            if i + 1 < n and d[i + 1, i] != 0.0:
                negatives += int(np.sum(np.linalg.eigvalsh(d[i : i + 2, i : i + 2]) < 0.0))
                i += 2
            else:
                negatives += int(d[i, i] < 0.0)
                i += 1
        return negatives - self._rigid.shape[1]

    def sturm_count(self, omega: float) -> int:
        """Elastic natural frequencies below ``omega`` (rad/s, > 0): the inertia of
        K0 − ω²M from ``scipy.linalg.ldl`` (Sylvester's law) minus the rigid-body modes."""
        w = real("omega", omega, 0.0, open_lo=True) * self._scales[3]
        return self._count_below(w * w)

    def _mu(self, p0: float, n: int, shift: float) -> np.ndarray:
        """The n eigenvalues μ of M⁻¹K(P0) nearest to ``shift`` (< 0), sorted by real part."""
        s_mat, e_mat = self._elastic_problem()[:2]
        a = np.eye(s_mat.shape[0]) + p0 * e_mat - (shift + 1.0) * s_mat
        nu = np.linalg.eigvals(np.linalg.solve(a, s_mat))
        nu = nu[np.argsort(-np.abs(nu), kind="stable")[:n]]
        mu = shift + 1.0 / nu
        return mu[np.lexsort((mu.imag, mu.real))]

    def frequencies(self, p0: float, n: int | None = None) -> np.ndarray:
        """Complex non-dimensional frequencies ω̄ = ω/ω1(0) at thrust ``p0`` (units of
        EI_ref/L²), sorted by real part: a divergent mode has a purely imaginary ω̄, a flutter
        pair ω̄ = a ± ib."""
        lim = _core.P0_LIMIT
        p0 = real("p0", p0, -lim, lim)
        n = self.n_elastic if n is None else count("n", n, 1, self.n_elastic)
        mu1 = float(self._eigenvalues_sym(1)[0])
        om = np.sqrt(self._mu(p0, n, -mu1).astype(complex)) / math.sqrt(mu1)
        om = om[np.lexsort((om.imag, om.real))]
        return om[:n]

    def stiffness(self, p0: float) -> np.ndarray:
        """K(P0) = K0 − P0·G + P0·F on the nodal DOFs, SI, with ``p0`` in N."""
        L, ei_ref, _, _ = self._scales
        lim = _core.P0_LIMIT * ei_ref / L**2
        p0 = real("p0", p0, -lim, lim)
        return self.k0 - p0 * self.g + p0 * self.f

    # ------------------------------------------------------------------ stability
    def _margin(self, p0: float, n_monitor: int, mu1: float) -> float:
        """> 0 when the lowest n_monitor modes are stable (the smallest gap / μ1), ≤ 0 otherwise."""
        mu = self._mu(p0, n_monitor + 1, -mu1)
        low = mu[:n_monitor]
        if np.any(low.imag != 0.0):
            return -float(np.max(np.abs(low.imag))) / mu1
        re = mu.real
        if re[0] <= 0.0:
            return float(re[0]) / mu1
        if np.any(mu.imag != 0.0):  # mode n_monitor + 1 complex with a higher one: ignore it
            re = re[:n_monitor]
        return float(min(re[0], np.min(np.diff(re)) if re.size > 1 else re[0])) / mu1

    def critical_force(
        self,
        n_monitor: int = _core.DEFAULT_N_MONITOR,
        *,
        p0_max: float = _core.DEFAULT_P0_MAX,
        p0_step: float | None = None,
        rel_tol: float = 1e-7,
    ) -> FiniteElementCritical:
        """Smallest P0 (units of EI_ref/L²) at which one of the lowest ``n_monitor`` modes of the
        whole (undamped) FE model loses stability.

        A sweep in steps of ``p0_step`` evaluates a stability margin (the smallest gap between
        consecutive monitored μ = ω², or μ1, scaled by μ1(0); negative once a pair is complex or
        μ1 < 0). Where the margin has a positive local minimum between sweep points it is
        minimised (a narrow flutter window may hide there); the first sign change is refined by
        Brent's method and the bracket confirmed (bisection as a fallback) to ``rel_tol``.

        Parameters
        ----------
        n_monitor : int
            Monitored modes, in [1, min(MAX_MODES, n_elastic − 1)].
        p0_max : float
            Largest thrust searched, in (0, P0_LIMIT] (the core's bound, 1e7).
        p0_step : float, optional
            Sweep step, in [p0_max / MAX_SWEEP_STEPS, p0_max]; default 5, within that range.
        rel_tol : float
            Relative bisection tolerance, in [1e-12, 1e-3].

        Returns
        -------
        FiniteElementCritical
            Kind ``"none"`` (``p0 = inf``) if the monitored modes stay stable up to ``p0_max``.

        Raises
        ------
        flexlv.ConvergenceError
            Only for a numerical failure (an eigen-solve or the root finding).
        """
        from scipy.optimize import brentq, minimize_scalar

        n_monitor = count("n_monitor", n_monitor, 1, min(_core.MAX_MODES, self.n_elastic - 1))
        p0_max = real("p0_max", p0_max, 0.0, _core.P0_LIMIT, open_lo=True)
        if p0_step is None:
            p0_step = min(max(5.0, p0_max / MAX_SWEEP_STEPS), p0_max)
        p0_step = real("p0_step", p0_step, p0_max / MAX_SWEEP_STEPS, p0_max)
        rel_tol = real("rel_tol", rel_tol, 1e-12, 1e-3)
        mu1 = float(self._eigenvalues_sym(1)[0])

        def margin(p):
            try:
                return self._margin(p, n_monitor, mu1)
            except np.linalg.LinAlgError as exc:
                raise ConvergenceError(f"finite-element eigen-solve at P0 = {quote(p)}: {exc}") from None

        ps = [0.0]
        gs = [margin(0.0)]
        bracket: tuple[float, float] | None = None
        while bracket is None:
            p = min(ps[-1] + p0_step, p0_max)
            g = margin(p)
            ps.append(p)
            gs.append(g)
            if g <= 0.0:
                bracket = (ps[-2], p)
            elif len(gs) >= 3 and gs[-2] < gs[-3] and gs[-2] < g:
                res = minimize_scalar(
                    margin, bounds=(ps[-3], p), method="bounded", options={"xatol": 1e-9 * p}
                )
                if res.fun <= 0.0:
                    bracket = (ps[-3], float(res.x))
            if bracket is None and p >= p0_max:
                return FiniteElementCritical(math.inf, "none", (0, 0), 0.0, p0_max)
        lo, hi = bracket
        try:
            root = brentq(margin, lo, hi, xtol=0.25 * rel_tol * hi, rtol=4 * np.finfo(float).eps, maxiter=200)
        except RuntimeError as exc:
            raise ConvergenceError(f"finite-element critical force: {exc}") from None
        a, b = root * (1.0 - 0.5 * rel_tol), root * (1.0 + 0.5 * rel_tol)
        if lo <= a and b <= hi and margin(a) > 0.0 and margin(b) <= 0.0:
            lo, hi = a, b
        for _ in range(_MAX_BISECTIONS):
            if hi - lo <= rel_tol * hi:
                break
            mid = 0.5 * (lo + hi)
            if margin(mid) > 0.0:
                lo = mid
            else:
                hi = mid
        else:
            raise ConvergenceError(f"critical force bisection did not reach rel_tol = {quote(rel_tol)}")
        p_cr = 0.5 * (lo + hi)
        mu = self._mu(hi, n_monitor + 1, -mu1)[:n_monitor]
        complex_idx = np.nonzero(mu.imag != 0.0)[0]
        w1 = math.sqrt(mu1)
        if complex_idx.size:
            k = int(complex_idx[0])
            mu_lo = self._mu(lo, n_monitor + 1, -mu1)
            freq = math.sqrt(max(0.5 * (mu_lo[k].real + mu_lo[k + 1].real), 0.0)) / w1
            return FiniteElementCritical(p_cr, "flutter", (k + 1, k + 2), freq, p0_max)
        return FiniteElementCritical(p_cr, "divergence", (1, 1), 0.0, p0_max)

    def reduced(self, n_modes: int, damping=None) -> ReducedFiniteElementVehicle:
        """The FE model reduced on its own first ``n_modes`` elastic modes (SI), with modal damping
        ratios ``damping`` (one, or one per mode) on them and the joint dashpots. The reduced
        matrices are formed in the shift-invert coordinates (no digits lost to a short element)."""
        from flexlv.structure.ritz import damping_ratios

        n = count("n_modes", n_modes, 1, min(_core.MAX_MODES, self.n_elastic))
        s_mat, e_mat, d_mat, chol, p = self._elastic_problem()
        m = s_mat.shape[0]
        nu, u = sla.eigh(s_mat, subset_by_index=[m - n, m - 1])
        nu, u = nu[::-1], u[:, ::-1]
        u = u / np.sqrt(nu)[None, :]  # uᵀ S u = I: mass-normalised
        w2_bar = 1.0 / nu - 1.0
        L, ei_ref, m_ref, tau = self._scales
        omega = np.sqrt(w2_bar) / tau
        zeta = damping_ratios(damping, n)
        z = np.zeros(n) if zeta is None else np.asarray(zeta)
        thrust = (u.T @ e_mat @ u) * (L**2 / ei_ref) / tau**2
        c = np.diag(2.0 * z * omega) + (u.T @ d_mat @ u) / tau
        # the modes at the nodal DOFs: v = C⁻ᵀ·P·u, q = T·v, then SI (unit modal masses)
        v = sla.solve_triangular(chol.T, p @ u, lower=False)
        phi = self._t @ v
        amp = 1.0 / math.sqrt(m_ref * L)
        scale = np.full(phi.shape[0], amp / L)
        for _, w, _ in self.nodes:
            scale[w] = amp
        return ReducedFiniteElementVehicle(
            omega=omega,
            k0=np.diag(omega**2),
            thrust=thrust,
            c=0.5 * (c + c.T),
            phi=phi * scale[:, None],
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
        a scan in P0 by ~1 % of the first mode's scale, then bisection.

        Undamped (``damping=None`` and no joint dashpot): the first P0 where a monitored
        μ = ω² pair turns complex (flutter) or a μ crosses zero (divergence). Damped (modal
        ``damping`` ratios ζ, one or one per mode, and/or joint dashpots), as the core defines it:
        the eigenvalues s of the first-order system ``[[0, I], [-K(P0), -C]]`` with
        ``C = diag(2 ζ_i ω_i) + Φᵀ C_joint Φ``; the monitored ones are those with Im s ≥ 0, the
        ``n_monitor`` smallest |s|; unstable when one has Re s > 0 (divergence if it is real,
        flutter otherwise).
        """
        r = self.reduced(n_modes, damping)
        n_monitor = count("n_monitor", n_monitor, 1, r.omega.size)
        p0_max = real("p0_max", p0_max, 0.0, open_lo=True)
        rel_tol = real("rel_tol", rel_tol, 1e-14, 1e-3)
        omega, k0, gf = r.omega, r.k0, r.thrust
        damped = damping is not None or bool(np.any(self._nodal[4] != 0.0))
        w1 = omega[0]
        scale = self.natural_frequencies(min(n_monitor + 1, self.n_elastic))[-1] ** 2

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

    def __repr__(self) -> str:
        return (
            f"FiniteElementVehicle({self.vehicle!r}, n_elements={self.n_elements}, "
            f"boundary={self.boundary!r}, axial_load={self.axial_load!r})"
        )


class FiniteElementBeam(FiniteElementVehicle):
    """The finite-element model of the paper's jointed beam (the preset: the FE model of
    :class:`flexlv.JointedBeam`, non-dimensional L = EI = m = 1).

    Parameters
    ----------
    l1 : float
        Joint position from the nose, in [MIN_L1, 1 − MIN_L1] = [0.01, 0.99] (the core's range).
    kr, ks : float
        Rotational and shear joint stiffness (EI/L, EI/L³), in the core's range
        ``[MIN_STIFFNESS, MAX_STIFFNESS]`` (1e-6 to 1e12).
    n_elements : int, optional
        Total number of elements (default 100), shared between the segments in proportion to
        their lengths, at least one each; an integer with ``MIN_ELEMENTS <= n_elements <=
        MAX_ELEMENTS`` (2 and 1000).
    boundary, axial_load : str, optional
        As :class:`FiniteElementVehicle` (``"clamped-free"`` with a stiff joint and
        ``axial_load="uniform"`` is Beck's column).

    Examples
    --------
    >>> fe = FiniteElementBeam(0.2, 3000.0, 3000.0, n_elements=60)
    >>> fe.critical_force().kind
    'flutter'
    """

    def __init__(
        self,
        l1: float,
        kr: float,
        ks: float,
        n_elements: int = 100,
        *,
        boundary: str = "free-free",
        axial_load: str = "inertial",
    ) -> None:
        from flexlv.structure.beam import JointedBeam

        beam = JointedBeam(l1, kr, ks)
        n = count("n_elements", n_elements, MIN_ELEMENTS, MAX_ELEMENTS)
        n1 = min(max(1, round(n * beam.l1)), n - 1)
        super().__init__(beam, n, boundary=boundary, axial_load=axial_load, _pieces_elements=(n1, n - n1))
        self.l1, self.kr, self.ks = beam.l1, beam.kr, beam.ks

    @property
    def mass(self) -> np.ndarray:
        """Consistent mass matrix (n_dof × n_dof)."""
        return self.m

    def natural_frequencies(self, n: int = 8, *, richardson: bool = False) -> np.ndarray:
        """Elastic roots λ_i (λ⁴ = ω² at P0 = 0), the two rigid-body modes excluded.

        Parameters
        ----------
        n : int
            Number of roots, in [1, n_elastic].
        richardson : bool, optional
            If True, also solve on a mesh with twice as many elements and return the Richardson
            extrapolation (16·ω²_{h/2} − ω²_h)/15 of the eigenvalues (the h⁴ error term removed).
        """
        n = count("n", n, 1, self.n_elastic)
        if not isinstance(richardson, bool):
            raise TypeError(f"richardson must be True or False, got {richardson!r}")
        if richardson and 2 * self.n_elements > MAX_ELEMENTS:
            raise ValueError(
                f"n_elements = {self.n_elements} is out of range for richardson=True; allowed: "
                f"n_elements <= {MAX_ELEMENTS // 2}"
            )
        w2 = self._eigenvalues_sym(n)
        if richardson:
            fine = FiniteElementBeam(
                self.l1,
                self.kr,
                self.ks,
                2 * self.n_elements,
                boundary=self.boundary,
                axial_load=self.axial_load,
            )
            w2 = (16.0 * fine._eigenvalues_sym(n) - w2) / 15.0
        return np.sqrt(np.sqrt(w2))

    def eigenvalue_count_below(self, lam: float) -> int:
        """Number of elastic eigenvalues with λ_i < lam (Sturm count, P0 = 0), ``0 < lam <=
        MAX_LAM``: the inertia of K0 − lam⁴·M minus the rigid-body modes."""
        lam = real("lam", lam, 0.0, _core.MAX_LAM, open_lo=True)
        return self._count_below(lam**4)

    def stiffness(self, p0: float) -> np.ndarray:
        """K(P0) = K0 − P0·G + P0·F (non-symmetric for P0 ≠ 0), ``|p0| <= P0_LIMIT``."""
        return super().stiffness(p0)

    @property
    def nodes_x(self) -> np.ndarray:
        """Node positions from the nose (the joint node appears twice)."""
        return np.array([x for x, _, _ in self.nodes])

    def __repr__(self) -> str:
        return (
            f"FiniteElementBeam(l1={quote(self.l1)}, kr={quote(self.kr)}, ks={quote(self.ks)}, "
            f"n_elements={self.n_elements}, boundary={self.boundary!r}, "
            f"axial_load={self.axial_load!r})"
        )
