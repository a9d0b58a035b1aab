"""Command line: ``fstcheck run | validate | init | codes | receptance | spectrum | sweep``.

Exit codes (results-format.md): 0 all checked indicators within limits, 1 a limit exceeded,
2 invalid input or misuse (one line on stderr, no traceback), 3 computation failed (advice given).
"""
from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import List, Optional

import typer
from rich.console import Console

from fstcheck import __version__
from fstcheck.errors import FstcheckError, UsageError

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="Floating-slab track design checks by vehicle-track coupled dynamics.")


def _console(quiet: bool = False) -> Console:
    return Console(quiet=quiet, highlight=False, soft_wrap=False, width=None)


def _version(value: bool):
    if value:
        typer.echo(f"fstcheck {__version__}")
        raise typer.Exit(0)


@app.callback()
def _main(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                       help="Print the version and exit.")):
    """fstcheck — see `fstcheck COMMAND --help`."""


@app.command()
def validate(case: Path = typer.Argument(..., help="case TOML file")):
    """Load and check a case; print the resolved values with units. Computes nothing."""
    from fstcheck.case import load_case
    from fstcheck.case.display import render_case

    c = load_case(case)
    render_case(c, _console())


@app.command()
def init(out: Path = typer.Argument(..., help="case file to write"),
         preset: str = typer.Option("crh6", "--preset", help="vehicle preset (crh6, metro-b, metro-a)"),
         force: bool = typer.Option(False, "--force", help="overwrite an existing file")):
    """Write a commented starting case from a preset."""
    from fstcheck.atomic import write_text
    from fstcheck.case.init_template import init_case_text

    if out.exists() and not force:
        raise UsageError(f"{out}: exists (use --force to overwrite)")
    write_text(out, init_case_text(preset))
    typer.echo(f"wrote {out}")


@app.command()
def codes(code_id: Optional[str] = typer.Argument(None, help="profile id")):
    """List limit profiles, or print one profile's limits and sources."""
    from fstcheck.assess.codes_view import render_profile, render_profile_list

    con = _console()
    if code_id is None:
        render_profile_list(con)
    else:
        render_profile(code_id, con)


@app.command()
def run(cases: List[Path] = typer.Argument(..., help="case TOML file(s)"),
        json_out: Optional[Path] = typer.Option(None, "--json", help="write results JSON"),
        csv_dir: Optional[Path] = typer.Option(None, "--csv", help="write one CSV per table into DIR"),
        report: Optional[Path] = typer.Option(None, "--report", help="write an HTML (.html) or Markdown (.md) report"),
        junit: Optional[Path] = typer.Option(None, "--junit", help="write JUnit XML"),
        code: Optional[str] = typer.Option(None, "--code", help="limit profile id (overrides the case)"),
        save_histories: Optional[Path] = typer.Option(None, "--save-histories", help="write time histories (.npz)"),
        jobs: int = typer.Option(1, "--jobs", min=1, help="parallel local processes"),
        scheduler: Optional[str] = typer.Option(None, "--scheduler", help="run on a Dask cluster (ADDRESS, e.g. tcp://host:8786)"),
        no_cache: bool = typer.Option(False, "--no-cache", help="neither read nor write the result cache"),
        quiet: bool = typer.Option(False, "--quiet", help="no tables or progress")):
    """Run every [[condition]] of each case and print the pass/fail tables."""
    from fstcheck.runner import run_command

    code_ = run_command(cases, json_out=json_out, csv_dir=csv_dir, report=report, junit=junit,
                        code=code, save_histories=save_histories, jobs=jobs, quiet=quiet,
                        console=_console(quiet), scheduler=scheduler, no_cache=no_cache)
    raise typer.Exit(code_)


