"""Quantities with units at the edge of fstcheck (case loading and display).

Everything inside fstcheck is SI (m, kg, s, N, Pa, rad). A case file may give a value

* as a number: it is taken as SI, e.g. ``length = 3.6`` is 3.6 m, ``vertical_stiffness = 1.32e7``
  is 13.2 MN/m; the single exception are **train speeds** (``[[condition]] speed``,
  ``environment.reference_speed``), where a bare number is km/h (railway habit);
* as a string with units, parsed by pint: ``"13.2 kN/mm"``, ``"37.2 t"``, ``"1426.8 t*m^2"``,
  ``"0.02 N/mm^3"``, ``"140 km/h"``, ``"3217 cm^4"``, ``"9.8 kN*s/m"``.

:func:`parse_quantity` converts either to a float in SI after checking the dimension, and raises
:class:`fstcheck.errors.CaseError` (``file: key: expected a length, got "3.6 kN"``) otherwise.

Beware: in pint ``g`` is the gram, ``t`` the tonne, ``rad`` is dimensionless.
"""
from __future__ import annotations

import json
import math
import re
import sys
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from types import ModuleType

from fstcheck.errors import CaseError
from fstcheck.vocab import G


def _import_pint() -> ModuleType:
    """pint without its optional dask support. pint probes for dask at import and, when it is
    installed, imports ``dask.base`` (with toolz, jinja2, yaml: 0.07-0.1 s of CPU on the team's
    Xeon, a fifth of pint's import) only to let Quantities wrap dask arrays, which fstcheck never
    builds (it converts case values to floats). ``sys.modules["dask"] = None`` while pint is
    imported makes the probe find nothing; the entry is removed afterwards, so that the Dask
    executor (``--scheduler``) still imports dask normally."""
    if "pint" in sys.modules or "dask" in sys.modules:
        import pint
        return pint
    sys.modules["dask"] = None  # type: ignore[assignment]  # the import system's "not found"
    try:
        import pint
    finally:
        if sys.modules.get("dask", False) is None:
            del sys.modules["dask"]
    return pint


pint = _import_pint()


def _registry(cache_folder: str | Path | None = ":auto:") -> pint.UnitRegistry:
    """pint's registry, with its parsed definitions cached in ``cache_folder`` (":auto:": the
    user's cache directory; 0.04 s instead of 0.3 s of CPU to build it, every command that reads
    a case). pint keys the cache by its version, the Python version and the definition files'
    content. Where the cache cannot be used (a directory that cannot be created or written, a
    file left truncated by a concurrent first run, which pint does not check) the registry is
    built from the definitions without it: slower, never different."""
    if cache_folder is not None:
        try:
            return pint.UnitRegistry(cache_folder=cache_folder)
        except Exception:  # noqa: BLE001 - OSError, EOFError, UnpicklingError, ... of the cache
            pass
    return pint.UnitRegistry()


#: The one unit registry of fstcheck. Immutable configuration, safe as a module-level constant.
ureg: pint.UnitRegistry = _registry()
Q_ = ureg.Quantity


@dataclass(frozen=True)
class Dimension:
    """A physical dimension a case value may have."""

    name: str  #: human name used in messages ("length", "stiffness", ...)
    dimensionality: str | None  #: pint dimensionality; None = dimensionless
    si_unit: str  #: SI unit the value is converted to (pint syntax)
    si_label: str  #: SI unit as printed
    bare_unit: str | None = None  #: unit of a bare number if not SI (speeds: km/h)


def _d(name, dimensionality, si_unit, si_label, bare_unit=None):
    return Dimension(name, dimensionality, si_unit, si_label, bare_unit)


