# The light-wheel paper study (omura2025-light-wheel.yaml: the assumed 3 kg wheel,
# the same in every other line) with a cohesion that does not scale with gravity: c
# is the calibrated 2.2 kPa on the Moon too, as a physical bond would be. The Earth
# tests are omura2025-light-wheel's runs (the same keys: adopted when that study has
# run beside this one, under the same parent folder).
name: omura2025-fixed-cohesion
material: materials/fjs1.yaml
wheel:            # the paper's wheel (Sec. 3.3); its mass is not given: assumed
  diameter: 0.150
  width: 0.080
  n_grousers: 24
  grouser_height: 0.0085
  grouser_thickness: 0.002
  mass: 3.0       # assumed: not in the paper's text; the one lead (10 kg, a press report on
                  # Kobayashi et al.'s 2007 flights) may be the whole rig (docs/reference/material-file.md)
target:
  gravity: moon   # 9.81 / 6 m/s2, as in the paper
conditions:
  grid:
    omega: [pi, 2 pi]            # rad/s
    theta_deg: [-10, -5, 0, 5, 10]
durations:        # in the target's time; every test time follows the scaling law
  sink: 0.4       # s at most: the wheel sinks under its weight, not turning, until settled
  drive: {pi: 1.5, 2 pi: 3.0}   # as omura2025-light-wheel.yaml, whose Earth tests it shares (the docs' figures
                                # of this study were run with 1.5 s at both omegas, 2026-12-21)
fidelity: standard
seeds: [1, 2, 3]   # independent packings and wheel drops; means over seeds carry their spread
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
cohesion:
  scales_with_gravity: false
