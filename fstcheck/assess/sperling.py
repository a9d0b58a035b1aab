"""Sperling ride index W (GB 5599-85; GB/T 5599-2019 Appendix E).

Per spectral line of peak amplitude A (cm/s^2) and frequency f (Hz):
W_i = 0.896 (A^3 F(f) / f)^(1/10); lines combine as W = (sum W_i^10)^(1/10) over 0.5-40 Hz.
The constant 0.896 with A in cm/s^2 equals 3.567 with A in m/s^2 (0.896 * 100^0.3); the
rounded 3.57 used by some scripts gives values 0.083 % higher.

Spectral processing (:func:`sperling_segments`):

* ``"gb5599-2019"``: 5 s segments with 50 % overlap (hop = N // 2 samples), mean removed per
  segment, periodic Hann window, coherent-gain corrected amplitudes A_k = 2|X_k| / (N mean(w)),
  lines 0.5 <= f_k <= 40 Hz, W per segment, result = max over segments (GB/T 5599-2019 Appendix E as
  implemented by the third-party gbt5599-dynamics script [medium]). Samples after the last complete segment are
  not analysed; a record shorter than one segment is analysed as one segment of the whole record.
  Note: with the Hann window a pure tone on an FFT line also appears at half amplitude on the two
  neighbouring lines, so W comes out about 1.25^0.1 = 1.0226 times the single-line value (one
  reason why 2019 values exceed 1985 values, Zhang et al. 2023).
* ``"gb5599-1985"``: the whole record as one segment, mean removed, rectangular window,
  A_k = 2|X_k| / N.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.fft as sfft

__all__ = ["SPERLING_BAND_HZ", "SPERLING_WINDOW_S", "SPERLING_GRADES", "SperlingSegments",
           "sperling_frequency_correction", "sperling_sinusoid", "sperling_from_lines",
           "sperling_segments", "sperling", "sperling_grade"]

#: Frequency band of the summation (Hz), GB/T 5599-2019 Appendix E.
SPERLING_BAND_HZ = (0.5, 40.0)

#: Upper bounds of the grades excellent / good / qualified (GB 5599-85, GB/T 5599-2019).
SPERLING_GRADES = {
    "passenger": (2.50, 2.75, 3.00),   # GB 5599-85, GB/T 5599-2019 [medium-high]
    "freight": (3.50, 4.00, 4.25),     # GB 5599-85 [mem, medium]
    "locomotive": (2.75, 3.10, 3.45),  # TB/T 2360 / GB/T 5599-2019 [mem, low]
}

_METHODS = {"gb5599-2019": "hann", "gb5599-1985": "rectangular"}


def _direction(direction: str) -> str:
    d = str(direction).lower()
    if d not in ("vertical", "lateral"):
        raise ValueError(f"direction must be 'vertical' or 'lateral', got {direction!r}")
    return d


def sperling_frequency_correction(f, direction: str = "vertical") -> np.ndarray:
    """Sperling frequency-correction factor F(f) (dimensionless), GB 5599-85; GB/T 5599-2019 Appendix E.

    vertical: 0.325 f^2 (f < 5.9 Hz), 400/f^2 (5.9 <= f < 20 Hz), 1 (f >= 20 Hz);
    lateral:  0.8 f^2 (f < 5.4 Hz),  650/f^2 (5.4 <= f < 26 Hz), 1 (f >= 26 Hz).
    ``f`` in Hz (array). The piecewise law is evaluated for any f; restricting to 0.5-40 Hz is the
    caller's job (:func:`sperling_from_lines` does it).
    """
    f = np.asarray(f, dtype=float)
    if _direction(direction) == "vertical":
        c1, f1, c2, f2 = 0.325, 5.9, 400.0, 20.0
    else:
        c1, f1, c2, f2 = 0.8, 5.4, 650.0, 26.0
    with np.errstate(divide="ignore"):
        return np.where(f < f1, c1 * f**2, np.where(f < f2, c2 / f**2, 1.0))


def sperling_sinusoid(amplitude, frequency, direction: str = "vertical") -> np.ndarray | float:
    """Sperling index of one harmonic: W = 0.896 (A^3 F(f)/f)^0.1, A in cm/s^2 (GB 5599-85, §6).

    ``amplitude``: peak acceleration amplitude in m/s^2 (converted to cm/s^2 inside);
    ``frequency`` in Hz; result dimensionless. Vectorised over both arguments.
    """
    a_cm = 100.0 * np.abs(np.asarray(amplitude, dtype=float))
    f = np.asarray(frequency, dtype=float)
    w = 0.896 * (a_cm**3 * sperling_frequency_correction(f, direction) / f) ** 0.1
    return float(w) if np.ndim(w) == 0 else w


def sperling_from_lines(amplitudes, frequencies, direction: str = "vertical",
                        band: tuple[float, float] = SPERLING_BAND_HZ) -> np.ndarray | float:
    """W = 0.896 (sum_i A_i^3 F(f_i)/f_i)^0.1 over the lines with band[0] <= f_i <= band[1] (GB 5599-85).

    ``amplitudes``: peak amplitudes in m/s^2, shape (..., n_lines); ``frequencies``: Hz,
    shape (n_lines,). Result dimensionless, shape (...).
    """
    a_cm = 100.0 * np.abs(np.asarray(amplitudes, dtype=float))
    f = np.asarray(frequencies, dtype=float)
    sel = (f >= band[0]) & (f <= band[1])
    g = sperling_frequency_correction(f[sel], direction) / f[sel]
    total = np.sum(a_cm[..., sel] ** 3 * g, axis=-1)
    w = 0.896 * total**0.1
    return float(w) if np.ndim(w) == 0 else w


#: Length of the analysis windows of GB/T 5599-2019 Appendix E (s).
SPERLING_WINDOW_S = 5.0
#: Segments transformed together (the temporaries hold this many segments, not the record).
SEGMENTS_PER_BLOCK = 16


@dataclass(frozen=True)
class SperlingSegments:
    """Per-segment Sperling values and the processing used (for reports).

    ``values``: W of each segment; ``starts_s``: segment start times (s from the record start);
    ``fft_length``: samples per segment (= FFT length, no zero padding); ``frequency_resolution_hz``
    = fs / fft_length; ``window``: "hann" or "rectangular"; ``overlap``: fraction (0.5 or 0);
    ``method``, ``direction``, ``band_hz``.
    """

    values: np.ndarray
    starts_s: np.ndarray
    fft_length: int
    frequency_resolution_hz: float
    window: str
    overlap: float
    method: str
    direction: str
    band_hz: tuple[float, float] = SPERLING_BAND_HZ

    @property
    def value(self) -> float:
        """The assessed W: the maximum over segments."""
        return float(np.max(self.values))

    def describe(self) -> str:
        return (f"{self.method}: max W over {len(self.values)} segment(s) of {self.fft_length} samples "
                f"(df = {self.frequency_resolution_hz:.3g} Hz), {self.window} window, "
                f"{self.overlap:.0%} overlap, {self.band_hz[0]:g}-{self.band_hz[1]:g} Hz")


def sperling_segments(acceleration, fs: float, direction: str = "vertical", method: str = "gb5599-2019",
                      segment_s: float = SPERLING_WINDOW_S, window: str | None = None) -> SperlingSegments:
    """Sperling index W of each analysis segment (module docstring for the processing).

    ``acceleration``: 1-D car-body acceleration in m/s^2; ``fs`` Hz (must exceed 80 Hz so the
    band reaches 40 Hz); ``segment_s`` s (gb5599-2019 only); ``window`` overrides the method's
    window ("hann" or "rectangular"), None = the method's own.
    """
    x = np.asarray(acceleration, dtype=float)
    if x.ndim != 1:
        raise ValueError("sperling expects a 1-D acceleration history")
    direction = _direction(direction)
    if method not in _METHODS:
        raise ValueError(f"unknown Sperling method {method!r}; expected one of {list(_METHODS)}")
    if fs <= 2 * SPERLING_BAND_HZ[1]:
        raise ValueError(f"fs = {fs} Hz too low: the Sperling band reaches {SPERLING_BAND_HZ[1]} Hz")
    win_name = window or _METHODS[method]
    if win_name not in ("hann", "rectangular"):
        raise ValueError(f"window must be 'hann' or 'rectangular', got {window!r}")
    n = x.size
    if method == "gb5599-2019":
        nseg = int(round(segment_s * fs))
        if nseg >= n:
            nseg, hop = n, n
        else:
            hop = nseg // 2
        overlap = 0.0 if hop == nseg else 1.0 - hop / nseg
    else:
        nseg, hop, overlap = n, n, 0.0
    if nseg < 4:
        raise ValueError("record too short for a Sperling analysis")
    starts = np.arange(0, n - nseg + 1, hop)
    windows = np.lib.stride_tricks.sliding_window_view(x, nseg)
    w = np.hanning(nseg + 1)[:-1] if win_name == "hann" else np.ones(nseg)  # periodic Hann
    freqs = sfft.rfftfreq(nseg, d=1.0 / fs)
    values = np.empty(len(starts))
    for g in range(0, len(starts), SEGMENTS_PER_BLOCK):  # a few segments at a time: no copy of the record
        segs = windows[starts[g:g + SEGMENTS_PER_BLOCK]]
        segs = segs - segs.mean(axis=-1, keepdims=True)
        spec = sfft.rfft(segs * w, axis=-1)
        amp = 2.0 * np.abs(spec) / (nseg * np.mean(w))
        values[g:g + SEGMENTS_PER_BLOCK] = sperling_from_lines(amp, freqs, direction)
    return SperlingSegments(values=values, starts_s=starts / fs, fft_length=int(nseg),
                            frequency_resolution_hz=fs / nseg, window=win_name, overlap=overlap,
                            method=method, direction=direction)


def sperling(acceleration, fs: float, direction: str = "vertical", method: str = "gb5599-2019",
             segment_s: float = 5.0, window: str | None = None) -> float:
    """Sperling ride index W (dimensionless) of a car-body acceleration history (m/s^2, fs in Hz).

    GB/T 5599-2019 Appendix E as implemented by the gbt5599-dynamics script (``method="gb5599-2019"``: max over 5 s
    Hann segments) or GB 5599-85 (``"gb5599-1985"``: whole record, rectangular window). See
    :func:`sperling_segments` for the processing details.
    """
    return sperling_segments(acceleration, fs, direction, method, segment_s, window).value


def sperling_grade(w: float, vehicle: str = "passenger") -> str:
    """Grade of a Sperling index: "excellent" / "good" / "qualified" / "fails" (GB 5599-85, GB/T 5599-2019).

    Upper bounds (inclusive): passenger 2.50/2.75/3.00 (GB 5599-85, GB/T 5599-2019), freight
    3.50/4.00/4.25 (GB 5599-85 [mem]), locomotive 2.75/3.10/3.45 (TB/T 2360 [mem, low]).
    """
    if vehicle not in SPERLING_GRADES:
        raise ValueError(f"unknown vehicle {vehicle!r}; expected one of {list(SPERLING_GRADES)}")
    ex, good, qual = SPERLING_GRADES[vehicle]
    if w <= ex:
        return "excellent"
    if w <= good:
        return "good"
    if w <= qual:
        return "qualified"
    return "fails"
