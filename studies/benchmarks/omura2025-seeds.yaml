# One condition of studies/omura2025-light-wheel.yaml (omega = 2 pi, flat) with three
# seeds: how far averaging over seeds lowers the GSL error (the dated notebook, `git show 713b5a0:docs/study-omura2025.md`).
name: omura2025-seeds
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 3.0}
target: {gravity: moon}
conditions:
  cases: [{omega: 2 pi, theta_deg: 0}]
durations: {sink: 0.4, drive: 1.5}
fidelity: standard
seeds: [1, 2, 3]
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
