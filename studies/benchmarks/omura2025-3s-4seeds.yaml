# Issue 13 item 3: the paper study with a 3 s drive at both omegas, 4 seeds,
# so that every condition's steady state is judged over its seeds
# (docs/results/steady-state.md, "The verdicts over seeds, by drive"). Its omega = 2 pi runs are
# adopted from runs/omura2025-2pi-long and the flat omega = pi ones from
# runs/omura2025-pi-flat-long (same keys), so only the other omega = pi
# conditions run.
name: omura2025-3s-4seeds
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 3.0}   # mass assumed, as in studies/omura2025-light-wheel.yaml
target: {gravity: moon}
conditions:
  grid:
    omega: [pi, 2 pi]
    theta_deg: [-10, -5, 0, 5, 10]
durations: {sink: 0.4, drive: 3.0}
fidelity: standard
seeds: [1, 2, 3, 4]
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
