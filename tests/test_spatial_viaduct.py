"""The viaduct girder of the spatial track: a span alone against the beam and shaft closed forms,
and the spatial track on the seed 000 viaduct against the vertical model.

Girder alone (the girder builder of :mod:`fstcheck.track.spatial_assemble` on one 24 m span of
the seed 000 girder, 1 m elements): static midspan deflections P L^3/(48 EI) + P/(2 k) in both
bending planes (Euler-Bernoulli beam, Timoshenko & Gere (1972); k the span end's bearings) and
the torsion angle T L/(4 GJ) + T/(2 k_z b^2) of a midspan torque with the ends held by the
bearing pairs (St Venant torsion, Timoshenko & Goodier (1970) §109); first frequencies of the
simply supported span (pi/L)^2 sqrt(EI/m) (Blevins (1979) Table 8-1) and (pi/L) sqrt(GJ/rho I_p)
(wave equation of the shaft held against roll at both ends).
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from fstcheck.case import load_case
from fstcheck.errors import CaseError
from fstcheck.results import ChannelKey
from fstcheck.solve.spatial.coupled_setup import rail_dof_table, sensor_rows
from fstcheck.solve.spatial.coupled_types import TrackSensor
from fstcheck.track import build_track, one_rail_share, track_spec_from_case
from fstcheck.track.assemble import _Track
from fstcheck.track.dofs import MatrixBuilder
from fstcheck.track.spatial_assemble import GIRDER, SPATIAL_DOFS, _add_girders, build_spatial_track
from fstcheck.track.spatial_case import spatial_track_geometry
from fstcheck.track.spatial_system import GirderSection, SpatialTrackGeometry
from fstcheck.track.spec import RailSpec, TrackSpec, ViaductSpec

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "seed000-viaduct-light-fst.toml"

#: The seed 000 girder (Table 1: E 36 GPa, A 2.308 m^2, I 0.4558 m^4, 2500 kg/m^3); its lateral
#: and torsion data are ILLUSTRATIVE (the paper's model is vertical): I_z 3.0 m^4, J 0.9 m^4,
#: nu 0.2; bearings at y = +-1 m, lateral force at the centroid (depth 0) in the girder tests.
E, AREA, I_Y, RHO = 36e9, 2.308, 0.4558, 2500.0
I_Z, J, NU, B = 3.0, 0.9, 0.2, 1.0
G = E / (2 * (1 + NU))
M_PER_L, RHO_IP = RHO * AREA, RHO * (I_Y + I_Z)

#: Spatial keys added to the seed 000 case (illustrative, see above); fastener and isolator
#: lateral rates of seed 002 Table 2 and §3.3 (20 MN/m per fastener, 9.8 kN/mm per isolator).
SPATIAL_KEYS = f'''
[track.rail]
profile = "uic60"

[track.fastener]
lateral_stiffness = "20 MN/m"

[track.support]
lateral_stiffness = "9.8 kN/mm"

[foundation]
lateral_second_moment = "{I_Z} m^4"
torsion_constant = "{J} m^4"
bearing_lateral_positions = ["-{B} m", "{B} m"]
bearing_lateral_stiffness = "300 MN/m"
bearing_depth = "1.0 m"
slab_underside_height = "0.8 m"
'''


def _girder(L: float, k_z: float, k_y: float, depth: float = 0.0):
    """One span alone: the spatial builder's girder (vertical model's mesh, <= 1 m elements) on
    its bearings, no track above. Returns (builder matrices, first DOFs, node ids, x)."""
    via = ViaductSpec(span=L, EI=E * I_Y, mass_per_length=M_PER_L, bearing_stiffness=k_z,
                      bearing_damping=0.0)
    spec = TrackSpec(bed="steel-spring-fst", rail=RailSpec(EI=1.0, mass_per_length=1.0),
                     fastener_spacing=0.6, fastener_stiffness=1.0, fastener_damping=0.0,
                     viaduct=via, rails=2)
    section = GirderSection(lateral_bending_stiffness=E * I_Z, torsion_stiffness=G * J,
                            polar_inertia=RHO_IP, bearing_lateral_positions=(-B, B),
                            bearing_lateral_stiffness=k_y, bearing_depth=depth)
    geometry = SpatialTrackGeometry(rail_foot_depth=0.05, rail_head_height=0.1,
                                    rail_polar_inertia=1.0, fastener_roll_stiffness=0.0,
                                    girder=section)
    t = _Track(spec, L, L, 1, np.zeros(0), np.zeros((0, 2)), span_bounds=np.array([0.0, L]))
    b = MatrixBuilder(SPATIAL_DOFS)
    _add_girders(b, t, geometry)
    mats, first = b.finish()
    ids, x = t.bridge[0]
    return mats, first, ids, x


def _dof(first, ids, x, at: float, name: str) -> int:
    node = ids[int(np.argmin(np.abs(x - at)))]
    return int(first[node] + SPATIAL_DOFS.local(GIRDER, name))


def test_girder_static_midspan_deflections_and_torsion():
    """Exact for nodal loads (Hermite bending and linear torsion elements reproduce the beam and
    shaft nodally): relative error < 1e-9 (measured ~1e-13), bearings' compliance included."""
    L, k_z, k_y, P, T = 24.0, 3.39e9, 3.0e8, 1.0e5, 1.0e5
    mats, first, ids, x = _girder(L, k_z, k_y)
    K = mats["K"].tocsc()
    cases = (("w", P, P * L ** 3 / (48 * E * I_Y) + P / (2 * k_z)),
             ("v", P, P * L ** 3 / (48 * E * I_Z) + P / (2 * k_y)),
             ("phi", T, T * L / (4 * G * J) + T / 2 / (k_z * B * B)))
    for name, load, expected in cases:
        f = np.zeros(K.shape[0])
        f[_dof(first, ids, x, L / 2, name)] = load
        u = sla.spsolve(K, f)
        got = u[_dof(first, ids, x, L / 2, name)]
        print(f"\n{name}: {got:.9e} vs {expected:.9e}")
        assert got == pytest.approx(expected, rel=1e-9)


