# Issue 13 item 6, the first suspect for the sinkage the GSL does not
# predict (docs/results/grain-stiffness.md): at fixed E the Earth test's grains are
# 6x softer against their load (E / (rho g d)), so every contact overlaps
# (6)^(2/3) = 3.3x more, relative to the grain, than in the lunar run.
# Here E ~ g: the lunar run's grains get E / 6, and every dimensionless
# group of the pair matches. The Earth tests are physically the fixed-E
# arm's (E at 9.81 m/s2 is the preset's either way), but a run's key holds
# the whole fidelity, flag included, so they run again here. Compare the
# steady sinkage difference with the fixed-E arm,
# studies/benchmarks/shared-packing-off.yaml, in the same conditions and seeds.
name: sinkage-stiff-pair
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 3.0}   # mass assumed, as in studies/omura2025-light-wheel.yaml
target: {gravity: moon}
conditions:
  cases:
    - {omega: pi, theta_deg: 0}
    - {omega: pi, theta_deg: 5}
    - {omega: 2 pi, theta_deg: 0}
durations: {sink: 0.4, drive: 1.5}
fidelity: {preset: standard, stiffness_scales_with_gravity: true}
seeds: 3   # the first 3 of the fixed-E arm's 6
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
