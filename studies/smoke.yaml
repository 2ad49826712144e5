# Tiny and fast, for CI: a short track, two foundation stiffnesses, coarse frequency steps.
study: smoke
model: track2d
base:
  geometry: {bays: 40}
  mesh: {elements_per_bay: 2}
analyses:
  track_stiffness: {first_seat: 19, last_seat: 23}
  receptance: {seat: 21, f_max: 1200 Hz, f_step: 10 Hz}
grid:
  foundation.stiffness: [50 MN/m^3, 200 MN/m^3]