def test_bearings_lateral_force_below_the_centroid_rolls_the_girder():
    """Bearings' lateral force ``bearing_depth`` d = 1 m below the centroid, lateral load P at
    midspan at the centroid: each end carries P/2 at depth d, a torque (P/2) d that the bearing
    pair holds by k_z b^2 phi (no torque along the span, phi uniform): phi = P d/(2 k_z b^2),
    v_mid = P L^3/(48 EI_z) + P/(2 k_y) + phi d (statics, u_y = v - phi z at the bearing seat).
    Exact nodally: 1e-9 relative (measured ~1e-13)."""
    L, k_z, k_y, P, d = 24.0, 3.39e9, 3.0e8, 1.0e5, 1.0
    mats, first, ids, x = _girder(L, k_z, k_y, depth=d)
    f = np.zeros(mats["K"].shape[0])
    f[_dof(first, ids, x, L / 2, "v")] = P
    u = sla.spsolve(mats["K"].tocsc(), f)
    phi = P * d / (2 * k_z * B * B)
    v_mid = P * L ** 3 / (48 * E * I_Z) + P / (2 * k_y) + phi * d
    for at in (0.0, L / 2, L):
        assert u[_dof(first, ids, x, at, "phi")] == pytest.approx(phi, rel=1e-9)
    assert u[_dof(first, ids, x, L / 2, "v")] == pytest.approx(v_mid, rel=1e-9)


def test_girder_first_frequencies_against_the_closed_forms():
    """Near-rigid bearings (1e14 N/m): first vertical, lateral and torsional frequencies of the
    simply supported span. Bending (Hermite cubic, 1 m elements on 24 m): measured -3e-8
    vertical, -1.3e-6 lateral (the bearings' finite 1e14 N/m), bound 1e-5; torsion (linear
    elements, consistent mass): the element's dispersion omega_h/omega = 1 + (pi h/L)^2/24 to
    leading order (+7.1e-4 at h = 1 m; measured +7.03e-4), asserted within 2 % of that value and
    the whole error below 1e-3."""
    L = 24.0
    mats, first, ids, x = _girder(L, 1e14, 1e14)
    w2 = la.eigh(mats["K"].toarray(), mats["M"].toarray(), eigvals_only=True)
    omega = np.sqrt(w2[w2 > 0])
    closed = {"vertical": (math.pi / L) ** 2 * math.sqrt(E * I_Y / M_PER_L),
              "lateral": (math.pi / L) ** 2 * math.sqrt(E * I_Z / M_PER_L),
              "torsion": math.pi / L * math.sqrt(G * J / RHO_IP)}
    for name, w0 in closed.items():
        nearest = float(omega[np.argmin(np.abs(omega - w0))])
        err = nearest / w0 - 1
        print(f"\n{name}: {nearest / (2 * math.pi):.6f} Hz vs {w0 / (2 * math.pi):.6f} Hz, {err:+.2e}")
        if name == "torsion":
            disp = (math.pi * 1.0 / L) ** 2 / 24
            assert err == pytest.approx(disp, rel=0.02)
            assert 0 < err < 1e-3
        else:
            assert abs(err) < 1e-5


