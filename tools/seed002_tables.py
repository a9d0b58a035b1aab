"""Seed 002 side-by-side tables: the paper's Tables 5-16 against fstcheck results.

Reads fstcheck JSON results (docs/results-format.md: one run, several cases or a sweep) of the
seed 002 reference cases and writes Markdown tables in the paper's layout: the paper's rows
(working conditions) and columns (indicator x slab length, x slab length x thickness, or x slab
length x side-mounted isolators), each paper row followed by the fstcheck value and the
difference (fstcheck - paper) / paper in %.

The published values are tests/data/seed002_paper_tables.toml (seed 002 Tables 5-16, full
citation in docs/references.md). Each result is placed by its slab length, thickness and
side-mounted isolators (``track.side_isolator.count_per_end`` > 0: "+", none: "-"), read from the
variant's values (a sweep) or else from the case file the JSON names.

Usage::

    python tools/seed002_tables.py out36.json out48.json > docs/seed002-comparison.md
    python tools/seed002_tables.py sweep36.json sweep48.json > docs/seed002-comparison.md

Options: ``--paper FILE`` (published values), ``--notes FILE`` (Markdown prose: text before the
first ``### Table N`` heading is printed before the tables, each ``### Table N`` block after
that table), ``--commit``, ``--date``, ``--machine`` (header fields; defaults: git HEAD of this
repository, today UTC, this machine). Bad input: one line on stderr, exit 2.
"""
from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import platform
import re
import subprocess
import sys
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run as a script from any directory
    sys.path.insert(0, str(ROOT))

from fstcheck.case.loader import load_case  # noqa: E402
from fstcheck.errors import FstcheckError, UsageError  # noqa: E402
from fstcheck.units import parse_quantity  # noqa: E402

PAPER = ROOT / "tests" / "data" / "seed002_paper_tables.toml"
NOTES = ROOT / "tools" / "seed002_notes.md"
#: slab thickness of the fstcheck results compared with Tables 5-8 (mm): that of the reference
#: cases; the paper does not say which of its 350/450/550 mm slabs Tables 5-8 use
LENGTH_TABLES_THICKNESS_MM = 450
#: how each kind of paper table lays out its columns (tests/data/seed002_paper_tables.toml)
COLUMN_KINDS = ("length", "length-thickness", "length-side")
#: the case key whose value places a result in a "+" (> 0) or "-" (0) column
SIDE_COUNT_KEY = "track.side_isolator.count_per_end"
_DASHES = {"-", "–", "—", ""}


@dataclass(frozen=True)
class PaperColumn:
    """One column heading of a paper table: the values per slab key ("4.8" or "4.8/450")."""

    heading: str
    unit: str
    indicator: str
    values: dict[str, list[float | None]]
    limit: float | None = None


@dataclass(frozen=True)
class PaperTable:
    number: int
    title: str
    columns_kind: str          # "length", "length-thickness" or "length-side"
    columns: list[PaperColumn]
    side: str = "+"            # side-mounted isolators of the results compared ("+" or "-")


@dataclass(frozen=True)
class Paper:
    rows: list[str]            # the paper's row headings, in order
    conditions: dict[str, str]  # row heading -> fstcheck condition name
    tables: list[PaperTable]


@dataclass
class Run:
    """One fstcheck result (one case or one sweep variant) with its slab length and thickness."""

    source: str
    case_name: str
    version: str
    length_m: float
    thickness_mm: float
    side: str                  # side-mounted isolators: "+" installed, "-" none
    conditions: dict[str, dict[str, dict[str, Any]]] = field(default_factory=dict)
    solver: dict[str, dict[str, Any]] = field(default_factory=dict)

    @property
    def length_key(self) -> str:
        return f"{round(self.length_m, 3):g}"

    @property
    def thickness_key(self) -> str:
        return f"{self.thickness_mm:.0f}"


def _missing(x: float | None) -> float | None:
    return None if x is None or (isinstance(x, float) and math.isnan(x)) else x


