# The full benchmark (`gslrun bench`): what this 2-core machine affords in
# about an hour. One reference run (the finest scene, at the first
# condition), every knob of the base scene moved alone there, the presets
# and their GSL error at every condition, the stability sweeps at Earth
# gravity, and the spread of repeated runs. Read by gslrun/plan/benchplan.py;
# the results are in docs/results/presets.md.
base: standard            # the scene the knobs move away from
reference:                # errors are taken against this scene's runs
  # the `reference` preset as it was until 2026-12-23 (docs/results/presets.md measured
  # against it): 7 mm grains, E = 2e7 Pa, dt 0.15 t_R, the whole bed integrated.
  # The preset is now the 3.5 mm scene (docs/reference/presets.md), too dear for an hour.
  preset: standard
  name: reference-7mm
  particle_radius: 0.0035
  youngs_modulus: 2e7
  rayleigh_fraction: 0.15
  max_bed_length: 2.4
  freeze_beyond: null
conditions:               # the first is where the knobs and the reference run
  - {name: reference, gravity: moon, omega: pi, theta_deg: 0}
  - {name: climbing, gravity: moon, omega: pi, theta_deg: 10}
  - {name: fast, gravity: moon, omega: 2 pi, theta_deg: 0}
durations: {sink: 0.4, drive: 1.0}   # s of the target's time; GSL tests run in their own
knobs:                    # each value moved alone from the base
  particle_radius: [0.006]
  youngs_modulus: [5e6, 2e7]
  rayleigh_fraction: [0.1, 0.3]
  bed_width_factor: [1.5]
  bed_depth_factor: [0.3]
  output_interval: [0.01]
  rolling_model: [cdt, none]         # the material's (the shipped FJS-1 is epsd2), not the fidelity's
  freeze_beyond: [null, 1.0, 0.5]    # null: the whole bed integrated
  stiffness_scales_with_gravity: [true]
presets: [quick, standard]           # scored at every condition, with their GSL tests
stability:
  # the Earth-gravity test of the reference condition, by the scaling law
  condition: {name: reference-earth, earth_test_of: reference}
  durations: {sink: 0.2, drive: 0.4}
  dt_fractions: [0.05, 0.1, 0.2, 0.3, 0.45, 0.7, 1.0, 1.5]   # time step / Rayleigh time
  stiffnesses: [2e6, 5e6, 1e7, 2e7, 5e7, 1e8]                # Young's modulus [Pa]
spread:
  replicas: 4             # runs per scene, the wheel started 2 mm further each time
  seeds: [1, 2, 3, 4]     # bed seeds of the base scene
  scenes:                 # changes to the base: its old bed, the frozen far field off and wider, E ~ g
    - {name: standard}
    - name: "standard, old bed 2 B x 0.4 D, nothing frozen"
      changes: {bed_width_factor: 2.0, bed_depth_factor: 0.4, freeze_beyond: null}
    - {name: "standard, nothing frozen", changes: {freeze_beyond: null}}
    - {name: "standard, frozen beyond 1 D", changes: {freeze_beyond: 1.0}}
    - {name: "standard, E ~ g", changes: {stiffness_scales_with_gravity: true}}
frozen:                   # what frozen soil costs: the base with these windows, parked and resident,
  windows: [0.25, 0.5, 1.0]   # plus nothing frozen (freeze_beyond, wheel diameters)
  repeats: 3                  # CPU time scatters by a few per cent: medians of 3
