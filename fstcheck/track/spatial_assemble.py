"""Assembly of the spatial track: two rails and the slabs with vertical, lateral and roll DOFs.

The same builder as the vertical model (:mod:`fstcheck.track.assemble`) with more DOFs per node
(:data:`SPATIAL_DOFS`) and a second rail layer: placement of cells, slabs, fasteners and isolator
rows by :func:`fstcheck.track.assemble._place`, the left rail's mesh and vertical beam by
``_add_rail``, the slabs' mesh, vertical beams, support rows, side isolators and shear hinges by
``_add_slabs``, every beam by ``_add_beam``; numbering by position through
:class:`fstcheck.track.dofs.MatrixBuilder`, so M, C, K stay banded.

Model (seed 002 §2.1.2): each rail an Euler-Bernoulli (or shear-flexible, vertically) beam in
vertical and lateral bending plus St Venant torsion about its shear centre, on fasteners at
their real positions with vertical, lateral and roll rates acting at the rail foot; each slab a
beam in vertical and lateral bending and torsion about its centroid (the thin-plate slab of
seed 002 eq. (4) reduced to a beam: no cross-wise bending), on isolators at their lateral
positions under the slab (vertical + lateral rates) and side isolators at its ends; on a viaduct
each span a girder in vertical and lateral bending and torsion about its centroid on bearings at
their lateral positions (:func:`_add_girders`), the isolators then between slab and girder at
their real positions (:func:`_add_isolators`). Loss factors
as stiffness-proportional damping at a reference frequency per direction, as in the vertical
model (:mod:`fstcheck.track.assemble`): rail pinned-pinned mode on the fastener spacing in each
bending plane and in torsion (omega = (pi/s) sqrt(GJ/(rho I_p))), slab first free-free mode in
each bending plane
(Blevins 1979, Table 8-1) and in torsion (omega = (pi/L) sqrt(GJ/(rho I_p)), the free-free
shaft of the wave equation GJ phi'' = rho I_p phi_tt).
"""
from __future__ import annotations

import math

import numpy as np
import scipy.sparse as sp

from fstcheck.errors import CaseError
from fstcheck.track.assemble import FREE_FREE_ROOT_1, _add_beam, _add_rail, _add_slabs, \
    _add_viaduct, _place, _Track, centred_offsets
from fstcheck.track.curve_dynamics import rail_centre_distance
from fstcheck.track.dofs import BRIDGE, RAIL, SLAB, DofLayout, MatrixBuilder
from fstcheck.track.spatial_elements import (fastener_matrix, fastener_motion, isolator_matrix,
                                             isolator_motion, rectangle_torsion_constant,
                                             shear_modulus, torsion_mass, torsion_stiffness)
from fstcheck.track.spatial_system import ElementForces, SpatialTrackGeometry, SpatialTrackSystem
from fstcheck.track.spec import TrackSpec

__all__ = ["build_spatial_track", "SPATIAL_DOFS", "RAIL_LEFT", "RAIL_RIGHT", "SLAB", "GIRDER"]

#: Layer ids: the left rail is the vertical model's rail layer; the right rail a layer of its own;
#: the viaduct girder the vertical model's bridge layer.
RAIL_LEFT, RAIL_RIGHT, GIRDER = RAIL, 3, BRIDGE
_RAIL_DIRS = {"vertical": ("w", "theta"), "lateral": ("v", "psi"), "torsion": ("phi",)}
_SLAB_DIRS = {"vertical": ("w", "theta"), "lateral": ("v", "psi"), "roll": ("phi",)}
#: Node DOFs: w (m, down), theta = dw/dx, v (m, right), psi = dv/dx (yaw), phi (rad, roll).
SPATIAL_DOFS = DofLayout({RAIL_LEFT: _RAIL_DIRS, RAIL_RIGHT: _RAIL_DIRS, SLAB: _SLAB_DIRS,
                          GIRDER: _RAIL_DIRS})
_LAYERS = {RAIL_LEFT: "rail_left", RAIL_RIGHT: "rail_right", SLAB: "slab", GIRDER: "girder"}
_SECTION = ("w", "v", "phi")


