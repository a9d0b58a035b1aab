"""Terminal tables (seed 002 Tables 5-16 layout) and the change rows of sweeps."""
from __future__ import annotations

import math

import pytest
from rich.console import Console

from fstcheck.report.sample import (
    TABLE9_RAIL_DISPLACEMENT, TABLE14_RAIL_DISPLACEMENT, sample_isolator_sweep, sample_results,
    sample_thickness_sweep,
)
from fstcheck.report.comparison_tables import (
    build_comparison_tables, change_rows, length_in_metres, max_relative_change,
)
from fstcheck.report.format import format_limit, format_value, variant_label, verdict_line
from fstcheck.report.result_tables import build_result_tables
from fstcheck.report.terminal import render_comparison, render_results
from fstcheck.results import ConditionResult, Indicator, Results


def _text(render, *args, **kwargs) -> str:
    console = Console(record=True, width=200, color_system=None)
    render(*args, console, **kwargs)
    return console.export_text()


@pytest.fixture(scope="module")
def results() -> Results:
    return sample_results(histories=False)


def test_format_engineering_precision():
    assert format_value(76.1431, "kN") == "76.143"
    assert format_value(0.0471, "g") == "0.047"
    assert format_value(1.54912, "–") == "1.549"
    assert format_value(2.5461, "mm") == "2.546"
    assert format_value(71.26, "dB") == "71.3"
    assert format_value(None, "kN") == "n/a"
    assert format_limit(250.0) == "250" and format_limit(1.0) == "1.0" and format_limit(0.9) == "0.9"
    assert format_limit(60.92) == "60.92" and format_limit(2.5, ">=") == "≥ 2.5"


def test_one_table_per_group_in_groups_order(results):
    titles = [t.title for t in build_result_tables(results)]
    assert titles == [
        "Wheel–rail safety indicators — sample-fst (gb5599-2019)",
        "Vehicle stability and comfort indicators — sample-fst (gb5599-2019)",
        "Rail vibration indicators — sample-fst (gb5599-2019)",
        "Slab vibration indicators — sample-fst (gb5599-2019)",
    ]  # "environment" has no indicators and is skipped


def test_table_cells_limit_row_footnotes_and_verdict(results):
    out = _text(render_results, results)
    # rows are conditions, columns indicators (label + unit)
    assert "Wheel–rail vertical force" in out and "(kN)" in out
    for name in ("Straight line-140", "Straight line-200", "Curve-160"):
        assert name in out
    assert "76.143" in out and "86.950" in out
    assert "180.512 ✗" in out  # the exceedance
    assert "n/a (needs spatial model)" in out
    assert "0.155 (peak 0.210)" in out  # statistic and raw peak both shown
    assert "1.549 excellent" in out  # Sperling with its grade
    # limit row last, with a footnote marker on the low-confidence limit and its footnote below
    limit_lines = [ln for ln in out.splitlines() if ln.startswith("Limit (")]
    assert len(limit_lines) == 4
    assert "170 [1]" in limit_lines[0] and "0.65" in limit_lines[0] and "0.8" in limit_lines[0]
    assert "[1] Wheel–rail vertical force: limit 170 kN (TB 10761-2013) has low confidence" in out
    assert "Limit (CJJ/T 191-2012)" in out  # one source -> named in the row label
    assert "Note: Synthetic numbers for a layout preview." in out
    assert out.rstrip().splitlines()[-1] == (
        "FAIL: 1 exceedance: Straight line-200: Wheel–rail vertical force 180.512 kN > 170 kN")


def test_limit_row_is_last_row_of_each_table(results):
    for model in build_result_tables(results):
        assert [r.kind for r in model.rows] == ["condition"] * 3 + ["limit"]


def test_failed_cell_is_red_in_terminal(results):
    console = Console(record=True, width=200, force_terminal=True, color_system="truecolor")
    render_results(results, console)
    ansi = console.export_text(styles=True)
    idx = ansi.index("180.512 ✗")
    assert "\x1b[1;31m" in ansi[max(0, idx - 30):idx]  # bold red


def test_pass_verdict_counts_checked_and_unchecked():
    res = sample_results(histories=False, fail=False)
    line = verdict_line(res)
    # 9 indicators x 3 conditions; derailment (n/a) and 2 RMS values (no limit) are unchecked
    assert line == "PASS: all 18 checked indicators within limits; 9 not checked (no limit or n/a)"


