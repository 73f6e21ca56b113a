# Issue 13 item 3: the paper study with the drive each omega needs to be
# steady over its seeds (docs/results/steady-state.md, "The verdicts over seeds, by drive"): 1.5 s at
# omega = pi, 3 s at 2 pi. One seed, run from empty folders and an empty bed
# cache, to measure its wall time per run against the 10.4 min of one seed
# (20 runs) when issue 13 was filed.
name: omura2025-mixed-drive
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 3.0}   # mass assumed, as in studies/omura2025-light-wheel.yaml
target: {gravity: moon}
conditions:
  grid:
    omega: [pi, 2 pi]
    theta_deg: [-10, -5, 0, 5, 10]
durations: {sink: 0.4, drive: {pi: 1.5, 2 pi: 3.0}}
fidelity: standard
seeds: [1]
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