def _required(value: float | None, key: str, what: str) -> float:
    if value is None:
        raise CaseError(f"the spatial track needs {what}", key=key)
    return float(value)


def _add_torsion(b: MatrixBuilder, ids: list[int], x: np.ndarray, GJ: float, polar: float,
                 loss_factor: float, omega_ref: float, layer: int) -> None:
    """St Venant torsion elements (GJ in N m^2, rho I_p ``polar`` in kg m) between consecutive
    nodes ``ids`` at ``x`` (m), on the layer's roll DOF phi; loss factor as in the module
    docstring."""
    name = "phi"
    for i in range(len(x) - 1):
        length = x[i + 1] - x[i]
        dofs = [b.dof(ids[i], name), b.dof(ids[i + 1], name)]
        k = torsion_stiffness(GJ, length)
        b.add("K", dofs, k)
        b.add("M", dofs, torsion_mass(polar, length))
        if loss_factor:
            b.add("C", dofs, loss_factor / omega_ref * k)


def _add_rails(b: MatrixBuilder, t: _Track, g: SpatialTrackGeometry) -> list[int]:
    """Both rails: the left by ``_add_rail`` (mesh, vertical beam, fastener nodes), the right on
    the same mesh; lateral bending and torsion on both. Returns the right rail's node ids."""
    spec, r = t.spec, t.spec.rail
    EI_z = _required(r.EI_lateral, "track.rail.lateral_second_moment", "the rail's lateral "
                     "second moment")
    GJ = _required(g.rail_torsion_stiffness if g.rail_torsion_stiffness is not None else r.GJ,
                   "track.rail.torsion_constant", "the rail's torsion constant")
    _add_rail(b, t)
    right = [b.node(x, RAIL_RIGHT) for x in t.rail_x]
    s, m = spec.fastener_spacing, r.mass_per_length
    w_pp = (math.pi / s) ** 2 * math.sqrt(r.EI / m)
    _add_beam(b, right, t.rail_x, r.EI, m, r.loss_factor, w_pp, rho_I=r.rho_I,
              kappa_GA=r.kappa_GA, layer=RAIL_RIGHT)
    w_lat = (math.pi / s) ** 2 * math.sqrt(EI_z / m)
    w_tor = math.pi / s * math.sqrt(GJ / g.rail_polar_inertia)
    for ids, layer in ((t.rail_nodes, RAIL_LEFT), (right, RAIL_RIGHT)):
        _add_beam(b, ids, t.rail_x, EI_z, m, r.loss_factor, w_lat,
                  rho_I=g.rail_lateral_rotary_inertia, kappa_GA=g.rail_lateral_shear_stiffness,
                  direction="lateral", layer=layer)
        _add_torsion(b, ids, t.rail_x, GJ, g.rail_polar_inertia, r.loss_factor, w_tor, layer)
    return right


def slab_torsion_stiffness(spec: TrackSpec, poisson_ratio: float) -> float:
    """GJ (N m^2) of the whole slab: E from its lateral rigidity E t w^3/12, G = E/(2(1 + nu)),
    J of the solid rectangle w x t (Timoshenko & Goodier 1970 §109)."""
    sl = spec.slab
    E = 12.0 * sl.EI_lateral / (sl.thickness * sl.width ** 3)
    return shear_modulus(E, poisson_ratio) * rectangle_torsion_constant(sl.width, sl.thickness)


def _add_slab_directions(b: MatrixBuilder, t: _Track, g: SpatialTrackGeometry) -> None:
    """Lateral bending and torsion of every slab on the mesh ``_add_slabs`` made."""
    sl = t.spec.slab
    if sl.EI_lateral is None or sl.roll_inertia_per_length is None:
        raise CaseError("the spatial track needs the slab's width, thickness and Young's modulus",
                        key="track.slab")
    GJ = slab_torsion_stiffness(t.spec, g.slab_poisson_ratio)
    w_lat = FREE_FREE_ROOT_1 ** 2 * math.sqrt(sl.EI_lateral / (sl.mass_per_length * sl.length ** 4))
    w_tor = math.pi / sl.length * math.sqrt(GJ / sl.roll_inertia_per_length)
    for ids, pts in zip(t.slab_ids, t.slab_x):
        _add_beam(b, ids, pts, sl.EI_lateral, sl.mass_per_length, sl.loss_factor, w_lat,
                  direction="lateral", layer=SLAB)
        _add_torsion(b, ids, pts, GJ, sl.roll_inertia_per_length, sl.loss_factor, w_tor, SLAB)


