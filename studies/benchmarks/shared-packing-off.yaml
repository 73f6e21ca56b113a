# The off arm of the common-random-numbers measurement for a GSL pair (issue 13
# item 5): each run pours its own bed, as every run does. Three conditions of
# studies/omura2025-light-wheel.yaml, six seeds each. The on arm started each Earth test's
# bed from its target's settled packing; it did not narrow the seed-to-seed
# spread of the steady GSL differences, so that option (beds.shared_packing) was
# removed after commit 9ead953: docs/results/shared-packing.md, "Common random numbers".
# This arm stays as the fixed-E reference of sinkage-stiff-pair.yaml.
name: shared-packing-off
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 3.0}
target: {gravity: moon}
conditions:
  cases:
    - {omega: pi, theta_deg: 0}
    - {omega: pi, theta_deg: 5}
    - {omega: 2 pi, theta_deg: 0}
durations: {sink: 0.4, drive: 1.5}
fidelity: standard                # fixed E (stiffness_scales_with_gravity off)
seeds: 6
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
