# Issue #13 item 3: the light-wheel paper study (studies/omura2025-light-wheel.yaml, the same in every
# other line) with the wheel launched at slip 0.05 (V = 0.95 omega r) instead of
# from rest, so that the drive spends less of its 1.5 s accelerating. 0.05 lies
# mid-way in the steady slips of the study (-0.2 .. 0.3); each GSL test starts at
# its target's slip, a dimensionless state, so the law still holds.
name: omura2025-launched
material: ../materials/fjs1.yaml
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
  drive: 1.5      # s of driving
fidelity: standard
seeds: [1]         # one of omura2025-light-wheel.yaml's three (its from-rest runs on the same bed are the baseline)
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
launch:
  slip: 0.05