def _section(b: MatrixBuilder, node: int) -> list[tuple[int, int]]:
    return [b.dof(node, name) for name in _SECTION]


class _ForceRows:
    """Element-force rows diag(k) B and diag(c) B of a set of connections, on (node, local DOF)
    columns until the numbering is known (:meth:`finish`)."""

    def __init__(self, directions: tuple[str, ...]):
        self.directions = directions
        self.x: list[float] = []
        self.y: list[float] = []
        self.side: list[str] = []
        self.rows = {"K": [], "C": []}

    def add(self, x: float, y: float, side: str, dofs: list[tuple[int, int]], B: np.ndarray,
            rates: dict[str, np.ndarray]) -> None:
        n = len(self.directions)
        self.x.append(x)
        self.y.append(y)
        self.side.append(side)
        for key, values in rates.items():
            self.rows[key].append((dofs, values[:n, None] * B[:n]))

    def finish(self, first: np.ndarray, n_dofs: int) -> ElementForces:
        n = len(self.directions)
        mats = {}
        for key, items in self.rows.items():
            r, c, v = [], [], []
            for e, (dofs, rows) in enumerate(items):
                cols = [first[node] + local for node, local in dofs]
                for i in range(n):
                    r.extend([e * n + i] * len(cols))
                    c.extend(cols)
                    v.extend(rows[i])
            mats[key] = sp.csr_matrix((v, (r, c)), shape=(n * len(items), n_dofs))
        return ElementForces(np.array(self.x), np.array(self.y), np.array(self.side),
                             self.directions, mats["K"], mats["C"])


def _add_fasteners(b: MatrixBuilder, t: _Track, g: SpatialTrackGeometry, right: list[int],
                   rail_y: dict[str, float]) -> _ForceRows:
    """Each fastener of each rail between the rail foot and the pad seat on the slab top at the
    rail's lateral position (or the rigid base); returns their force rows."""
    spec = t.spec
    k_y = _required(spec.fastener_lateral_stiffness, "track.fastener.lateral_stiffness",
                    "the fasteners' lateral stiffness")
    rates = {"K": np.array([spec.fastener_stiffness, k_y, g.fastener_roll_stiffness]),
             "C": np.array([spec.fastener_damping, spec.fastener_lateral_damping or 0.0,
                            g.fastener_roll_damping])}
    index = {round(x, 6): i for i, x in enumerate(t.rail_x)}
    top_z = None if spec.slab is None else -spec.slab.thickness / 2
    out = _ForceRows(("vertical", "lateral", "roll"))
    for x, left_node, bottom in zip(t.fast_x, t.fast_top, t.fast_bottom):
        nodes = {"left": left_node, "right": right[index[round(x, 6)]]}
        for side, node in nodes.items():
            seat = None if bottom < 0 else (rail_y[side], top_z)
            dofs = _section(b, node) + ([] if bottom < 0 else _section(b, bottom))
            B = fastener_motion(g.rail_foot_depth, seat)
            for key, values in rates.items():
                b.add(key, dofs, fastener_matrix(values, g.rail_foot_depth, seat))
            out.add(x, rail_y[side], side, dofs, B, rates)
    return out


