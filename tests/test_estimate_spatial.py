"""The spatial model's work estimate (fstcheck.solve.spatial.work), counted from the case values
without building anything, against the spatial track the model builder assembles: track length,
moving window and DOFs exactly equal."""
from __future__ import annotations

from pathlib import Path

import pytest

from fstcheck.case import load_case
from fstcheck.estimate import estimate_case

ROOT = Path(__file__).resolve().parents[1]

#: The lateral track values the spatial track needs and the seed 003/004 cases do not give (the
#: seed 002 values; they change no node, only matrix entries).
_FASTENER = '[track.fastener]\nlateral_stiffness = 2.0e7\n'
_SUPPORT = '[track.support]\nlateral_stiffness = "9.8 kN/mm"\nlateral_positions = ["-1.1 m", "1.1 m"]\n'
SPATIAL_KEYS = {
    "seed002-crh6-fst-3.6m": "",
    "seed002-crh6-fst-4.8m": "",
    "seed003-line5-monolithic": _FASTENER,
    "seed004-line3-monolithic": _FASTENER,
    "seed003-line5-steel-spring-fst": _FASTENER + _SUPPORT,
    "seed004-steel-spring-fst": _FASTENER + _SUPPORT,
}
#: (run.moving_window, run.distance): window forced, full track forced, the default rule
RUNS = [(True, "200 m"), (False, "200 m"), (None, "300 m")]


def _case(tmp_path: Path, name: str, window: bool | None, distance: str):
    ref = ROOT / "cases" / f"{name}.toml"
    flag = "" if window is None else f"moving_window = {str(window).lower()}\n"
    p = tmp_path / f"{name}.toml"
    p.write_text(f'extends = "{ref.as_posix()}"\nschema = 1\nname = "spatial-count"\n'
                 f'{SPATIAL_KEYS[name]}[run]\nmodel = "spatial"\ndistance = "{distance}"\n{flag}')
    return load_case(p)


@pytest.mark.parametrize("window,distance", RUNS, ids=["window", "full-track", "default"])
@pytest.mark.parametrize("name", list(SPATIAL_KEYS))
def test_spatial_count_equals_the_built_track(tmp_path, name, window, distance):
    """Reference: fstcheck.track.spatial_assemble.build_spatial_track of the length that
    fstcheck.solve.spatial.from_case.track_extent gives (the model builder's two steps), its
    n_dofs + the 35-DOF car. Tolerance: none, exact equality of the DOFs, the track length and
    the window choice (measured: equal on all 18 combinations; the seed 003 monolithic window at
    200 m is the one whose built length is one cell longer than the window, 141.0 m for 140.4 m:
    the builder rounds the rounded window up once more)."""
    from fstcheck.model import default_margin
    from fstcheck.solve.spatial.from_case import track_extent
    from fstcheck.track import track_spec_from_case
    from fstcheck.track.spatial_assemble import build_spatial_track
    from fstcheck.track.spatial_case import spatial_track_geometry
    from fstcheck.vehicle import build_vertical_vehicle

    case = _case(tmp_path, name, window, distance)
    spec = track_spec_from_case(case.track, case.foundation, case.run)
    length, used = track_extent(spec, case.run, build_vertical_vehicle(case.vehicle),
                                case.run.track_margin or default_margin(spec))
    track = build_spatial_track(spec, length, spatial_track_geometry(case, None))
    est = estimate_case(case)[0]
    assert est.moving_window == used
    assert est.track_length_m == track.length
    assert est.dofs == track.n_dofs + 35
    if window is not None:
        assert used == window


def test_spatial_estimate_equals_the_built_model(tmp_path):
    """Reference: the whole spatial model (fstcheck.solve.spatial.from_case.build_spatial_model,
    track and car) of the seed 002 4.8 m case on a 200 m moving window: SpatialModel.dofs and
    the track length exactly (measured: 7020 DOFs, 149.42 m, both equal)."""
    from fstcheck.solve.spatial.from_case import build_spatial_model

    case = _case(tmp_path, "seed002-crh6-fst-4.8m", True, "200 m")
    model = build_spatial_model(case, case.conditions[0])
    est = estimate_case(case)[0]
    assert (est.dofs, est.track_length_m, est.moving_window) == (
        model.dofs, model.track.length, model.inputs.moving_window)
    assert est.steps == model.lead_in_steps + model.evaluation_steps


