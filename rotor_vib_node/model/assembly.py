"""Assembly of a :class:`~rotor_vib_node.model.definition.RotorDefinition` into global matrices.

DOF layout (eq. 11): the 4 DOF of every shaft node first, node by node, ``q[4 i : 4 i + 4] = (x_i,
y_i, theta_x_i, theta_y_i)``, then ``(x, y)`` of each support's damper ring, in the order of the
supports, then ``(x, y)`` of each casing (the supports that have one, in their order). Every DOF
is relative to the airframe (the body frame). Coaxial layers (the disc-drum and the tie rod) share
the nodes of the common grid, so their elements add up node by node.

Matrices (dense; the largest rotors here have a few hundred DOF)::

    M        mass: shaft elements, disks, damper rings (eq. 10)
    K        stiffness: shaft elements, centering springs ring-to-ground (eq. 10; ring-to-casing
             where the support has a casing), casing mounts and links, linear bearings
    G        gyroscopic, multiplied by Omega (rad/s) in  M q'' + (C + Omega G) q' + K q = F
    Kst      angular-acceleration term, multiplied by dOmega/dt
    K_bearing  the supports' nonlinear elements linearised (the ball bearings between journal
             and ring; linear analyses only: the transient model replaces it by the elements'
             forces, e.g. the Hertz forces of eq. 15)
    C_support  the supports' linear damping ring-to-ground or casing (linear analyses; the
             transient model replaces it by the squeeze-film forces of eqs. 16-17 where a damper
             is defined)
    C_bearing  damping of the linear bearings
    C_casing   damping of the casing mounts and links (in every analysis and the transient model)
    C_rayleigh alpha M + beta (K + K_bearing), eqs. 13-14, from two modes of the linearised,
             non-rotating, undamped rotor; the casings' masses and mounts left out (their damping
             is their own, C_casing) and the modes those of the rotor on fixed casings, so a casing
             leaves the paper's calibration alone

``K_linear = K + K_bearing`` and ``C_linear = C_rayleigh + C_support + C_bearing + C_casing``
describe the rotor for the linear analyses (modal, Campbell, critical speeds, unbalance response).

"Ground" of a support element (a squeeze-film damper's housing) is the support's casing where it
has one (:meth:`RotorModel.ground_dofs`), the fixed frame otherwise.
"""

from __future__ import annotations

from dataclasses import dataclass, field
import math

import numpy as np
import scipy.linalg

from .definition import Location, RotorDefinition
from .elements import disk_matrices, timoshenko_shaft_element
from .supports import GROUND, JOURNAL, RING
from ..errors import ConfigError

NODE_DOF = 4
GRID_TOLERANCE_M = 1e-9


def node_grid(defn: RotorDefinition) -> np.ndarray:
    """Axial positions (m) of the nodes, ascending: the union of section ends and stations.

    Points closer than ``defn.grid_merge_tolerance_m`` are merged into one node, keeping a station
    (or a position given by ``{z_mm: ...}``) over a section end, and an end of an earlier layer
    over one of a later layer; sections then snap to the nearest node. Intervals longer than
    ``defn.max_element_length_m`` (if set) are split into equal elements.
    """
    candidates = [(z, 0) for z in defn.stations.values()]
    candidates += [(loc.z_m, 0) for loc in _all_locations(defn) if loc.z_m is not None]
    layer_rank = {}
    for sec in defn.sections:
        rank = layer_rank.setdefault(sec.layer, len(layer_rank) + 1)
        candidates += [(sec.z_start_m, rank), (sec.z_end_m, rank)]
    candidates.sort()
    tol = max(defn.grid_merge_tolerance_m, GRID_TOLERANCE_M)
    clusters: list[list[tuple[float, int]]] = []
    for z, rank in candidates:
        if clusters and z - clusters[-1][0][0] <= tol:
            clusters[-1].append((z, rank))
        else:
            clusters.append([(z, rank)])
    points = np.array([min(c, key=lambda p: (p[1], p[0]))[0] for c in clusters])
    if defn.max_element_length_m is not None:
        refined = [points[:1]]
        for a, b in zip(points[:-1], points[1:]):
            parts = max(1, int(np.ceil((b - a) / defn.max_element_length_m - 1e-9)))
            refined.append(np.linspace(a, b, parts + 1)[1:])
        points = np.concatenate(refined)
    return points


