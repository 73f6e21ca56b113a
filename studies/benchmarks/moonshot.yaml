# Issue 13 item 6, the moonshot: all 10 paper conditions with the steady GSL
# slip difference known to within +-0.02 (2 SE), in one sweep, timed from an
# empty output folder on this 2-core machine (target: at most 1 h wall).
# studies/omura2025-light-wheel.yaml with seeds by precision: every condition starts with
# 3 seeds (2 SE needs a spread across seeds) and gets more until its 2 SE is
# at most 0.02, or it has 12. Run it where no sibling study folder (and no
# bed cache) holds the same runs, or the sweep adopts them and the time says
# nothing, e.g. on a fresh clone:
#   .venv/bin/gslrun sweep studies/benchmarks/moonshot.yaml -j 2 --output runs/moonshot
name: moonshot
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 3.0}   # mass assumed, as in studies/omura2025-light-wheel.yaml
target: {gravity: moon}
conditions:
  grid:
    omega: [pi, 2 pi]
    theta_deg: [-10, -5, 0, 5, 10]
durations: {sink: 0.4, drive: 1.5}
fidelity: standard
seeds: {precision: 0.02, min: 3, max: 12}
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
