# Issue 13 item 3: does the lunar power on flat ground at omega = pi settle
# with a longer drive? At 1.5 s its seeds' mean drift between the last two
# quarters is -0.092 W (tolerance 0.060 W over 4 seeds, runs/moonshot-quiet),
# the one condition of the paper's ten not steady over its seeds.
# docs/results/steady-state.md, "The verdicts over seeds, by drive".
name: omura2025-pi-flat-long
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 3.0}   # mass assumed, as in studies/omura2025-light-wheel.yaml
target: {gravity: moon}
conditions:
  cases:
    - {omega: pi, theta_deg: 0}
durations: {sink: 0.4, drive: 3.0}
fidelity: standard
seeds: [1, 2, 3, 4]
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
