"""Reference data for slabtrack's zero-phase low-pass filter (src/dynamics/spectrum.rs, `lowpass`):
SciPy's forward-backward first-order Butterworth with odd padding of the same length.

Writes tests/data/filtfilt_scipy.csv (header line: dt, cutoff, pad; then x, y per line). With
--check, compares a fresh computation with the committed file and exits 1 if they differ.
"""
import io
import math
import sys
from pathlib import Path

import numpy as np
from scipy.signal import butter, filtfilt

DT, CUTOFF, N = 2e-5, 400.0, 5000
F0 = CUTOFF / math.sqrt(math.sqrt(2.0) - 1.0)
PAD = max(3, math.ceil(3.0 / (2.0 * math.pi * F0 * DT)))


def reference() -> str:
    rng = np.random.default_rng(20261216)
    x = 83_385.0 + np.cumsum(rng.normal(0.0, 400.0, N))
    x[2500:2520] += 40_000.0  # an impact
    b, a = butter(1, F0 / (0.5 / DT))
    y = filtfilt(b, a, x, padtype="odd", padlen=PAD)
    out = io.StringIO()
    out.write("# scipy.signal.filtfilt(butter(1, f0), padtype='odd', padlen=pad); scripts/filtfilt_reference.py\n")
    out.write(f"{DT!r},{CUTOFF!r},{PAD}\n")
    for xi, yi in zip(x, y):
        out.write(f"{float(xi)!r},{float(yi)!r}\n")
    return out.getvalue()


if __name__ == "__main__":
    path = Path(__file__).resolve().parent.parent / "tests" / "data" / "filtfilt_scipy.csv"
    text = reference()
    if "--check" in sys.argv:
        old = np.loadtxt(path, delimiter=",", comments="#", skiprows=2)
        new = np.loadtxt(io.StringIO(text), delimiter=",", comments="#", skiprows=2)
        worst = float(np.max(np.abs(old - new)))
        print(f"filtfilt reference: largest difference from the committed file {worst:.3e}")
        sys.exit(0 if worst < 1e-6 else 1)
    path.write_text(text)
    print(f"wrote {path}: {N} samples, pad {PAD}")
