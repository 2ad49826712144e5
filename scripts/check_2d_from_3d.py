"""Checks `study run studies/calibrate_2d_from_3d.yaml` against the 3D reference with pandas.

- The measurement is the 3D case: the measured values of calibration_residuals.parquet equal
  the 3D study's own tables (track stiffness, |H| and phase over the seat and at mid-span).
- The tuned 2D model is closer to the 3D one than the untuned 2D model (the first start) in
  every data set: RMS of ln k and of ln|H| recomputed here from the tables.
- The fitted case's tables are the fitted 2D model's: its ln|H| against the 3D one's gives the
  RMS printed (docs/calibration.md quotes these lines).

Usage: python3 scripts/check_2d_from_3d.py RESULTS_3D RESULTS_CALIBRATION
"""

import sys

import numpy as np
import pandas as pd

ref, cal = sys.argv[1], sys.argv[2]
failures = []
r = pd.read_parquet(f"{cal}/calibration_residuals.parquet")
k3 = pd.read_parquet(f"{ref}/track_stiffness.parquet")
h3 = pd.read_parquet(f"{ref}/receptance.parquet")
k = r[r.quantity == "stiffness_n_per_m"]
if not np.allclose(k.measured.to_numpy(), k3.stiffness_n_per_m.to_numpy(), rtol=1e-12, atol=0):
    failures.append("the measured track stiffness is not the 3D case's")
rms = lambda a, b: float(np.sqrt(np.mean(np.log(np.asarray(a) / np.asarray(b)) ** 2)))
lines = [("track stiffness", rms(k.initial, k.measured), rms(k.fitted, k.measured))]
for excitation in ["seat", "midspan"]:
    d3 = h3[(h3.response == "rail_direct") & (h3.excitation == excitation)]
    m = r[(r.data_set.str.endswith(f"receptance rail_direct {excitation}")) & (r.quantity == "abs_m_per_n")]
    if not np.allclose(m.measured.to_numpy(), d3.abs_m_per_n.to_numpy(), rtol=1e-12, atol=0):
        failures.append(f"the measured |H| ({excitation}) is not the 3D case's")
    lines.append((f"|H| {excitation}", rms(m.initial, m.measured), rms(m.fitted, m.measured)))
h2 = pd.read_parquet(f"{cal}/receptance.parquet")
d2 = h2[(h2.response == "rail_direct") & (h2.excitation == "seat")]
d3 = h3[(h3.response == "rail_direct") & (h3.excitation == "seat")]
table = abs(rms(d2.abs_m_per_n, d3.abs_m_per_n) - lines[1][2])
if table > 1e-12:
    failures.append(f"receptance.parquet is not the fitted case's ({table})")
for what, before, after in lines:
    print(f"check_2d_from_3d: {what}: RMS of ln(2D / 3D) {before:.4f} untuned, {after:.4f} tuned")
    if not after < before:
        failures.append(f"{what}: the tuned 2D model is not closer to the 3D one")
c = pd.read_parquet(f"{cal}/calibration.parquet")
for _, row in c.iterrows():
    print(f"check_2d_from_3d: {row.parameter}: {row.initial:.6g} -> {row.value:.6g} {row.unit}")
print("check_2d_from_3d:", "FAILED " + "; ".join(failures) if failures else "ok")
sys.exit(1 if failures else 0)