def _case_spec(tmp_path: Path):
    path = tmp_path / "viaduct-spatial.toml"
    path.write_text(f'extends = "{CASE.as_posix()}"\nschema = 1\nname = "v"\n{SPATIAL_KEYS}',
                    encoding="utf-8")
    case = load_case(path)
    return case, track_spec_from_case(case.track, case.foundation, case.run)


def _scaled_solve(A, f: np.ndarray) -> np.ndarray:
    """Sparse solve after symmetric diagonal scaling D A D, D = |diag A|^-1/2 (the stiff girder
    and slab against the soft rail, rotations against translations)."""
    d = 1.0 / np.sqrt(np.abs(A.diagonal()))
    D = sp.diags(d)
    return d * sla.spsolve((D @ A @ D).tocsc(), d * f)


#: Tolerance (of the largest displacement) per frequency: the stiff girder under the soft rail
#: makes the dynamic stiffness ill-conditioned (cond 4e12 at 4 Hz, 9e11 at 10 Hz), where the
#: vertical model's own solution moves by 1.4e-9 and 2.1e-9 between two sparse solvers (scaled
#: or not); measured spatial - vertical: < 1e-12 static, 7.3e-10 at 4 Hz, 5.1e-9 at 10 Hz,
#: 1.2e-11 at 63 Hz.
_VERTICAL_TOL = {0.0: 1e-9, 4.0: 5e-9, 10.0: 2e-8, 63.0: 1e-9}


@pytest.mark.parametrize("freq_hz", [0.0, 4.0, 10.0, 63.0])
def test_viaduct_vertical_part_reproduces_the_vertical_model(tmp_path, freq_hz):
    """Seed 000 track on its viaduct, equal vertical loads on both rails above the middle span:
    rail, slab and girder vertical receptance equal the vertical model's (one rail's share, same
    mesh and bearings) within :data:`_VERTICAL_TOL` of the largest displacement; the lateral and
    roll DOFs stay at round-off. Static, at the girder's first mode (~4.2 Hz), the slab on
    springs (~10 Hz) and 63 Hz."""
    case, whole = _case_spec(tmp_path)
    ts = build_spatial_track(whole, 60.0, spatial_track_geometry(case))
    tv = build_track(one_rail_share(whole), 60.0)
    x0 = 37.5 + 0.13
    f_s = ts.rail_head_load_vector("left", x0, 1e5, 0.0) + ts.rail_head_load_vector("right", x0,
                                                                                    1e5, 0.0)
    f_v = tv.rail_load_vector(np.array([x0]), np.array([1e5]))
    w = 2 * np.pi * freq_hz
    u_s = _scaled_solve(ts.K - w * w * ts.M + 1j * w * ts.C, f_s)
    u_v = _scaled_solve(tv.K - w * w * tv.M + 1j * w * tv.C, f_v)
    scale = np.max(np.abs(u_v)) * _VERTICAL_TOL[freq_hz]
    pairs = [(ts.rail_dofs(side)[d], tv.dof_map["rail"][d]) for side in ("left", "right")
             for d in ("w", "theta")]
    pairs += [(ts.dof_map["slab"]["w"], tv.dof_map["slab"]["w"]),
              (ts.dof_map["girder"]["w"], tv.dof_map["bridge"]["w"]),
              (ts.dof_map["girder"]["theta"], tv.dof_map["bridge"]["theta"])]
    for spatial, vertical in pairs:
        np.testing.assert_allclose(u_s[spatial], u_v[vertical], rtol=0, atol=scale)
    for layer in ("rail_left", "rail_right", "slab", "girder"):
        for dof in ("v", "psi", "phi"):
            assert np.max(np.abs(u_s[ts.dof_map[layer][dof]])) < scale
    girder = np.max(np.abs(u_s[ts.dof_map["girder"]["w"]]))
    print(f"\n{freq_hz} Hz: rail {np.max(np.abs(u_v)):.3e} m, girder {girder:.3e} m")
    if freq_hz == 0.0:  # statically the girder takes part (not a detached layer): ~30 %
        assert girder > 0.1 * np.max(np.abs(u_v))