#: Dimension ids accepted by :func:`parse_quantity`.
DIMENSIONS: dict[str, Dimension] = {
    "length": _d("length", "[length]", "m", "m"),
    "mass": _d("mass", "[mass]", "kg", "kg"),
    "inertia": _d("mass moment of inertia", "[mass] * [length] ** 2", "kg*m**2", "kg·m²"),
    "stiffness": _d("stiffness", "[mass] / [time] ** 2", "N/m", "N/m"),
    "damping": _d("damping coefficient", "[mass] / [time]", "N*s/m", "N·s/m"),
    "stiffness_per_area": _d("stiffness per area", "[mass] / [length] ** 2 / [time] ** 2",
                             "N/m**3", "N/m³"),
    "damping_per_area": _d("damping per area", "[mass] / [length] ** 2 / [time]",
                           "N*s/m**3", "N·s/m³"),
    "stiffness_per_length": _d("stiffness per length", "[mass] / [length] / [time] ** 2",
                               "N/m**2", "N/m²"),
    "damping_per_length": _d("damping per length", "[mass] / [length] / [time]",
                             "N*s/m**2", "N·s/m²"),
    "modulus": _d("modulus", "[mass] / [length] / [time] ** 2", "Pa", "Pa"),
    "density": _d("density", "[mass] / [length] ** 3", "kg/m**3", "kg/m³"),
    "second_moment": _d("second moment of area", "[length] ** 4", "m**4", "m⁴"),
    "area": _d("area", "[length] ** 2", "m**2", "m²"),
    "mass_per_length": _d("mass per length", "[mass] / [length]", "kg/m", "kg/m"),
    "speed": _d("speed", "[length] / [time]", "m/s", "m/s"),
    "train_speed": _d("speed", "[length] / [time]", "m/s", "m/s", bare_unit="km/h"),
    "frequency": _d("frequency", "1 / [time]", "Hz", "Hz"),
    "time": _d("time", "[time]", "s", "s"),
    "angle": _d("angle", None, "rad", "rad"),
    "rotational_stiffness": _d("rotational stiffness", "[mass] * [length] ** 2 / [time] ** 2",
                               "N*m", "N·m/rad"),
    "rotational_damping": _d("rotational damping", "[mass] * [length] ** 2 / [time]",
                             "N*m*s", "N·m·s/rad"),
    "force": _d("force", "[mass] * [length] / [time] ** 2", "N", "N"),
    "number": _d("number", None, "dimensionless", ""),
}

_MAX_TEXT = 100
_FLOAT = r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?"
_NUMBER_RE = re.compile(rf"^\s*{_FLOAT}\s*$")
# "<number>[×10^n] <unit expression>"
_QUANTITY_RE = re.compile(
    rf"^\s*(?P<num>{_FLOAT})(?:\s*[×xX*]\s*10\s*(?:\^|\*\*)\s*(?P<exp>[+-]?\d{{1,3}}))?"
    r"\s*(?P<unit>.*?)\s*$")
# characters a unit expression may contain
_UNIT_CHARS_RE = re.compile(r"^[^\W\d]?[\w\s*/^()+\-·²³⁴¹⁻µμ%°]*$")
# small exponents (m^2, s**-1, m^(1/2) is not supported) and superscripts may carry digits
_UNIT_EXPONENT_RE = re.compile(r"(?:\^|\*\*)\s*\(?\s*[+-]?\d{1,2}\s*\)?|[²³⁴¹⁻]")
_DB_RE = re.compile(rf"^\s*({_FLOAT})\s*(dB)?\s*$", re.IGNORECASE)


def article(word: str) -> str:
    """'a' or 'an' for ``word`` (English indefinite article)."""
    return "an" if word[:1].lower() in "aeiou" else "a"