def _all_locations(defn: RotorDefinition):
    for item in [*defn.disks, *defn.supports, *defn.linear_bearings, *defn.unbalance]:
        yield item.at
    yield from defn.response


def rayleigh_coefficients(w1: float, w2: float, xi1: float, xi2: float) -> tuple[float, float]:
    """alpha, beta of C = alpha M + beta K giving damping ratios xi1, xi2 at w1, w2 (rad/s).

    Eq. (14).

    From xi_i = alpha / (2 w_i) + beta w_i / 2 for i = 1, 2. The paper's form ``alpha = 2 (xi2/w2 -
    xi1/w1) / (1/w2^2 - 1/w1^2)``, ``beta = 2 (xi2 w2 - xi1 w1) / (w2^2 - w1^2)`` is this solution
    (multiply alpha's numerator and denominator by w1^2 w2^2).
    """
    if w1 <= 0 or w2 <= 0 or w1 == w2:
        raise ValueError('Rayleigh damping needs two distinct positive frequencies')
    alpha = 2.0 * (xi2 / w2 - xi1 / w1) / (1.0 / w2**2 - 1.0 / w1**2)
    beta = 2.0 * (xi2 * w2 - xi1 * w1) / (w2**2 - w1**2)
    return alpha, beta


def distinct_frequencies(omegas: np.ndarray, rel_tol: float = 1e-2) -> np.ndarray:
    """Return ascending frequencies with near-equal values merged.

    Near-equal values are the x/y pairs of an isotropic rotor.
    """
    out: list[float] = []
    for w in np.sort(omegas):
        if not out or w > out[-1] * (1.0 + rel_tol):
            out.append(float(w))
    return np.asarray(out)


