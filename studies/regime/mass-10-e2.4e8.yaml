# Issue 35: the 10 kg wheel, the study's candidate (its mass is the one lead: a press
# article on Kobayashi et al.'s 2007 parabolic-flight rig, whose 150 mm wheel the paper
# reuses, reports "a wheel 15 cm in diameter, weighing 10 kg"; taken as the wheel's load,
# an inference, not a measurement: docs/results/paper-regime.md). At the two extreme
# conditions, seeds 1-3, each with its GSL Earth test.
# Fixed-E pair at E = 2.4e8 Pa (item 5), the shipped study's E: six times the E at which the
# lunar climbing slip stops moving with E (4e7 Pa), so that the Earth test, whose grains are
# six times softer against their load, is as stiff as that. The base of the scene checks at
# that E (mass-10-e2.4e8-*.yaml).
# Swept by scripts/regime_campaign.sh.
name: regime-mass-10-e2.4e8
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 10.0}
target: {gravity: moon}
conditions:
  cases:
    - {omega: 2 pi, theta_deg: 10}
    - {omega: pi, theta_deg: -10}
durations: {sink: 0.4, drive: {pi: 1.5, 2 pi: 3.0}}
fidelity: {preset: standard, youngs_modulus: 2.4e8}
seeds: [1, 2, 3]
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
  reduced_weight: {}   # the baselines the GSL is judged against (issue 35 item 4): M / 6 under
  equal_mass: {}       # Earth gravity at the lunar omega, and the lunar wheel itself under Earth gravity
