# For the before/after timing in the dated notebook, `git show 713b5a0:docs/study-omura2025.md`, "Cost: before and after the lean-scene changes": studies/omura2025-light-wheel.yaml
# with the standard preset as it was before the lean-scene changes.
# The paper's study (Omura & Ishigami, Table 3): 10 lunar conditions, each
# predicted by an Earth-gravity test with alpha = 6, beta = gamma = 1.
name: omura2025-before
material: ../materials/fjs1.yaml
wheel:            # the paper's wheel (Sec. 3.3); its mass is not given: assumed
  diameter: 0.150
  width: 0.080
  n_grousers: 24
  grouser_height: 0.0085
  grouser_thickness: 0.002
  mass: 3.0
target:
  gravity: moon   # 9.81 / 6 m/s2, as in the paper
conditions:
  grid:
    omega: [pi, 2 pi]            # rad/s
    theta_deg: [-10, -5, 0, 5, 10]
durations:        # in the target's time; every test time follows the scaling law
  sink: 0.4       # s at most: the wheel sinks under its weight, not turning, until settled
  drive: 1.5      # s of driving
fidelity:          # the standard preset as it was before the lean-scene changes
  preset: standard
  bed_width_factor: 2.0
  bed_depth_factor: 0.4
  freeze_beyond: null
  stiffness_scales_with_gravity: false
seeds: [1]
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
