# Rail-pad sweep: stiffness and damping varied together (a softer pad is usually also less
# damped): five pads from 10 to 160 MN/m.
study: pads
model: track2d
analyses:
  track_stiffness: {}
  receptance: {f_max: 1500 Hz, f_step: 1 Hz}
zip:
  - pads.stiffness: [10 MN/m, 20 MN/m, 40 MN/m, 80 MN/m, 160 MN/m]
    pads.damping: [5 kN s/m, 7.5 kN s/m, 10 kN s/m, 15 kN s/m, 20 kN s/m]
