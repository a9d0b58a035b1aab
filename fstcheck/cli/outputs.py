"""Output files of ``run`` and ``sweep`` (JSON, CSV, JUnit, HTML/Markdown report, histories).

Imported by the command bodies only; each writer's renderer is imported when its file is asked
for (a run without output files imports none of them).
"""
from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any, Sequence

__all__ = ["case_text", "write_run_outputs", "write_sweep_outputs"]


def case_text(case) -> str:
    """The resolved case as ``fstcheck validate`` prints it, as plain text for a report."""
    from rich.console import Console

    from fstcheck.case.display import render_case

    con = Console(record=True, width=110, file=io.StringIO())
    render_case(case, con)
    return con.export_text()


def _write_report(path: Path, results_list, texts, settings, **variant_kw) -> None:
    if Path(path).suffix.lower() in (".html", ".htm"):
        from fstcheck.report.html import write_html_report

        write_html_report(path, results_list, texts, settings, **variant_kw)
    else:
        from fstcheck.report.markdown import write_markdown_report

        write_markdown_report(path, results_list, texts, settings, **variant_kw)


def write_run_outputs(results_list: Sequence, cases: Sequence, *, json_out=None, csv_dir=None,
                      junit=None, report=None, save_histories=None) -> None:
    """The files ``fstcheck run`` was asked for. Several cases: the JSON is an array of the
    one-case documents and each case's CSV tables go into ``csv_dir/<case name>/``."""
    single = len(results_list) == 1
    if json_out:
        from fstcheck.report.json_out import results_to_json, write_json

        if single:
            write_json(json_out, results_list[0])
        else:
            from fstcheck.atomic import write_text

            docs = [results_to_json(r) for r in results_list]
            write_text(json_out, json.dumps(docs, indent=2, ensure_ascii=False, allow_nan=False) + "\n")
    if csv_dir:
        from fstcheck.report.csv_out import write_csv_tables

        for res in results_list:
            write_csv_tables(csv_dir if single else Path(csv_dir) / res.case_name, res)
    if junit:
        from fstcheck.report.junit import write_junit

        write_junit(junit, results_list)
    if report:
        settings = [{c.name: (c.solver.to_dict() if c.solver else None) for c in r.conditions}
                    for r in results_list]
        _write_report(report, results_list, [case_text(c) for c in cases], settings)
    if save_histories:
        from fstcheck.report.histories import save_histories_npz

        save_histories_npz(save_histories, results_list)


def write_sweep_outputs(shown: Sequence[tuple[dict[str, Any], Any]],
                        si: Sequence[tuple[dict[str, Any], Any]], base, *, json_out=None,
                        csv_dir=None, junit=None, report=None, change_row: str = "auto",
                        along: str | None = None) -> None:
    """The files ``fstcheck sweep`` was asked for: ``shown`` pairs each variant's values as the
    user wrote them with its Results (tables), ``si`` the validated SI values (JSON)."""
    if json_out:
        from fstcheck.report.json_out import write_json

        write_json(json_out, list(si))
    if csv_dir:
        from fstcheck.report.csv_out import write_csv_tables

        write_csv_tables(csv_dir, list(shown), change_row=change_row, along=along)
    if junit:
        from fstcheck.report.junit import write_junit

        write_junit(junit, list(shown))
    if report:
        _write_report(report, [], case_text(base), None, variants=list(shown),
                      change_row=change_row, along=along)
