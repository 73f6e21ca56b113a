# Issue 16 item 2: how much GSL error a cohesion that does not scale adds,
# against cohesion over ground pressure c / p (p = M g / (B D); the wheel's
# mass sets it). The paper's wheel with mass 3 kg (the paper gives none;
# studies/omura2025.yaml assumes 3 kg) in three paper conditions, with the
# soil's cohesion fixed (scales_with_gravity: false): the lunar soil has the
# c measured at 9.81 m/s2, as a real soil would.
# E ~ g (stiffness_scales_with_gravity): with it, and a cohesion that
# scales, the pair's DEM is self-similar term by term, so its GSL error is
# zero but for noise (measured: docs/study-omura2025.md, "The moonshot",
# -0.003 +- 0.011 at 2 pi +10 deg); at a fixed E the pair also differs in
# the grains' softness against their load, an error of the DEM that is not
# the law's. So what this study's GSL differences show is the fixed
# cohesion's part alone. The three masses share their beds.
#   .venv/bin/gslrun sweep studies/cohesion-pressure/mass-3kg-fixed.yaml -j 2 --output runs/cohesion-3kg
#   .venv/bin/gslrun compare studies/cohesion-pressure/mass-3kg-fixed.yaml --output runs/cohesion-3kg
name: mass-3kg-fixed
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 3.0}   # assumed, as in studies/omura2025.yaml
target: {gravity: moon}
conditions:
  cases:
    - {omega: pi, theta_deg: 0}
    - {omega: pi, theta_deg: 5}
    - {omega: 2 pi, theta_deg: 0}
durations: {sink: 0.4, drive: 1.5}
fidelity: {preset: standard, stiffness_scales_with_gravity: true}
seeds: [1, 2, 3]
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
cohesion:
  scales_with_gravity: false
