# The default 2D slab track of the thesis (Table 3.1): static track stiffness over seats
# 55-67 and the direct and cross receptances over seat 61 and at midspan, 0-1500 Hz.
study: default2d
model: track2d
base:
  rail: {bending_stiffness: 6.4 MN m^2, shear_stiffness: 250 MN, mass_per_length: 60 kg/m}
  slab: {bending_stiffness: 30 MN m^2, shear_stiffness: 2.1 GN, mass_per_length: 580 kg/m, width: 1.2 m, height: 0.2 m}
  pads: {stiffness: 40 MN/m, damping: 10 kN s/m}
  foundation: {stiffness: 100 MN/m^3, damping: 82 kN s/m^3, formulation: consistent}
  mesh: {elements_per_bay: 4}
analyses:
  track_stiffness: {first_seat: 55, last_seat: 67}
  receptance: {seat: 61, excitations: [seat, midspan], f_min: 0 Hz, f_max: 1500 Hz, f_step: 1 Hz}