@dataclass
class RotorModel:
    """Global matrices and DOF bookkeeping of one rotor (see module docstring)."""

    definition: RotorDefinition
    z_nodes_m: np.ndarray
    M: np.ndarray
    K: np.ndarray
    G: np.ndarray
    Kst: np.ndarray
    K_bearing: np.ndarray
    C_support: np.ndarray
    C_bearing: np.ndarray
    C_rayleigh: np.ndarray
    rayleigh_alpha: float = 0.0
    rayleigh_beta: float = 0.0
    rayleigh_frequencies_rad_s: tuple[float, float] | None = None
    support_nodes: list[int] = field(default_factory=list)
    disk_nodes: list[int] = field(default_factory=list)
    C_casing: np.ndarray | None = None
    casing_index: list[int | None] = field(default_factory=list)  # per support: its casing's
    M_casing: np.ndarray | None = None  # the casings' masses (part of M)
    K_casing: np.ndarray | None = None  # their mounts and links (part of K)

    @property
    def n_nodes(self) -> int:
        """Return the number of shaft nodes."""
        return len(self.z_nodes_m)

    @property
    def n_dof(self) -> int:
        """Return the number of DOFs."""
        return self.M.shape[0]

    @property
    def K_linear(self) -> np.ndarray:
        """Return K + K_bearing, the stiffness of the linear analyses."""
        return self.K + self.K_bearing

    @property
    def C_linear(self) -> np.ndarray:
        """Return the damping of the linear analyses (module docstring)."""
        C = self.C_rayleigh + self.C_support + self.C_bearing
        return C if self.C_casing is None else C + self.C_casing

    def static_force(self) -> np.ndarray:
        """Return the constant load vector (N): static loads and a ground-fixed machine's weight.

        Each ``static_loads`` entry at its station's x and y DOFs; ``gravity_m_s2`` (rotor frame)
        as ``M q_g``, q_g the uniform field of the gravity vector on every mass, rings and casings
        included: the same term a maneuver's gravity adds (``model/maneuver.py``), here fixed.
        Zero for the aero rotor, whose weight comes with its maneuver.
        """
        F = np.zeros(self.n_dof)
        for load in self.definition.static_loads:
            node = self.resolve(load.at)
            F[self.node_dof(node, 0)] += load.force_N[0]
            F[self.node_dof(node, 1)] += load.force_N[1]
        if self.definition.gravity_m_s2 is not None:
            F += self.M @ rigid_field(self, np.asarray(self.definition.gravity_m_s2), np.zeros(2))
        return F

    @property
    def mass_kg(self) -> float:
        """Total mass: sum of the x-translation row of M against a unit x translation."""
        ux = np.zeros(self.n_dof)
        ux[0: NODE_DOF * self.n_nodes: NODE_DOF] = 1.0
        ux[NODE_DOF * self.n_nodes:: 2] = 1.0
        return float(ux @ self.M @ ux)

    def node_dof(self, node: int, which: int = 0) -> int:
        """Return the global index of DOF ``which`` of shaft node ``node``.

        ``which``: 0 x, 1 y, 2 theta_x, 3 theta_y.
        """
        return NODE_DOF * node + which

    def ring_dof(self, support: int, which: int = 0) -> int:
        """Global index of the ring x (0) or y (1) DOF of support ``support``."""
        return NODE_DOF * self.n_nodes + 2 * support + which

    def casing_dofs_of(self, support: int) -> tuple[int, int] | None:
        """Return the casing's (x, y) DOFs of support ``support``, or None (a rigid casing)."""
        k = self.casing_index[support] if support < len(self.casing_index) else None
        if k is None:
            return None
        base = NODE_DOF * self.n_nodes + 2 * len(self.support_nodes) + 2 * k
        return (base, base + 1)

    def ground_dofs(self, support: int) -> tuple[int, int] | None:
        """Return what "ground" is for the elements of support ``support``: its casing, or None."""
        return self.casing_dofs_of(support)

    @property
    def casing_dofs(self) -> np.ndarray:
        """(n_casings, 2) global x/y DOF of each casing, in support order."""
        rows = [self.casing_dofs_of(i) for i in range(len(self.support_nodes))]
        return np.array([r for r in rows if r is not None], dtype=int).reshape(-1, 2)

    def point_dofs(self) -> list[tuple[int, int]]:
        """Return (x DOF, shaft node at its axial position) of every 2-DOF point mass.

        The damper rings and the casings, each at its support's node.
        """
        out = []
        for k, node in enumerate(self.support_nodes):
            out.append((self.ring_dof(k, 0), node))
        for k, node in enumerate(self.support_nodes):
            c = self.casing_dofs_of(k)
            if c is not None:
                out.append((c[0], node))
        return out

    @property
    def journal_dofs(self) -> np.ndarray:
        """(n_supports, 2) global x/y DOF of the shaft journal at each support (nonlinear DOF)."""
        return np.array(
            [[self.node_dof(n, 0), self.node_dof(n, 1)] for n in self.support_nodes], dtype=int
        )

    @property
    def ring_dofs(self) -> np.ndarray:
        """(n_supports, 2) global x/y DOF of each damper ring (nonlinear DOF)."""
        return np.array(
            [[self.ring_dof(i, 0), self.ring_dof(i, 1)] for i in range(len(self.support_nodes))],
            dtype=int,
        )

    @property
    def nonlinear_dofs(self) -> np.ndarray:
        """Return the journal and ring DOFs of every support (the nonlinear DOFs)."""
        return np.concatenate([self.journal_dofs.ravel(), self.ring_dofs.ravel()])

    def resolve(self, loc: Location) -> int:
        """Return the node index of a location."""
        return resolve_location(self.definition, self.z_nodes_m, loc)

    def unbalance_vector(self) -> tuple[np.ndarray, np.ndarray]:
        """Unbalance as (cos, sin) force shape vectors per unit Omega^2.

        The force of unbalance ``m e`` at phase ``phi`` and shaft angle ``psi`` is ``m e Omega^2
        (cos(psi + phi), sin(psi + phi))``; so ``F = Omega^2 (a cos psi + b sin psi)`` with ``a = m
        e (cos phi, sin phi)`` and ``b = m e (-sin phi, cos phi)`` on the node's (x, y).
        """
        a = np.zeros(self.n_dof)
        b = np.zeros(self.n_dof)
        for u in self.definition.unbalance:
            n = self.resolve(u.at)
            ix, iy = self.node_dof(n, 0), self.node_dof(n, 1)
            me, ph = u.magnitude_kg_m, u.phase_rad
            a[ix] += me * np.cos(ph)
            a[iy] += me * np.sin(ph)
            b[ix] += -me * np.sin(ph)
            b[iy] += me * np.cos(ph)
        return a, b


