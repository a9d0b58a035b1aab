"""The spatial track's cross-section data and its assembled finite-element system.

:class:`SpatialTrackGeometry` holds what the spatial model needs beyond the whole-track
:class:`fstcheck.track.spec.TrackSpec`: heights of the rail foot and head above/below the rail's
shear centre, the rail's polar mass moment, the fastener roll rates and the lateral positions of
the isolators. :class:`SpatialTrackSystem` is the assembled model of
:func:`fstcheck.track.spatial_assemble.build_spatial_track`. Frame and DOFs: x forward, y right,
z down (:mod:`fstcheck.track.spatial_elements`); units SI.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from fstcheck.errors import CaseError
from fstcheck.track.dofs import DofLayout
from fstcheck.track.elements import hermite_shape
from fstcheck.track.spatial_elements import head_load, section_point
from fstcheck.track.spec import TrackSpec

#: Rail sides; the left rail lies at y = -s/2, the right rail at +s/2 (s rail centre distance).
SIDES: tuple[str, ...] = ("left", "right")


def _check(name: str, value: float | None, minimum: float = 0.0, strict: bool = False) -> None:
    if value is None:
        return
    ok = math.isfinite(value) and (value > minimum if strict else value >= minimum)
    if not ok:
        bound = ">" if strict else ">="
        raise CaseError(f"expected a finite value {bound} {minimum:g}, got {value!r}", key=name)


@dataclass(frozen=True)
class GirderSection:
    """What the spatial model needs of a viaduct girder beyond the vertical model's
    :class:`fstcheck.track.spec.ViaductSpec` (whole deck, SI).

    ``lateral_bending_stiffness`` E I_z (N m^2) about the vertical axis; ``torsion_stiffness``
    G J (N m^2, St Venant); ``polar_inertia`` rho I_p (kg m) about the girder's centroid per
    length; ``bearing_lateral_positions`` (m, y of each bearing of a span end, from the track
    centre line, which lies above the girder's centre line); ``bearing_lateral_stiffness`` and
    ``bearing_lateral_damping`` (N/m, N s/m) of a span end's bearings together, shared equally
    among them as the vertical ``bearing_stiffness`` and ``bearing_damping`` are;
    ``bearing_depth`` (m): the bearings' seat (where their lateral force acts) below the girder's
    centroid; ``slab_underside_height`` (m): the slab underside above the girder's centroid (the
    girder's top above its centroid plus the isolators' installed height). Reference axis: the
    centroid, the shear centre on it (a section symmetric about its vertical axis; the vertical
    offset of the shear centre neglected).
    """

    lateral_bending_stiffness: float
    torsion_stiffness: float
    polar_inertia: float
    bearing_lateral_positions: tuple[float, ...]
    bearing_lateral_stiffness: float
    bearing_lateral_damping: float = 0.0
    bearing_depth: float = 0.0
    slab_underside_height: float = 0.0

    def __post_init__(self) -> None:
        for name in ("lateral_bending_stiffness", "torsion_stiffness", "polar_inertia",
                     "bearing_lateral_stiffness"):
            _check(name, getattr(self, name), strict=True)
        for name in ("bearing_lateral_damping", "bearing_depth", "slab_underside_height"):
            _check(name, getattr(self, name))
        ys = self.bearing_lateral_positions
        if not all(math.isfinite(y) for y in ys):
            raise CaseError(f"expected finite positions (m), got {ys!r}",
                            key="foundation.bearing_lateral_positions")
        if len(set(ys)) < 2:
            raise CaseError("the spatial model needs the bearings of a span end at two or more "
                            f"different lateral positions (they carry the girder's torsion), got "
                            f"{list(ys)!r}", key="foundation.bearing_lateral_positions")


@dataclass(frozen=True)
class SpatialTrackGeometry:
    """Cross-section data of the spatial track (SI).

    ``rail_foot_depth`` (m): rail foot underside (pad top) below the rail's shear centre;
    ``rail_head_height`` (m): running surface above the shear centre; ``rail_polar_inertia``
    (kg m): rho I_p about the shear centre per length; ``rail_torsion_stiffness`` (N m^2): GJ,
    None = the spec's ``rail.GJ``; ``fastener_roll_stiffness``/``_damping`` (N m/rad,
    N m s/rad) of one fastener; ``isolator_lateral_positions`` (m, y of each isolator of a row,
    from the track centre line) and ``side_isolator_lateral_positions`` likewise (the spec's row
    and side values are shared equally among them); ``isolator_depth`` (m): where the isolators'
    lateral force acts below the slab centroid (None = the slab underside, thickness/2);
    ``slab_poisson_ratio`` for the slab's torsion (0.2, the case format's default of
    ``track.slab.poisson_ratio``, which the track spec does not carry yet);
    ``rail_centre_distance`` (m, None = from the gauge,
    :func:`fstcheck.track.curve_dynamics.rail_centre_distance`); ``rail_lateral_shear_stiffness``
    kappa_y G A (N) of the rail's lateral bending, None = Euler-Bernoulli, and
    ``rail_lateral_rotary_inertia`` rho I_z (kg m) for the Timoshenko option; ``girder`` the
    viaduct girder's lateral, torsion and bearing data (None: no viaduct).
    """

    rail_foot_depth: float
    rail_head_height: float
    rail_polar_inertia: float
    fastener_roll_stiffness: float
    fastener_roll_damping: float = 0.0
    rail_torsion_stiffness: float | None = None
    isolator_lateral_positions: tuple[float, ...] = ()
    side_isolator_lateral_positions: tuple[float, ...] = ()
    isolator_depth: float | None = None
    slab_poisson_ratio: float = 0.2
    rail_centre_distance: float | None = None
    rail_lateral_shear_stiffness: float | None = None
    rail_lateral_rotary_inertia: float = 0.0
    girder: GirderSection | None = None

    def __post_init__(self) -> None:
        for name in ("rail_foot_depth", "rail_head_height", "fastener_roll_stiffness",
                     "fastener_roll_damping", "isolator_depth"):
            _check(name, getattr(self, name))
        _check("rail_polar_inertia", self.rail_polar_inertia, strict=True)
        _check("rail_torsion_stiffness", self.rail_torsion_stiffness, strict=True)
        _check("rail_centre_distance", self.rail_centre_distance, strict=True)
        _check("rail_lateral_shear_stiffness", self.rail_lateral_shear_stiffness, strict=True)
        _check("rail_lateral_rotary_inertia", self.rail_lateral_rotary_inertia)
        _check("slab_poisson_ratio", self.slab_poisson_ratio)
        if not self.slab_poisson_ratio < 0.5:
            raise CaseError(f"expected a value < 0.5, got {self.slab_poisson_ratio!r}",
                            key="slab_poisson_ratio")
        for name in ("isolator_lateral_positions", "side_isolator_lateral_positions"):
            ys = getattr(self, name)
            if not all(math.isfinite(y) for y in ys):
                raise CaseError(f"expected finite positions (m), got {ys!r}", key=name)


@dataclass
class ElementForces:
    """Spring-damper elements of one kind (fasteners or isolators) and their force recovery.

    ``x`` and ``y`` (m, along and across the track: an isolator's lateral position, a fastener's
    rail) and ``side`` ("left"/"right" rail; isolators: "") per element; ``stiffness`` and
    ``damping`` are sparse (n_elements * n_directions, n_dofs) maps of the DOF vector u and
    velocity v to the element forces in ``directions`` (N, N m for roll), positive in compression
    (:func:`fstcheck.track.spatial_elements.relative_motion`).
    """

    x: np.ndarray
    y: np.ndarray
    side: np.ndarray
    directions: tuple[str, ...]
    stiffness: sp.csr_matrix
    damping: sp.csr_matrix

    def __len__(self) -> int:
        return len(self.x)

    def forces(self, u: np.ndarray, v: np.ndarray | None = None) -> np.ndarray:
        """Element forces (n_elements, n_directions) of displacements u (and velocities v)."""
        f = self.stiffness @ u
        if v is not None:
            f = f + self.damping @ v
        return np.asarray(f).reshape(len(self.x), len(self.directions))


@dataclass
class SpatialTrackSystem:
    """Assembled spatial track: sparse symmetric M, C, K and the DOF bookkeeping.

    ``dof_map[layer][dof]``: global index of that DOF at every node of the layer in position order
    (layers ``rail_left``, ``rail_right``, ``slab``; DOFs of :attr:`layout`); ``rail_x`` the rail
    node positions (both rails), ``slab_x`` per slab the node positions, ``fastener_x`` and
    ``isolator_x`` the element positions (m); ``fasteners`` (vertical, lateral, roll; both rails)
    and ``isolators`` (vertical, lateral) recover the element forces. On a viaduct also the
    layer ``girder``: ``girder_x`` and ``girder_dofs`` per span its node positions and DOFs, and
    ``bearings`` (vertical, lateral; None without a viaduct).
    """

    spec: TrackSpec
    geometry: SpatialTrackGeometry
    length: float
    M: sp.csr_matrix
    C: sp.csr_matrix
    K: sp.csr_matrix
    layout: DofLayout
    dof_map: dict[str, dict[str, np.ndarray]]
    rail_x: np.ndarray
    slab_x: list[np.ndarray]
    slab_dofs: list[dict[str, np.ndarray]]
    fastener_x: np.ndarray
    isolator_x: np.ndarray
    rail_y: dict[str, float]
    fasteners: ElementForces
    isolators: ElementForces
    notes: list[str] = field(default_factory=list)
    period: float = 0.0  # cell length (m): one slab + joint gap, or one fastener spacing
    n_cells: int = 0
    girder_x: list[np.ndarray] = field(default_factory=list)
    girder_dofs: list[dict[str, np.ndarray]] = field(default_factory=list)
    bearings: ElementForces | None = None

    @property
    def n_dofs(self) -> int:
        return self.K.shape[0]

    @property
    def cell_dofs(self) -> int:
        """DOFs per cell (the numbering repeats every cell); the two rails' end nodes at the
        track end are the first nodes of a next cell."""
        end = len(self.layout.names(0)) * 2
        return (self.n_dofs - end) // self.n_cells if self.n_cells else 0

    def half_bandwidth(self) -> int:
        """Largest |i - j| of a non-zero K, C or M entry."""
        out = 0
        for mat in (self.K, self.C, self.M):
            coo = mat.tocoo()
            if coo.nnz:
                out = max(out, int(np.max(np.abs(coo.row - coo.col))))
        return out

    def rail_dofs(self, side: str) -> dict[str, np.ndarray]:
        """DOF indices per DOF name of the ``side`` ("left"/"right") rail's nodes."""
        if side not in SIDES:
            raise ValueError(f"no rail side {side!r} (sides: left, right)")
        return self.dof_map[f"rail_{side}"]

    def _element(self, x: float) -> tuple[int, float, float]:
        e = int(np.clip(np.searchsorted(self.rail_x, x, side="right") - 1, 0, len(self.rail_x) - 2))
        h = float(self.rail_x[e + 1] - self.rail_x[e])
        return e, h, (x - float(self.rail_x[e])) / h

    def rail_interpolation(self, side: str, x: float, direction: str
                           ) -> tuple[np.ndarray, np.ndarray]:
        """DOFs and weights of one rail's displacement at x (m) in ``direction``: "vertical"
        (w, cubic Hermite on w, theta), "lateral" (v, Hermite on v, psi; Przemieniecki 1968 §5.6)
        or "torsion" (phi, linear on phi; Przemieniecki 1968 ch. 5)."""
        d = self.rail_dofs(side)
        e, h, xi = self._element(x)
        if direction == "torsion":
            return np.array([d["phi"][e], d["phi"][e + 1]]), np.array([1.0 - xi, xi])
        t, r = {"vertical": ("w", "theta"), "lateral": ("v", "psi")}[direction]
        return (np.array([d[t][e], d[r][e], d[t][e + 1], d[r][e + 1]]), hermite_shape(xi, h))

    def girder_point_row(self, x: float, direction: str, y: float = 0.0
                         ) -> tuple[np.ndarray, np.ndarray]:
        """DOFs and weights of the girder's motion at x (m) of its section point at lateral
        position y (m, right, at the centroid's height): "vertical" u_z = w + phi y (cubic
        Hermite on w, theta; linear on phi), "lateral" v (Hermite on v, psi) or "roll" phi
        (linear; Przemieniecki 1968 §5.6 and ch. 5; :func:`section_point`). At a pier the span
        ending there. ValueError where no girder lies under x."""
        for xs, dofs in zip(self.girder_x, self.girder_dofs):
            if xs[0] - 1e-6 <= x <= xs[-1] + 1e-6:
                e = int(np.clip(np.searchsorted(xs, x, side="right") - 1, 0, len(xs) - 2))
                h = float(xs[e + 1] - xs[e])
                xi = min(max((x - float(xs[e])) / h, 0.0), 1.0)
                roll = (np.array([dofs["phi"][e], dofs["phi"][e + 1]]), np.array([1.0 - xi, xi]))
                if direction == "roll":
                    return roll
                t, r = ("w", "theta") if direction == "vertical" else ("v", "psi")
                bend = (np.array([dofs[t][e], dofs[r][e], dofs[t][e + 1], dofs[r][e + 1]]),
                        hermite_shape(xi, h))
                if direction != "vertical" or y == 0.0:
                    return bend
                return np.concatenate([bend[0], roll[0]]), np.concatenate([bend[1], y * roll[1]])
        raise ValueError(f"no viaduct girder under x = {x:g} m")

    def rail_head_load_vector(self, side: str, xs, vertical, lateral, offset=0.0) -> np.ndarray:
        """Consistent nodal loads of forces on the ``side`` rail's head at ``xs`` (m): vertical
        (N, down), lateral (N, right) at the running surface ``rail_head_height`` above the shear
        centre and ``offset`` (m, right) beside it (:func:`head_load`, torque F_z e + F_y h)."""
        f = np.zeros(self.n_dofs)
        xs, fz, fy, ey = np.broadcast_arrays(np.atleast_1d(xs), vertical, lateral, offset)
        for x, a, b, e in zip(xs, fz, fy, ey):
            loads = head_load(a, b, self.geometry.rail_head_height, e)
            for load, direction in zip(loads, ("vertical", "lateral", "torsion")):
                dofs, weights = self.rail_interpolation(side, float(x), direction)
                f[dofs] += weights * load
        return f

    def rail_displacement(self, u: np.ndarray, side: str, xs, direction: str) -> np.ndarray:
        """Rail shear-centre displacement (m; rad for "torsion") at ``xs`` (m) from ``u``."""
        out = []
        for x in np.atleast_1d(xs):
            dofs, weights = self.rail_interpolation(side, float(x), direction)
            out.append(weights @ u[dofs])
        return np.array(out)

    def rail_head_displacement(self, u: np.ndarray, side: str, x: float, offset: float = 0.0
                               ) -> np.ndarray:
        """(vertical, lateral) displacement (m) of the ``side`` rail's running surface at x (m),
        ``rail_head_height`` above the shear centre and ``offset`` (m, right) beside it:
        u_z = w + phi e, u_y = v + phi h (:func:`section_point`); the transpose of
        :meth:`rail_head_load_vector`, so loads and displacements are work-conjugate."""
        section = [self.rail_displacement(u, side, x, direction)[0]
                   for direction in ("vertical", "lateral", "torsion")]
        return (section_point(offset, -self.geometry.rail_head_height) @ section)[:2]
