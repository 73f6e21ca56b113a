# Issue 16 item 2: how much GSL error a cohesion that does not scale adds,
# against cohesion over ground pressure. The paper's wheel with mass 6 kg
# (the 3 kg of studies/omura2025-light-wheel.yaml is assumed too; the mass sets the
# ground pressure M g / (B D), so c / p) in three paper conditions, cohesion
# similar (scales_with_gravity: true). The similar and the fixed study of one
# mass share their Earth tests (the soil at 9.81 m/s2 is one soil).
name: mass-6kg-similar
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 6}
target: {gravity: moon}
conditions:
  cases:
    - {omega: pi, theta_deg: 0}
    - {omega: pi, theta_deg: 5}
    - {omega: 2 pi, theta_deg: 0}
durations: {sink: 0.4, drive: 1.5}
fidelity: standard
seeds: [1, 2, 3]
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
cohesion:
  scales_with_gravity: true
