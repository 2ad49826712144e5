"""Checks the tables of `study run studies/hammer.yaml` with pandas, independently of slabtrack.

- calibration_residuals.parquet: every residual recomputed from its measured and fitted value
  and the measurement file's coherence, w = |gamma| / sqrt(1 - gamma^2) on ln|H| and on the
  wrapped phase (docs/calibration.md), within 1e-9; the measured values equal the files'.
- calibration.parquet: each estimate within 3 standard errors of the truth the synthetic data
  were made at (scripts/make_hammer_data.py), its interval inside the bounds, no note.
- cases.parquet: the fitted case is `ok` at the estimates.

Usage: python3 scripts/check_hammer.py RESULTS_DIR STUDIES_DIR
"""

import sys

import numpy as np
import pandas as pd

out, studies = sys.argv[1], sys.argv[2]
TRUTH = {"pads.stiffness": 60e6, "pads.damping": 15e3, "foundation.stiffness": 150e6, "foundation.damping": 120e3}
failures = []
r = pd.read_parquet(f"{out}/calibration_residuals.parquet")
for n, excitation in enumerate(["seat", "midspan"]):
    m = pd.read_csv(f"{studies}/data/hammer_{excitation}.csv", comment="#")
    g2 = m.coherence.to_numpy()
    w = np.sqrt(g2) / np.sqrt(np.maximum(1 - g2, 1e-4))
    rows = r[r.data_set == f"{n}: receptance rail_direct {excitation}"]
    mag, ph = rows[rows.quantity == "abs_m_per_n"], rows[rows.quantity == "phase_rad"]
    if len(mag) != len(m) or len(ph) != len(m):
        failures.append(f"{excitation}: {len(mag)} and {len(ph)} residual rows for {len(m)} measured points")
        continue
    if np.max(np.abs(mag.measured.to_numpy() / m.abs_m_per_n.to_numpy() - 1)) > 1e-12:
        failures.append(f"{excitation}: measured |H| differs from the file")
    expect = w * (np.log(mag.fitted.to_numpy()) - np.log(mag.measured.to_numpy()))
    d = ph.fitted.to_numpy() - ph.measured.to_numpy()
    expect_phase = w * (d - 2 * np.pi * np.round(d / (2 * np.pi)))
    err = max(np.max(np.abs(expect - mag.residual)), np.max(np.abs(expect_phase - ph.residual)))
    print(f"check_hammer: {excitation}: {len(m)} points, residuals recomputed within {err:.1e}")
    if err > 1e-9:
        failures.append(f"{excitation}: residuals differ from the recomputed ones by {err}")
c = pd.read_parquet(f"{out}/calibration.parquet")
for _, row in c.iterrows():
    t = TRUTH[row.parameter]
    z = (row.value - t) / row.std_error
    print(f"check_hammer: {row.parameter}: {row.value:.6g} {row.unit} (truth {t:g}, {z:+.2f} standard errors)")
    if abs(z) > 3 or not (row.lower <= row.ci95_low < row.value < row.ci95_high <= row.upper) or not pd.isna(row.note):
        failures.append(f"{row.parameter}: {row.to_dict()}")
cases = pd.read_parquet(f"{out}/cases.parquet")
if list(cases.status) != ["ok"] or any(abs(cases[p][0] / c.set_index("parameter").value[p] - 1) > 1e-12 for p in TRUTH):
    failures.append(f"the fitted case: {cases[['status', *TRUTH]].to_dict()}")
print("check_hammer:", "FAILED " + "; ".join(failures) if failures else "ok")
sys.exit(1 if failures else 0)
