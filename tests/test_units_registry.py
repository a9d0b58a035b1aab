"""The unit registry: cached definitions where the user cache can be written, plain otherwise."""
from __future__ import annotations

import pint
import pytest

from fstcheck import units


def test_registry_without_a_writable_cache_falls_back(monkeypatch):
    """A cache directory that cannot be created (OSError) gives an uncached registry that parses
    the same quantities, not a failure at import."""
    real = pint.UnitRegistry

    def registry(*args, **kwargs):
        if kwargs.get("cache_folder"):
            raise FileNotFoundError("no cache directory")
        return real(*args, **kwargs)

    monkeypatch.setattr(units.pint, "UnitRegistry", registry)
    ureg = units._registry()
    assert ureg("13.2 kN/mm").to_base_units().magnitude == 13.2e6


def test_module_registry_parses_case_quantities():
    """The module's registry (cached or not) gives SI values of the case-file strings."""
    assert units.ureg("37.2 t").to("kg").magnitude == 37200.0
    assert abs(units.ureg("0.02 N/mm^3").to_base_units().magnitude - 2.0e7) <= 2.0e7 * 1e-15


#: case-file strings of every dimension the case format uses, and conversions the display makes
QUANTITIES = ["13.2 kN/mm", "37.2 t", "1426.8 t*m^2", "0.02 N/mm^3", "140 km/h", "3217 cm^4",
              "9.8 kN*s/m", "34.5 GPa", "2500 kg/m^3", "60.64 kg/m", "1:40", "1 mrad", "20 Hz",
              "0.1 ms", "160 kN", "77.45 cm^2", "50 N*s/mm", "4000 km", "1.5 MN*m"]


def _values(ureg) -> list[float]:
    out = []
    for text in QUANTITIES:
        try:
            q = ureg(text)
        except Exception:  # noqa: BLE001 - a ratio such as 1:40 is not a pint expression
            continue
        out.append(q.to_base_units().magnitude if hasattr(q, "to_base_units") else float(q))
    return out


def test_cached_registry_parses_exactly_as_the_uncached(tmp_path):
    """The definitions pint reads back from its cache give the same SI values, bit for bit, as
    those parsed from its definition files (first build writes the cache, second reads it)."""
    plain = _values(pint.UnitRegistry())
    first = units._registry(tmp_path / "cache")
    assert list((tmp_path / "cache").glob("*.pickle"))  # the cache was written
    second = units._registry(tmp_path / "cache")
    assert _values(first) == plain and _values(second) == plain


def test_cache_folder_that_cannot_be_created_falls_back_quietly(tmp_path, capfd):
    """A cache path below a regular file (NotADirectoryError, also for root, to whom a read-only
    directory is writable): an uncached registry, nothing printed, the same values."""
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    ureg = units._registry(blocker / "cache")
    assert _values(ureg) == _values(pint.UnitRegistry())
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_truncated_cache_files_fall_back_quietly(tmp_path, capfd):
    """Cache files cut short (a concurrent first run of two processes, a full disk: pint writes
    them in place and reads them back unchecked, UnpicklingError) give an uncached registry, not
    a failure of every command."""
    folder = tmp_path / "cache"
    units._registry(folder)
    for f in folder.glob("*.pickle"):
        f.write_bytes(f.read_bytes()[:100])
    ureg = units._registry(folder)
    assert _values(ureg) == _values(pint.UnitRegistry())
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_pint_is_imported_without_dask_and_dask_still_imports():
    """fstcheck.units imports pint with its dask probe answered "absent" (start-up), and leaves
    dask importable for the Dask executor."""
    import subprocess
    import sys

    code = ("import sys, fstcheck.units as u\n"
            "print('dask' in sys.modules, u.pint.compat.HAS_DASK)\n"
            "before = u.ureg('140 km/h').to('m/s').magnitude\n"
            "import dask.distributed\n"
            "print(repr(before), repr(u.ureg('140 km/h').to('m/s').magnitude))\n")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr
    first, second = proc.stdout.splitlines()
    assert first == "False False"  # no dask at import, pint told it is absent
    before, after = (float(x) for x in second.split())
    assert after == before  # the registry still works once dask is imported
    assert before == pytest.approx(140 / 3.6, abs=1e-14)
