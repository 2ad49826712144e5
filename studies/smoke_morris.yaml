# CI's Morris study (seconds): four factors, six trajectories, track stiffness and a coarse
# receptance. scripts/check_sensitivity.py recomputes its indices with SALib.
study: smoke_morris
model: track2d
analyses:
  track_stiffness: {first_seat: 55, last_seat: 67}
  receptance: {excitations: [seat], f_max: 400 Hz, f_step: 2 Hz}
sensitivity:
  method: morris
  factors:
    pads.stiffness: {from: 20 MN/m, to: 80 MN/m, scale: log}
    foundation.stiffness: {from: 25 MN/m^3, to: 400 MN/m^3, scale: log}
    slab.bending_stiffness: {from: 15 MN m^2, to: 60 MN m^2}
    rail.mass_per_length: {from: 50 kg/m, to: 70 kg/m}
  trajectories: 6
  levels: 4
  seed: 7
