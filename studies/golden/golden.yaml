# The result regression guard (docs/explanation/golden.md): a few minutes of
# real runs whose steady figures are stored with the code
# (studies/golden/record.json). `make golden` reruns it and compares; the
# solver tests do too. Two conditions, two seeds, lunar targets and their
# GSL Earth tests, at the tiny preset (a scene for checking, not physics).
name: golden
material: ../materials/fjs1.yaml
wheel: {mass: 3.0}
target: {gravity: moon}
conditions:
  cases:
    - {omega: pi, theta_deg: 0}
    - {omega: pi, theta_deg: 10}
durations: {sink: 0.2, drive: 0.5}
fidelity: tiny
seeds: [1, 2]
methods:
  gsl: {}
