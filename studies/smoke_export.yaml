# Tiny and fast, for CI: the 2D track whose exported matrices scripts/check_export.py reads
# with SciPy (`study export studies/smoke_export.yaml --case 0`) to recompute its modes, its
# stiffness over the middle seat and its direct receptance; one case on each bed formulation.
study: smoke_export
model: track2d
base:
  geometry: {bays: 20}
  mesh: {elements_per_bay: 2}
  modes: {f_max: 500 Hz}
analyses:
  track_stiffness: {}
  modes: {}
  receptance: {f_max: 1000 Hz, f_step: 50 Hz}
grid:
  foundation.formulation: [consistent, lumped]