def describe_value(value: object) -> str:
    """How a user's value is quoted in messages: strings in double quotes, TOML spelling."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        text = value if len(value) <= 60 else value[:57] + "..."
        return json.dumps(text, ensure_ascii=False)
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, list):
        return "an array"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _clean(x: float) -> float:
    """Round away binary noise of unit conversion (0.02 N/mm^3 -> 2e7, not 19999999.999999996).

    Only a change below 1e-13 (relative) is applied, so true values (140 km/h = 38.888... m/s)
    keep their full precision.
    """
    if x == 0.0 or not math.isfinite(x):
        return x
    rounded = float(f"{x:.12g}")
    return rounded if abs(rounded - x) <= 1e-13 * abs(x) else x


class _QuantityError(ValueError):
    """Internal: the text is not a quantity of the wanted dimension."""


@lru_cache(maxsize=4096)
def _parse_text(text: str, dimension: str) -> float:
    dim = DIMENSIONS[dimension]
    if len(text) > _MAX_TEXT:
        raise _QuantityError
    if _NUMBER_RE.match(text):
        # a bare number inside a string: dimensionless, or km/h for train speeds
        number = float(text)
        if dim.bare_unit is not None:
            return float(Q_(number, dim.bare_unit).to(dim.si_unit).magnitude)
        if dim.dimensionality is None:
            return number
        raise _QuantityError
    m = _QUANTITY_RE.match(text)
    if m is None:
        raise _QuantityError
    unit_text = m.group("unit")
    if not unit_text or not _UNIT_CHARS_RE.match(unit_text):
        raise _QuantityError
    # the unit expression carries no numbers of its own, except small exponents and "1/x"
    rest = _UNIT_EXPONENT_RE.sub("", unit_text)
    rest = re.sub(r"^\s*1\s*/", "", rest)
    if re.search(r"\d", rest):
        raise _QuantityError
    magnitude = float(m.group("num"))
    if m.group("exp") is not None:
        magnitude *= 10.0 ** int(m.group("exp"))
    try:
        units = ureg.parse_units(unit_text.replace("·", "*"))
        q = Q_(magnitude, units)
        if dim.dimensionality is None:
            if not q.dimensionless:
                raise _QuantityError
        elif q.dimensionality != ureg.get_dimensionality(dim.dimensionality):
            raise _QuantityError
        return float(q.to(dim.si_unit).magnitude)
    except _QuantityError:
        raise
    except Exception as exc:  # pint raises many different types on bad text
        raise _QuantityError from exc


def parse_quantity(value: object, dimension: str, file: str | None = None,
                   key: str | None = None) -> float:
    """Return ``value`` as a float in SI units of ``dimension`` (a key of :data:`DIMENSIONS`).

    Numbers are SI (for ``train_speed`` km/h); strings must carry units of the right dimension.
    Booleans, tables, arrays, dates and non-finite numbers are rejected. Raises
    :class:`CaseError` ``(f'expected a {dimname}, got "{value}"', file, key)``.
    """
    if dimension not in DIMENSIONS:
        raise KeyError(f"unknown dimension {dimension!r}")
    dim = DIMENSIONS[dimension]
    expected = f"expected {article(dim.name)} {dim.name}"
    if dim.bare_unit:
        expected += f" (a bare number is {dim.bare_unit})"
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise CaseError(f"{expected}, got {describe_value(value)}", file=file, key=key)
    if isinstance(value, str):
        try:
            result = _parse_text(value.strip(), dimension)
        except _QuantityError:
            raise CaseError(f"{expected}, got {describe_value(value)}", file=file,
                            key=key) from None
    else:
        try:
            result = float(value)
        except OverflowError:
            raise CaseError(f"{expected}, got a number out of range", file=file,
                            key=key) from None
        if dim.bare_unit is not None:
            result = float(Q_(result, dim.bare_unit).to(dim.si_unit).magnitude)
    if not math.isfinite(result):
        raise CaseError(f"{expected}, got {describe_value(value)} (not a finite number)",
                        file=file, key=key)
    return _clean(result)


def parse_level_db(value: object, file: str | None = None, key: str | None = None) -> float:
    """A level or level correction in dB: a number or a string like ``"-5 dB"``."""
    if isinstance(value, bool):
        raise CaseError(f"expected a level in dB, got {describe_value(value)}", file=file, key=key)
    if isinstance(value, (int, float)):
        try:
            result = float(value)
        except OverflowError:
            raise CaseError("expected a level in dB, got a number out of range", file=file,
                            key=key) from None
    elif isinstance(value, str) and len(value) <= _MAX_TEXT and (match := _DB_RE.match(value)):
        result = float(match.group(1))
    else:
        raise CaseError(f"expected a level in dB, got {describe_value(value)}", file=file, key=key)
    if not math.isfinite(result):
        raise CaseError(f"expected a level in dB, got {describe_value(value)}", file=file, key=key)
    return result


def parse_load(value: object, file: str | None = None, key: str | None = None) -> float:
    """A load in N: a force (``"160 kN"``) or a mass (``"16 t"``, converted with g = 9.81 m/s^2).

    A bare number is N.
    """
    try:
        return parse_quantity(value, "force", file, key)
    except CaseError:
        if not isinstance(value, str):
            raise
    try:
        return _clean(parse_quantity(value, "mass", file, key) * G)
    except CaseError:
        raise CaseError(f"expected a force or a mass, got {describe_value(value)}", file=file,
                        key=key) from None


# ---------------------------------------------------------------- display helpers
#: Preferred engineering units for display, per dimension: (unit in pint syntax, label).
DISPLAY_UNITS: dict[str, tuple[str, str]] = {
    "length": ("m", "m"),
    "mass": ("t", "t"),
    "inertia": ("t*m**2", "t·m²"),
    "stiffness": ("kN/mm", "kN/mm"),
    "damping": ("kN*s/m", "kN·s/m"),
    "stiffness_per_area": ("N/mm**3", "N/mm³"),
    "damping_per_area": ("N*s/m**3", "N·s/m³"),
    "stiffness_per_length": ("MN/m**2", "MN/m²"),
    "damping_per_length": ("kN*s/m**2", "kN·s/m²"),
    "modulus": ("GPa", "GPa"),
    "density": ("kg/m**3", "kg/m³"),
    "second_moment": ("cm**4", "cm⁴"),
    "area": ("cm**2", "cm²"),
    "mass_per_length": ("kg/m", "kg/m"),
    "speed": ("m/s", "m/s"),
    "train_speed": ("km/h", "km/h"),
    "frequency": ("Hz", "Hz"),
    "time": ("s", "s"),
    "angle": ("mrad", "mrad"),
    "rotational_stiffness": ("MN*m", "MN·m/rad"),
    "force": ("kN", "kN"),
    "number": ("dimensionless", ""),
}


def format_number(x: float) -> str:
    """A compact number: ``37200``, ``0.43``, ``1.32e7``."""
    text = f"{x:.6g}"
    if "e" in text:
        mantissa, exponent = text.split("e")
        text = f"{mantissa}e{int(exponent)}"
    return text


def format_si(value: float, dimension: str) -> str:
    """``"37.2 t (37200 kg)"``: the value in a display unit, then in SI if that differs."""
    dim = DIMENSIONS[dimension]
    unit, label = DISPLAY_UNITS.get(dimension, (dim.si_unit, dim.si_label))
    if dim.dimensionality is None and dimension != "angle":
        return format_number(value)
    si = f"{format_number(value)} {dim.si_label}"
    if dimension == "second_moment" and abs(value) >= 1e-3:
        unit, label = "m**4", "m⁴"
    if dimension == "area" and abs(value) >= 0.1:
        unit, label = "m**2", "m²"
    if dimension == "modulus" and abs(value) < 1e9:
        unit, label = "MPa", "MPa"
    if dimension == "mass" and abs(value) < 100:
        unit, label = "kg", "kg"
    shown = Q_(value, dim.si_unit).to(unit).magnitude
    text = f"{format_number(shown)} {label}"
    return text if label == dim.si_label else f"{text} ({si})"
