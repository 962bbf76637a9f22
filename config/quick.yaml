# Quick experiment: the whole workflow in a few minutes on 2 cores (small block, short
# stroke). Same procedure and keys as config/config.yaml; only the scale differs.
seed: 7
target_force: 0.6
block:
  top_side: 0.012
  bottom_side: 0.009
  height: 0.010
  target_particles: 120
  max_settle_time: 1.0
puncture:
  dt: 1.0e-5
  depth_fraction: 0.3
  trigger_force: 0.05
  output_interval: 2.0e-3
  max_overlap_fraction: 5.0
  cone: {included_angle: 60.0, base_diameter: 0.004, shank_height: 0.004}
ascent:
  steps: 4
  increments: {X1: 0.2e-3, X2: 1.6e+6, X3: 1.6e+6, X4: 200.0, X5: 200.0, X6: 0.2e-3}
bbd:
  center_points: 3
  # a 120-particle block's specimens differ by up to x5 at the centre point (0.37 N on the
  # base specimen, 1.54 and 1.81 N on the other two): the blocked analysis would lift the
  # surface to a mean specimen that this box cannot bring down to 0.6 N
  specimen_analysis: pooled
optimise:
  starts: 20
verify:
  replicates: 3
report:
  compare_with: null   # config.yaml's sibling is a paper-scale result, not this experiment's
