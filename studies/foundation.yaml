# Foundation stiffness sweep: how the bed modulus under the slab sets the track stiffness at
# rail level and the receptance, for three rail-pad stiffnesses (second axis).
# 5 bed moduli from 25 to 400 MN/m^3 (log spaced) x 3 pad stiffnesses = 15 cases.
study: foundation
model: track2d
analyses:
  track_stiffness: {first_seat: 55, last_seat: 67}
  receptance: {seat: 61, excitations: [seat, midspan], f_max: 1500 Hz, f_step: 1 Hz}
grid:
  foundation.stiffness: {from: 25 MN/m^3, to: 400 MN/m^3, num: 5, scale: log}
  pads.stiffness: [20 MN/m, 40 MN/m, 80 MN/m]
