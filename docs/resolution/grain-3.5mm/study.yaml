name: grain-3.5mm
material: /work/pin/studies/materials/fjs1.yaml
wheel:
  diameter: 0.15
  width: 0.08
  n_grousers: 24
  grouser_height: 0.0085
  grouser_thickness: 0.002
  mass: 3.0
target:
  gravity: moon
conditions:
  cases:
  - omega: pi
    theta_deg: 0
durations:
  sink: 0.4
  drive: 1.5
fidelity:
  preset: standard
  particle_radius: 0.00175
seeds:
- 1
methods:
  gsl:
    alpha: 6
    beta: 1
    gamma: 1
