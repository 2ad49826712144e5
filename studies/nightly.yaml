# Nightly sensitivity sweep, meant for an unattended scheduled run (progress is logged as
# plain lines when not on a terminal; failed cases are listed and give exit code 1; a rerun
# resumes from the cache). One-at-a-time central differences (10 % down and up) of the main
# track parameters around Table 3.1: sensitivity.parquet gets the elasticity d ln y / d ln x
# and the derivative of every summary. Beside the design run the cases that are not
# differences: the lumped bed, a finer mesh, a soft zone and a random foundation with five
# seeds. The global screening of the same parameters, studies/morris.yaml (seeded Morris
# design), runs beside it in the nightly job (scripts/nightly.sh).
study: nightly
model: track2d
analyses:
  track_stiffness: {first_seat: 55, last_seat: 67}
  receptance: {excitations: [seat, midspan], f_max: 1500 Hz, f_step: 1 Hz}
sensitivity:
  method: oat
  step: 10 %
  factors:
    - pads.stiffness
    - pads.damping
    - foundation.stiffness
    - foundation.damping
    - slab.bending_stiffness
    - slab.mass_per_length
    - rail.bending_stiffness
    - rail.mass_per_length
cases:
  - {foundation.formulation: lumped}
  - {mesh.elements_per_bay: 8}
  - {foundation.variation: zones, foundation.zones: [{from: 36 m, to: 42 m, factor: 0.3}]}
  - {foundation.variation: random, foundation.random.cov: 0.3, foundation.random.correlation_length: 3 m, foundation.random.seed: 1}
  - {foundation.variation: random, foundation.random.cov: 0.3, foundation.random.correlation_length: 3 m, foundation.random.seed: 2}
  - {foundation.variation: random, foundation.random.cov: 0.3, foundation.random.correlation_length: 3 m, foundation.random.seed: 3}
  - {foundation.variation: random, foundation.random.cov: 0.3, foundation.random.correlation_length: 3 m, foundation.random.seed: 4}
  - {foundation.variation: random, foundation.random.cov: 0.3, foundation.random.correlation_length: 3 m, foundation.random.seed: 5}
