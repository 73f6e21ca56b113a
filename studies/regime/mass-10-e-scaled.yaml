# Issue 35 item 5: as studies/regime/mass-10.yaml (the study's 10 kg wheel), with E ~ g
# (the lunar run's grains get E / 6), so that every dimensionless group of the GSL pair
# matches, stiffness included. The Earth tests are physically mass-10's but run again
# (a run's key holds the whole fidelity). Swept by scripts/regime_campaign.sh.
name: regime-mass-10-e-scaled
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 10.0}
target: {gravity: moon}
conditions:
  cases:
    - {omega: 2 pi, theta_deg: 10}
    - {omega: pi, theta_deg: -10}
durations: {sink: 0.4, drive: {pi: 1.5, 2 pi: 3.0}}
fidelity: {preset: standard, stiffness_scales_with_gravity: true}
seeds: [1, 2, 3]
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