def _isolator_rows(t: _Track, g: SpatialTrackGeometry) -> list[tuple[float, int, int, tuple,
                                                                     float, float, float, float]]:
    """(x, slab node, girder node (-1: rigid foundation), lateral positions, k_z, c_z, k_y, c_y)
    of every support row and side isolator group: ``_add_slabs`` lists per slab its rows, then
    (with side isolators) the two slab ends; ``_add_viaduct`` sets the girder nodes."""
    spec, sup = t.spec, t.spec.support
    n_rows = len(centred_offsets(spec.slab.length, sup.spacing, sup.end_offset))
    side = bool(spec.side_isolator_stiffness or spec.side_isolator_damping)
    per_slab = n_rows + (2 if side else 0)
    if len(t.isolators) != per_slab * len(t.slabs):
        raise RuntimeError("isolator list of _add_slabs not in the expected order")
    row = ("isolator_lateral_positions", sup.lateral_stiffness or 0.0,
           sup.lateral_damping or 0.0)
    ends = ("side_isolator_lateral_positions", spec.side_isolator_lateral_stiffness or 0.0,
            spec.side_isolator_lateral_damping or 0.0)
    out = []
    for i, (x, node, bottom, k, c) in enumerate(t.isolators):
        key, k_y, c_y = row if i % per_slab < n_rows else ends
        ys = getattr(g, key)
        if not ys:
            raise CaseError("the spatial track needs the lateral positions (m) of the isolators",
                            key=key)
        out.append((x, node, bottom, ys, k, c, k_y, c_y))
    return out


def _add_points(b: MatrixBuilder, out: _ForceRows, x: float, nodes: tuple[int, int],
                ys: tuple[float, ...], depths: tuple[float, float | None],
                rates: tuple[float, float, float, float]) -> None:
    """A group of isolators (or bearings) of rates (k_z, c_z, k_y, c_y) shared equally among
    its lateral positions ``ys`` (m) at x (m): between the carried node ``nodes[0]`` (its force
    point ``depths[0]`` m below the section's axis) and the carrying girder node ``nodes[1]``
    (``depths[1]`` m; node -1: the rigid foundation)."""
    top, bottom = nodes
    n = len(ys)
    k, c, k_y, c_y = rates
    values = {"K": np.array([k / n, k_y / n, 0.0]), "C": np.array([c / n, c_y / n, 0.0])}
    for y in ys:
        base = None if bottom < 0 else (y, depths[1])
        dofs = _section(b, top) + ([] if bottom < 0 else _section(b, bottom))
        for key, v in values.items():
            b.add(key, dofs, isolator_matrix(v[0], v[1], (y, depths[0]), base))
        out.add(x, y, "", dofs, isolator_motion((y, depths[0]), base), values)


def _add_isolators(b: MatrixBuilder, t: _Track, g: SpatialTrackGeometry) -> _ForceRows:
    """Isolators under each slab at their lateral positions to the rigid foundation or the
    girder below (the same force point in the girder's section: ``slab_underside_height`` +
    thickness/2 - depth above its axis), the group's rates shared equally (their own rotational
    stiffness neglected); returns their force rows."""
    half = t.spec.slab.thickness / 2
    depth = half if g.isolator_depth is None else g.isolator_depth
    girder_depth = None if g.girder is None else -(g.girder.slab_underside_height + half - depth)
    out = _ForceRows(("vertical", "lateral"))
    for x, node, bottom, ys, k, c, k_y, c_y in _isolator_rows(t, g):
        _add_points(b, out, x, (node, bottom), ys, (depth, girder_depth), (k, c, k_y, c_y))
    return out


def _add_girders(b: MatrixBuilder, t: _Track, g: SpatialTrackGeometry) -> _ForceRows:
    """The viaduct: the vertical model's spans (``_add_viaduct``: mesh at the slab nodes above,
    <= 1 m, vertical Hermite beams, a bearing at each span end, the isolators set onto the
    girder) plus lateral bending and torsion of each span (loss factor at its first simply
    supported lateral mode, omega = (pi/L)^2 sqrt(EI_z/m) (Blevins 1979, Table 8-1), and first
    torsional mode of the shaft held against roll at both ends, omega = (pi/L) sqrt(GJ/(rho I_p))
    (wave equation GJ phi'' = rho I_p phi_tt, phi = 0 at x = 0, L)), and the bearings at
    their lateral positions with vertical and lateral rates (lateral force at ``bearing_depth``
    below the girder's centroid) to the rigid piers. Returns the bearings' force rows."""
    via, gs = t.spec.viaduct, g.girder
    if gs is None:
        raise CaseError("the spatial track on a viaduct needs the girder's lateral bending, "
                        "torsion and bearing data", key="foundation.lateral_second_moment")
    _add_viaduct(b, t)
    m, L = via.mass_per_length, via.span
    w_lat = (math.pi / L) ** 2 * math.sqrt(gs.lateral_bending_stiffness / m)
    w_tor = math.pi / L * math.sqrt(gs.torsion_stiffness / gs.polar_inertia)
    for ids, pts in t.bridge:
        _add_beam(b, ids, pts, gs.lateral_bending_stiffness, m, via.loss_factor, w_lat,
                  direction="lateral", layer=GIRDER)
        _add_torsion(b, ids, pts, gs.torsion_stiffness, gs.polar_inertia, via.loss_factor, w_tor,
                     GIRDER)
    out = _ForceRows(("vertical", "lateral"))
    for x, node, _, k, c in t.bearings:
        _add_points(b, out, x, (node, -1), gs.bearing_lateral_positions, (gs.bearing_depth, None),
                    (k, c, gs.bearing_lateral_stiffness, gs.bearing_lateral_damping))
    return out