def test_isolators_and_bearings_carry_the_load_and_are_free_under_rigid_motion(tmp_path):
    """Statics of the whole structure: under a vertical and a lateral load on the rails the
    isolators' and the bearings' forces each sum to the loads (equilibrium; within 1e-6, measured
    2.4e-7: the bearing forces are 3.4e9 N/m times girder displacements of a system of condition
    ~1e12); a common rigid motion (translation and roll about the track centre line) of slab and
    girder strains no isolator (round-off, 1e-9 of the loaded forces)."""
    case, whole = _case_spec(tmp_path)
    ts = build_spatial_track(whole, 60.0, spatial_track_geometry(case))
    x0 = 37.5 + 0.13
    f = ts.rail_head_load_vector("left", x0, 1e5, 2e4) + ts.rail_head_load_vector("right", x0,
                                                                                  1e5, 2e4)
    u = _scaled_solve(ts.K, f)
    bearing = ts.bearings.forces(u)
    np.testing.assert_allclose(bearing.sum(axis=0), [2e5, 4e4], rtol=1e-6)
    iso = ts.isolators.forces(u)
    np.testing.assert_allclose(iso.sum(axis=0), [2e5, 4e4], rtol=1e-6)
    # rigid roll phi about the girder's axis: the slab's axis, h = 0.8 + 0.25/2 m above it,
    # moves laterally by phi h more (u_y = -phi z, z down)
    rigid = np.zeros(ts.n_dofs)
    phi, h = 3e-4, 0.8 + 0.125
    for layer, v in (("slab", 2e-3 + phi * h), ("girder", 2e-3)):
        d = ts.dof_map[layer]
        rigid[d["w"]], rigid[d["v"]], rigid[d["phi"]] = 1e-3, v, phi
    assert np.max(np.abs(ts.isolators.forces(rigid))) < 1e-9 * np.max(np.abs(iso))


def test_missing_girder_keys_name_the_key(tmp_path):
    """A viaduct case run spatially without the girder's lateral data: CaseError naming the key
    (exit 2); one bearing position cannot hold the girder's torsion."""
    path = tmp_path / "bare.toml"
    path.write_text(f'extends = "{CASE.as_posix()}"\nschema = 1\nname = "v"\n'
                    '[track.fastener]\nlateral_stiffness = "20 MN/m"\n', encoding="utf-8")
    with pytest.raises(CaseError, match="foundation.lateral_second_moment"):
        spatial_track_geometry(load_case(path))
    case, _ = _case_spec(tmp_path)
    one = case.foundation.model_copy(update={"bearing_lateral_positions": [0.0, 0.0]})
    with pytest.raises(CaseError, match="foundation.bearing_lateral_positions"):
        spatial_track_geometry(case.model_copy(update={"foundation": one}))


def test_deck_relative_sensor_is_the_rail_minus_the_girder_point_below(tmp_path):
    """The deck-relative rail sensor row (:func:`fstcheck.solve.spatial.coupled_setup.sensor_rows`)
    under a load on the left rail only (the girder rolls): the rail head's vertical displacement
    minus the girder's w + phi y at the rail's y, read at a girder node (exact, 1e-12 relative)."""
    case, whole = _case_spec(tmp_path)
    ts = build_spatial_track(whole, 60.0, spatial_track_geometry(case))
    x0 = float(ts.fastener_x[np.argmin(np.abs(ts.fastener_x - 37.5))])
    u = _scaled_solve(ts.K, ts.rail_head_load_vector("left", x0, 1e5, 0.0))
    sensor = TrackSensor("rail", "vertical", x0, "left", ChannelKey("deck_rel_rail_disp"),
                         relative_to_girder=True)
    ptr, idx, wts = sensor_rows(ts, rail_dof_table(ts), (sensor,))
    got = float(wts[ptr[0]:ptr[1]] @ u[idx[ptr[0]:ptr[1]]])
    span = next(k for k, xs in enumerate(ts.girder_x) if xs[0] <= x0 <= xs[-1])
    j = int(np.argmin(np.abs(ts.girder_x[span] - x0)))
    assert abs(ts.girder_x[span][j] - x0) < 1e-9
    d = ts.girder_dofs[span]
    below = u[d["w"][j]] + ts.rail_y["left"] * u[d["phi"][j]]
    expected = ts.rail_head_displacement(u, "left", x0)[0] - below
    assert abs(u[d["phi"][j]]) > 1e-6 * abs(below)  # the girder does roll under this load
    assert got == pytest.approx(expected, rel=1e-12)
