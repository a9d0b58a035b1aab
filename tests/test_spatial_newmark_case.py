"""`run.integrator = "newmark"` with the spatial model through the command line: the run uses the
Newmark car (the JSON's solver block says so) and its indicators agree with Zhai's."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from fstcheck.cli import main
from spatial_case_fixtures import short_spatial_case_file


def _case(tmp_path: Path, integrator: str) -> Path:
    """The cut-down seed 002 4.8 m case (tests/spatial_case_fixtures.py), its straight-140
    condition only, 15 m after a 10 m lead-in on the spatial model."""
    return short_spatial_case_file(
        tmp_path, run=f'distance = "15 m"\nlead_in = "10 m"\nmodel = "spatial"\n'
                      f'integrator = "{integrator}"',
        conditions='[[condition]]\nname = "straight-140"\nspeed = "140 km/h"\n', name=integrator)


@pytest.mark.slow
def test_newmark_case_runs_and_agrees_with_zhai(tmp_path, capsys):
    """Both integrators on the seed 002 straight-140 condition (US grade 6 irregularity, CRH6):
    the JSON's solver.integrator names each; the indicators computed by both agree: the rail
    accelerations' RMS (band to 2 kHz, where the schemes' high-frequency behaviour differs:
    Zhai's damps, Newmark's does not) within 5e-3 relative (measured -1.7e-3 vertical, -5.5e-4
    lateral), every other indicator within 2e-4 (measured at most 6.2e-5, the wheelset lateral
    force; the coupled solver's Newmark - Zhai difference at 1e-4 s is below 3.4e-4 of the
    wheel forces' range, tests/test_spatial_newmark.py)."""
    values = {}
    for integrator in ("zhai", "newmark"):
        out = tmp_path / f"{integrator}.json"
        rc = main(["run", str(_case(tmp_path, integrator)), "--json", str(out), "--quiet",
                   "--no-cache"])
        assert rc in (0, 1)
        (cond,) = json.loads(out.read_text())["conditions"]
        assert cond["solver"]["model"] == "spatial"
        assert cond["solver"]["integrator"] == integrator
        values[integrator] = {i["id"]: i["value"] for i in cond["indicators"] if i["value"]}
    assert values["zhai"].keys() == values["newmark"].keys()
    errors = {k: values["newmark"][k] / v - 1.0 for k, v in values["zhai"].items()}
    print({k: f"{e:+.1e}" for k, e in errors.items()})
    assert {"derailment_coefficient", "wheelset_lateral_force"} <= errors.keys()
    for ind, e in errors.items():
        rail_rms = ind.startswith("rail_") and ind.endswith("acceleration_rms")
        assert abs(e) < (5e-3 if rail_rms else 2e-4), ind
