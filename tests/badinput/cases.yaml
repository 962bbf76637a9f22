# The bad-input corpus (issue 20): every case must end in a non-zero exit status, one final
# line "plugcal: error: ..." containing `expect`, no traceback, no new file and no file of
# the user's changed or removed. Run by tests/badinput/test_badinput.py.
#
# A case is:
#   id       unique name
#   argv     a plugcal command line, run in a fresh directory; or
#   workflow the --configfile files of a workflow run, checked by the workflow's start-up
#            check (plugcal.config, which workflow/rules/common.smk calls) on top of
#            config/config.yaml
#   files    files to create first: text, or {base: NAME, set: {dotted.key: value},
#            unset: [dotted.key]} (a mapping of `bases` below, edited, written as YAML), or
#            {base_file: PATH} (a file of the repository) with the same edits
#   dirs     empty directories to create first
#   expect   a fragment of the error line
# Nothing here may run a real DEM puncture or fill: every case fails before the work.
# Exponents carry a sign (1.25e+6): PyYAML reads 1.25e6 as a string.

bases:
  params:
    contact_radius: 1.5e-3
    normal_stiffness: 4.5e+6
    tangential_stiffness: 4.5e+6
    critical_normal_stress: 2600.0
    critical_tangential_stress: 2600.0
    bond_radius: 1.5e-3
  scene:
    dt: 1.0e-5
    duration: 1.0e-3
    gravity: [0, 0, -9.81]
    materials:
      block: {density: 395, youngs: 1.25e+6, poisson: 0.43}
      steel: {density: 7850, youngs: 7.0e+10, poisson: 0.35}
    interactions:
      - {pair: [block, block], restitution: 0.20, static_friction: 0.65, rolling_friction: 0.43}
      - {pair: [block, steel], restitution: 0.21, static_friction: 0.44, rolling_friction: 0.13}
    particles:
      material: block
      list: [{x: 0, y: 0, z: 0.002, r: 0.001}]
    walls:
      - {type: plane, name: floor, material: steel, point: [0, 0, 0], normal: [0, 0, 1]}
    output: {interval: 1.0e-3}
  empty: {}

