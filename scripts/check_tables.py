#!/usr/bin/env python3
"""Reads the tables of a study run with pandas and pyarrow, as a user would, and checks
their columns, row counts and values. Usage: check_tables.py RESULTS_DIR (of studies/smoke.yaml)."""
import json
import sys
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq


def main(out: Path) -> None:
    cases = pd.read_parquet(out / "cases.parquet")
    assert len(cases) == 2, cases
    assert (cases["status"] == "ok").all(), cases[["case_id", "status", "error"]]
    assert list(cases["foundation.stiffness"]) == [50e6, 200e6]
    assert cases["stiffness_mean_n_per_m"].is_monotonic_increasing
    for col in ["case_id", "case_index", "elapsed_s", "receptance_peak1_hz", "pinned_pinned_hz"]:
        assert col in cases.columns, col

    rec = pd.read_parquet(out / "receptance.parquet")
    assert set(rec["response"]) == {"rail_direct", "slab_cross"}
    assert set(rec["excitation"]) == {"seat", "midspan"}
    assert len(rec) == 2 * 2 * 2 * 121
    assert ((rec["abs_m_per_n"] ** 2 - rec["re_m_per_n"] ** 2 - rec["im_m_per_n"] ** 2).abs() < 1e-30).all()

    stiff = pd.read_parquet(out / "track_stiffness.parquet")
    joined = stiff.merge(cases[["case_id", "foundation.stiffness"]], on="case_id")
    assert joined.groupby("foundation.stiffness")["stiffness_n_per_m"].mean().is_monotonic_increasing

    meta = pq.read_metadata(out / "cases.parquet").metadata
    assert meta[b"study"] == b"smoke", meta
    manifest = json.loads((out / "manifest.json").read_text())
    assert [c["status"] for c in manifest["cases"]] == ["ok", "ok"]
    print(f"check_tables: {out}: pandas {pd.__version__} read every table")
    print("check_tables: 1 passed, 0 failed")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
