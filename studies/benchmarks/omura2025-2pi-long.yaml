# How long the omega = 2 pi conditions need to reach steady state on today's
# soil (issue #13 item 3). In the moonshot (1.5 s drive, 2026-12-22) every
# omega = pi run was steady in slip, but at 2 pi only 14 of 24 lunar runs
# and 14 of 24 Earth tests: their slip still fell by 0.02-0.10 between the
# last two quarters (the wheel still gaining speed). The 2 pi row of
# studies/omura2025-light-wheel.yaml with a 3 s drive, seeds 1-4 (their beds are
# longer than the moonshot's, so they are new packings):
#   .venv/bin/gslrun sweep studies/benchmarks/omura2025-2pi-long.yaml -j 2
#   .venv/bin/python scripts/steady_counts.py runs/omura2025-2pi-long
name: omura2025-2pi-long
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 3.0}   # mass assumed, as in studies/omura2025-light-wheel.yaml
target: {gravity: moon}
conditions:
  grid:
    omega: [2 pi]
    theta_deg: [-10, -5, 0, 5, 10]
durations: {sink: 0.4, drive: 3.0}
fidelity: standard
seeds: [1, 2, 3, 4]
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
