"""Text of values, limits, units, group titles, variant labels and verdict lines.

Shared by every renderer (terminal, HTML, Markdown, CSV, JUnit): one formatting of a value per
display unit (:func:`format_value`), of a limit (:func:`format_limit`) and of a varied value of
a sweep (:func:`variant_label`).
"""
from __future__ import annotations

import math
import re
from typing import Any, Iterable, Mapping, Sequence

from fstcheck.results import Results

__all__ = ["GROUP_TITLES", "unit_shown", "format_value", "format_limit", "group_title",
           "failed_operator", "with_unit", "exceedances", "verdict_line",
           "comparison_verdict_line", "format_varied", "variant_label", "key_symbol"]

#: Table titles per group (seed 002 Tables 5-8 wording).
GROUP_TITLES = {
    "wheel-rail safety": "Wheel–rail safety indicators",
    "vehicle stability and comfort": "Vehicle stability and comfort indicators",
    "rail vibration": "Rail vibration indicators",
    "slab vibration": "Slab vibration indicators",
    "environment": "Environmental vibration indicators",
}

_NO_UNIT = {"", "-", "–", "—", "1", None}

#: Decimals shown per display unit (seed 002 prints 3 decimals for kN, g, mm and indices).
_DECIMALS = {"kN": 3, "N": 1, "g": 3, "mm": 3, "m": 4, "m/s^2": 3, "m/s²": 3, "dB": 1,
             "Hz": 2, "%": 1, "kN/mm": 2, "s": 3}
_DEFAULT_DECIMALS = 3
#: short symbols of varied keys in variant labels (seed 002: "L = 3.6 m", "h = 350 mm")
_SYMBOLS = {"track.slab.length": "L", "track.slab.thickness": "h", "track.slab.width": "b",
            "track.side_isolator.count_per_end": "side isolators per slab end"}
_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"

def unit_shown(unit: str | None) -> bool:
    return unit not in _NO_UNIT


def _decimals(unit: str | None) -> int:
    return _DECIMALS.get(unit or "", _DEFAULT_DECIMALS)


def format_value(value: float | None, unit: str | None = None) -> str:
    """Engineering precision per unit: kN, g, mm and indices 3 decimals (76.143), dB 1."""
    if value is None:
        return "n/a"
    if not math.isfinite(value):
        return str(value)
    return f"{value:.{_decimals(unit)}f}"


def format_limit(limit: float | None, comparison: str | None = "<=") -> str:
    """A limit as codes print it: 250, 60.92, 1.0, 0.15; ">=" limits get a "≥ " prefix."""
    if limit is None:
        return "—"
    s = f"{limit:.4g}"
    if "e" not in s and "." not in s and abs(limit) < 10:
        s += ".0"
    return ("≥ " + s) if comparison == ">=" else s


def group_title(group: str) -> str:
    return GROUP_TITLES.get(group, group[:1].upper() + group[1:] + " indicators")


def failed_operator(comparison: str | None) -> str:
    return "<" if comparison == ">=" else ">"


def with_unit(text: str, unit: str | None) -> str:
    return f"{text} {unit}" if unit_shown(unit) else text


def exceedances(results: Results, prefix: str = "") -> list[str]:
    """One line per failing condition × indicator: "curve-160: Derailment coefficient 0.950 > 0.9"."""
    out = []
    for cond in results.conditions:
        for ind in cond.indicators:
            if ind.passed is False:
                value = with_unit(format_value(ind.value, ind.unit), ind.unit)
                limit = with_unit(format_limit(ind.limit, None), ind.unit)
                out.append(f"{prefix}{cond.name}: {ind.label} {value} {failed_operator(ind.comparison)} {limit}")
    return out


def _counts(results_iter: Iterable[Results]) -> tuple[int, int]:
    checked = unchecked = 0
    for res in results_iter:
        for cond in res.conditions:
            for ind in cond.indicators:
                if ind.passed is None:
                    unchecked += 1
                else:
                    checked += 1
    return checked, unchecked


def _verdict(checked: int, unchecked: int, fails: list[str], max_items: int | None) -> str:
    tail = f"; {unchecked} not checked (no limit or n/a)" if unchecked else ""
    if not fails:
        if checked == 0:
            return f"PASS: no indicator has both a value and a limit{tail}"
        return f"PASS: all {checked} checked indicators within limits{tail}"
    word = "exceedance" if len(fails) == 1 else "exceedances"
    shown = fails if max_items is None or len(fails) <= max_items else fails[:max_items]
    more = f"; … and {len(fails) - len(shown)} more (see the tables)" if len(shown) < len(fails) else ""
    return f"FAIL: {len(fails)} {word}: " + "; ".join(shown) + more


def verdict_line(results: Results, max_items: int | None = 10) -> str:
    """ "PASS: all N checked indicators within limits" or "FAIL: k exceedances: ..." (each
    failing condition/indicator with value vs limit; at most ``max_items`` listed)."""
    checked, unchecked = _counts([results])
    return _verdict(checked, unchecked, exceedances(results), max_items)


def comparison_verdict_line(variant_results: Sequence[tuple[Mapping[str, Any], Results]],
                            max_items: int | None = 10) -> str:
    """The verdict over every variant of a sweep; failures name their variant."""
    fails: list[str] = []
    for values, res in variant_results:
        fails += exceedances(res, prefix=f"[{variant_label(values)}] ")
    checked, unchecked = _counts(r for _, r in variant_results)
    return _verdict(checked, unchecked, fails, max_items)


def format_varied(value: Any) -> str:
    """A varied value as written, number and unit spaced: ``"350mm"`` -> ``350 mm``, 0.35 ->
    ``0.35``, True -> ``true``, lists and tables element by element."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return re.sub(rf"^\s*({_NUM})\s*(?=[^\s\d.])", r"\1 ", value).strip()
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k} = {format_varied(v)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(format_varied(v) for v in value) + "]"
    return str(value)


def key_symbol(key: str) -> str:
    """The name of a varied key in labels: "L" for track.slab.length ("h" thickness, "b" width,
    "side isolators per slab end" for track.side_isolator.count_per_end), else the key without
    its "track." prefix."""
    return _SYMBOLS.get(key) or (key[len("track."):] if key.startswith("track.") else key)


def variant_label(values: Mapping[str, Any]) -> str:
    """ "L = 3.6 m, h = 350 mm" from {"track.slab.length": "3.6 m", "track.slab.thickness":
    "350mm"}; a boolean key reads "with side isolators" / "without side isolators"."""
    parts = []
    for key, value in values.items():
        if isinstance(value, bool):
            name = key_symbol(key).replace("_", " ").replace(".", " ")
            parts.append(f"with {name}" if value else f"without {name}")
        else:
            parts.append(f"{key_symbol(key)} = {format_varied(value)}")
    return ", ".join(parts) or "base"
