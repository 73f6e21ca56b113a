# Issue 13 item 6, the first suspect for the one GSL error the moonshot
# found beyond its noise (studies/benchmarks/moonshot.yaml: climbing 10 deg
# at omega = 2 pi, slip difference -0.023 +- 0.017 with 12 seeds at fixed
# E = 1e7 Pa). At fixed E the Earth test's grains are 6x softer against their
# load (E / (rho g d)) than the lunar run's. Here E ~ g: the lunar run's
# grains get E / 6, so every dimensionless group of the pair matches, and a
# GSL error that remains is not the softness mismatch. The Earth tests are
# physically the moonshot's (E at 9.81 m/s2 is the preset's either way);
# seeds 1-12, as many as the moonshot's fixed-E arm has at this condition.
#   .venv/bin/gslrun sweep studies/benchmarks/stiff-pair-2pi-10.yaml -j 2 --output runs/stiff-pair-2pi-10
#   .venv/bin/gslrun compare studies/benchmarks/stiff-pair-2pi-10.yaml --output runs/stiff-pair-2pi-10
name: stiff-pair-2pi-10
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 3.0}   # mass assumed, as in studies/omura2025-light-wheel.yaml
target: {gravity: moon}
conditions:
  cases:
    - {omega: 2 pi, theta_deg: 10}
durations: {sink: 0.4, drive: 1.5}
fidelity: {preset: standard, stiffness_scales_with_gravity: true}
seeds: 12
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
