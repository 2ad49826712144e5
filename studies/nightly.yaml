# Nightly sensitivity sweep, meant for an unattended scheduled run (progress is logged as
# plain lines when not on a terminal; failed cases are listed and give exit code 1; a rerun
# resumes from the cache). One-at-a-time variations of every main track parameter around
# Table 3.1, then a random foundation with five seeds.
study: nightly
model: track2d
analyses:
  track_stiffness: {first_seat: 55, last_seat: 67}
  receptance: {excitations: [seat, midspan], f_max: 1500 Hz, f_step: 1 Hz}
cases:
  - {}
  - {pads.stiffness: 20 MN/m}
  - {pads.stiffness: 80 MN/m}
  - {pads.damping: 5 kN s/m}
  - {pads.damping: 20 kN s/m}
  - {foundation.stiffness: 50 MN/m^3}
  - {foundation.stiffness: 200 MN/m^3}
  - {foundation.damping: 41 kN s/m^3}
  - {foundation.damping: 164 kN s/m^3}
  - {slab.bending_stiffness: 15 MN m^2}
  - {slab.bending_stiffness: 60 MN m^2}
  - {slab.mass_per_length: 435 kg/m}
  - {slab.mass_per_length: 725 kg/m}
  - {rail.bending_stiffness: 4.8 MN m^2}
  - {rail.mass_per_length: 54 kg/m, rail.bending_stiffness: 4.9 MN m^2}
  - {foundation.formulation: lumped}
  - {mesh.elements_per_bay: 8}
  - {foundation.variation: zones, foundation.zones: [{from: 36 m, to: 42 m, factor: 0.3}]}
  - {foundation.variation: random, foundation.random.cov: 0.3, foundation.random.correlation_length: 3 m, foundation.random.seed: 1}
  - {foundation.variation: random, foundation.random.cov: 0.3, foundation.random.correlation_length: 3 m, foundation.random.seed: 2}
  - {foundation.variation: random, foundation.random.cov: 0.3, foundation.random.correlation_length: 3 m, foundation.random.seed: 3}
  - {foundation.variation: random, foundation.random.cov: 0.3, foundation.random.correlation_length: 3 m, foundation.random.seed: 4}
  - {foundation.variation: random, foundation.random.cov: 0.3, foundation.random.correlation_length: 3 m, foundation.random.seed: 5}
