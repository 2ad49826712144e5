"""Writes the synthetic hammer-test data of studies/hammer.yaml (studies/data/hammer_*.csv).

They are not measurements: the default 2D track (thesis Table 3.1) computed by slabtrack at
pads 60 MN/m and 15 kN s/m, bed 150 MN/m^3 and 120 kN s/m^3 (studies/data/hammer_truth.yaml),
its direct receptance over seat 61 and at mid-span from 20 to 1200 Hz every 2 Hz, with 2 %
multiplicative normal noise on |H| and 0.02 rad on the phase (seed 25), and a coherence column
as an analyser would give it. Usage:

    study run studies/data/hammer_truth.yaml --out /tmp/hammer_truth
    python3 scripts/make_hammer_data.py /tmp/hammer_truth studies/data
"""

import sys

import numpy as np
import pyarrow.parquet as pq

truth, out = sys.argv[1], sys.argv[2]
t = pq.read_table(f"{truth}/receptance.parquet").to_pandas()
rng = np.random.default_rng(25)
for excitation in ["seat", "midspan"]:
    d = t[(t.response == "rail_direct") & (t.excitation == excitation)]
    magnitude = d.abs_m_per_n.values * np.exp(0.02 * rng.standard_normal(len(d)))
    phase = d.phase_rad.values + 0.02 * rng.standard_normal(len(d))
    # gamma^2 = 1 / (1 + 2 n_d sigma^2) for sigma = 0.02 and 25 averages (Bendat & Piersol).
    coherence = np.full(len(d), 1.0 / (1.0 + 2 * 25 * 0.02**2))
    with open(f"{out}/hammer_{excitation}.csv", "w") as f:
        f.write(f"# synthetic hammer test ({excitation}): see scripts/make_hammer_data.py\n")
        f.write("freq_hz,abs_m_per_n,phase_deg,coherence\n")
        for row in zip(d.freq_hz, magnitude, np.degrees(phase), coherence):
            f.write("{:g},{:.6e},{:.4f},{:.4f}\n".format(*row))
k = pq.read_table(f"{truth}/track_stiffness.parquet").to_pandas()
noise = np.exp(0.01 * rng.standard_normal(len(k)))
with open(f"{out}/track_stiffness.csv", "w") as f:
    f.write("# synthetic track stiffness (1 % noise): see scripts/make_hammer_data.py\n")
    f.write("x_m,stiffness_n_per_m,sigma\n")
    for x, s in zip(k.x_m, k.stiffness_n_per_m * noise):
        f.write(f"{x:.4f},{s:.5e},0.01\n")
