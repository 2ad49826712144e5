# Mesh convergence of the 2D track: elements per rail-seat spacing 1 to 16, with both
# foundation formulations. Static stiffness and the receptance peaks converge (see the
# verification tests: below 0.5 % from 8 to 16 elements per bay).
study: mesh
model: track2d
analyses:
  track_stiffness: {}
  receptance: {f_max: 1500 Hz, f_step: 1 Hz}
grid:
  mesh.elements_per_bay: [1, 2, 4, 8, 16]
  foundation.formulation: [consistent, lumped]
