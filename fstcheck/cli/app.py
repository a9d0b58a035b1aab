"""The typer application and :func:`main`, the console-script entry point.

Exit codes (docs/results-format.md): 0 every checked indicator within its limit, 1 a limit
exceeded, 2 invalid input or misuse (one line on stderr, no traceback), 3 computation failed
(with advice), 130 interrupted. Commands raise :class:`~fstcheck.errors.FstcheckError`
subclasses, or ``typer.Exit(0|1|3)`` for a verdict; only :func:`main` prints errors.
"""
from __future__ import annotations

import importlib
import logging
import os
import sys

import click
import typer

from fstcheck._version import __version__
from fstcheck.cli.fast_exit import can_exit_now, exit_now
from fstcheck.errors import FstcheckError

__all__ = ["app", "build_app", "main", "COMMAND_MODULES"]

#: modules that each define ``register(app: typer.Typer) -> None``, in the order of ``--help``
COMMAND_MODULES = ("fstcheck.cli.run", "fstcheck.cli.sweep", "fstcheck.cli.validate",
                   "fstcheck.cli.init", "fstcheck.cli.codes", "fstcheck.cli.frequency",
                   "fstcheck.cli.contact")

#: command-line usage errors: click's, and those of the click copy that typer >= 0.2x vendors
#: (its ``ClickException`` derives from ``typer.TyperException``, not from click's)
_USAGE_ERRORS: tuple[type[BaseException], ...] = (click.exceptions.ClickException,) + (
    (typer.TyperException,) if hasattr(typer, "TyperException") else ())
_ABORTS: tuple[type[BaseException], ...] = (KeyboardInterrupt, click.exceptions.Abort, typer.Abort)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"fstcheck {__version__}")
        raise typer.Exit(0)


def _root(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                       help="Print the version and exit.")) -> None:
    """fstcheck — see `fstcheck COMMAND --help`."""


def build_app() -> typer.Typer:
    """The typer app with every command module of :data:`COMMAND_MODULES` registered."""
    application = typer.Typer(add_completion=False, no_args_is_help=True,
                              help="Floating-slab track design checks by vehicle-track coupled "
                                   "dynamics.")
    application.callback()(_root)
    for name in COMMAND_MODULES:
        importlib.import_module(name).register(application)
    return application


app = build_app()


class _StderrLines(logging.Handler):
    """One ``fstcheck: message`` line on the stderr of the moment (not the one at set-up)."""

    def emit(self, record: logging.LogRecord) -> None:
        print(f"fstcheck: {record.getMessage()}", file=sys.stderr)


def _show_solver_notices() -> None:
    """Print the solver's one-off notices (e.g. "compiling the solver (first run, ~N s)") as one
    ``fstcheck:`` line on stderr; the handler is attached once per process."""
    log = logging.getLogger("fstcheck.solver")
    if not any(isinstance(h, _StderrLines) for h in log.handlers):
        log.addHandler(_StderrLines())
        log.setLevel(logging.INFO)
        log.propagate = False


def main(argv: list[str] | None = None) -> int:
    """Console-script entry point: maps fstcheck errors to exit codes and one-line messages. As
    the program itself (``argv`` None: the arguments are the process's) it ends the process
    without the interpreter's teardown where that loses nothing (:mod:`fstcheck.cli.fast_exit`);
    called with ``argv`` (tests, scripts) it returns the exit code."""
    rc = _run(argv)
    if argv is None and can_exit_now():
        exit_now(rc)
    return rc


def _run(argv: list[str] | None) -> int:
    """The command of ``argv`` (None: ``sys.argv``); its exit code (module docstring)."""
    _show_solver_notices()
    try:
        rc = app(args=argv, standalone_mode=False)
        return int(rc or 0)
    except FstcheckError as e:
        print(f"fstcheck: {e}", file=sys.stderr)
        return e.exit_code
    except typer.Exit as e:
        return e.exit_code
    except _ABORTS:
        print("fstcheck: interrupted", file=sys.stderr)
        return 130
    except _USAGE_ERRORS as e:  # usage errors of the command line itself
        message = e.format_message() if hasattr(e, "format_message") else str(e)
        print(f"fstcheck: {message}", file=sys.stderr)
        return 2
    except Exception as e:
        if os.environ.get("FSTCHECK_DEBUG"):
            raise
        # a defect of fstcheck, not of the design: exit 3 (computation failed), never 1, so that
        # a CI gate does not read it as an exceeded limit
        print(f"fstcheck: internal error ({type(e).__name__}: {e}); the computation did not finish. "
              "Please report it with the case file; FSTCHECK_DEBUG=1 shows the traceback.",
              file=sys.stderr)
        return 3
