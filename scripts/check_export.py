#!/usr/bin/env python3
"""Reads a case's exported model (`study export`) with tools we did not write and repeats the
program's analyses on it. Usage: check_export.py RESULTS_DIR EXPORT_DIR, where RESULTS_DIR is
a `study run` of the same study (it holds the case's tables) and EXPORT_DIR the export of one
of its cases; with --direct-receptance (a run whose receptance method is direct) the
receptance is checked too.

Checks, against the case's own tables:
- K.mtx, M.mtx, C.mtx read by scipy.io.mmread: square, symmetric, as many equations as the
  DOF table (dofs.csv, read by pandas) and case.json;
- the lowest eigenvalues of K phi = omega^2 M phi by scipy.sparse.linalg.eigsh (shift-invert
  about 0) against the real modes of modes.parquet, relative 1e-8 on the frequency [Hz];
- the static compliance b^T K^-1 b under the seat load (operators.mtx, the column named
  rail_seat in operators.csv) by scipy.sparse.linalg.spsolve against 1 / k at the seat's x in
  track_stiffness.parquet, relative 1e-8;
- with --direct-receptance: H = b^T (K + i w C - w^2 M)^-1 b at three frequencies
  against receptance.parquet, relative 1e-8;
- mesh.vtu read by meshio: its points and its cells of each type against case.json;
- model.inp read by meshio's ABAQUS reader: its nodes, beams (B21/B31) and C3D10 against the
  case's rail, panel beam and solid cells (case.json), and its springs, dashpots, node and
  element sets against what the writer reports (case.json, `abaqus`). meshio skips keywords it
  does not know (sections, materials, *MPC, *BOUNDARY, steps) but refuses element types it
  does not know, so the check registers ABAQUS's SPRING1/DASHPOT1 as vertices and
  SPRING2/DASHPOT2 as lines."""
import json
import sys
from pathlib import Path

import meshio
import numpy as np
import pandas as pd
import scipy.io
import scipy.sparse.linalg as sla

RELATIVE = 1e-8


def check(what: str, ours: float, theirs: float) -> float:
    rel = abs(theirs / ours - 1)
    assert rel < RELATIVE, f"{what}: ours {ours!r}, SciPy {theirs!r}, relative {rel:.2e}"
    return rel


