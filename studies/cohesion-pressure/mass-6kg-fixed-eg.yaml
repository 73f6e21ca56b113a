# Issue 16 item 2: how much GSL error a cohesion that does not scale adds,
# against cohesion over ground pressure c / p (p = M g / (B D); the wheel's
# mass sets it). The paper's wheel with mass 6 kg (the paper gives none;
# studies/omura2025-light-wheel.yaml assumes 3 kg) in three paper conditions, with the
# soil's cohesion fixed (scales_with_gravity: false): the lunar soil has the
# c measured at 9.81 m/s2, as a real soil would.
# E ~ g (stiffness_scales_with_gravity): with it, and a cohesion that
# scales, the pair's DEM is self-similar term by term, so its GSL error is
# zero but for noise (measured: docs/results/grain-stiffness.md,
# -0.003 +- 0.011 at 2 pi +10 deg); at a fixed E the pair also differs in
# the grains' softness against their load, an error of the DEM that is not
# the law's. This arm removes that error, but its lunar soil is an
# approximation of its own: grains 6x softer than the Earth soil's, held by
# the Earth soil's bonds (k_c unchanged), so the bonds squeeze their
# contacts harder. Measured 2026-12-22: the lunar wheel sank 3.2-4.8 mm
# deeper than predicted, where at fixed E (the 3 kg wheel of
# studies/omura2025-fixed-cohesion.yaml, whose lunar k_c is 3.3x the
# Earth's instead) it sat about 8 mm higher; which
# of the two lunar soils has the calibrated c under lunar gravity is not
# measured (docs/results/physical-cohesion.md, "Why the measured lunar k_c").
# The three masses share their beds.
#   .venv/bin/gslrun sweep studies/cohesion-pressure/mass-6kg-fixed-eg.yaml -j 2 --output runs/cohesion-6kg-eg
#   .venv/bin/gslrun compare studies/cohesion-pressure/mass-6kg-fixed-eg.yaml --output runs/cohesion-6kg-eg
name: mass-6kg-fixed-eg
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
fidelity: {preset: standard, stiffness_scales_with_gravity: true}
seeds: [1, 2, 3]
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
cohesion:
  scales_with_gravity: false
