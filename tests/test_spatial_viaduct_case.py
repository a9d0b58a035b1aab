"""The seed 000 viaduct case through the command line with run.model = "spatial", against the
vertical model on the same case.

The case extends cases/seed000-viaduct-light-fst.toml with the spatial model's inputs (the
girder's lateral and torsion data of tests/test_spatial_viaduct.py, illustrative; seed 002
fastener and isolator lateral rates; the S1002 wheel on the UIC60 rail) and the "metro-b" car
(the seed 000 "metro-a" preset has no spatial data), over a short run (10 m lead-in, 25 m
evaluated: the evaluation zone needs more than the car's 20 m; rail_max_frequency 1000 Hz, so
a time step of 1e-4 s: 40 s of CPU for the spatial run, 13 s for the vertical). Both models then run over the
same rail (the vertical model's profile, docs/model.md) and the same track and viaduct; they
differ in the car (10-DOF against 35-DOF with the preset's full suspension) and the contact
(the case's linear 1.38 GN/m spring against the S1002/UIC60 contact layer), which bounds the
agreement; the tolerances are stated per indicator with the measured values.
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from test_spatial_viaduct import CASE, SPATIAL_KEYS

ROOT = Path(__file__).resolve().parents[1]

#: indicator -> relative tolerance of spatial against vertical; measured (extended case, 100 km/h):
#: rail and slab vertical displacement relative to the girder +0.18 % / +0.15 % (absolute
#: 15.33 / 15.32 mm rail), largest wheel load +0.17 %, rail and slab vertical acceleration RMS
#: +1.7 % / +2.2 %. Not asserted (the car models differ, as on the seed 002 track, docs/model.md):
#: car-body vertical acceleration -8.9 %, Sperling W vertical -0.5 %, wheel-load reduction rate
#: -18.6 % (0.0364 against 0.0447).
TOLERANCE = {
    "rail_vertical_displacement": 0.005,
    "slab_vertical_displacement": 0.005,
    "wheel_rail_vertical_force": 0.01,
    "rail_vertical_acceleration_rms": 0.05,
    "slab_vertical_acceleration_rms": 0.05,
}


def _run(tmp_path: Path, model: str) -> dict:
    case = tmp_path / f"{model}.toml"
    case.write_text(f'extends = "{CASE.as_posix()}"\nschema = 1\nname = "seed000-{model}"\n'
                    f'{SPATIAL_KEYS}\n[vehicle]\npreset = "metro-b"\nwheel_profile = "s1002"\n\n'
                    f'[run]\nmodel = "{model}"\nlead_in = "10 m"\ndistance = "25 m"\n'
                    'rail_max_frequency = "1000 Hz"\n',
                    encoding="utf-8")
    out = tmp_path / f"{model}.json"
    proc = subprocess.run([sys.executable, "-m", "fstcheck.cli", "run", str(case), "--no-cache",
                           "--quiet", "--json", str(out)], cwd=ROOT, capture_output=True,
                          text=True, timeout=600)
    # exit 1: the case fails its displacement limits (as the seed 000 case itself); not 2 or 3
    assert proc.returncode in (0, 1), proc.stderr
    (condition,) = json.loads(out.read_text(encoding="utf-8"))["conditions"]
    return condition


@pytest.mark.slow
def test_spatial_viaduct_case_runs_and_agrees_with_the_vertical_model(tmp_path):
    """python -m fstcheck.cli run on the extended seed 000 case: the spatial model runs (solver
    block "spatial", a full track, no moving window on a viaduct) and its vertical indicators
    lie within :data:`TOLERANCE` of the vertical model's; the FST displacements are relative to
    the girder in both (note "relative to the viaduct deck")."""
    spatial, vertical = _run(tmp_path, "spatial"), _run(tmp_path, "vertical")
    assert spatial["solver"]["model"] == "spatial" and not spatial["solver"]["moving_window"]
    s = {i["id"]: i for i in spatial["indicators"]}
    v = {i["id"]: i for i in vertical["indicators"]}
    for name in ("rail_vertical_displacement", "slab_vertical_displacement"):
        assert "relative to the viaduct deck" in (s[name]["note"] or "")
        assert "relative to the viaduct deck" in (v[name]["note"] or "")
    for name, tol in TOLERANCE.items():
        a, b = s[name]["value"], v[name]["value"]
        print(f"\n{name}: spatial {a:.4g}, vertical {b:.4g}, {a / b - 1:+.2%}")
        assert a == pytest.approx(b, rel=tol), name
