# CI's Sobol' study (seconds): Saltelli's design over three factors, 32 samples (160 cases),
# track stiffness. scripts/check_sensitivity.py recomputes its indices with SALib.
study: smoke_sobol
model: track2d
analyses:
  track_stiffness: {first_seat: 55, last_seat: 67}
sensitivity:
  method: sobol
  factors:
    pads.stiffness: {from: 20 MN/m, to: 80 MN/m}
    foundation.stiffness: {from: 25 MN/m^3, to: 400 MN/m^3, scale: log}
    slab.bending_stiffness: {from: 15 MN m^2, to: 60 MN m^2}
  samples: 32
  seed: 3