def test_long_n_a_note_goes_to_a_footnote_and_varying_limits_per_row():
    inds = lambda v, lim: [  # noqa: E731
        Indicator(id="derailment_coefficient", label="Derailment coefficient", group="wheel-rail safety",
                  unit="–", value=None, note="the vertical model has no lateral wheel-rail forces"),
        Indicator(id="average_max_acceleration_vertical", label="Average max. acceleration",
                  group="vehicle stability and comfort", unit="g", value=v, limit=lim, comparison="<=",
                  passed=v <= lim, source="GB 5599-85", confidence="low"),
    ]
    res = Results("c", "c.toml", "x", {}, "gb5599-85", "t",
                  [ConditionResult("a-80", 80.0, inds(0.040, 0.0466), None),
                   ConditionResult("a-120", 120.0, inds(0.070, 0.0574), None)])
    out = _text(render_results, res)
    assert "n/a [1]" in out and "[1] n/a: the vertical model has no lateral wheel-rail forces" in out
    assert "per condition [1]" in out  # footnotes are numbered per table
    assert "[1] Average max. acceleration: the limits per condition (GB 5599-85) have low confidence" in out
    assert "0.040 (limit 0.0466)" in out and "0.070 ✗ (limit 0.0574)" in out


# --------------------------------------------------------------------------- sweeps
def test_variant_labels_and_lengths():
    assert variant_label({"track.slab.length": "3.6 m", "track.slab.thickness": "350 mm"}) == "L = 3.6 m, h = 350 mm"
    assert variant_label({"track.slab.length": "4.8 m", "track.slab.thickness": "450 mm"}) == "L = 4.8 m, h = 450 mm"
    assert variant_label({"track.slab.length": "3.6m"}) == "L = 3.6 m"
    assert variant_label({"side_isolators": True}) == "with side isolators"
    assert (variant_label({"track.side_isolator.count_per_end": 0})
            == "side isolators per slab end = 0")
    assert length_in_metres("350 mm") == pytest.approx(0.35)
    assert length_in_metres("1100 m") == 1100.0  # e.g. a curve radius: any key with a length
    assert length_in_metres(0.35) is None  # bare numbers carry no unit here (the sweep adds it)
    assert length_in_metres("20 kN*s/m") is None and length_in_metres(True) is None


def test_comparison_table_layout_table9():
    variants = sample_thickness_sweep(limit=5.0)
    out = _text(render_comparison, variants, change_row="per-100mm")
    assert "Rail vertical displacement (mm) — seed002 (gb5599-2019)" in out
    assert "L = 3.6 m" in out and "L = 4.8 m" in out and "h = 350 mm" in out and "h = 550 mm" in out
    assert "5.506 ✗" in out  # 5.506 mm > 5.0 mm
    lines = out.splitlines()
    change = next(ln for ln in lines if ln.startswith("maximum change per 100 mm (%)"))
    assert change.split()[-2:] == ["3.1", "3.4"]  # seed 002 Table 9 prints 3.1 and 3.4
    limit_i = next(i for i, ln in enumerate(lines) if ln.startswith("Limit ("))
    assert lines.index(change) == limit_i + 1  # limit row, then the change row
    model = build_comparison_tables(variants)[0]
    assert [r.kind for r in model.rows][-2:] == ["limit", "change"]
    assert [c.span for c in model.rows[-1].cells] == [3, 0, 0, 3, 0, 0]


def test_comparison_table_layout_table14_max_change():
    out = _text(render_comparison, sample_isolator_sweep(), change_row="max-change")
    assert "without side isolators" in out and "with side isolators" in out
    change = next(ln for ln in out.splitlines() if ln.startswith("maximum change (%)"))
    assert change.split()[-2:] == ["49.77", "42.87"]  # the paper prints 49.77 and 40.78, see docs
    assert "PASS: no indicator has both a value and a limit" in out


def test_auto_change_row_mode():
    assert build_comparison_tables(sample_thickness_sweep())[0].rows[-1].label == "maximum change per 100 mm (%)"
    assert build_comparison_tables(sample_isolator_sweep())[0].rows[-1].label == "maximum change (%)"
    with pytest.raises(ValueError, match="per-100mm"):
        build_comparison_tables(sample_isolator_sweep(), change_row="per-100mm")
    assert build_comparison_tables(sample_isolator_sweep(), change_row="none")[0].rows[-1].kind == "limit"


def test_change_rows_helper_matches_table9():
    rows = change_rows(sample_thickness_sweep(), "rail_vertical_displacement")
    assert [g for g, _ in rows] == ["L = 3.6 m", "L = 4.8 m"]
    assert [round(v, 1) for _, v in rows] == [3.1, 3.4]


