# The "truth" of the synthetic hammer data (scripts/make_hammer_data.py): not a study to run for results.
study: hammer_truth
model: track2d
base:
  pads: {stiffness: 60 MN/m, damping: 15 kN s/m}
  foundation: {stiffness: 150 MN/m^3, damping: 120 kN s/m^3}
analyses:
  track_stiffness: {first_seat: 55, last_seat: 67}
  receptance: {f_min: 20 Hz, f_max: 1200 Hz, f_step: 2 Hz}
