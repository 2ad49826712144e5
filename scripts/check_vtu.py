#!/usr/bin/env python3
"""Reads the ParaView drawings of a 3D study with meshio (an independent VTK reader) and checks
them against the study's own tables. Usage: check_vtu.py RESULTS_DIR (of studies/smoke3d.yaml).

Per case: the point and cell counts `cases` records; ten-node tetrahedra for the solid section
and lines for the beams and pads; the largest static displacement `cases` records (1e-12); the
downward deflection of the rail point over the middle seat equals 1 / k there from
`track_stiffness` (1e-9: the same unit load, two code paths); the mode-shape fields name the
first real modes of `modes` (to 0.1 Hz), and each is M-normalised so not all zero."""
import sys
from pathlib import Path

import meshio
import numpy as np
import pandas as pd


def main(out: Path) -> None:
    cases = pd.read_parquet(out / "cases.parquet")
    stiffness = pd.read_parquet(out / "track_stiffness.parquet")
    modes = pd.read_parquet(out / "modes.parquet")
    assert (cases["status"] == "ok").all(), cases[["case_id", "status", "error"]]
    assert (cases["model"] == "track3d").all()
    for _, case in cases.iterrows():
        path = out / "vtk" / f"{case['case_id']}.vtu"
        m = meshio.read(path)
        assert len(m.points) == case["vtk_points"], (len(m.points), case["vtk_points"])
        n_cells = sum(len(b.data) for b in m.cells)
        assert n_cells == case["vtk_cells"], (n_cells, case["vtk_cells"])
        kinds = {b.type for b in m.cells}
        assert kinds == {"tetra10", "line"}, kinds
        u = m.point_data["static_displacement_m_per_n"]
        umax = np.linalg.norm(u, axis=1).max()
        assert abs(umax / case["vtk_static_max_m_per_n"] - 1) < 1e-12, (umax, case["vtk_static_max_m_per_n"])
        # The rail's points are the highest line of points; the loaded one is over the middle seat.
        length = case["geometry.bays"] * case["geometry.seat_spacing"]
        rail = np.isclose(m.points[:, 2], m.points[:, 2].max())
        at = rail & np.isclose(m.points[:, 0], 0.5 * length)
        assert at.sum() == 1, at.sum()
        w = -u[at][0, 2]
        k = stiffness[(stiffness["case_id"] == case["case_id"]) & np.isclose(stiffness["x_m"], 0.5 * length)]
        assert len(k) == 1, k
        assert abs(w * k["stiffness_n_per_m"].iloc[0] - 1) < 1e-9, (w, k)
        real = modes[(modes["case_id"] == case["case_id"]) & (modes["kind"] == "real")].sort_values("mode")
        shapes = [name for name in m.point_data if name.startswith("mode_")]
        assert len(shapes) == min(6, len(real)), shapes
        for name, f in zip(shapes, real["freq_hz"]):
            assert name == f"mode_{name.split('_')[1]}_{f:.1f}hz", (name, f)
            assert np.abs(m.point_data[name]).max() > 0, name
        print(f"{path.name}: {len(m.points)} points, {n_cells} cells, 1/k at the middle seat {w:.6e} m/N: ok")


if __name__ == "__main__":
    main(Path(sys.argv[1]))