def build_spatial_track(spec: TrackSpec, min_length: float,
                        geometry: SpatialTrackGeometry) -> SpatialTrackSystem:
    """Assemble the spatial track of at least ``min_length`` (m) from the WHOLE-track ``spec``
    (:func:`fstcheck.track.track_spec_from_case`, ``rails`` = 2) and the cross-section
    ``geometry``. Slab beds on discrete isolators and monolithic beds; the length is rounded up to
    whole cells as in the vertical model."""
    if spec.rails != 2:
        raise ValueError("build_spatial_track needs the whole track (TrackSpec.rails = 2)")
    if spec.viaduct is not None and spec.slab is None:
        raise CaseError("the spatial track models a viaduct under a slab bed only", key="track.type")
    if spec.slab is not None and spec.support.kind != "discrete":
        raise CaseError("the spatial track models discrete isolators only", key="track.support.kind")
    s = rail_centre_distance(spec.gauge) if geometry.rail_centre_distance is None \
        else geometry.rail_centre_distance
    rail_y = {"left": -s / 2, "right": s / 2}
    b = MatrixBuilder(SPATIAL_DOFS)
    t = _place(spec, min_length)
    right = _add_rails(b, t, geometry)
    isolators = _ForceRows(("vertical", "lateral"))
    bearings = None
    if spec.slab is not None:
        _add_slabs(b, t)
        _add_slab_directions(b, t, geometry)
        if spec.viaduct is not None:
            bearings = _add_girders(b, t, geometry)
        isolators = _add_isolators(b, t, geometry)
    fasteners = _add_fasteners(b, t, geometry, right, rail_y)
    mats, first = b.finish()
    n = mats["K"].shape[0]
    nodes = {RAIL_LEFT: t.rail_nodes, RAIL_RIGHT: right, SLAB: [i for ids in t.slab_ids for i in ids]}
    if t.bridge:
        nodes[GIRDER] = [i for ids, _ in t.bridge for i in ids]

    def dofs_of(layer: int, ids: list[int]) -> dict[str, np.ndarray]:
        return {name: first[np.asarray(ids, int)] + b.layout.local(layer, name)
                for name in b.layout.names(layer)}

    dof_map = {_LAYERS[layer]: dofs_of(layer, ids) for layer, ids in nodes.items()}
    return SpatialTrackSystem(
        spec=spec, geometry=geometry, length=t.length, M=mats["M"], C=mats["C"], K=mats["K"],
        layout=b.layout, dof_map=dof_map, rail_x=t.rail_x, slab_x=list(t.slab_x),
        slab_dofs=[dofs_of(SLAB, ids) for ids in t.slab_ids], fastener_x=np.asarray(t.fast_x),
        isolator_x=np.array(isolators.x), rail_y=rail_y, fasteners=fasteners.finish(first, n),
        isolators=isolators.finish(first, n), notes=list(t.notes), period=t.period,
        n_cells=t.n_cells, girder_x=[pts for _, pts in t.bridge],
        girder_dofs=[dofs_of(GIRDER, ids) for ids, _ in t.bridge],
        bearings=None if bearings is None else bearings.finish(first, n))