def test_variants_out_of_order_are_sorted_within_their_group():
    variants = sample_thickness_sweep()
    shuffled = [variants[k] for k in (2, 0, 4, 1, 5, 3)]
    model = build_comparison_tables(shuffled)[0]
    assert [c.sub for c in model.columns[:3]] == ["h = 350 mm", "h = 450 mm", "h = 550 mm"]
    assert model.rows[-1].cells[0].text == "3.1"


# --------------------------------------------------------------------------- change rows
def test_change_definition_by_hand():
    # (110 - 100) / 100 = 10 % over a 200 mm step -> 5 % per 100 mm; 2nd pair 1/110 = 0.91 %
    assert max_relative_change([[100.0, 110.0]]) == pytest.approx(10.0)
    assert max_relative_change([[100.0, 110.0, 111.0]], [0.35, 0.55, 0.75], per=0.1) == pytest.approx(5.0)
    # relative to the earlier variant, magnitude only
    assert max_relative_change([[2.0, 1.0]]) == pytest.approx(50.0)
    assert max_relative_change([[None, 1.0], [0.0, 1.0]]) is None
    with pytest.raises(ValueError):
        max_relative_change([[1.0, 2.0]], [0.35, 0.35], per=0.1)


def _cols(table, start, width):
    return [list(row[start:start + width]) for _, row in table]