@app.command()
def sweep(case: Path = typer.Argument(..., help="case TOML file"),
          vary: List[str] = typer.Option([], "--vary", help="KEY=V1,V2,... (units allowed; replaces the key's \\[sweep.vary] list; repeatable)"),
          json_out: Optional[Path] = typer.Option(None, "--json", help="write results JSON (variants form)"),
          csv_dir: Optional[Path] = typer.Option(None, "--csv", help="write one CSV per comparison table into DIR"),
          report: Optional[Path] = typer.Option(None, "--report", help="write an HTML (.html) or Markdown (.md) report"),
          junit: Optional[Path] = typer.Option(None, "--junit", help="write JUnit XML"),
          code: Optional[str] = typer.Option(None, "--code", help="limit profile id (overrides the case)"),
          change_row: str = typer.Option("auto", "--change-row", help="auto, per-100mm, max-change or none"),
          along: Optional[str] = typer.Option(None, "--along", help="varied key of the columns within a group and of the change row (default: the last)"),
          jobs: int = typer.Option(1, "--jobs", min=1, help="parallel local processes"),
          scheduler: Optional[str] = typer.Option(None, "--scheduler", help="run on a Dask cluster (ADDRESS, e.g. tcp://host:8786)"),
          no_cache: bool = typer.Option(False, "--no-cache", help="neither read nor write the result cache"),
          quiet: bool = typer.Option(False, "--quiet", help="no tables or progress")):
    """Run the product of \\[sweep.vary] and --vary and print comparison tables (seed 002 Tables 9-16)."""
    from fstcheck.batch.sweep import sweep_command

    raise typer.Exit(sweep_command(case, vary=vary, json_out=json_out, csv_dir=csv_dir, report=report,
                                   junit=junit, code=code, jobs=jobs, scheduler=scheduler,
                                   no_cache=no_cache, quiet=quiet, console=_console(quiet),
                                   change_row=change_row, along=along))


@app.command()
def receptance(case: Path = typer.Argument(...),
               csv_dir: Optional[Path] = typer.Option(None, "--csv"),
               json_out: Optional[Path] = typer.Option(None, "--json"),
               plot_dir: Optional[Path] = typer.Option(None, "--plots"),
               quiet: bool = typer.Option(False, "--quiet")):
    """Track receptances (rail, slab, foundation) and key frequencies."""
    from fstcheck.frequency_cli import receptance_command

    raise typer.Exit(receptance_command(case, csv_dir, json_out, plot_dir, quiet))


@app.command()
def spectrum(case: Path = typer.Argument(...),
             csv_dir: Optional[Path] = typer.Option(None, "--csv"),
             json_out: Optional[Path] = typer.Option(None, "--json"),
             plot_dir: Optional[Path] = typer.Option(None, "--plots"),
             quiet: bool = typer.Option(False, "--quiet")):
    """Pseudo-excitation PSDs, transmission and ground vibration level."""
    from fstcheck.frequency_cli import spectrum_command

    raise typer.Exit(spectrum_command(case, csv_dir, json_out, plot_dir, quiet))


def main(argv: list[str] | None = None) -> int:
    """Console-script entry point: maps fstcheck errors to exit codes and one-line messages."""
    try:
        rc = app(args=argv, standalone_mode=False)
        return int(rc or 0)
    except FstcheckError as e:
        print(f"fstcheck: {e}", file=sys.stderr)
        return e.exit_code
    except typer.Exit as e:
        return e.exit_code
    except KeyboardInterrupt:
        print("fstcheck: interrupted", file=sys.stderr)
        return 130
    except Exception as e:  # click usage errors
        import click

        if isinstance(e, click.exceptions.ClickException):
            print(f"fstcheck: {e.format_message()}", file=sys.stderr)
            return 2
        if isinstance(e, click.exceptions.Abort):
            print("fstcheck: aborted", file=sys.stderr)
            return 130
        if os.environ.get("FSTCHECK_DEBUG"):
            raise
        # a defect of fstcheck, not of the design: exit 3 (computation failed), never 1, so that
        # a CI gate does not read it as an exceeded limit
        print(f"fstcheck: internal error ({type(e).__name__}: {e}); the computation did not finish. "
              "Please report it with the case file; FSTCHECK_DEBUG=1 shows the traceback.",
              file=sys.stderr)
        return 3


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
