# The 3D model (thesis section 3.2.2) as the reference of studies/calibrate_2d_from_3d.yaml:
# the default track on the low mesh with the default 6.5 m solid section, its track stiffness
# along seats 55-67 and its modal receptance over seat 61 and at mid-span (20-1000 Hz every
# 2 Hz, modes below 1500 Hz). Run it first, from the repository's root:
#   study run studies/solid3d.yaml            (results/solid3d, about a minute on two cores)
study: solid3d
model: track3d
base:
  mesh: {preset: low}
analyses:
  track_stiffness: {}
  receptance: {f_min: 20 Hz, f_max: 1000 Hz, f_step: 2 Hz, method: modal}
