"""Case keys of the spatial track (rail section, fastener roll, isolator positions) and
:func:`fstcheck.track.spatial_case.spatial_track_geometry`: units, defaults, bad input."""
from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest
import tomli_w

from fstcheck.case import load_case
from fstcheck.case.loader import apply_override
from fstcheck.cli import main
from fstcheck.errors import CaseError
from fstcheck.track.spatial_case import (pad_roll_rate, side_face_positions, spatial_track_geometry,
                                         strip_centre_positions)

ROOT = Path(__file__).resolve().parents[1]
SEED002 = ROOT / "cases" / "seed002-crh6-fst-3.6m.toml"
E_CHN60, NU_CHN60, RHO_CHN60 = 2.059e11, 0.3, 7830.0  # seed 002 Table 2


def _case_file(tmp_path: Path, drop: tuple[str, ...] = (), **overrides) -> Path:
    """The seed 002 3.6 m case with overrides (``a__b__c`` = key ``a.b.c``) and dropped keys."""
    raw = tomllib.loads(SEED002.read_text(encoding="utf-8"))
    raw.pop("sweep", None)
    for key in drop:
        *table, last = key.split(".")
        node = raw
        for part in table:
            node = node[part]
        node.pop(last, None)
    for key, value in overrides.items():
        apply_override(raw, key.replace("__", "."), value)
    path = tmp_path / "case.toml"
    path.write_text(tomli_w.dumps(raw), encoding="utf-8")
    return path


def _geometry(tmp_path: Path, drop: tuple[str, ...] = (), **overrides):
    path = _case_file(tmp_path, drop, **overrides)
    return spatial_track_geometry(load_case(path))


def test_keys_parse_with_units(tmp_path):
    geometry = _geometry(
        tmp_path, track__rail__foot_depth="45 mm", track__rail__head_height="13.1 cm",
        track__rail__polar_second_moment="3800 cm^4", track__rail__torsion_constant="2.2e-6 m^4",
        track__fastener__roll_stiffness="60 kN*m/rad",
        track__fastener__roll_damping="0.2 kN*m*s/rad",
        track__support__lateral_positions=["-1.1 m", "1100 mm"],
        track__support__lateral_force_height="50 mm",
        track__side_isolator__lateral_positions=[-1.4, "1.4 m"])
    g_rail = E_CHN60 / (2 * (1 + NU_CHN60))
    assert geometry.rail_foot_depth == pytest.approx(0.045, rel=1e-12)
    assert geometry.rail_head_height == pytest.approx(0.131, rel=1e-12)
    assert geometry.rail_polar_inertia == pytest.approx(RHO_CHN60 * 3.8e-5, rel=1e-12)
    assert geometry.rail_torsion_stiffness == pytest.approx(g_rail * 2.2e-6, rel=1e-12)
    assert geometry.fastener_roll_stiffness == pytest.approx(6.0e4, rel=1e-12)
    assert geometry.fastener_roll_damping == pytest.approx(200.0, rel=1e-12)
    assert geometry.isolator_lateral_positions == pytest.approx((-1.1, 1.1), rel=1e-12)
    assert geometry.side_isolator_lateral_positions == pytest.approx((-1.4, 1.4), rel=1e-12)
    assert geometry.isolator_depth == pytest.approx(0.45 / 2 - 0.05, rel=1e-12)