T = 0.35, 0.45, 0.55  # thickness (m)
# seed 002 Tables 9-13 (values, 3 decimals) and the printed "maximum per 100 mm range of change".
SWEEP_3 = {
    "T9 rail vertical displacement": (TABLE9_RAIL_DISPLACEMENT, (3.1, 3.4)),
    "T9 rail acceleration RMS": ((("", (7.754, 7.701, 7.682, 7.572, 7.577, 7.671)),
                                  ("", (8.669, 8.566, 8.579, 8.482, 8.472, 8.443)),
                                  ("", (10.331, 10.309, 10.300, 9.921, 9.986, 9.989)),
                                  ("", (7.657, 7.610, 7.586, 7.578, 7.579, 7.607)),
                                  ("", (9.909, 8.763, 8.599, 8.566, 8.586, 8.566))), (11.6, 1.2)),
    "T10 slab vertical displacement": ((("", (3.863, 3.797, 3.757, 3.095, 3.090, 3.233)),
                                        ("", (3.832, 3.765, 3.760, 3.192, 3.217, 3.189)),
                                        ("", (3.797, 3.881, 3.861, 3.121, 3.127, 3.123)),
                                        ("", (3.732, 3.675, 3.714, 3.321, 3.051, 3.459)),
                                        ("", (3.750, 3.734, 3.752, 3.368, 3.215, 3.383))), (2.2, 13.4)),
    "T10 slab acceleration RMS": ((("", (1.032, 1.334, 0.914, 0.968, 0.953, 1.073)),
                                   ("", (1.311, 1.139, 1.551, 1.147, 1.249, 1.084)),
                                   ("", (1.366, 1.556, 1.318, 1.238, 1.513, 1.235)),
                                   ("", (1.219, 1.390, 1.319, 1.125, 1.226, 1.513)),
                                   ("", (1.146, 1.444, 1.164, 1.284, 1.494, 1.171))), (36.2, 23.3)),
    "T11 slab lateral displacement": ((("", (0.290, 0.296, 0.293, 0.155, 0.132, 0.150)),
                                       ("", (0.339, 0.374, 0.383, 0.155, 0.201, 0.224)),
                                       ("", (0.508, 0.510, 0.489, 0.342, 0.371, 0.390)),
                                       ("", (0.275, 0.203, 0.251, 0.194, 0.187, 0.217)),
                                       ("", (0.233, 0.241, 0.292, 0.165, 0.246, 0.262))), (26.2, 49.3)),
    "T11 slab lateral acceleration RMS": ((("", (0.050, 0.048, 0.038, 0.046, 0.043, 0.025)),
                                           ("", (0.058, 0.051, 0.053, 0.040, 0.043, 0.030)),
                                           ("", (0.090, 0.079, 0.062, 0.062, 0.073, 0.055)),
                                           ("", (0.087, 0.074, 0.061, 0.072, 0.062, 0.060)),
                                           ("", (0.123, 0.078, 0.059, 0.074, 0.093, 0.084))), (37.0, 42.3)),
    "T12 derailment coefficient": ((("", (0.181, 0.184, 0.184, 0.190, 0.189, 0.189)),
                                    ("", (0.181, 0.182, 0.180, 0.190, 0.188, 0.186)),
                                    ("", (0.186, 0.189, 0.195, 0.182, 0.189, 0.194)),
                                    ("", (0.301, 0.306, 0.305, 0.293, 0.307, 0.312)),
                                    ("", (0.271, 0.272, 0.278, 0.268, 0.272, 0.273))), (2.5, 4.8)),
    "T12 wheel-load shedding rate": ((("", (0.154, 0.157, 0.158, 0.152, 0.153, 0.155)),
                                      ("", (0.178, 0.180, 0.183, 0.175, 0.179, 0.180)),
                                      ("", (0.267, 0.284, 0.280, 0.283, 0.284, 0.278)),
                                      ("", (0.283, 0.287, 0.287, 0.289, 0.294, 0.294)),
                                      ("", (0.283, 0.286, 0.295, 0.302, 0.305, 0.306))), (6.2, 2.1)),
    "T13 lateral stability index": ((("", (1.701, 1.700, 1.698, 1.708, 1.708, 1.709)),
                                     ("", (1.941, 1.939, 1.934, 1.948, 1.949, 1.947)),
                                     ("", (2.003, 2.006, 2.002, 2.007, 2.005, 2.002)),
                                     ("", (2.120, 2.117, 2.112, 2.122, 2.121, 2.120)),
                                     ("", (2.179, 2.173, 2.174, 2.181, 2.179, 2.176))), (3.0, 2.0)),
    "T13 comfort index": ((("", (0.737, 0.736, 0.734, 0.741, 0.746, 0.749)),
                           ("", (0.745, 0.746, 0.742, 0.753, 0.761, 0.762)),
                           ("", (0.930, 0.942, 0.942, 0.931, 0.936, 0.936)),
                           ("", (1.105, 1.099, 1.092, 1.119, 1.119, 1.119)),
                           ("", (1.207, 1.197, 1.187, 1.200, 1.202, 1.198))), (1.3, 1.1)),
}
# seed 002 Tables 14-16: (-, +) per length; printed "maximum change (%)".
SWEEP_2 = {
    "T14 rail vertical displacement": (TABLE14_RAIL_DISPLACEMENT, (49.77, 40.78)),
    "T14 rail lateral displacement": ((("", (0.519, 0.209, 0.322, 0.253)), ("", (0.523, 0.218, 0.329, 0.263)),
                                       ("", (0.745, 0.375, 0.588, 0.356)), ("", (0.624, 0.292, 0.397, 0.320)),
                                       ("", (0.787, 0.286, 0.385, 0.303))), (63.66, 39.45)),
    "T15 slab vertical displacement": ((("", (3.741, 2.016, 2.995, 1.849)), ("", (3.759, 2.033, 3.006, 1.850)),
                                        ("", (3.763, 2.039, 3.102, 1.859)), ("", (3.718, 1.990, 2.864, 1.772)),
                                        ("", (3.726, 1.999, 2.975, 1.789))), (46.48, 40.07)),
    "T15 slab lateral displacement": ((("", (0.252, 0.104, 0.127, 0.118)), ("", (0.347, 0.111, 0.196, 0.125)),
                                       ("", (0.503, 0.244, 0.385, 0.217)), ("", (0.152, 0.145, 0.289, 0.195)),
                                       ("", (0.241, 0.103, 0.241, 0.170))), (68.01, 43.64)),
    "T16 car-body vertical acceleration": ((("", (0.048, 0.047, 0.042, 0.042)), ("", (0.055, 0.053, 0.050, 0.048)),
                                            ("", (0.059, 0.057, 0.057, 0.053)), ("", (0.045, 0.045, 0.044, 0.041)),
                                            ("", (0.050, 0.049, 0.046, 0.045))), (3.64, 7.01)),
    "T16 vertical stability index": ((("", (1.550, 1.549, 1.563, 1.558)), ("", (1.825, 1.823, 1.829, 1.826)),
                                      ("", (1.872, 1.870, 1.872, 1.871)), ("", (1.620, 1.619, 1.630, 1.626)),
                                      ("", (1.651, 1.649, 1.654, 1.652))), (0.12, 0.32)),
}

# Printed values our definition reproduces to the printed digit (see docs/reports.md).
EXACT_3 = {("T9 rail vertical displacement", 0), ("T9 rail vertical displacement", 1),
           ("T9 rail acceleration RMS", 0), ("T9 rail acceleration RMS", 1),
           ("T10 slab vertical displacement", 0), ("T10 slab vertical displacement", 1),
           ("T10 slab acceleration RMS", 0), ("T11 slab lateral displacement", 0),
           ("T12 derailment coefficient", 1), ("T13 comfort index", 0), ("T13 comfort index", 1)}
