# Vehicle-track interaction (thesis sections 3.3.2, 4.1.3): the bogie of Table 3.2 at 250 km/h
# over 40 m of the default track, smooth rail and ISO 3095 limit roughness (2 cm to 1 m),
# by complex modal superposition of the track (DIFF's method, modes below 1500 Hz), with the
# envelopes of the slab bending moment and the foundation force.
study: contact
model: track2d
base:
  vehicle: {speed: 250 km/h, axle_load: 17 t}
  irregularity: {lambda_min: 2 cm, lambda_max: 1 m, seed: 1}
analyses:
  contact: {distance: 40 m, dt: 2e-5, method: modal, output_rate: 10000 Hz, slab_response: on}
grid:
  irregularity.kind: [none, iso3095]
