# The thesis's fine-tuning (sections 3.2 and 5: "by tuning the design parameters, a similar
# track stiffness at the rail level can be achieved"): the 2D model's pad stiffness, bed
# modulus and slab bending stiffness fitted to the 3D model's track stiffness and direct
# receptances (over seat 61 and at mid-span, 20-1000 Hz every 2 Hz). The 3D results are the
# measurement: run studies/solid3d.yaml first, from the repository's root, then this study:
#   study run studies/solid3d.yaml
#   study run studies/calibrate_2d_from_3d.yaml
# The track stiffness weighs 200 times a receptance point: it is what the thesis tunes for, and
# its 49 points would otherwise count for little against the receptances' 1964 residuals.
# docs/calibration.md reports what the fit found.
study: calibrate_2d_from_3d
model: track2d
analyses:
  track_stiffness: {}
  receptance: {f_min: 20 Hz, f_max: 1000 Hz, f_step: 2 Hz}
calibrate:
  parameters:
    pads.stiffness: {from: 10 MN/m, to: 200 MN/m}
    foundation.stiffness: {from: 20 MN/m^3, to: 800 MN/m^3}
    slab.bending_stiffness: {from: 5 MN m^2, to: 200 MN m^2}
  data:
    - {kind: track_stiffness, from_study: ../results/solid3d, case: 0, weight: 200}
    - {kind: receptance, excitation: seat, from_study: ../results/solid3d, case: 0}
    - {kind: receptance, excitation: midspan, from_study: ../results/solid3d, case: 0}