def test_chn60_preset_defaults(tmp_path):
    """Defaults of the chn60 preset and the seed 002 fasteners (Table 2: k_z = 3.0e7 N/m,
    c_z = 7.5e4 N s/m): foot depth + head height = the 176 mm rail height of GB/T 2585;
    I_p = I_y + I_z = 3.741e-5 m^4 (the form of the "torsional inertia" I_0 of Zhai's track data,
    Huo & Dai (2019) Table 2); G K = 1.9587e5 N m^2, the CHN60 "torsional stiffness" of the same
    table, to the rounding of the preset's torsion constant (247.33 cm^4: measured -1.9e-5,
    tolerance 5e-5); roll rates k b^2/12 with the 150 mm foot; slab Poisson ratio 0.2."""
    geometry = _geometry(tmp_path, drop=("track.fastener.roll_stiffness",
                                         "track.fastener.roll_damping",
                                         "track.support.lateral_positions",
                                         "track.side_isolator.lateral_positions",
                                         "track.support.lateral_force_height"))
    assert geometry.rail_foot_depth + geometry.rail_head_height == pytest.approx(0.176, rel=1e-12)
    assert geometry.rail_polar_inertia == pytest.approx(RHO_CHN60 * 3.741e-5, rel=1e-12)
    assert geometry.rail_torsion_stiffness == pytest.approx(1.9587e5, rel=5e-5)
    assert geometry.fastener_roll_stiffness == pytest.approx(3.0e7 * 0.15 ** 2 / 12, rel=1e-12)
    assert geometry.fastener_roll_damping == pytest.approx(7.5e4 * 0.15 ** 2 / 12, rel=1e-12)
    assert geometry.isolator_lateral_positions == pytest.approx((-0.725, 0.725), rel=1e-12)
    assert geometry.side_isolator_lateral_positions == pytest.approx((-1.45, 1.45), rel=1e-12)
    assert geometry.isolator_depth == pytest.approx(0.225, rel=1e-12)
    assert geometry.slab_poisson_ratio == 0.2
    assert geometry.rail_lateral_shear_stiffness is None


def test_lateral_timoshenko_data_from_the_lateral_shear_coefficient(tmp_path):
    """kappa_y G A and rho I_z of the chn60 preset (A = 77.45 cm^2, I_z = 524 cm^4)."""
    geometry = _geometry(tmp_path, track__rail__lateral_shear_coefficient=0.5)
    g_rail = E_CHN60 / (2 * (1 + NU_CHN60))
    assert geometry.rail_lateral_shear_stiffness == pytest.approx(0.5 * g_rail * 77.45e-4, rel=1e-12)
    assert geometry.rail_lateral_rotary_inertia == pytest.approx(RHO_CHN60 * 524e-8, rel=1e-12)


def test_pad_roll_rate_is_the_limit_of_a_row_of_springs():
    """k b^2/12 against n springs k/n at the centres of n equal strips: sum (k/n) y_i^2 =
    k b^2/12 (1 - 1/n^2) (midpoint rule, exact for the quadratic integrand up to that term)."""
    k, b, n = 3.0e7, 0.15, 1000
    ys = np.array(strip_centre_positions(n, b))
    springs = float(np.sum(k / n * ys ** 2))
    assert springs == pytest.approx(k * b ** 2 / 12 * (1 - 1 / n ** 2), rel=1e-12)
    assert pad_roll_rate(k, b) == pytest.approx(springs, rel=2e-6)


def test_default_positions():
    assert strip_centre_positions(3, 2.9) == pytest.approx((-2.9 / 3, 0.0, 2.9 / 3), abs=1e-15)
    assert side_face_positions(4, 2.9) == (-1.45, -1.45, 1.45, 1.45)
    with pytest.raises(CaseError, match="track.side_isolator.lateral_positions"):
        side_face_positions(3, 2.9)


def test_odd_side_isolator_count_needs_positions(tmp_path):
    path = _case_file(tmp_path, drop=("track.side_isolator.lateral_positions",),
                      track__side_isolator__count_per_end=1)
    with pytest.raises(CaseError) as err:
        spatial_track_geometry(load_case(path))
    assert err.value.exit_code == 2
    assert "case.toml: track.side_isolator.lateral_positions: missing required key" in str(err.value)


@pytest.mark.parametrize("overrides, drop, key", [
    ({"track__rail__preset": "uic60"}, (), "track.rail.torsion_constant"),
    ({}, ("track.rail.preset",), "track.rail.foot_depth"),
])
def test_missing_spatial_value_names_the_key(tmp_path, overrides, drop, key):
    """uic60 has no torsion constant; a rail without preset has no section heights."""
    rail = {"track__rail__youngs_modulus": 2.059e11, "track__rail__second_moment": "3217 cm^4",
            "track__rail__mass_per_length": "60.64 kg/m"} if drop else {}
    path = _case_file(tmp_path, drop, **overrides, **rail)
    with pytest.raises(CaseError, match=rf"case.toml: {key}: missing required key"):
        spatial_track_geometry(load_case(path))


