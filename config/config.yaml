# plugcal default experiment: the paper's calibration (Bai et al. 2023) at paper scale.
# SI units throughout (m, N/m^3, Pa, s, N); every key is documented in config/README.md.
seed: 20230617                 # base seed: specimen of the screening/ascent/BBD runs
target_force: 4.633            # measured mean maximum puncture force [N] (paper)

materials:                     # paper Table 1
  substrate: {density: 395.0, youngs: 1.25e+6, poisson: 0.43}
  steel: {density: 7850.0, youngs: 7.0e+10, poisson: 0.35}
interactions:                  # "dynamic friction" of Table 1 = EDEM rolling friction
  - {pair: [substrate, substrate], restitution: 0.20, static_friction: 0.65, rolling_friction: 0.43}
  - {pair: [substrate, steel], restitution: 0.21, static_friction: 0.44, rolling_friction: 0.13}

block:                         # ASSUMPTION: 105-cell tray cell (the paper gives no size)
  top_side: 0.035
  bottom_side: 0.017
  height: 0.042
  particle_radius: 1.0e-3
  radius_sd: 0.0
  target_particles: 3882
  pour_excess: 1.12
  fill_friction_factor: 0.3
  dt: 2.0e-5
  settle_ke_per_particle: 1.0e-12
  max_settle_time: 2.0

puncture:                      # texture analyser settings (paper) + numerical protocol
  speed: 0.030
  return_speed: 0.045
  depth_fraction: 0.6
  trigger_force: 0.34
  start_gap: 1.0e-3
  do_return: false
  dt: auto                     # per design point: min(dt_rayleigh_fraction x Rayleigh time,
  dt_rayleigh_fraction: 0.15   #   dt_bond_fraction x bond-network stability limit), rerun at
  dt_bond_fraction: 0.5        #   0.8 x dt if a contact under load passes max_contact_stability
  max_contact_stability: 1.0   #   (omega*dt; 0.2 x Rayleigh went unstable there: docs/puncture.md)
  output_interval: 1.0e-3
  sample_interval: 0.1
  smoothing_stroke: 5.0e-4
  normal_stress: signed
  bond_damping_ratio: 0.0
  clamp_normal_force: false
  max_overlap_fraction: 1.5
  cone:                        # ASSUMPTION: the paper gives no cone geometry
    included_angle: 60.0
    base_diameter: 0.010
    shank_height: 0.030

factors:                       # paper Table 2 (screening ranges)
  - {name: X1, key: contact_radius, low: 1.2e-3, high: 2.0e-3, unit: m}
  - {name: X2, key: normal_stiffness, low: 1.0e+6, high: 8.0e+6, unit: N/m^3}
  - {name: X3, key: tangential_stiffness, low: 1.0e+6, high: 8.0e+6, unit: N/m^3}
  - {name: X4, key: critical_normal_stress, low: 2200.0, high: 3000.0, unit: Pa}
  - {name: X5, key: critical_tangential_stress, low: 2200.0, high: 3000.0, unit: Pa}
  - {name: X6, key: bond_radius, low: 1.2e-3, high: 2.0e-3, unit: m}

screening:
  generators: [ABC, BCD]       # 2^(6-2) resolution IV, E = ABC, F = BCD
  run_order: paper             # paper (Table 3 order) | standard | random (seeded)
  alpha: 0.05

ascent:
  source: derive               # derive (from this run's ANOVA) | paper (Table 5's factors)
  paper_factors: [X2, X3, X6]
  paper_start: {X2: 0.9e+6, X3: 0.9e+6, X6: 1.1e-3}   # Table 5 step 1 (used with source: paper)
  n_factors: 3                 # most significant factors that go forward
  mode: fixed_increment        # fixed_increment (paper) | proportional (textbook)
  steps: 6
  start: {}                    # step-1 values per factor [SI]; default: path centred on the screening centre
  increments: {X1: 0.2e-3, X2: 1.6e+6, X3: 1.6e+6, X4: 200.0, X5: 200.0, X6: 0.2e-3}
  edge: shift                  # best step at an end of the path: shift | extend | error

bbd:
  center_points: 5
  replicate_specimens: true   # centre points 2-5 on new specimens: they give the pure error
  specimen_analysis: blocked  # surface on the base specimen's 13 runs less its offset from the
                              #   centre mean; pooled: all 17 in one fit (docs/statistics.md)

optimise:
  starts: 60
  rule: center                 # D = 1 solution nearest the design centre

verify:
  replicates: 5                # new specimens at the calibrated point (issue 22: power, TOST)
  physical_csv: null           # optional CSV of physical replicate forces [N]
  equivalence_margin: 0.05     # TOST margin relative to target_force (+-5 %)

report:
  # the published sibling of this run, the same experiment on specimens of another seed
  # (config/seed2.yaml): the verification section says what its verification gave
  compare_with: reports/results_seed2