def load_paper(path: Path) -> Paper:
    """The published values of seed 002 (nan = not legible in the copy held -> None)."""
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise UsageError(f"{path}: cannot read the published tables: {exc}") from exc
    tables = []
    for t in data["table"]:
        cols = [PaperColumn(c["heading"], c["unit"], c["indicator"],
                            {k: [_missing(v) for v in vs] for k, vs in c["values"].items()},
                            c.get("limit")) for c in t["column"]]
        for c in cols:
            for key, vs in c.values.items():
                if len(vs) != len(data["rows"]):
                    raise UsageError(f"{path}: Table {t['number']}, {c.heading} {key}: "
                                     f"{len(vs)} values for {len(data['rows'])} rows")
        side = t.get("side_isolators", "+")
        if t["columns"] not in COLUMN_KINDS or side not in ("+", "-"):
            raise UsageError(f"{path}: Table {t['number']}: columns {t['columns']!r} / "
                             f"side_isolators {side!r} unknown")
        tables.append(PaperTable(t["number"], t["title"], t["columns"], cols, side))
    return Paper(list(data["rows"]), dict(data["conditions"]), tables)


def _slab_of_case(doc: dict[str, Any], json_path: Path) -> tuple[float, float, int]:
    """Slab length (m), thickness (mm) and side isolators per slab end of the case file a JSON
    result names."""
    name = doc.get("case", {}).get("file")
    if not name:
        raise UsageError(f"{json_path}: case.file: missing (cannot place the result)")
    candidates = [Path(name), json_path.parent / name, ROOT / name]
    for p in candidates:
        if p.is_file():
            case = load_case(p)
            side = case.track.side_isolator
            return (case.track.slab.length, case.track.slab.thickness * 1000.0,
                    side.count_per_end if side is not None else 0)
    raise UsageError(f"{json_path}: case.file: {name} not found (run the tool from the "
                     "directory the run was started in)")


def _slab_value(values: dict[str, Any], key: str, default: float, json_path: Path) -> float:
    """A variant's slab length or thickness in m (a number is SI, a string has units)."""
    if key not in values:
        return default
    v = values[key]
    return float(v) if isinstance(v, (int, float)) else parse_quantity(v, "length",
                                                                     str(json_path), key)


def _run(doc: dict[str, Any], conditions: list[dict[str, Any]],
         slab: tuple[float, float, int], source: str, version: str) -> Run:
    run = Run(source, doc.get("case", {}).get("name", "?"), version, slab[0], slab[1],
              "+" if slab[2] > 0 else "-")
    for c in conditions:
        run.conditions[c["name"]] = {i["id"]: i for i in c["indicators"]}
        run.solver[c["name"]] = c.get("solver") or {}
    return run