EXACT_2 = {("T14 rail vertical displacement", 0), ("T14 rail lateral displacement", 0),
           ("T15 slab vertical displacement", 0), ("T15 slab vertical displacement", 1),
           ("T15 slab lateral displacement", 0), ("T15 slab lateral displacement", 1),
           ("T16 car-body vertical acceleration", 0), ("T16 vertical stability index", 0),
           ("T16 vertical stability index", 1)}
# Printed values no reading of the printed inputs can give (paper inconsistencies).
INCONSISTENT = {("T12 derailment coefficient", 0), ("T13 lateral stability index", 0),
                ("T13 lateral stability index", 1), ("T14 rail vertical displacement", 1)}


def _bounds(series, h=0.0005):
    """Range of the change row when every printed input may be off by its rounding (±h)."""
    lo = hi = 0.0
    for row in series:
        for a, b in zip(row[:-1], row[1:]):
            d = abs(b - a)
            hi = max(hi, (d + 2 * h) / (abs(a) - h) * 100)
            lo = max(lo, max(0.0, d - 2 * h) / (abs(a) + h) * 100)
    return lo, hi


def _cases():
    for name, (table, printed) in SWEEP_3.items():
        for g, p in enumerate(printed):
            yield pytest.param(name, g, _cols(table, 3 * g, 3), list(T), p, 1, id=f"{name} L{g}")
    for name, (table, printed) in SWEEP_2.items():
        for g, p in enumerate(printed):
            yield pytest.param(name, g, _cols(table, 2 * g, 2), None, p, 2, id=f"{name} L{g}")


@pytest.mark.parametrize("name,g,series,positions,printed,decimals", list(_cases()))
def test_change_rows_against_seed002(name, g, series, positions, printed, decimals):
    per = 0.1 if positions else None
    value = max_relative_change(series, positions, per=per)
    key = (name, g)
    lo, hi = _bounds(series)
    tol = 0.5 * 10 ** -decimals
    if key in EXACT_2 | EXACT_3:
        assert round(value, decimals) == pytest.approx(printed), (value, printed)
    elif key in INCONSISTENT:
        assert not (lo - tol <= printed <= hi + tol), (lo, hi, printed)
    else:  # reproduces within the rounding of the printed 3-decimal inputs
        assert round(value, decimals) != pytest.approx(printed)
        assert lo - tol <= printed <= hi + tol, (lo, hi, printed)
    assert math.isfinite(value)


# --------------------------------------------------------------------------- narrow terminals
def test_narrow_console_compacts_then_splits_tables(results):
    console = Console(record=True, width=80, color_system=None)
    render_results(results, console)
    out = console.export_text()
    assert max(len(line) for line in out.splitlines() if not line.startswith("  [")) <= 80
    # no peaks and n/a reasons as footnotes in the compact form; every value still printed
    assert "(peak" not in out.split("Vehicle stability")[0]
    assert "n/a [2]" in out and "n/a: needs spatial model" in out
    assert "180.512 ✗" in out and "76.143" in out
    wide = _text(render_results, results)
    assert "(part" not in wide and "0.155 (peak 0.210)" in wide


def test_narrow_console_splits_a_sweep_at_group_boundaries():
    console = Console(record=True, width=80, color_system=None)
    render_comparison(sample_thickness_sweep(), console)
    out = console.export_text()
    assert "(part 1 of 2)" in out and "(part 2 of 2)" in out
    part1, part2 = out.split("(part 2 of 2)")
    assert "L = 3.6 m" in part1 and "L = 4.8 m" not in part1 and "L = 4.8 m" in part2
    change = [ln.split()[-1] for ln in out.splitlines() if ln.startswith("maximum change per 100 mm (%)")]
    assert change == ["3.1", "3.4"]


def test_n_a_notes_that_start_with_n_a_are_not_doubled():
    ind = Indicator(id="wheelset_lateral_force", label="H", group="wheel-rail safety", unit="kN", value=None,
                    note="n/a (needs spatial model)")
    ind2 = Indicator(id="derailment_coefficient", label="Q/P", group="wheel-rail safety", unit="–", value=None,
                     note="n/a (needs spatial model): curve R = 1100 m")
    res = Results("c", "c.toml", "x", {}, "p", "t", [ConditionResult("curve-140", 140.0, [ind, ind2], None)])
    out = _text(render_results, res)
    assert "n/a (needs spatial model)" in out and "n/a (n/a" not in out
    assert "[1] n/a: needs spatial model: curve R = 1100 m" in out