def test_copied_constants_equal_the_builders():
    """The window margins, DOFs per node and car DOFs the count copies (to stay import-free)
    are the builders' own values."""
    from fstcheck.solve.spatial import from_case
    from fstcheck.solve.spatial import work
    from fstcheck.solve.time import timeline
    from fstcheck.track.spatial_assemble import SPATIAL_DOFS
    from fstcheck.vehicle.spatial import build_spatial_vehicle
    from fstcheck.vehicle.spatial_params import spatial_params_from_case

    assert work.WINDOW_FRONT_MARGIN == from_case.WINDOW_FRONT_MARGIN
    assert work.WINDOW_REAR_MARGINS == timeline.WINDOW_REAR_MARGINS
    assert work.WINDOW_FRONT_MARGINS == timeline.WINDOW_FRONT_MARGINS
    assert {SPATIAL_DOFS.count(layer) for layer in SPATIAL_DOFS.directions} == {work.DOFS_PER_NODE}
    case = load_case(ROOT / "cases" / "seed002-crh6-fst-4.8m.toml")
    car = build_spatial_vehicle(spatial_params_from_case(case.vehicle))
    assert car.n_dofs == work.VEHICLE_DOFS


def _viaduct_case(tmp_path: Path, distance: str):
    from test_spatial_viaduct import CASE, SPATIAL_KEYS  # the seed 000 case with girder keys

    p = tmp_path / "viaduct.toml"
    p.write_text(f'extends = "{CASE.as_posix()}"\nschema = 1\nname = "v"\n{SPATIAL_KEYS}\n'
                 f'[run]\nmodel = "spatial"\ndistance = "{distance}"\n', encoding="utf-8")
    return load_case(p)


@pytest.mark.parametrize("distance", ["60 m", "300 m"])
def test_viaduct_count_equals_the_built_track(tmp_path, distance):
    """Reference: build_spatial_track of the seed 000 viaduct (25 m slabs with 0.02 m joints on
    25 m spans, so span ends fall inside slabs further along) with the girder keys of
    tests/test_spatial_viaduct.py: n_dofs + 35, track length, no window. Tolerance: none (exact;
    measured 10 290 and 24 740 DOFs, equal)."""
    from fstcheck.model import default_margin
    from fstcheck.solve.spatial.from_case import track_extent
    from fstcheck.track import track_spec_from_case
    from fstcheck.track.spatial_assemble import build_spatial_track
    from fstcheck.track.spatial_case import spatial_track_geometry
    from fstcheck.vehicle import build_vertical_vehicle

    case = _viaduct_case(tmp_path, distance)
    spec = track_spec_from_case(case.track, case.foundation, case.run)
    length, used = track_extent(spec, case.run, build_vertical_vehicle(case.vehicle),
                                case.run.track_margin or default_margin(spec))
    track = build_spatial_track(spec, length, spatial_track_geometry(case, None))
    est = estimate_case(case)[0]
    assert (est.dofs, est.track_length_m, est.moving_window) == (track.n_dofs + 35, track.length,
                                                                  used)
    assert not used


def test_long_viaduct_is_scaled_from_its_first_cells(tmp_path, monkeypatch):
    """Beyond VIADUCT_EXACT_CELLS the slab and girder nodes are scaled from the cells counted:
    the 300 m seed 000 viaduct (17 cells) scaled from 8 cells against its exact count. Tolerance
    1 % (measured: +0.59 %, the girder span that reaches past the counted cells; 3 cells +2.4 %,
    12 cells +0.22 %: the error falls as one span over the cells counted, 500 by default)."""
    from fstcheck.solve.spatial import work

    case = _viaduct_case(tmp_path, "300 m")
    exact = estimate_case(case)[0].dofs
    monkeypatch.setattr(work, "VIADUCT_EXACT_CELLS", 8)
    scaled = estimate_case(case)[0].dofs
    assert scaled != exact and abs(scaled / exact - 1) < 0.01