def main(results: Path, export: Path, direct_receptance: bool) -> None:
    case = json.loads((export / "case.json").read_text())
    cid = case["case_id"]
    K = scipy.io.mmread(export / "K.mtx").tocsc()
    M = scipy.io.mmread(export / "M.mtx").tocsc()
    C = scipy.io.mmread(export / "C.mtx").tocsc()
    B = scipy.io.mmread(export / "operators.mtx").tocsc()
    dofs = pd.read_csv(export / "dofs.csv")
    ops = pd.read_csv(export / "operators.csv")
    n = case["equations"]
    assert K.shape == M.shape == C.shape == (n, n), (K.shape, n)
    assert len(dofs) == n and list(dofs["equation_1based"]) == list(range(1, n + 1))
    assert B.shape == (n, len(ops)), B.shape
    for name, A in [("K", K), ("M", M), ("C", C)]:
        assert abs(A - A.T).max() == 0, f"{name} is not symmetric"
    assert set(dofs["dof"]) <= {"ux", "uy", "uz", "rx", "ry", "rz"}
    pd.testing.assert_frame_equal(pd.read_parquet(export / "dofs.parquet"), dofs, check_dtype=False, rtol=0, atol=0)

    worst = {}
    modes = pd.read_parquet(results / "modes.parquet")
    real = modes[(modes["case_id"] == cid) & (modes["kind"] == "real")].sort_values("mode")
    count = min(10, len(real))
    assert count > 0, f"no real modes of case {cid} in modes.parquet"
    lam = sla.eigsh(K, k=count, M=M, sigma=0.0, which="LM", return_eigenvectors=False)
    freq = np.sqrt(np.sort(lam)) / (2 * np.pi)
    worst["modes"] = max(check(f"mode {k + 1} [Hz]", f, g) for k, (f, g) in enumerate(zip(real["freq_hz"], freq)))

    column = ops.index[ops["name"] == "rail_seat"][0]
    b = B[:, column].toarray().ravel()
    compliance = b @ sla.spsolve(K, b)
    stiffness = pd.read_parquet(results / "track_stiffness.parquet")
    at = stiffness[(stiffness["case_id"] == cid) & np.isclose(stiffness["x_m"], case["receptance_seat_x_m"])]
    assert len(at) == 1, at
    worst["stiffness"] = check("track stiffness at the seat [N/m]", at["stiffness_n_per_m"].iloc[0], 1 / compliance)

    if direct_receptance:
        r = pd.read_parquet(results / "receptance.parquet")
        r = r[(r["case_id"] == cid) & (r["response"] == "rail_direct") & (r["excitation"] == "seat")]
        rel = []
        for f in r["freq_hz"].iloc[[1, len(r) // 2, -1]]:
            w = 2 * np.pi * f
            h = b @ sla.spsolve((K + 1j * w * C - w * w * M).tocsc(), b.astype(complex))
            row = r[r["freq_hz"] == f].iloc[0]
            rel.append(check(f"receptance at {f} Hz [m/N]", complex(row["re_m_per_n"], row["im_m_per_n"]), h))
        worst["receptance"] = max(rel)

    mesh = meshio.read(export / "mesh.vtu")
    assert len(mesh.points) == case["nodes"], (len(mesh.points), case["nodes"])
    counts = {b.type: 0 for b in mesh.cells}
    for block in mesh.cells:
        counts[block.type] += len(block.data)
    expected = {k: v for k, v in case["cells"].items() if v > 0}
    assert counts == expected, (counts, expected)
    assert np.isclose(dofs["x_m"], mesh.points[dofs["node_1based"] - 1, 0]).all(), "DOF table and mesh disagree"

    abaqus = meshio.abaqus._abaqus.abaqus_to_meshio_type
    abaqus.update({"SPRING1": "vertex", "DASHPOT1": "vertex", "SPRING2": "line", "DASHPOT2": "line"})
    inp = meshio.read(export / "model.inp", file_format="abaqus")
    assert len(inp.points) == case["nodes"], (len(inp.points), case["nodes"])
    assert np.allclose(inp.points[:, 0], mesh.points[:, 0]), "the .inp and .vtu nodes differ"
    sizes = [len(b.data) for b in inp.cells]
    written = case["abaqus"]["elements"]
    beam = "B21" if case["model"] == "track2d" else "B31"
    parts = case["parts"]
    assert written[beam] == parts["rail"] + parts["panel_beam"], (written, parts)
    assert written.get("C3D10", 0) == parts["solid"], (written, parts)
    assert sum(sizes) == sum(written.values()), (sizes, written)
    by_type = {}
    for block in inp.cells:
        by_type[block.type] = by_type.get(block.type, 0) + len(block.data)
    expected = {
        "line": written[beam] + written.get("SPRING2", 0) + written.get("DASHPOT2", 0),
        "vertex": written.get("SPRING1", 0) + written.get("DASHPOT1", 0),
        "tetra10": written.get("C3D10", 0),
    }
    assert by_type == {k: v for k, v in expected.items() if v}, (by_type, expected)
    assert sorted(inp.point_sets) == sorted(case["abaqus"]["node_sets"]), inp.point_sets.keys()
    assert sorted(inp.cell_sets) == sorted(case["abaqus"]["element_sets"]), inp.cell_sets.keys()
    pads = written.get("SPRING2", 0)
    assert pads >= parts["pad"], (pads, parts)

    print(
        f"{export}: {n} equations; SciPy vs ours, largest relative difference: "
        + ", ".join(f"{k} {v:.1e}" for k, v in worst.items())
        + f"; meshio: .vtu {len(mesh.points)} points, cells {counts}; .inp {len(inp.points)} nodes, "
        + f"elements {written}, {len(inp.point_sets)} node sets, {len(inp.cell_sets)} element sets: ok"
    )


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--direct-receptance"]
    main(Path(args[0]), Path(args[1]), "--direct-receptance" in sys.argv)