def resolve_location(defn: RotorDefinition, z_nodes: np.ndarray, loc: Location) -> int:
    """Node index of a location (station name, node index or axial position)."""
    if loc.node is not None:
        if loc.node >= len(z_nodes):
            raise ConfigError(
                defn.source,
                loc.field,
                f'node {loc.node} does not exist (nodes 0..{len(z_nodes) - 1})',
            )
        return loc.node
    if loc.station is not None:
        if loc.station not in defn.stations:
            raise ConfigError(
                defn.source,
                loc.field,
                f'unknown station {loc.station!r} '
                f'(defined: {", ".join(sorted(defn.stations)) or "none"})',
            )
        z = defn.stations[loc.station]
    else:
        z = loc.z_m
    i = int(np.argmin(np.abs(z_nodes - z)))
    if abs(z_nodes[i] - z) > GRID_TOLERANCE_M:
        raise ConfigError(defn.source, loc.field, f'z = {z * 1e3:g} mm is not on the rotor')
    return i


def _on_shaft(defn: RotorDefinition, z: np.ndarray, node: int, field_name: str) -> None:
    zn = z[node]
    tol = max(defn.grid_merge_tolerance_m, GRID_TOLERANCE_M)
    if not any(s.z_start_m - tol <= zn <= s.z_end_m + tol for s in defn.sections):
        raise ConfigError(
            defn.source,
            field_name,
            f'node {node} (z = {zn * 1e3:g} mm) is not on any shaft section',
        )


def assemble(defn: RotorDefinition) -> RotorModel:
    """Global matrices of the rotor (module docstring).

    With Rayleigh damping if the definition asks for it.
    """
    z = node_grid(defn)
    n_nodes = len(z)
    casing_index = _casing_index(defn)
    n_cas = sum(c is not None for c in casing_index)
    n = NODE_DOF * n_nodes + 2 * len(defn.supports) + 2 * n_cas
    m = {key: np.zeros((n, n)) for key in (
        'M', 'K', 'G', 'Kst', 'K_bearing', 'C_support', 'C_bearing', 'C_casing', 'M_casing',
        'K_casing',
    )}
    _add_shaft(defn, z, m)
    disk_nodes = _add_disks(defn, z, m)
    support_nodes = _add_supports(defn, z, casing_index, m)
    casing_base = NODE_DOF * n_nodes + 2 * len(defn.supports)
    for link in defn.casing_links if n_cas else ():
        a, b = (casing_base + 2 * casing_index[s] for s in link.supports)
        for axis in (0, 1):
            _add_spring(m['K_casing'], a + axis, b + axis, link.stiffness_N_m[axis])
            _add_spring(m['C_casing'], a + axis, b + axis, link.damping_N_s_m[axis])
    m['M'] += m['M_casing']
    m['K'] += m['K_casing']
    _add_linear_bearings(defn, z, m)
    for loc in [u.at for u in defn.unbalance] + list(defn.response):
        _on_shaft(defn, z, resolve_location(defn, z, loc), loc.field)

    model = RotorModel(
        defn,
        z,
        m['M'],
        m['K'],
        m['G'],
        m['Kst'],
        m['K_bearing'],
        m['C_support'],
        m['C_bearing'],
        np.zeros((n, n)),
        support_nodes=support_nodes,
        disk_nodes=disk_nodes,
        C_casing=m['C_casing'] if n_cas else None,
        casing_index=casing_index,
        M_casing=m['M_casing'] if n_cas else None,
        K_casing=m['K_casing'] if n_cas else None,
    )
    if defn.rayleigh is not None:
        _apply_rayleigh(model)
    return model


def _casing_index(defn: RotorDefinition) -> list[int | None]:
    """Return each support's casing mass (index among the casing masses), None if it has none."""
    casing_index: list[int | None] = []
    for sup in defn.supports:
        if sup.casing is None or defn.casing_model != 'flexible':
            casing_index.append(None)
        else:
            casing_index.append(sum(c is not None for c in casing_index))
    return casing_index


def _add_shaft(defn: RotorDefinition, z: np.ndarray, m: dict) -> None:
    """Add the Timoshenko shaft elements of every section (elements.py) to M, K, G."""
    for sec in defn.sections:
        first, last = (
            int(np.argmin(np.abs(z - sec.z_start_m))),
            int(np.argmin(np.abs(z - sec.z_end_m))),
        )
        for a, b in zip(range(first, last), range(first + 1, last + 1)):
            Me, Ke, Ge = timoshenko_shaft_element(
                z[b] - z[a],
                sec.outer_diameter_m,
                sec.inner_diameter_m,
                sec.material.E_Pa,
                sec.material.nu,
                sec.material.rho_kg_m3,
                sec.material.G_Pa,
                defn.shear,
                defn.rotary_inertia,
            )
            dofs = np.r_[NODE_DOF * a: NODE_DOF * a + 4, NODE_DOF * b: NODE_DOF * b + 4]
            ix = np.ix_(dofs, dofs)
            m['M'][ix] += Me
            m['K'][ix] += Ke
            m['G'][ix] += Ge


