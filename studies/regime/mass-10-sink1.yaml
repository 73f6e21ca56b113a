# Issue 35: the 10 kg wheel, the study's candidate (its mass is the one lead: a press
# article on Kobayashi et al.'s 2007 parabolic-flight rig, whose 150 mm wheel the paper
# reuses, reports "a wheel 15 cm in diameter, weighing 10 kg"; taken as the wheel's load,
# an inference, not a measurement: docs/results/paper-regime.md). At the two extreme
# conditions, seeds 1-3, each with its GSL Earth test.
# Sink-in check (item 3): a 1.0 s sink-in cap against the shipped 0.4 s, at which no run of mass-10 met the settle criterion (the Earth test still bounces).
# Swept by scripts/regime_campaign.sh.
name: regime-mass-10-sink1
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 10.0}
target: {gravity: moon}
conditions:
  cases:
    - {omega: 2 pi, theta_deg: 10}
    - {omega: pi, theta_deg: -10}
durations: {sink: 1.0, drive: {pi: 1.5, 2 pi: 3.0}}
fidelity: standard
seeds: [1, 2, 3]
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
