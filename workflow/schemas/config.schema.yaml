$schema: "https://json-schema.org/draft/2020-12/schema"
description: plugcal experiment config (SI units); see config/README.md
type: object
additionalProperties: false
required: [seed, target_force, factors]
properties:
  seed: {type: integer, minimum: 0, default: 20230617}
  target_force: {type: number, exclusiveMinimum: 0, default: 4.633}
  materials:
    type: object
    additionalProperties:
      type: object
      additionalProperties: false
      required: [density, youngs, poisson]
      properties:
        density: {type: number, exclusiveMinimum: 0}
        youngs: {type: number, exclusiveMinimum: 0}
        poisson: {type: number, exclusiveMinimum: -1, exclusiveMaximum: 0.5}
  interactions:
    type: array
    items:
      type: object
      additionalProperties: false
      required: [pair, restitution, static_friction]
      properties:
        pair: {type: array, items: {type: string}, minItems: 2, maxItems: 2}
        restitution: {type: number, exclusiveMinimum: 0, maximum: 1}
        static_friction: {type: number, minimum: 0}
        rolling_friction: {type: number, minimum: 0, default: 0.0}
  block:
    type: object
    additionalProperties: false
    properties:
      top_side: {type: number, exclusiveMinimum: 0, default: 0.035}
      bottom_side: {type: number, exclusiveMinimum: 0, default: 0.017}
      height: {type: number, exclusiveMinimum: 0, default: 0.042}
      particle_radius: {type: number, exclusiveMinimum: 0, default: 1.0e-3}
      radius_sd: {type: number, minimum: 0, default: 0.0}
      target_particles: {type: integer, minimum: 10, default: 3882}
      pour_excess: {type: number, minimum: 1, default: 1.12}
      fill_friction_factor: {type: number, minimum: 0, maximum: 1, default: 0.3}
      dt: {type: number, exclusiveMinimum: 0, default: 2.0e-5}
      settle_ke_per_particle: {type: number, exclusiveMinimum: 0, default: 1.0e-12}
      max_settle_time: {type: number, exclusiveMinimum: 0, default: 2.0}
  puncture:
    type: object
    additionalProperties: false
    properties:
      speed: {type: number, exclusiveMinimum: 0, default: 0.030}
      return_speed: {type: number, exclusiveMinimum: 0, default: 0.045}
      depth_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.6}
      trigger_force: {type: number, exclusiveMinimum: 0, default: 0.34}
      start_gap: {type: number, minimum: 0, default: 1.0e-3}
      do_return: {type: boolean, default: false}
      return_distance: {type: number, exclusiveMinimum: 0, default: 0.005}
      dt:
        description: "time step [s], or auto = min(dt_rayleigh_fraction x Rayleigh time, dt_bond_fraction x bond-network limit) per design point"
        oneOf: [{type: number, exclusiveMinimum: 0}, {const: auto}]
        default: 1.0e-5
      output_interval: {type: number, exclusiveMinimum: 0, default: 1.0e-3}
      sample_interval: {type: number, exclusiveMinimum: 0, default: 0.1}
      smoothing_stroke: {type: number, exclusiveMinimum: 0, default: 5.0e-4}
      normal_stress: {enum: [signed, absolute, legacy_api], default: signed}
      bond_damping_ratio: {type: number, minimum: 0, default: 0.0}
      clamp_normal_force: {type: boolean, default: false}
      max_overlap_fraction: {type: number, exclusiveMinimum: 0, default: 1.5}
      dt_bond_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.5}
      dt_rayleigh_fraction: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.15}
      max_contact_stability: {type: number, minimum: 0, default: 1.0}
      # model switches (docs/edem-parity.md): the first value of each is plugcal's own
      bond_lifetime: {enum: [stress, contact], default: stress}
      bond_moments: {enum: [applied, not_applied], default: applied}
      bond_shear_velocity: {enum: [contact_point, centres], default: contact_point}
      bond_network: {enum: [per_run, shared], default: per_run}
      formation_contact_radius:
        description: "contact radius [m] at which the shared bond network forms (bond_network: shared)"
        type: number
        exclusiveMinimum: 0
        default: 1.05e-3
      support: {enum: [free, tray], default: free}
      dynamic_friction: {enum: [rolling, ignored], default: rolling}
      peak_series: {enum: [smoothed, interval, sampled], default: smoothed}
      # the curve features (plugcal.specimen.features), of a DEM run and of a measured curve
      stiffness_window_start: {description: "initial stiffness: window start [m of stroke from the trigger]", type: number, minimum: 0, default: 0.0}
      stiffness_window_end: {description: "initial stiffness: window end [m of stroke from the trigger]", type: number, exclusiveMinimum: 0, default: 2.0e-3}
      residual_window_start: {description: "residual force: window start [m after the peak]", type: number, minimum: 0, default: 2.0e-3}
      residual_window_end: {description: "residual force: window end [m after the peak]", type: number, exclusiveMinimum: 0, default: 5.0e-3}
      cone:
        type: object
        additionalProperties: false
        properties:
          included_angle: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 180, default: 60.0}
          base_diameter: {type: number, exclusiveMinimum: 0, default: 0.010}
          shank_height: {type: number, minimum: 0, default: 0.030}
          offset: {type: array, items: {type: number}, minItems: 2, maxItems: 2, default: [0.0, 0.0]}
  factors:
    type: array
    minItems: 2
    items:
      type: object
      additionalProperties: false
      required: [name, key, low, high, unit]
      properties:
        name: {type: string, pattern: "^X[0-9]+$"}
        key: {enum: [contact_radius, normal_stiffness, tangential_stiffness, critical_normal_stress, critical_tangential_stress, bond_radius]}
        low: {type: number}
        high: {type: number}
        unit: {type: string}
  screening:
    type: object
    additionalProperties: false
    default: {}
    properties:
      generators: {type: array, items: {type: string}, default: [ABC, BCD]}
      run_order: {enum: [paper, standard, random], default: paper}
      alpha: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.05}
  ascent:
    type: object
    additionalProperties: false
    default: {}
    properties:
      source: {enum: [derive, paper], default: derive}
      paper_factors: {type: array, items: {type: string}, default: [X2, X3, X6]}
      n_factors: {type: integer, minimum: 1, default: 3}
      mode: {enum: [fixed_increment, proportional], default: fixed_increment}
      steps: {type: integer, minimum: 3, default: 6}
      start: {type: object, additionalProperties: {type: number}, default: {}}
      paper_start: {type: object, additionalProperties: {type: number}, default: {X2: 0.9e+6, X3: 0.9e+6, X6: 1.1e-3}}
      increments: {type: object, additionalProperties: {type: number}, default: {}}
      edge: {enum: [shift, extend, error], default: shift}
  bbd:
    type: object
    additionalProperties: false
    default: {}
    properties:
      center_points: {type: integer, minimum: 1, default: 5}
      replicate_specimens:
        description: "centre points 2.. on new specimens (seed + 101..), so they measure pure error"
        type: boolean
        default: true
      specimen_analysis:
        description: "blocked: surface on the base specimen's runs less its offset, the centre's specimen spread as pure error; pooled: all runs in one fit"
        enum: [blocked, pooled]
        default: blocked
  optimise:
    type: object
    additionalProperties: false
    default: {}
    properties:
      starts: {type: integer, minimum: 1, default: 60}
      rule: {enum: [center, nearest_to], default: center}
      bootstrap_draws: {type: integer, minimum: 20, default: 500}
  verify:
    type: object
    additionalProperties: false
    default: {}
    properties:
      replicates: {type: integer, minimum: 2, default: 5}
      physical_csv: {type: [string, "null"], default: null}
      # TOST equivalence margin, relative to target_force (0.05 = +-5 %)
      equivalence_margin: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, default: 0.05}
  targets:
    description: "the curve features the calibration matches (plugcal.specimen.features); the peak's target is target_force"
    type: object
    additionalProperties: false
    default: {}
    properties:
      features:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [peak_force_n, peak_displacement_m, work_to_peak_j, initial_stiffness_n_per_m, residual_force_n]}
        default: [peak_force_n]
      measured_curves:
        description: "texture-analyser exports (docs/data/measured_curves.md): the targets of the features other than the peak"
        type: array
        items: {type: string}
        default: []
      desirability:
        description: "Design-Expert's goal of each feature: target is best (YAML anchors: one definition of the goal keys)"
        type: object
        additionalProperties: false
        default: {}
        properties:
          peak_force_n:
            type: object
            additionalProperties: false
            default: {}
            properties: &goal
              importance: {description: "Design-Expert importance 1..5 (+ .. +++++): the exponent of d in the composite D", type: integer, minimum: 1, maximum: 5, default: 3}
              weight_low: {description: "shape exponent of d below the target", type: number, minimum: 0.1, maximum: 10, default: 1.0}
              weight_high: {description: "shape exponent of d above the target", type: number, minimum: 0.1, maximum: 10, default: 1.0}
              low: {description: "lower limit (d = 0 below) [SI]; null: the observed minimum of the design", type: [number, "null"], default: null}
              high: {description: "upper limit (d = 0 above) [SI]; null: the observed maximum of the design", type: [number, "null"], default: null}
          peak_displacement_m: &measured_goal
            type: object
            additionalProperties: false
            default: {}
            properties:
              <<: *goal
              target: {description: "target value [SI]; null: the mean of the measured curves", type: [number, "null"], default: null}
          work_to_peak_j: *measured_goal
          initial_stiffness_n_per_m: *measured_goal
          residual_force_n: *measured_goal
  report:
    description: "what the calibration report adds beside this run's results"
    type: object
    additionalProperties: false
    default: {}
    properties:
      compare_with:
        description: "directory of the other published seed's results (e.g. reports/results_seed2): the verification section names its verdict, read from <dir>/ttest.json; null: none"
        type: [string, "null"]
        default: null
