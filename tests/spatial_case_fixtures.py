"""A cut-down seed 002 case for the spatial model's case -> model -> channels tests.

The 4.8 m slab case of seed 002 with a 30 m evaluation after a 20 m lead-in and its five
conditions, the curves' entry and exit transitions cut from the case's assumed 100 m to 10 m (so
that a circular curve remains in the short run). The contact geometry is the case's own (stated
again here): the S1002 wheel on the UIC60 rail of the Manchester contact benchmark (Shackleton &
Iwnicki (2008)), a stand-in for the paper's LMA wheel on CHN60 rail whose coordinates are not
shipped.
"""
from __future__ import annotations

from pathlib import Path

from fstcheck.case import Case, load_case
from fstcheck.track.spatial_system import SpatialTrackGeometry

ROOT = Path(__file__).resolve().parents[1]
CASE_48 = ROOT / "cases" / "seed002-crh6-fst-4.8m.toml"

#: illustrative cross-section data of the CHN60 rail on the seed 002 track (the values of
#: tests/test_track_spatial.py): heights, rho I_p, pad roll rate k_z b^2/12, G J
GEOMETRY = SpatialTrackGeometry(rail_foot_depth=0.05, rail_head_height=0.126,
                                rail_polar_inertia=7830 * (3.217e-5 + 5.24e-6),
                                fastener_roll_stiffness=5.6e4,
                                rail_torsion_stiffness=205.9e9 / 2.6 * 2.15e-6,
                                isolator_lateral_positions=(-1.0, 1.0),
                                side_isolator_lateral_positions=(-1.0, 1.0))


#: the seed 002 conditions (section 4.1) with 10 m transitions: a short run keeps a circular curve
CONDITIONS = "".join(
    f'[[condition]]\nname = "{name}"\nspeed = "{speed} km/h"\n' + (
        f'curve_radius = "{radius} m"\ncant = "{cant} mm"\ntransition_length = "10 m"\n' if radius else "")
    for name, speed, radius, cant in (("straight-140", 140, None, None), ("straight-160", 160, None, None),
                                      ("straight-200", 200, None, None), ("curve-140", 140, 1100, 120),
                                      ("curve-160", 160, 1500, 110)))


def short_spatial_case_file(tmp_path: Path, run: str = "", extra: str = "",
                            conditions: str = CONDITIONS, name: str = "short-spatial") -> Path:
    """The cut-down seed 002 4.8 m case file ``tmp_path/<name>.toml`` (``run`` lines replace the
    [run] table's body, ``conditions`` the five conditions, ``extra`` is appended)."""
    text = f'''extends = "{CASE_48.as_posix()}"
schema = 1
name = "seed002-4.8m-{name}"

[vehicle]
wheel_profile = "s1002"
flange_back_distance = "1360 mm"
rolling_circle_span = "1500 mm"

[track.rail]
profile = "uic60"

{conditions}
[run]
{run or 'distance = "30 m"' + chr(10) + 'lead_in = "20 m"'}
{extra}
'''
    path = tmp_path / f"{name}.toml"
    path.write_text(text, encoding="utf-8")
    return path


def short_spatial_case(tmp_path: Path, run: str = "", extra: str = "") -> Case:
    """The cut-down seed 002 4.8 m case, loaded (:func:`short_spatial_case_file`)."""
    return load_case(short_spatial_case_file(tmp_path, run, extra))


def window_against_full_track(case_file: Path, overrides: dict, pick) -> tuple[dict, dict]:
    """``run_case`` of the condition ``pick(case)`` of ``case_file`` (with ``overrides``) on the
    moving window and on the full track: (indicator values by window flag, DOFs by window
    flag); asserts that each run used the window it was given."""
    from fstcheck.pipeline import run_case

    values, dofs = {}, {}
    for window in (True, False):
        case = load_case(case_file, overrides={**overrides, "run.moving_window": window})
        (cond,) = run_case(case, conditions=[pick(case)]).conditions
        assert cond.solver.extra["moving_window"] is window
        dofs[window] = cond.solver.dofs
        values[window] = {i.id: i.value for i in cond.indicators if i.value is not None}
    return values, dofs


def assert_window_tolerance(values: dict) -> None:
    """The moving window's documented accuracy against the full track, indicator by indicator:
    rail acceleration RMS 1 %, fastener / isolator / foundation force 1e-4 (their static part is
    solved on the window's own stiffness), every other indicator 1e-5 (relative)."""
    errors = {ind: values[True][ind] / full - 1.0 for ind, full in values[False].items() if full}
    print("window vs full track, relative:", {k: f"{e:+.1e}" for k, e in errors.items()})
    for ind, error in errors.items():
        rail_rms = ind.startswith("rail_") and ind.endswith("acceleration_rms")
        element = ind in ("fastener_force", "isolator_force", "foundation_force")
        assert abs(error) < (0.01 if rail_rms else 1e-4 if element else 1e-5), ind