def _add_disks(defn: RotorDefinition, z: np.ndarray, m: dict) -> list[int]:
    """Add the rigid disks to M, G and Kst; return their nodes."""
    disk_nodes = []
    for disk in defn.disks:
        node = resolve_location(defn, z, disk.at)
        _on_shaft(defn, z, node, disk.at.field)
        Md, Gd, Kd = disk_matrices(disk.mass_kg, disk.Jd_kg_m2, disk.Jp_kg_m2)
        ix = np.ix_(
            range(NODE_DOF * node, NODE_DOF * node + 4),
            range(NODE_DOF * node, NODE_DOF * node + 4),
        )
        m['M'][ix] += Md
        m['G'][ix] += Gd
        m['Kst'][ix] += Kd
        disk_nodes.append(node)
    return disk_nodes


def _add_supports(defn: RotorDefinition, z: np.ndarray, casing_index: list, m: dict) -> list[int]:
    """Add the supports: rings, centring springs, dampers, casings, linear parts; their nodes.

    Each element's linear stiffness goes between its two points (journal, ring, ground) into
    K_bearing.
    """
    n_nodes = len(z)
    n_sup = len(defn.supports)
    casing_base = NODE_DOF * n_nodes + 2 * n_sup
    support_nodes = []
    for i, sup in enumerate(defn.supports):
        node = resolve_location(defn, z, sup.at)
        _on_shaft(defn, z, node, sup.at.field)
        support_nodes.append(node)
        for axis in (0, 1):
            r = NODE_DOF * n_nodes + 2 * i + axis
            g = None if casing_index[i] is None else casing_base + 2 * casing_index[i] + axis
            m['M'][r, r] += sup.ring_mass_kg
            if not sup.mount_angle_rad:
                _add_spring(m['K'], r, g, sup.centering_stiffness_N_m[axis])
            _add_spring(m['C_support'], r, g, sup.damping_N_s_m[axis])
            if g is not None:
                m['M_casing'][g, g] += sup.casing.mass_kg
                _add_spring(m['K_casing'], g, None, sup.casing.stiffness_N_m[axis])
                _add_spring(m['C_casing'], g, None, sup.casing.damping_N_s_m[axis])
            points = {JOURNAL: NODE_DOF * node + axis, RING: r, GROUND: g}
            for el in sup.elements:
                k = el.kind.linear_stiffness_N_m(el.params)
                if k:
                    _add_spring(
                        m['K_bearing'], points[el.kind.between[0]], points[el.kind.between[1]], k
                    )
        if sup.mount_angle_rad:  # a housing's mount along its principal axes
            base_r = NODE_DOF * n_nodes + 2 * i
            base_g = None if casing_index[i] is None else casing_base + 2 * casing_index[i]
            _add_spring_2d(
                m['K'], base_r, base_g, sup.centering_stiffness_N_m, sup.mount_angle_rad
            )
    if len(set(support_nodes)) != len(support_nodes):
        raise ConfigError(defn.source, 'supports', 'two supports at the same node')
    return support_nodes


def _add_linear_bearings(defn: RotorDefinition, z: np.ndarray, m: dict) -> None:
    """Add the linear bearings' stiffness (K) and damping (C_bearing) at their journals."""
    K, C_bearing = m['K'], m['C_bearing']
    for brg in defn.linear_bearings:
        node = resolve_location(defn, z, brg.at)
        _on_shaft(defn, z, node, brg.at.field)
        jx, jy = NODE_DOF * node, NODE_DOF * node + 1
        K[jx, jx] += brg.kxx_N_m
        K[jy, jy] += brg.kyy_N_m
        K[jx, jy] += brg.kxy_N_m
        K[jy, jx] += brg.kyx_N_m
        C_bearing[jx, jx] += brg.cxx_N_s_m
        C_bearing[jy, jy] += brg.cyy_N_s_m