def load_runs(json_path: Path) -> list[Run]:
    """Every result of one fstcheck JSON file: one run, ``cases`` or sweep ``variants``."""
    try:
        doc = json.loads(json_path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise UsageError(f"{json_path}: cannot read the results: {exc}") from exc
    try:
        return _runs_of(doc, json_path)
    except (KeyError, TypeError, AttributeError) as exc:
        raise UsageError(f"{json_path}: not an fstcheck result (missing {exc})") from exc


def _runs_of(doc: dict[str, Any], json_path: Path) -> list[Run]:
    version = doc.get("tool", {}).get("version", "?")
    runs: list[Run] = []
    for case_doc in doc.get("cases", [doc]):
        if "variants" in case_doc:
            length, thickness, count = _slab_of_case(case_doc, json_path)
            for k, var in enumerate(case_doc["variants"]):
                values = var.get("values", {})
                slab = (_slab_value(values, "track.slab.length", length, json_path),
                        _slab_value(values, "track.slab.thickness", thickness / 1000.0,
                                    json_path) * 1000.0,
                        int(values.get(SIDE_COUNT_KEY, count)))
                runs.append(_run(case_doc, var["conditions"], slab,
                                 f"{json_path.name} variant {k}", version))
        elif "conditions" in case_doc:
            runs.append(_run(case_doc, case_doc["conditions"], _slab_of_case(case_doc, json_path),
                             json_path.name, version))
        else:
            raise UsageError(f"{json_path}: conditions: missing (not an fstcheck result)")
    return runs


RunKey = tuple[str, str, str]   # (length key, thickness key, side "+"/"-")


def index_runs(runs: list[Run]) -> dict[RunKey, Run]:
    """Runs by (length key, thickness key, side isolators); two results for one slab are
    refused."""
    out: dict[RunKey, Run] = {}
    for r in runs:
        key = (r.length_key, r.thickness_key, r.side)
        if key in out:
            raise UsageError(f"{r.source}: a second result for L = {key[0]} m, h = {key[1]} mm, "
                             f"side isolators {key[2]} (first: {out[key].source})")
        out[key] = r
    return out


def difference_percent(paper: float | None, ours: float | None) -> float | None:
    """(fstcheck - paper) / paper x 100; None when either is missing or the paper value is 0."""
    if paper is None or ours is None or paper == 0:
        return None
    return (ours - paper) / paper * 100.0


def _fmt(x: float | None, missing: str = "–") -> str:
    return missing if x is None else f"{x:.3f}"


def _fmt_limit(x: float | None) -> str:
    return "–" if x is None else f"{x:g}"


def _fmt_diff(d: float | None) -> str:
    return "–" if d is None else f"{d:+.1f}"


def _ours(run: Run | None, condition: str, column: PaperColumn) -> float | None:
    """The fstcheck value of a column in the paper's unit (the display units agree)."""
    if run is None or condition not in run.conditions:
        return None
    ind = run.conditions[condition].get(column.indicator)
    if ind is None:
        raise UsageError(f"{run.source}: conditions[{condition}]: no indicator "
                         f"{column.indicator}")
    unit = ind.get("unit") or ""
    if not (unit == column.unit or (unit in _DASHES and column.unit in _DASHES)):
        raise UsageError(f"{run.source}: {condition}.{column.indicator}: unit {unit!r}, "
                         f"the paper's column is in {column.unit!r}")
    return ind.get("value")


def _slots(table: PaperTable, column: PaperColumn) -> list[tuple[str, RunKey, str]]:
    """(paper key, run key, header suffix) of each sub-column of a paper column."""
    slots = []
    h = str(LENGTH_TABLES_THICKNESS_MM)
    for key in column.values:
        if table.columns_kind == "length":
            slots.append((key, (key, h, table.side), f"L = {key} m"))
        elif table.columns_kind == "length-side":
            length, side = key.split("/")
            slots.append((key, (length, h, side), f"L = {length} m, {side}"))
        else:
            length, thickness = key.split("/")
            slots.append((key, (length, thickness, table.side),
                          f"L = {length} m, {thickness} mm"))
    return slots


def _limit_cells(table: PaperTable, runs: dict[RunKey, Run]) -> list[list[str]]:
    """Rows paper / fstcheck / difference of the limits (only where the paper prints limits)."""
    paper, ours, diff = [], [], []
    for col in table.columns:
        for _key, run_key, _ in _slots(table, col):
            run = runs.get(run_key)
            limits = {i[col.indicator].get("limit") for i in run.conditions.values()} if run else set()
            several = len(limits) > 1
            ours_limit = limits.pop() if len(limits) == 1 else None
            paper.append(_fmt_limit(col.limit))
            ours.append("per condition" if several else _fmt_limit(ours_limit))
            diff.append(_fmt_diff(difference_percent(col.limit, ours_limit)))
    return [["Specified code limits", "paper", *paper], ["", "fstcheck", *ours],
            ["", "Δ (%)", *diff]]


def render_table(table: PaperTable, paper: Paper, runs: dict[RunKey, Run]) -> str:
    """One paper table as Markdown: per paper row the rows paper, fstcheck, Δ (%)."""
    header = ["Calculation working condition", ""]
    for col in table.columns:
        unit = "" if col.unit in _DASHES else f" ({col.unit})"
        header += [f"{col.heading}{unit}, {s}" for _, _, s in _slots(table, col)]
    lines = ["| " + " | ".join(header) + " |",
             "| --- | --- |" + " ---: |" * (len(header) - 2)]
    for i, row in enumerate(paper.rows):
        condition = paper.conditions[row]
        p_cells, o_cells, d_cells = [], [], []
        for col in table.columns:
            for key, run_key, _ in _slots(table, col):
                run = runs.get(run_key)
                p, o = col.values[key][i], _ours(run, condition, col)
                p_cells.append(_fmt(p))
                o_cells.append("not run" if run is None or condition not in run.conditions
                               else _fmt(o, "n/a"))
                d_cells.append(_fmt_diff(difference_percent(p, o)))
        for label, kind, cells in ((row, "paper", p_cells), ("", "fstcheck", o_cells),
                                   ("", "Δ (%)", d_cells)):
            lines.append("| " + " | ".join([label, kind, *cells]) + " |")
    if any(c.limit is not None for c in table.columns):
        lines += ["| " + " | ".join(r) + " |" for r in _limit_cells(table, runs)]
    return "\n".join(lines)


def render_mapping(table: PaperTable, runs: dict[RunKey, Run]) -> str:
    """The fstcheck indicator behind each paper column, with the statistic of the results."""
    out = []
    for col in table.columns:
        stat = next((r.conditions[c][col.indicator].get("statistic")
                     for r in runs.values() for c in r.conditions
                     if col.indicator in r.conditions[c]), None)
        unit = "" if col.unit in _DASHES else f", {col.unit}"
        out.append(f"- {col.heading}{unit} = `{col.indicator}`" + (f": {stat}" if stat else ""))
    return "\n".join(out)


def split_notes(text: str) -> tuple[str, dict[int, str]]:
    """Notes prose: (text before the first "### Table N", {N: text of that block})."""
    parts = re.split(r"^### Table (\d+)[^\n]*\n", text, flags=re.M)
    return parts[0].strip(), {int(n): body.strip() for n, body in zip(parts[1::2], parts[2::2])}


def _git_commit() -> str:
    try:
        proc = subprocess.run(["git", "rev-parse", "--short=12", "HEAD"], cwd=ROOT,
                              capture_output=True, text=True, timeout=10, check=True)
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return proc.stdout.strip()


def _machine() -> str:
    return (f"{platform.system()} {platform.machine()}, {os.cpu_count()} cores, "
            f"Python {platform.python_version()}")


def render_header(runs: list[Run], commit: str, date: str, machine: str) -> str:
    versions = sorted({r.version for r in runs})
    lines = ["# Seed 002: published tables against fstcheck", "",
             "Generated by `python tools/seed002_tables.py` from fstcheck JSON results; the "
             "published values are typed in from seed 002 Tables 5-16 "
             "(tests/data/seed002_paper_tables.toml). Each paper row is followed by the "
             "fstcheck value and the difference Δ = (fstcheck − paper) / paper in %; "
             "`not run` = no fstcheck result for that slab, `n/a` = the model gives no value, "
             "`–` = no value (not legible in the paper, or no difference).", "",
             f"- fstcheck version {', '.join(versions)}, commit {commit}",
             f"- date {date}", f"- machine {machine}", "", "| result | case | slab | "
             "conditions | model | time step (s) | moving window | wall time (s) |",
             "| --- | --- | --- | --- | --- | ---: | --- | ---: |"]
    for r in runs:
        solvers = list(r.solver.values())
        models = sorted({str(s["model"]) for s in solvers if s.get("model")})
        steps = sorted({s["time_step_s"] for s in solvers if s.get("time_step_s")})
        windows = sorted({str(s["moving_window"]) for s in solvers if "moving_window" in s})
        wall = sum(s.get("wall_time_s") or 0.0 for s in solvers)
        lines.append(f"| {r.source} | {r.case_name} | L = {r.length_key} m, "
                     f"h = {r.thickness_key} mm, side isolators {r.side} | {len(r.conditions)} | {', '.join(models)} | "
                     f"{', '.join(f'{s:g}' for s in steps)} | {', '.join(windows)} | "
                     f"{wall:.0f} |")
    return "\n".join(lines)


def render_document(paper: Paper, runs: list[Run], notes: str, commit: str, date: str,
                    machine: str) -> str:
    indexed = index_runs(runs)
    preamble, per_table = split_notes(notes)
    parts = [render_header(runs, commit, date, machine)]
    if preamble:
        parts.append(preamble)
    for table in paper.tables:
        parts += [f"## Table {table.number}: {table.title}", render_table(table, paper, indexed),
                  render_mapping(table, indexed)]
        if table.number in per_table:
            parts.append(per_table[table.number])
    return "\n\n".join(parts) + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", nargs="+", type=Path, help="fstcheck JSON results")
    ap.add_argument("--paper", type=Path, default=PAPER)
    ap.add_argument("--notes", type=Path, default=NOTES)
    ap.add_argument("--commit", default=None)
    ap.add_argument("--date", default=None)
    ap.add_argument("--machine", default=None)
    args = ap.parse_args(argv)
    try:
        paper = load_paper(args.paper)
        runs = [r for p in args.results for r in load_runs(p)]
        notes = args.notes.read_text(encoding="utf-8") if args.notes.is_file() else ""
        date = args.date or datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
        sys.stdout.write(render_document(paper, runs, notes, args.commit or _git_commit(), date,
                                         args.machine or _machine()))
    except FstcheckError as exc:
        print(f"seed002_tables: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
