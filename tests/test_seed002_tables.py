"""tools/seed002_tables.py: each fstcheck value lands in the paper's cell, with its difference.

Reference values: seed 002 Tables 5-16 as typed in tests/data/seed002_paper_tables.toml;
the fstcheck side is a small synthetic JSON result (docs/results-format.md), so every expected
cell is known exactly. Differences are (fstcheck - paper) / paper in %, printed to 0.1 %.
"""
from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import pytest

from fstcheck.indicators import INDICATORS

ROOT = Path(__file__).resolve().parents[1]
CASE_48 = ROOT / "cases" / "seed002-crh6-fst-4.8m.toml"
CASE_36 = ROOT / "cases" / "seed002-crh6-fst-3.6m.toml"
CONDITIONS = ["straight-140", "straight-160", "straight-200", "curve-140", "curve-160"]


def _tool():
    spec = importlib.util.spec_from_file_location("seed002_tables",
                                                  ROOT / "tools" / "seed002_tables.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # the module's dataclasses look themselves up there
    spec.loader.exec_module(module)
    return module


tool = _tool()


def _indicator(iid: str, value: float | None, limit: float | None = None) -> dict:
    info = INDICATORS[iid]
    return {"id": iid, "label": info.label, "value": value, "unit": info.unit, "limit": limit,
            "comparison": "<=", "passed": None, "source": None, "confidence": None,
            "statistic": f"statistic of {iid}", "peak": value, "where": None}


def _conditions(values: dict[str, dict[str, float]]) -> list[dict]:
    """Every indicator of every condition; ``values[condition][id]`` where given, else 1.0."""
    return [{"name": c, "speed_kmh": 140.0, "passed": True,
             "indicators": [_indicator(i, values.get(c, {}).get(i, 1.0),
                                       60.0 if i == "wheelset_lateral_force" else None)
                            for i in INDICATORS],
             "solver": {"model": "spatial", "time_step_s": 1e-4, "moving_window": True,
                        "wall_time_s": 10.0}}
            for c in CONDITIONS]


def _write(path: Path, case_file: Path, values: dict, variants: list[dict] | None = None) -> Path:
    doc = {"schema": 1, "tool": {"name": "fstcheck", "version": "9.9.9"},
           "case": {"name": case_file.stem, "file": str(case_file)}, "passed": True}
    if variants is None:
        doc["conditions"] = _conditions(values)
    else:
        doc["variants"] = [{"values": v, "passed": True, "conditions": _conditions(values)}
                           for v in variants]
    path.write_text(json.dumps(doc), encoding="utf-8")
    return path


def _cells(markdown: str, table: int) -> tuple[list[str], list[list[str]]]:
    """Header and body rows of the Markdown table under "## Table N"."""
    block = markdown.split(f"## Table {table}:")[1].split("\n## ")[0]
    rows = [[c.strip() for c in line.strip().strip("|").split("|")]
            for line in block.splitlines() if line.startswith("|")]
    return rows[0], rows[2:]


def _cell(markdown: str, table: int, header: str, row: str, kind: str) -> str:
    head, body = _cells(markdown, table)
    col = head.index(header)
    start = next(k for k, r in enumerate(body) if r[0] == row)
    kinds = [r[1] for r in body[start:start + 3]]
    return body[start + kinds.index(kind)][col]


def _document(paths: list[Path]) -> str:
    paper = tool.load_paper(tool.PAPER)
    runs = [r for p in paths for r in tool.load_runs(p)]
    return tool.render_document(paper, runs, "", "abc", "2026-12-16", "test machine")


def test_values_land_in_their_cells(tmp_path):
    # Paper values: seed 002 Table 5 (L = 4.8 m, Straight line-140: H 12.188 kN; Curve-160:
    # Q/P 0.291) and Table 7 (L = 3.6 m, Curve-140: rail lateral displacement 0.292 mm).
    out48 = _write(tmp_path / "48.json", CASE_48,
                   {"straight-140": {"wheelset_lateral_force": 15.0},
                    "curve-160": {"derailment_coefficient": 0.3}})
    out36 = _write(tmp_path / "36.json", CASE_36,
                   {"curve-140": {"rail_lateral_displacement": 0.146}})
    md = _document([out36, out48])
    h = "Wheel-axle lateral force (kN), L = 4.8 m"
    assert _cell(md, 5, h, "Straight line-140", "paper") == "12.188"
    assert _cell(md, 5, h, "Straight line-140", "fstcheck") == "15.000"
    assert _cell(md, 5, h, "Straight line-140", "Δ (%)") == "+23.1"  # 2.812/12.188 = 23.07 %
    q = "Derailment coefficient, L = 4.8 m"
    assert _cell(md, 5, q, "Curve-160", "fstcheck") == "0.300"
    assert _cell(md, 5, q, "Curve-160", "Δ (%)") == "+3.1"           # 0.009/0.291 = 3.09 %
    r = "Rail lateral displacement (mm), L = 3.6 m"
    assert _cell(md, 7, r, "Curve-140", "paper") == "0.292"
    assert _cell(md, 7, r, "Curve-140", "Δ (%)") == "-50.0"
    # the 3.6 m result does not leak into the 4.8 m column
    assert _cell(md, 7, "Rail lateral displacement (mm), L = 4.8 m", "Curve-140",
                 "fstcheck") == "1.000"
    # limits row: paper 60.92 kN, fstcheck 60 kN -> -1.5 %
    assert _cell(md, 5, h, "Specified code limits", "paper") == "60.92"
    assert _cell(md, 5, h, "Specified code limits", "fstcheck") == "60"
    assert _cell(md, 5, h, "Specified code limits", "Δ (%)") == "-1.5"
    # Tables 9-13 compare results without side isolators: the reference cases (with them)
    # fill none of their columns, but the "+" columns of Tables 14-16 (seed 002 Table 14,
    # L = 3.6 m, "+", Curve-140: rail lateral displacement 0.292 mm, as Table 7)
    assert _cell(md, 12, "Derailment coefficient, L = 4.8 m, 450 mm", "Curve-160",
                 "fstcheck") == "not run"
    r14 = "Lateral displacement of the rail (mm), L = 3.6 m, +"
    assert _cell(md, 14, r14, "Curve-140", "paper") == "0.292"
    assert _cell(md, 14, r14, "Curve-140", "fstcheck") == "0.146"
    assert _cell(md, 14, "Lateral displacement of the rail (mm), L = 3.6 m, -", "Curve-140",
                 "fstcheck") == "not run"


def test_sweep_variants_fill_the_thickness_columns(tmp_path):
    # Paper: seed 002 Table 13, L = 3.6 m, 550 mm, Straight line-200: comfort index 0.942.
    side = "track.side_isolator.count_per_end"
    out = _write(tmp_path / "sweep.json", CASE_36, {"straight-200": {"comfort_index": 0.471}},
                 variants=[{"track.slab.thickness": 0.35, side: 0},
                           {"track.slab.thickness": "550 mm", side: 0},
                           {"track.slab.thickness": "550 mm", side: 2}])
    md = _document([out])
    c = "Comfort index, L = 3.6 m, 550 mm"
    assert _cell(md, 13, c, "Straight line-200", "fstcheck") == "0.471"
    assert _cell(md, 13, c, "Straight line-200", "Δ (%)") == "-50.0"
    assert _cell(md, 13, "Comfort index, L = 3.6 m, 450 mm", "Straight line-200",
                 "fstcheck") == "not run"
    # Tables 5-8 and 14-16 take the 450 mm results only: none here
    assert _cell(md, 6, "Comfort index, L = 3.6 m", "Straight line-200", "fstcheck") == "not run"
    assert _cell(md, 16, "Vertical stability of the car body, L = 3.6 m, +",
                 "Straight line-200", "fstcheck") == "not run"


def test_side_isolator_variants_fill_tables_14_to_16(tmp_path):
    # Paper: seed 002 Table 15, L = 4.8 m, Straight line-200: slab vertical displacement
    # 3.102 mm without ("-") and 1.859 mm with ("+") side-mounted isolators.
    side = "track.side_isolator.count_per_end"
    out = _write(tmp_path / "sweep.json", CASE_48,
                 {"straight-200": {"slab_vertical_displacement": 3.102}},
                 variants=[{side: 0}, {side: 2}])
    md = _document([out])
    col = "Vertical displacement of the floating slab (mm), L = 4.8 m, {}"
    assert _cell(md, 15, col.format("-"), "Straight line-200", "paper") == "3.102"
    assert _cell(md, 15, col.format("-"), "Straight line-200", "Δ (%)") == "+0.0"
    assert _cell(md, 15, col.format("+"), "Straight line-200", "paper") == "1.859"
    assert _cell(md, 15, col.format("+"), "Straight line-200", "Δ (%)") == "+66.9"  # 3.102/1.859
    # the "-" variant at 450 mm is Tables 9-13's 450 mm column, the "+" one Tables 5-8's
    assert _cell(md, 10, "Vertical displacement at the central part of the floating slab (mm), "
                 "L = 4.8 m, 450 mm", "Straight line-200", "fstcheck") == "3.102"
    assert _cell(md, 8, "Track vertical displacement (mm), L = 4.8 m", "Straight line-200",
                 "fstcheck") == "3.102"


def test_missing_values(tmp_path):
    # seed 002 Table 6, L = 4.8 m, Straight line-140 comfort index is not legible (nan); a null
    # fstcheck value prints n/a and no difference.
    out = _write(tmp_path / "48.json", CASE_48, {"straight-140": {"comfort_index": None}})
    md = _document([out])
    c = "Comfort index, L = 4.8 m"
    assert _cell(md, 6, c, "Straight line-140", "paper") == "–"
    assert _cell(md, 6, c, "Straight line-140", "fstcheck") == "n/a"
    assert _cell(md, 6, c, "Straight line-140", "Δ (%)") == "–"


def test_paper_tables_are_complete():
    # 5 rows per list; every column maps to a registered indicator id whose display unit is the
    # paper's column unit (g, mm, kN or dimensionless).
    paper = tool.load_paper(tool.PAPER)
    assert [t.number for t in paper.tables] == list(range(5, 17))
    for t in paper.tables:
        for c in t.columns:
            assert c.indicator in INDICATORS
            assert INDICATORS[c.indicator].unit == c.unit or c.unit == "-"
            n_keys = {"length": 2, "length-side": 4, "length-thickness": 6}[t.columns_kind]
            assert len(c.values) == n_keys


def test_bad_input_is_one_line_exit_2(tmp_path, capsys):
    out = _write(tmp_path / "48.json", CASE_48, {})
    doc = json.loads(out.read_text())
    doc["conditions"][0]["indicators"][0]["unit"] = "N"
    out.write_text(json.dumps(doc))
    assert tool.main([str(out), "--commit", "x"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "wheelset_lateral_force" in err and "kN" in err
    # two results for the same slab are refused
    a = _write(tmp_path / "a.json", CASE_48, {})
    assert tool.main([str(a), str(a)]) == 2
    assert "second result" in capsys.readouterr().err


@pytest.mark.parametrize("text", ["{", '{"schema": 1}'])
def test_not_a_result(tmp_path, capsys, text):
    p = tmp_path / "x.json"
    p.write_text(text)
    assert tool.main([str(p)]) == 2
    assert "x.json" in capsys.readouterr().err