cases:
  # ------------------------------------------------------------------ plugcal block
  - id: block-height-text
    argv: [block, --config, c.yaml, --seed, "1", --out, b.npz]
    files: {c.yaml: "block: {height: tall}\n"}
    expect: "c.yaml: block.height: expected number, got 'tall'"
  - id: block-target-particles-text
    argv: [block, --config, c.yaml, --seed, "1", --out, b.npz]
    files: {c.yaml: "block: {target_particles: many}\n"}
    expect: "block.target_particles: expected integer"
  - id: block-target-particles-fraction
    argv: [block, --config, c.yaml, --seed, "1", --out, b.npz]
    files: {c.yaml: "block: {target_particles: 100.5}\n"}
    expect: "block.target_particles: expected integer"
  - id: block-target-particles-too-few
    argv: [block, --config, c.yaml, --seed, "1", --out, b.npz]
    files: {c.yaml: "block: {target_particles: 5}\n"}
    expect: "block.target_particles: must be >= 10"
  - id: block-height-negative
    argv: [block, --config, c.yaml, --seed, "1", --out, b.npz]
    files: {c.yaml: "block: {height: -0.01}\n"}
    expect: "block.height: must be > 0"
  - id: block-height-nan
    argv: [block, --config, c.yaml, --seed, "1", --out, b.npz]
    files: {c.yaml: "block: {height: .nan}\n"}
    expect: "block.height: must be a finite number"
  - id: block-height-bool
    argv: [block, --config, c.yaml, --seed, "1", --out, b.npz]
    files: {c.yaml: "block: {height: true}\n"}
    expect: "block.height: expected number, got True"
  - id: block-unknown-key
    argv: [block, --config, c.yaml, --seed, "1", --out, b.npz]
    files: {c.yaml: "block: {heigth: 0.04}\n"}
    expect: "block: unknown key 'heigth'"
  - id: block-unknown-top-level-key
    argv: [block, --config, c.yaml, --seed, "1", --out, b.npz]
    files: {c.yaml: "blok: {height: 0.04}\n"}
    expect: "unknown key 'blok'"
  - id: block-config-not-mapping
    argv: [block, --config, c.yaml, --seed, "1", --out, b.npz]
    files: {c.yaml: "- 1\n- 2\n"}
    expect: "c.yaml: the config must be a mapping"
  - id: block-config-malformed
    argv: [block, --config, c.yaml, --seed, "1", --out, b.npz]
    files: {c.yaml: "block:\n  height: [0.04\n  top_side: 0.03\n"}
    expect: "c.yaml: malformed YAML at line"
  - id: block-config-missing
    argv: [block, --config, nope.yaml, --seed, "1", --out, b.npz]
    expect: "file not found: nope.yaml"
  - id: block-poisson-bool
    argv: [block, --config, c.yaml, --seed, "1", --out, b.npz]
    files: {c.yaml: "materials:\n  substrate: {density: 395.0, youngs: 1.25e+6, poisson: true}\n  steel: {density: 7850.0, youngs: 7.0e+10, poisson: 0.35}\n"}
    expect: "materials.substrate.poisson: expected number"
  - id: block-restitution-above-one
    argv: [block, --config, c.yaml, --seed, "1", --out, b.npz]
    files: {c.yaml: "interactions:\n  - {pair: [substrate, substrate], restitution: 1.5, static_friction: 0.5}\n"}
    expect: "interactions[0].restitution: must be <= 1"
  - id: block-inverted-frustum
    argv: [block, --config, c.yaml, --seed, "1", --out, b.npz]
    files: {c.yaml: "block: {top_side: 0.010, bottom_side: 0.020}\n"}
    expect: "block.top_side must be >= block.bottom_side"
  - id: block-no-steel
    argv: [block, --config, c.yaml, --seed, "1", --out, b.npz]
    files: {c.yaml: "materials:\n  substrate: {density: 395.0, youngs: 1.25e+6, poisson: 0.43}\n"}
    expect: "needs a material named 'steel'"
  - id: block-seed-negative
    argv: [block, --seed, "-1", --out, b.npz]
    expect: "--seed must be >= 0"
  - id: block-seed-text
    argv: [block, --seed, one, --out, b.npz]
    expect: "block: argument --seed: invalid int value"
  - id: block-seed-missing
    argv: [block, --out, b.npz]
    expect: "the following arguments are required: --seed"
  - id: block-out-is-directory
    argv: [block, --seed, "1", --out, od]
    dirs: [od]
    expect: "--out od: is a directory"
  - id: block-out-foreign-file
    argv: [block, --seed, "1", --out, b.npz]
    files: {b.npz: "a user's file, not a block\n"}
    expect: "--out b.npz: exists and was not written by plugcal"
  - id: block-stats-foreign-file
    argv: [block, --seed, "1", --out, b.npz, --stats, s.json]
    files: {s.json: "{\"mine\": 1}\n"}
    expect: "--stats s.json: exists and was not written by plugcal"

  # --------------------------------------------------------------- plugcal puncture
  - id: puncture-speed-text
    argv: [puncture, --block, b.npz, --params, p.yaml, --config, c.yaml, --out, run]
    files: {p.yaml: {base: params}, c.yaml: "puncture: {speed: fast}\n"}
    expect: "c.yaml: puncture.speed: expected number, got 'fast'"
  - id: puncture-dt-text
    argv: [puncture, --block, b.npz, --params, p.yaml, --config, c.yaml, --out, run]
    files: {p.yaml: {base: params}, c.yaml: "puncture: {dt: quick}\n"}
    expect: "puncture.dt: expected number or 'auto'"
  - id: puncture-speed-infinite
    argv: [puncture, --block, b.npz, --params, p.yaml, --config, c.yaml, --out, run]
    files: {p.yaml: {base: params}, c.yaml: "puncture: {speed: .inf}\n"}
    expect: "puncture.speed: must be a finite number"
  - id: puncture-cone-angle
    argv: [puncture, --block, b.npz, --params, p.yaml, --config, c.yaml, --out, run]
    files: {p.yaml: {base: params}, c.yaml: "puncture: {cone: {included_angle: 200.0}}\n"}
    expect: "puncture.cone.included_angle: must be < 180"
  - id: puncture-cone-offset-three
    argv: [puncture, --block, b.npz, --params, p.yaml, --config, c.yaml, --out, run]
    files: {p.yaml: {base: params}, c.yaml: "puncture: {cone: {offset: [0.0, 0.0, 0.0]}}\n"}
    expect: "puncture.cone.offset: wrong number of items"
  - id: puncture-do-return-number
    argv: [puncture, --block, b.npz, --params, p.yaml, --config, c.yaml, --out, run]
    files: {p.yaml: {base: params}, c.yaml: "puncture: {do_return: 1}\n"}
    expect: "puncture.do_return: expected boolean"
  - id: puncture-depth-fraction-one
    argv: [puncture, --block, b.npz, --params, p.yaml, --config, c.yaml, --out, run]
    files: {p.yaml: {base: params}, c.yaml: "puncture: {depth_fraction: 1.0}\n"}
    expect: "puncture.depth_fraction: must be < 1"
  - id: puncture-normal-stress-enum
    argv: [puncture, --block, b.npz, --params, p.yaml, --config, c.yaml, --out, run]
    files: {p.yaml: {base: params}, c.yaml: "puncture: {normal_stress: both}\n"}
    expect: "puncture.normal_stress: must be one of"
  - id: puncture-unknown-key
    argv: [puncture, --block, b.npz, --params, p.yaml, --config, c.yaml, --out, run]
    files: {p.yaml: {base: params}, c.yaml: "puncture: {sped: 0.03}\n"}
    expect: "puncture: unknown key 'sped'"
  - id: params-bool-is-not-1-pa
    argv: [puncture, --block, b.npz, --params, p.yaml, --out, run]
    files: {p.yaml: {base: params, set: {critical_normal_stress: true}}}
    expect: "p.yaml.critical_normal_stress: not a number: True"
  - id: params-text
    argv: [puncture, --block, b.npz, --params, p.yaml, --out, run]
    files: {p.yaml: {base: params, set: {bond_radius: big}}}
    expect: "p.yaml.bond_radius: not a number: 'big'"
  - id: params-missing-key
    argv: [puncture, --block, b.npz, --params, p.yaml, --out, run]
    files: {p.yaml: {base: params, unset: [bond_radius]}}
    expect: "p.yaml: missing key 'bond_radius'"
  - id: params-unknown-key
    argv: [puncture, --block, b.npz, --params, p.yaml, --out, run]
    files: {p.yaml: {base: params, set: {friction: 0.5}}}
    expect: "p.yaml: unknown key 'friction'"
  - id: params-negative-stiffness
    argv: [puncture, --block, b.npz, --params, p.yaml, --out, run]
    files: {p.yaml: {base: params, set: {normal_stiffness: -4.5e+6}}}
    expect: "p.yaml.normal_stiffness = -4.5e+06 is outside the physical range"
  - id: params-nan
    argv: [puncture, --block, b.npz, --params, p.yaml, --out, run]
    files: {p.yaml: {base: params, set: {contact_radius: .nan}}}
    expect: "p.yaml.contact_radius = nan is outside the physical range"
  - id: params-not-mapping
    argv: [puncture, --block, b.npz, --params, p.yaml, --out, run]
    files: {p.yaml: "- 1.5e-3\n"}
    expect: "p.yaml: expected a mapping of the six bond parameters"
  - id: params-missing-file
    argv: [puncture, --block, b.npz, --params, nope.yaml, --out, run]
    expect: "file not found: nope.yaml"
  - id: puncture-out-is-file
    argv: [puncture, --block, b.npz, --params, p.yaml, --out, run]
    files: {p.yaml: {base: params}, run: "a user's file\n"}
    expect: "--out run: exists and is not a directory"
  - id: puncture-out-foreign-directory
    argv: [puncture, --block, b.npz, --params, p.yaml, --out, run]
    files: {p.yaml: {base: params}, run/keep.txt: "keep me\n"}
    expect: "--out run: directory exists and is not a plugcal output"
  - id: puncture-out-other-command
    argv: [puncture, --block, b.npz, --params, p.yaml, --out, run]
    files:
      p.yaml: {base: params}
      run/summary.json: "{}\n"
      run/.plugcal-manifest.json: "{\"command\": \"dem run\", \"files\": [\"summary.json\"]}\n"
    expect: "holds the output of 'plugcal dem run', not of 'plugcal puncture'"
  - id: puncture-block-not-a-block
    argv: [puncture, --block, b.npz, --params, p.yaml, --out, run]
    files: {p.yaml: {base: params}, b.npz: "not a zip file\n"}
    expect: "b.npz: not a valid block file"
  - id: puncture-block-missing
    argv: [puncture, --block, b.npz, --params, p.yaml, --out, run]
    files: {p.yaml: {base: params}}
    expect: "block file not found: b.npz"

  # ---------------------------------------------------------------- plugcal dem run
  - id: scene-duration-nan
    argv: [dem, run, s.yaml, --out, out]
    files: {s.yaml: {base: scene, set: {duration: .nan}}}
    expect: "s.yaml: duration: must be a finite number, got nan"
  - id: scene-duration-text
    argv: [dem, run, s.yaml, --out, out]
    files: {s.yaml: {base: scene, set: {duration: long}}}
    expect: "s.yaml: duration: expected number"
  - id: scene-unknown-key
    argv: [dem, run, s.yaml, --out, out]
    files: {s.yaml: {base: scene, set: {durration: 1.0}}}
    expect: "unknown key 'durration'"
  - id: scene-particle-z-nan
    argv: [dem, run, s.yaml, --out, out]
    files: {s.yaml: {base: scene, set: {particles.list.0.z: .nan}}}
    expect: "particles.list[0].z: must be a finite number"
  - id: scene-particle-radius-negative
    argv: [dem, run, s.yaml, --out, out]
    files: {s.yaml: {base: scene, set: {particles.list.0.r: -0.001}}}
    expect: "particles.list[0].r"
  - id: scene-csv-duplicate-column
    argv: [dem, run, s.yaml, --out, out]
    files:
      s.yaml: {base: scene, set: {particles: {file: p.csv, material: block}}}
      p.csv: "x,y,z,z,r\n0,0,0.002,0.002,0.001\n"
    expect: "particles file p.csv: duplicate column"
  - id: scene-csv-z-text
    argv: [dem, run, s.yaml, --out, out]
    files:
      s.yaml: {base: scene, set: {particles: {file: p.csv, material: block}}}
      p.csv: "x,y,z,r\n0,0,high,0.001\n"
    expect: "line 2 (particle 0), column 'z': 'high' is not a number"
  - id: scene-csv-z-infinite
    argv: [dem, run, s.yaml, --out, out]
    files:
      s.yaml: {base: scene, set: {particles: {file: p.csv, material: block}}}
      p.csv: "x,y,z,r\n0,0,inf,0.001\n"
    expect: "column 'z': 'inf' is not finite"
  - id: scene-wall-unknown-material
    argv: [dem, run, s.yaml, --out, out]
    files: {s.yaml: {base: scene, set: {walls.0.material: glass}}}
    expect: "walls[0].material: unknown material 'glass'"
  - id: scene-gravity-two-components
    argv: [dem, run, s.yaml, --out, out]
    files: {s.yaml: {base: scene, set: {gravity: [0, -9.81]}}}
    expect: "gravity: wrong number of items"
  - id: scene-malformed-yaml
    argv: [dem, run, s.yaml, --out, out]
    files: {s.yaml: "dt: 1.0e-5\nduration: [1.0\nmaterials: {}\n"}
    expect: "s.yaml: malformed YAML at line"
  - id: scene-missing
    argv: [dem, run, nope.yaml, --out, out]
    expect: "scene file not found: nope.yaml"
  - id: scene-out-is-file
    argv: [dem, run, s.yaml, --out, out]
    files: {s.yaml: {base: scene}, out: "a user's file\n"}
    expect: "--out out: exists and is not a directory"
  - id: scene-out-foreign-directory
    argv: [dem, run, s.yaml, --out, results]
    files: {s.yaml: {base: scene}, results/keep.txt: "keep me\n"}
    expect: "--out results: directory exists and is not a plugcal output"

  # -------------------------------------------------------------- plugcal dem bench
  - id: bench-pack-duplicate-column
    argv: [dem, bench, --pack, p.csv, --steps, "1"]
    files: {p.csv: "x,y,z,z,r\n0,0,0.002,0.002,0.001\n"}
    expect: "p.csv: column 'z' appears more than once in the header"
  - id: bench-pack-missing
    argv: [dem, bench, --pack, nope.csv, --steps, "1"]
    expect: "pack file not found: nope.csv"
  - id: bench-steps-zero
    argv: [dem, bench, --pack, p.csv, --steps, "0"]
    files: {p.csv: "x,y,z,r\n0,0,0.002,0.001\n"}
    expect: "--steps must be >= 1"
  - id: bench-out-is-directory
    argv: [dem, bench, --pack, p.csv, --steps, "1", --out, od]
    files: {p.csv: "x,y,z,r\n0,0,0.002,0.001\n"}
    dirs: [od]
    expect: "--out od: is a directory"

  # ------------------------------------------------------------- plugcal dem verify
  - id: verify-unknown-case
    argv: [dem, verify, --case, nope, --out, out]
    expect: "unknown verification case(s) ['nope']"
  - id: verify-out-is-file
    argv: [dem, verify, --case, momentum, --out, out]
    files: {out: "a user's file\n"}
    expect: "--out out: exists and is not a directory"
  - id: verify-out-foreign-directory
    argv: [dem, verify, --case, momentum, --out, out]
    files: {out/notes.md: "mine\n"}
    expect: "--out out: directory exists and is not a plugcal output"

  # ------------------------------------------------------- plugcal analyze screening
  - id: screening-duplicate-response-column
    argv: [analyze, screening, d.csv, --factors, "A,B", --response, y, --out, out]
    files: {d.csv: "A,B,y,y\n-1,-1,1,5\n1,-1,2,5\n-1,1,3,5\n1,1,4,5\n"}
    expect: "d.csv: column 'y' appears more than once in the header"
  - id: screening-duplicate-factor-column
    argv: [analyze, screening, d.csv, --factors, "A,B", --response, y, --out, out]
    files: {d.csv: "A,A,B,y\n-1,-1,-1,1\n1,1,-1,2\n-1,-1,1,3\n1,1,1,4\n"}
    expect: "d.csv: column 'A' appears more than once in the header"
  - id: screening-missing-column
    argv: [analyze, screening, d.csv, --factors, "A,C", --response, y, --out, out]
    files: {d.csv: "A,B,y\n-1,-1,1\n1,-1,2\n-1,1,3\n1,1,4\n"}
    expect: "d.csv: missing column(s) C"
  - id: screening-text-cell
    argv: [analyze, screening, d.csv, --factors, "A,B", --response, y, --out, out]
    files: {d.csv: "A,B,y\n-1,-1,1\n1,-1,abc\n-1,1,3\n1,1,4\n"}
    expect: "d.csv: non-numeric cell 'abc' in column y, row 2"
  - id: screening-nan-cell
    argv: [analyze, screening, d.csv, --factors, "A,B", --response, y, --out, out]
    files: {d.csv: "A,B,y\n-1,-1,1\n1,-1,2\n-1,1,nan\n1,1,4\n"}
    expect: "d.csv: non-finite value 'nan' in column y, row 3"
  - id: screening-empty-cell
    argv: [analyze, screening, d.csv, --factors, "A,B", --response, y, --out, out]
    files: {d.csv: "A,B,y\n-1,-1,1\n1,,2\n-1,1,3\n1,1,4\n"}
    expect: "d.csv: empty cell in column B, row 2"
  - id: screening-no-rows
    argv: [analyze, screening, d.csv, --factors, "A,B", --response, y, --out, out]
    files: {d.csv: "A,B,y\n"}
    expect: "d.csv: no data rows"
  - id: screening-missing-file
    argv: [analyze, screening, nope.csv, --factors, "A,B", --response, y, --out, out]
    expect: "file not found: nope.csv"
  - id: screening-alpha-out-of-range
    argv: [analyze, screening, d.csv, --factors, "A,B", --response, y, --alpha, "1.5", --out, out]
    files: {d.csv: "A,B,y\n-1,-1,1\n1,-1,2\n-1,1,3\n1,1,4\n"}
    expect: "--alpha must be between 0 and 1"
  - id: screening-factor-listed-twice
    argv: [analyze, screening, d.csv, --factors, "A,A", --response, y, --out, out]
    files: {d.csv: "A,B,y\n-1,-1,1\n1,-1,2\n-1,1,3\n1,1,4\n"}
    expect: "--factors: A listed twice"
  - id: screening-response-is-factor
    argv: [analyze, screening, d.csv, --factors, "A,y", --response, y, --out, out]
    files: {d.csv: "A,B,y\n-1,-1,1\n1,-1,2\n-1,1,3\n1,1,4\n"}
    expect: "--response y is also listed in --factors"
  - id: screening-levels-malformed
    argv: [analyze, screening, d.csv, --factors, "A,B", --response, y, --levels, "A=1", --out, out]
    files: {d.csv: "A,B,y\n-1,-1,1\n1,-1,2\n-1,1,3\n1,1,4\n"}
    expect: "--levels: malformed item 'A=1'"
  - id: screening-out-is-input-directory
    argv: [analyze, screening, d/data.csv, --factors, "A,B", --response, y, --out, d]
    files: {d/data.csv: "A,B,y\n-1,-1,1\n1,-1,2\n-1,1,3\n1,1,4\n", d/notes.txt: "mine\n"}
    expect: "--out d: directory exists and is not a plugcal output"
  - id: screening-out-is-working-directory
    argv: [analyze, screening, d.csv, --factors, "A,B", --response, y, --out, .]
    files: {d.csv: "A,B,y\n-1,-1,1\n1,-1,2\n-1,1,3\n1,1,4\n"}
    expect: "--out .: directory exists and is not a plugcal output"
  - id: screening-out-is-file
    argv: [analyze, screening, d.csv, --factors, "A,B", --response, y, --out, out]
    files: {d.csv: "A,B,y\n-1,-1,1\n1,-1,2\n-1,1,3\n1,1,4\n", out: "mine\n"}
    expect: "--out out: exists and is not a directory"
  - id: screening-unknown-option
    argv: [analyze, screening, d.csv, --factors, "A,B", --responze, y, --out, out]
    expect: "analyze screening: the following arguments are required: --response"

  # ------------------------------------------------------------- plugcal analyze rsm
  - id: rsm-target-nan
    argv: [analyze, rsm, d.csv, --factors, "A,B", --response, y, --target, nan, --out, out]
    files: {d.csv: "A,B,y\n-1,-1,1\n1,-1,2\n-1,1,3\n1,1,4\n"}
    expect: "--target must be a finite number"
  - id: rsm-duplicate-column
    argv: [analyze, rsm, d.csv, --factors, "A,B", --response, y, --out, out]
    files: {d.csv: "A,B,B,y\n-1,-1,-1,1\n1,-1,-1,2\n-1,1,1,3\n1,1,1,4\n"}
    expect: "d.csv: column 'B' appears more than once in the header"
  - id: rsm-model-unknown
    argv: [analyze, rsm, d.csv, --factors, "A,B", --response, y, --model, cubic, --out, out]
    expect: "analyze rsm: argument --model: invalid choice: 'cubic'"
  - id: rsm-out-other-command
    argv: [analyze, rsm, d.csv, --factors, "A,B", --response, y, --out, out]
    files:
      d.csv: "A,B,y\n-1,-1,1\n1,-1,2\n-1,1,3\n1,1,4\n"
      out/analysis.json: "{}\n"
      out/.plugcal-manifest.json: "{\"command\": \"analyze screening\", \"files\": [\"analysis.json\"]}\n"
    expect: "holds the output of 'plugcal analyze screening', not of 'plugcal analyze rsm'"

  # ------------------------------------------------------------ plugcal replay-paper
  - id: replay-out-is-file
    argv: [replay-paper, --out, out]
    files: {out: "mine\n"}
    expect: "--out out: exists and is not a directory"
  - id: replay-out-foreign-directory
    argv: [replay-paper, --out, out]
    files: {out/audit.csv: "my own audit\n"}
    expect: "--out out: directory exists and is not a plugcal output"
  - id: replay-paper-dir-missing
    argv: [replay-paper, --paper-dir, nope, --out, out]
    expect: "nope/table1_material.yaml: the paper's Table 1 is missing"

  # ------------------------------------------- workflow config (start-up check)
  - id: workflow-low-above-high
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {factors: [
      {name: X1, key: contact_radius, low: 2.0e-3, high: 1.2e-3, unit: m},
      {name: X2, key: normal_stiffness, low: 1.0e+6, high: 8.0e+6, unit: N/m^3},
      {name: X3, key: tangential_stiffness, low: 1.0e+6, high: 8.0e+6, unit: N/m^3},
      {name: X4, key: critical_normal_stress, low: 2200.0, high: 3000.0, unit: Pa},
      {name: X5, key: critical_tangential_stress, low: 2200.0, high: 3000.0, unit: Pa},
      {name: X6, key: bond_radius, low: 1.2e-3, high: 2.0e-3, unit: m}]}}}
    expect: "factors[0] (X1, contact_radius): low = 0.002 must be below high = 0.0012"
  - id: workflow-negative-range-standard-order
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {screening: {run_order: standard}, factors: [
      {name: X1, key: contact_radius, low: 1.2e-3, high: 2.0e-3, unit: m},
      {name: X2, key: normal_stiffness, low: -1.0e+6, high: 8.0e+6, unit: N/m^3},
      {name: X3, key: tangential_stiffness, low: 1.0e+6, high: 8.0e+6, unit: N/m^3},
      {name: X4, key: critical_normal_stress, low: 2200.0, high: 3000.0, unit: Pa},
      {name: X5, key: critical_tangential_stress, low: 2200.0, high: 3000.0, unit: Pa},
      {name: X6, key: bond_radius, low: 1.2e-3, high: 2.0e-3, unit: m}]}}}
    expect: "factors[1] (X2, normal_stiffness): low = -1e+06 is outside the physical range"
  - id: workflow-negative-range-paper-order
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {factors: [
      {name: X1, key: contact_radius, low: 1.2e-3, high: 2.0e-3, unit: m},
      {name: X2, key: normal_stiffness, low: 1.0e+6, high: 8.0e+6, unit: N/m^3},
      {name: X3, key: tangential_stiffness, low: 1.0e+6, high: 8.0e+6, unit: N/m^3},
      {name: X4, key: critical_normal_stress, low: 2200.0, high: 3000.0, unit: Pa},
      {name: X5, key: critical_tangential_stress, low: -2200.0, high: 3000.0, unit: Pa},
      {name: X6, key: bond_radius, low: 1.2e-3, high: 2.0e-3, unit: m}]}}}
    expect: "factors[4] (X5, critical_tangential_stress): low = -2200 is outside the physical range"
  - id: workflow-parameter-varied-twice
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {factors: [
      {name: X1, key: contact_radius, low: 1.2e-3, high: 2.0e-3, unit: m},
      {name: X2, key: normal_stiffness, low: 1.0e+6, high: 8.0e+6, unit: N/m^3},
      {name: X3, key: normal_stiffness, low: 1.0e+6, high: 8.0e+6, unit: N/m^3},
      {name: X4, key: critical_normal_stress, low: 2200.0, high: 3000.0, unit: Pa},
      {name: X5, key: critical_tangential_stress, low: 2200.0, high: 3000.0, unit: Pa},
      {name: X6, key: bond_radius, low: 1.2e-3, high: 2.0e-3, unit: m}]}}}
    expect: "factors[2] (X3, normal_stiffness): parameter normal_stiffness is also varied by factors[1]"
  - id: workflow-factor-name-pattern
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {factors: [
      {name: Y1, key: contact_radius, low: 1.2e-3, high: 2.0e-3, unit: m},
      {name: X2, key: normal_stiffness, low: 1.0e+6, high: 8.0e+6, unit: N/m^3}]}}}
    expect: "factors[0].name: 'Y1' does not match the pattern"
  - id: workflow-range-nan
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {factors: [
      {name: X1, key: contact_radius, low: .nan, high: 2.0e-3, unit: m},
      {name: X2, key: normal_stiffness, low: 1.0e+6, high: 8.0e+6, unit: N/m^3},
      {name: X3, key: tangential_stiffness, low: 1.0e+6, high: 8.0e+6, unit: N/m^3},
      {name: X4, key: critical_normal_stress, low: 2200.0, high: 3000.0, unit: Pa},
      {name: X5, key: critical_tangential_stress, low: 2200.0, high: 3000.0, unit: Pa},
      {name: X6, key: bond_radius, low: 1.2e-3, high: 2.0e-3, unit: m}]}}}
    expect: "factors[0].low: must be a finite number"
  - id: workflow-unknown-top-level-key
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {bogus: 1}}}
    expect: "user.yaml, line"
  - id: workflow-malformed-yaml
    workflow: [user.yaml]
    files: {user.yaml: "seed: 7\nfactors: [\n  {name: X1\n"}
    expect: "user.yaml: malformed YAML at line"
  - id: workflow-target-force-text
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {target_force: high}}}
    expect: "target_force: expected number, got 'high'"
  - id: workflow-target-force-bool
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {target_force: true}}}
    expect: "target_force: expected number, got True"
  - id: workflow-target-force-zero
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {target_force: 0.0}}}
    expect: "target_force: must be > 0"
  - id: workflow-seed-negative
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {seed: -3}}}
    expect: "seed: must be >= 0"
  - id: workflow-run-order-unknown
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {screening: {run_order: shuffled}}}}
    expect: "screening.run_order: must be one of"
  - id: workflow-ascent-increment-unknown-factor
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {ascent.increments.X9: 1.0}}}
    expect: "ascent.increments.X9: not a factor of the design"
  - id: workflow-ascent-too-many-factors
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {ascent.n_factors: 7}}}
    expect: "ascent.n_factors = 7 exceeds the 6 factors"
  - id: workflow-block-text
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {block.height: tall}}}
    expect: "block.height: expected number, got 'tall'"
  - id: workflow-config-not-mapping
    workflow: [user.yaml]
    files: {user.yaml: "- seed\n"}
    expect: "user.yaml: the config must be a mapping"
  - id: workflow-paper-order-other-fraction
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {screening: {generators: [ABC]}}}}
    expect: "screening.run_order: 'paper' orders the paper's design only"
  - id: workflow-generator-bad-letter
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {screening: {generators: [ABZ, BCD], run_order: standard}}}}
    expect: "screening.generators: generator 'ABZ'"
  - id: workflow-parameter-without-factor
    workflow: [user.yaml]
    files: {user.yaml: {base_file: config/quick.yaml, set: {factors: [
      {name: X1, key: contact_radius, low: 1.2e-3, high: 2.0e-3, unit: m},
      {name: X2, key: normal_stiffness, low: 1.0e+6, high: 8.0e+6, unit: N/m^3},
      {name: X3, key: tangential_stiffness, low: 1.0e+6, high: 8.0e+6, unit: N/m^3},
      {name: X4, key: critical_normal_stress, low: 2200.0, high: 3000.0, unit: Pa},
      {name: X5, key: critical_tangential_stress, low: 2200.0, high: 3000.0, unit: Pa}]}}}
    expect: "factors: no factor sets the bond parameter bond_radius"
  # ------------------------------------ targets: and measured curves (issue 23, item 1)
  - id: workflow-curve-text-cell
    workflow: [user.yaml]
    files:
      user.yaml: "targets: {features: [peak_force_n, initial_stiffness_n_per_m], measured_curves: [c.csv]}\n"
      c.csv: "# TMS-Pro export\ndisplacement_mm,force_n\n0,0.34\n0.3,abc\n0.6,0.2\n"
    expect: "c.csv, line 4: non-numeric cell 'abc' in column force_n"
  - id: workflow-curve-not-monotone
    workflow: [user.yaml]
    files:
      user.yaml: "targets: {features: [peak_force_n, work_to_peak_j], measured_curves: [c.csv]}\n"
      c.csv: "displacement_mm_A,force_n_A,displacement_mm_B,force_n_B\n0,0.34,0,0.34\n0.3,2.0,0.3,2.0\n0.2,1.0,0.6,1.0\n"
    expect: "c.csv:A: displacement is not increasing at sample 3 (0.0003 then 0.0002 m)"
  - id: workflow-curve-no-peak
    workflow: [user.yaml]
    files:
      user.yaml: "targets: {features: [peak_force_n, work_to_peak_j], measured_curves: [c.csv]}\n"
      c.csv: "displacement_mm_A,force_n_A,displacement_mm_B,force_n_B\n0,0.34,0,0.34\n0.3,2.0,0.3,2.0\n0.6,3.0,0.6,1.0\n"
    expect: "c.csv: replicate A: no peak (the force still rises at the last sample, 0.6 mm)"
  - id: workflow-curve-one-replicate
    workflow: [user.yaml]
    files:
      user.yaml: "targets: {features: [peak_force_n, work_to_peak_j], measured_curves: [c.csv]}\n"
      c.csv: "displacement_mm,force_n\n0,0.34\n0.3,2.0\n0.6,1.0\n"
    expect: "1 replicate(s); the spread of a feature needs at least 2"
  - id: workflow-curve-empty-cell-inside
    workflow: [user.yaml]
    files:
      user.yaml: "targets: {features: [peak_force_n, work_to_peak_j], measured_curves: [c.csv]}\n"
      c.csv: "displacement_mm_A,force_n_A,displacement_mm_B,force_n_B\n0,0.34,0,0.34\n0.3,,0.3,2.0\n0.6,1.0,0.6,1.0\n"
    expect: "c.csv, line 3: empty cell in column force_n_A"
  - id: workflow-curve-header-not-pairs
    workflow: [user.yaml]
    files:
      user.yaml: "targets: {features: [peak_force_n, work_to_peak_j], measured_curves: [c.csv]}\n"
      c.csv: "Force (N),Distance (mm)\n0.34,0\n2.0,0.3\n1.0,0.6\n"
    expect: "c.csv, line 1: columns 1-2 are 'Force (N)', 'Distance (mm)'; expected displacement_mm<label>, force_n<label>"
  - id: workflow-curve-missing
    workflow: [user.yaml]
    files:
      user.yaml: "targets: {features: [peak_force_n, work_to_peak_j], measured_curves: [nowhere.csv]}\n"
    expect: "measured curve file not found: nowhere.csv"
  - id: workflow-curve-window-leaves-the-curve
    workflow: [user.yaml]
    files:
      user.yaml: "targets: {features: [peak_force_n, residual_force_n], measured_curves: [c.csv]}\n"
      c.csv: "displacement_mm_A,force_n_A,displacement_mm_B,force_n_B\n0,0.34,0,0.34\n0.3,2.0,0.3,2.0\n0.6,1.0,0.6,1.0\n"
    expect: "residual_force_n is undefined for replicate c.csv:A"
  - id: workflow-target-feature-without-target
    workflow: [user.yaml]
    files:
      user.yaml: "targets: {features: [peak_force_n, initial_stiffness_n_per_m]}\n"
    expect: "targets.features lists initial_stiffness_n_per_m: it needs targets.desirability.initial_stiffness_n_per_m.target or targets.measured_curves"
  - id: workflow-target-feature-unknown
    workflow: [user.yaml]
    files:
      user.yaml: "targets: {features: [peak_force_n, stiffness]}\n"
    expect: "targets.features"
  - id: workflow-target-importance-six
    workflow: [user.yaml]
    files:
      user.yaml: "targets: {desirability: {peak_force_n: {importance: 6}}}\n"
    expect: "targets.desirability.peak_force_n.importance"
  - id: workflow-stiffness-window-reversed
    workflow: [user.yaml]
    files:
      user.yaml: "puncture: {stiffness_window_start: 3.0e-3, stiffness_window_end: 1.0e-3}\n"
    expect: "puncture.stiffness_window_start/_end: needs 0 <= start < end [m], got [0.003, 0.001]"
  # -------------------------- report.compare_with: the other published seed (issue 22, item 2)
  - id: workflow-compare-with-missing
    workflow: [user.yaml]
    files:
      user.yaml: "report: {compare_with: nowhere}\n"
    expect: "user.yaml, line 1: report.compare_with: file not found: nowhere/ttest.json"
  - id: workflow-compare-with-not-a-ttest
    workflow: [user.yaml]
    files:
      user.yaml: "report: {compare_with: other}\n"
      other/ttest.json: "{\"mean_n\": 4.7, \"target_n\": 4.633}\n"
    expect: "other/ttest.json: no one_sample.n (not a ttest.json of plugcal's verify_ttest)"
  - id: workflow-compare-with-another-target
    workflow: [user.yaml]
    files:
      user.yaml: "report: {compare_with: other}\n"
      other/ttest.json: "{\"replicates\": [0.5, 0.6, 0.7], \"mean_n\": 0.6, \"target_n\": 0.6, \"one_sample\": {\"n\": 3, \"sig_two_tailed\": 1.0}}\n"
    expect: "other/ttest.json: tested against 0.6 N, not this run's target_force 4.633 N"