def test_roll_default_needs_the_foot_width(tmp_path):
    path = _case_file(tmp_path, drop=("track.fastener.roll_stiffness",),
                      track__rail__preset="chn60")
    raw = tomllib.loads(path.read_text(encoding="utf-8"))
    raw["track"]["rail"] = {"youngs_modulus": 2.059e11, "second_moment": "3217 cm^4",
                            "lateral_second_moment": "524 cm^4", "area": "77.45 cm^2",
                            "mass_per_length": "60.64 kg/m", "poisson_ratio": 0.3,
                            "torsion_constant": "247.33 cm^4", "foot_depth": "40 mm",
                            "head_height": "136 mm"}
    path.write_text(tomli_w.dumps(raw), encoding="utf-8")
    with pytest.raises(CaseError, match=r"track.fastener.roll_stiffness: missing required key"
                                        r".*track.rail.foot_width"):
        spatial_track_geometry(load_case(path))


@pytest.mark.parametrize("content, key", [
    ('[track.rail]\nfoot_depth = "-40 mm"\n', "track.rail.foot_depth"),
    ('[track.rail]\nhead_height = "136 kN"\n', "track.rail.head_height"),
    ('[track.rail]\npolar_second_moment = "3741 cm^2"\n', "track.rail.polar_second_moment"),
    ('[track.rail]\nlateral_shear_coefficient = 1.5\n', "track.rail.lateral_shear_coefficient"),
    ('[track.fastener]\nroll_stiffness = "56 kN"\n', "track.fastener.roll_stiffness"),
    ('[track.fastener]\nroll_damping = -1\n', "track.fastener.roll_damping"),
    ('[track.support]\nlateral_positions = [-1.1]\n', "track.support.lateral_positions"),
    ('[track.support]\nlateral_positions = [-1.1, 1.6]\n', "track.support.lateral_positions"),
    ('[track.support]\nlateral_positions = ["-1.1 m", "1.1 kg"]\n',
     "track.support.lateral_positions"),
    ('[track.support]\nlateral_force_height = "0.5 m"\n', "track.support.lateral_force_height"),
    ('[track.side_isolator]\nlateral_positions = [-1.45, 1.45, 1.45]\n',
     "track.side_isolator.lateral_positions"),
])
def test_bad_values_exit_2_naming_the_key(tmp_path, capsys, content, key):
    path = tmp_path / "bad.toml"
    path.write_text(f'extends = "{SEED002.as_posix()}"\n' + content, encoding="utf-8")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    assert "bad.toml" in err and key in err


def test_isolator_positions_are_discrete_support_keys(tmp_path, capsys):
    """A continuous layer has no isolator rows: lateral_positions cannot be mixed in."""
    path = tmp_path / "bad.toml"
    path.write_text(f'extends = "{(ROOT / "cases" / "seed001-damping-pad-fst.toml").as_posix()}"\n'
                    '[track.support]\nlateral_positions = [-1.0, 1.0]\n', encoding="utf-8")
    assert main(["validate", str(path)]) == 2
    assert "track.support" in capsys.readouterr().err


def test_monolithic_bed_has_no_isolators():
    geometry = spatial_track_geometry(load_case(ROOT / "cases" / "seed003-line5-monolithic.toml"))
    assert geometry.isolator_lateral_positions == ()
    assert geometry.isolator_depth is None


def test_side_isolators_switched_off_keep_their_positions_unused(tmp_path):
    """count_per_end = 0 (a with/without comparison overrides the count alone): the case loads,
    and the spatial track has no side isolators, whatever positions the removed ones had."""
    path = _case_file(tmp_path, track__side_isolator__count_per_end=0)
    geometry = spatial_track_geometry(load_case(path))
    with_them = spatial_track_geometry(load_case(_case_file(tmp_path)))
    assert len(with_them.side_isolator_lateral_positions) > 0
    assert len(geometry.side_isolator_lateral_positions) == 0
