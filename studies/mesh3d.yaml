# The 3D model's three meshes of the solid section (thesis section 4.2.3: low, medium, high;
# 518, 1362, 2262 nodes per bay against the thesis's 532, 1374, 2284), 10 bays: track
# stiffness along seats 55-67, the modes below 1500 Hz and the modal receptance over the
# middle seat, to see what the mesh changes at rail level.
study: mesh3d
model: track3d
analyses:
  track_stiffness: {}
  modes: {}
  receptance: {method: modal}
grid:
  mesh.preset: [low, medium, high]
