# Calibration of the default 2D track to hammer tests: the pads' and the bed's stiffness and
# damping fitted to the direct receptance over seat 61 and at mid-span (20-1200 Hz every 2 Hz).
# The data in studies/data/ are synthetic, made by slabtrack itself at known parameters with
# 2 % noise (scripts/make_hammer_data.py), so the fit can be checked against the truth:
# pads 60 MN/m and 15 kN s/m, bed 150 MN/m^3 and 120 kN s/m^3.
study: hammer
model: track2d
analyses:
  receptance: {seat: 61, excitations: [seat, midspan], f_min: 20 Hz, f_max: 1200 Hz, f_step: 2 Hz}
calibrate:
  parameters:
    pads.stiffness: {from: 10 MN/m, to: 200 MN/m}
    pads.damping: {from: 1 kN s/m, to: 100 kN s/m}
    foundation.stiffness: {from: 20 MN/m^3, to: 800 MN/m^3}
    foundation.damping: {from: 10 kN s/m^3, to: 1000 kN s/m^3}
  data:
    - {kind: receptance, response: rail_direct, excitation: seat, file: data/hammer_seat.csv}
    - {kind: receptance, response: rail_direct, excitation: midspan, file: data/hammer_midspan.csv}
