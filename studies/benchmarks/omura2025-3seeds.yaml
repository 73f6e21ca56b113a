# studies/omura2025-light-wheel.yaml with three bed seeds per condition: the GSL slip
# RMSE of the seeds' mean prediction against their mean target, per
# condition (the dated notebook, `git show 713b5a0:docs/study-omura2025.md`, "Seeds in every condition").
name: omura2025-3seeds
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 3.0}
target: {gravity: moon}
conditions:
  grid:
    omega: [pi, 2 pi]
    theta_deg: [-10, -5, 0, 5, 10]
durations: {sink: 0.4, drive: 1.5}
fidelity: standard
seeds: [1, 2, 3]
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
