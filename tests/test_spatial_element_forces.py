"""Element forces of the spatial track as the coupled solver's maxima read them
(fstcheck.solve.spatial.coupled_setup.element_groups / group_elements), against track statics.

References: static equilibrium of the rails and of the slabs (Timoshenko & Gere (1972): the
support reactions of a structure on springs sum to the applied load), with the wheel loads
standing on the seed 002 4.8 m track; the vertical model's element definitions (one fastener of
one rail, one rail's share of an isolator row, one rail's share of a slab's support force), as
hand-counted weights.
"""
from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from fstcheck.case import load_case
from fstcheck.solve.spatial.coupled_setup import _rail_side_weights, element_groups, group_elements
from fstcheck.track import track_spec_from_case
from fstcheck.track.spatial_assemble import build_spatial_track

from spatial_case_fixtures import CASE_48, GEOMETRY

P = 70.0e3  # static wheel load, N


@pytest.fixture(scope="module")
def track():
    case = load_case(CASE_48)
    return build_spatial_track(track_spec_from_case(case.track, case.foundation, case.run), 20.0,
                               GEOMETRY)


def _static_forces(track, loads: dict[str, float], x: float) -> dict[str, np.ndarray]:
    """Each group's element forces (N) of the static state K u = f under vertical loads (N,
    + down) on the rails' nodes nearest x (m): the element rows of the kernel's maxima times u."""
    f = np.zeros(track.n_dofs)
    node = int(np.argmin(np.abs(track.rail_x - x)))
    for side, load in loads.items():
        f[track.rail_dofs(side)["w"][node]] += load
    u = spla.spsolve(sp.csc_matrix(track.K), f)
    names, gptr, _, ptr, idx, k, _, _ = element_groups(track, (0.0, track.length))
    per_element = np.add.reduceat(k * u[idx], ptr[:-1])
    return {name: per_element[gptr[g]:gptr[g + 1]] for g, name in enumerate(names)}


def test_standing_wheels_load_equals_the_sum_of_element_forces(track):
    """Two wheels of P = 70 kN standing on both rails above a fastener in the middle of the
    20 m track: the fastener forces of both rails, the half-row isolator forces and the
    half-slab foundation forces each sum to 2 P within 1e-10 (static equilibrium, compression
    positive; measured 1.0e-14, 6.0e-13, 6.0e-13: round-off of the sparse solve), the left and
    right halves carry P each (symmetry, within 1e-12 P; measured 6e-15), and the fastener under
    the load carries a share of P as a rail on elastic supports does (measured 0.363 P; seed 002
    4.8 m track, 30 kN/mm fasteners at 0.6 m)."""
    x = track.fastener_x[np.argmin(np.abs(track.fastener_x - 0.5 * track.length))]
    forces = _static_forces(track, {"left": P, "right": P}, float(x))
    for name in ("fastener_vertical", "isolator_vertical", "foundation_vertical"):
        assert forces[name].sum() == pytest.approx(2 * P, rel=1e-10), name
        left, right = forces[name][0::2], forces[name][1::2]
        assert np.abs(left - right).max() < 1e-12 * P, name
    share = forces["fastener_vertical"].max() / P
    print(f"largest fastener force {share:.3f} P")
    assert 0.3 < share < 0.45


def test_one_loaded_rail_keeps_its_load_on_its_fasteners(track):
    """One wheel (P) on the left rail only: the left rail's fasteners carry P and the right
    rail's none (each rail's vertical equilibrium, within 1e-10 P; measured 1.3e-14, 8.6e-16);
    the slab's isolators carry P in all (measured 6.4e-13), more of it on the loaded side."""
    forces = _static_forces(track, {"left": P}, 0.5 * track.length)
    fasteners = forces["fastener_vertical"]
    side = track.fasteners.side
    assert fasteners[side == "left"].sum() == pytest.approx(P, rel=1e-10)
    assert abs(fasteners[side == "right"].sum()) < 1e-10 * P
    isolators = forces["isolator_vertical"]
    assert isolators.sum() == pytest.approx(P, rel=1e-10)
    assert isolators[0::2].sum() > isolators[1::2].sum()


def test_half_row_and_half_slab_weights(track):
    """group_elements on the seed 002 layout (two isolators per row at y = -+1 m, two side
    isolators per slab end): a half row is one isolator (weights of 1, one per row), a half slab
    the isolators of its side (3 rows + 2 ends = 5 per side) at the slab centre; an isolator on
    the centre line is shared 1/2 to each side."""
    x, W = group_elements(track, "isolators", "half_row")
    assert W.shape[0] == len(track.isolators) and np.allclose(W.sum(axis=1), 1.0)
    xs, Ws = group_elements(track, "isolators", "half_slab")
    assert W.shape[1] == Ws.shape[1] and np.allclose(Ws.sum(axis=1), 5.0)
    centres = [0.5 * (p[0] + p[-1]) for p in track.slab_x]
    assert np.allclose(xs, np.repeat(centres, 2))
    assert _rail_side_weights(np.array([-1.1, 0.0, 1.1])).tolist() == [[1, 0], [0.5, 0.5], [0, 1]]
