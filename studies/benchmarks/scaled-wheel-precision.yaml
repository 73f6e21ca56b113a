# Beyond the paper: predict the paper's lunar wheel from Earth tests of
# smaller wheels (gamma = D'/D = 0.5 and 0.75; gamma = 1 is the paper's test,
# the control). beta = gamma^2 (the default of scaled_wheels): the test wheel
# keeps the target's width, so as many grains lie across it, and is shorter
# and lighter (D' = gamma D, M' = gamma^2 M); grousers scale with D.
# Three of the paper's conditions (Omura & Ishigami, Table 3), seeds by precision:
# each condition gets seeds until the steady slip difference of EVERY test
# (gamma = 1, 0.75, 0.5) is known to 2 SE <= 0.02, or it has 12 (issue 16 item 1).
# The lunar targets and the gamma = 1 tests are the moonshot's runs
# (studies/benchmarks/moonshot.yaml): a sweep in runs/ adopts those finished there.
name: scaled-wheel-precision
material: ../materials/fjs1.yaml
wheel:            # the paper's wheel (Sec. 3.3); its mass is not given: assumed
  diameter: 0.150
  width: 0.080
  n_grousers: 24
  grouser_height: 0.0085
  grouser_thickness: 0.002
  mass: 3.0       # assumed, as in omura2025-light-wheel.yaml
target:
  gravity: moon
conditions:
  cases:
    - {omega: pi, theta_deg: 0}
    - {omega: pi, theta_deg: 10}
    - {omega: 2 pi, theta_deg: 0}
durations:        # as omura2025-light-wheel.yaml, in the target's time
  sink: 0.4
  drive: 1.5
fidelity: standard
seeds: {precision: 0.02, min: 3, max: 12}
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
  scaled_wheels:
    - {gamma: 0.75}
    - {gamma: 0.5}
