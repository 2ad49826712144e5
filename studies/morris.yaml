# Morris screening of the default 2D track (thesis Table 3.1) over ten track parameters: which
# of them move the track stiffness and the receptance peaks, and how non-linearly (sigma).
# 10 trajectories x 11 points = 110 cases; mu* (mean absolute elementary effect) is in the
# output's unit per the factor's whole range; sensitivity.parquet also gives it normalised by the
# output's range over the design.
study: morris
model: track2d
analyses:
  track_stiffness: {first_seat: 55, last_seat: 67}
  receptance: {excitations: [seat, midspan], f_max: 1500 Hz, f_step: 1 Hz}
sensitivity:
  method: morris
  factors:
    pads.stiffness: {from: 20 MN/m, to: 80 MN/m, scale: log}
    pads.damping: {from: 5 kN s/m, to: 20 kN s/m}
    foundation.stiffness: {from: 25 MN/m^3, to: 400 MN/m^3, scale: log}
    foundation.damping: {from: 41 kN s/m^3, to: 164 kN s/m^3}
    slab.bending_stiffness: {from: 15 MN m^2, to: 60 MN m^2}
    slab.mass_per_length: {from: 435 kg/m, to: 725 kg/m}
    rail.bending_stiffness: {from: 4.8 MN m^2, to: 8 MN m^2}
    rail.mass_per_length: {from: 50 kg/m, to: 70 kg/m}
    rail.shear_stiffness: {from: 150 MN, to: 350 MN}
    geometry.seat_spacing: {from: 0.6 m, to: 0.7 m}
  trajectories: 10
  levels: 4
  seed: 1