def _add_spring(K: np.ndarray, a: int, b: int | None, k: float) -> None:
    """Add a spring (or damper) k between DOF a and DOF b (None: ground) to K."""
    K[a, a] += k
    if b is not None:
        K[b, b] += k
        K[a, b] -= k
        K[b, a] -= k


def _add_spring_2d(K: np.ndarray, a: int, b: int | None, k_principal, angle_rad: float) -> None:
    """Add a lateral spring of principal stiffnesses ``k_principal`` at ``angle_rad`` from x.

    Between the (x, y) DOF pairs starting at ``a`` and ``b`` (None: ground):
    ``k = R diag(k1, k2) R^T``, R the rotation by the angle.
    """
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    rot = np.array([[c, -s], [s, c]])
    k = rot @ np.diag(k_principal) @ rot.T
    ia = [a, a + 1]
    K[np.ix_(ia, ia)] += k
    if b is not None:
        ib = [b, b + 1]
        K[np.ix_(ib, ib)] += k
        K[np.ix_(ia, ib)] -= k
        K[np.ix_(ib, ia)] -= k


def undamped_frequencies_rad_s(M: np.ndarray, K: np.ndarray) -> np.ndarray:
    """Natural frequencies (rad/s, ascending) of the undamped, non-rotating system (K, M)."""
    w2 = scipy.linalg.eigh(K, M, eigvals_only=True)
    return np.sqrt(np.clip(w2, 0.0, None))


def _apply_rayleigh(model: RotorModel) -> None:
    r = model.definition.rayleigh
    M, K = model.M, model.K_linear
    if model.M_casing is not None:  # the rotor on fixed casings (module docstring)
        keep = np.setdiff1d(np.arange(model.n_dof), model.casing_dofs.ravel())
        omegas = distinct_frequencies(undamped_frequencies_rad_s(M[np.ix_(keep, keep)],
                                                                 K[np.ix_(keep, keep)]))
        M, K = M - model.M_casing, K - model.K_casing
    else:
        omegas = distinct_frequencies(undamped_frequencies_rad_s(M, K))
    omegas = omegas[
        omegas > 1e-6 * max(omegas.max(), 1.0)
    ]  # rigid-body modes carry no Rayleigh damping
    if max(r.modes) > len(omegas):
        raise ConfigError(
            model.definition.source,
            'damping.rayleigh.modes',
            f'the rotor has only {len(omegas)} distinct non-zero modes',
        )
    w1, w2 = omegas[r.modes[0] - 1], omegas[r.modes[1] - 1]
    alpha, beta = rayleigh_coefficients(w1, w2, r.ratios[0], r.ratios[1])
    model.rayleigh_alpha, model.rayleigh_beta = alpha, beta
    model.rayleigh_frequencies_rad_s = (float(w1), float(w2))
    model.C_rayleigh = alpha * M + beta * K


def load_model(path, casing_model: str | None = None) -> RotorModel:
    """Load, validate and assemble a rotor YAML file.

    ``casing_model`` (``rigid`` or ``flexible``) overrides the file's; None or "" keeps it.
    """
    from dataclasses import replace

    from .definition import load_rotor

    defn = load_rotor(path)
    if casing_model:
        defn = replace(defn, casing_model=casing_model)
    return assemble(defn)


def rigid_field(model: 'RotorModel', value0: np.ndarray, slope: np.ndarray) -> np.ndarray:
    """DOF vector of the lateral field ``(fx, fy)(z) = value0 + slope * z``.

    ``value0`` and ``slope`` are 2-vectors.
    """
    z_nodes = model.z_nodes_m
    q = np.zeros(model.n_dof)
    q[0: NODE_DOF * model.n_nodes: NODE_DOF] = value0[0] + slope[0] * z_nodes
    q[1: NODE_DOF * model.n_nodes: NODE_DOF] = value0[1] + slope[1] * z_nodes
    q[2: NODE_DOF * model.n_nodes: NODE_DOF] = -slope[1]  # theta_x = -dy/dz
    q[3: NODE_DOF * model.n_nodes: NODE_DOF] = slope[0]  # theta_y = dx/dz
    for r, node in model.point_dofs():  # rings and casings, at their support's node
        q[r] = value0[0] + slope[0] * z_nodes[node]
        q[r + 1] = value0[1] + slope[1] * z_nodes[node]
    return q
