# Issue 14: grain-size convergence (docs/results/grain-size.md). The standard scene
# with only the grain diameter changed to 7 mm (E = 1e7 Pa, dt = 0.2 t_R,
# bed 2.5 B x 0.5 D, far field parked beyond 0.5 D). The shipped FJS-1 with
# its `grains:` entry for this grain (k_c 2.2e5 J/m3: c 2.21 kPa, phi 40.3
# deg, bulk 1640 kg/m3 on 4 packings, as the 10 mm soil's 2.21 kPa, 38.3 deg,
# 1645 kg/m3; docs/results/soil-calibration.md, "Contact values per grain"). One paper
# condition (lunar, flat, omega = pi) and its GSL Earth test, 4 independent beds.
name: grain-7mm
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 3.0}   # mass assumed, as in studies/omura2025-light-wheel.yaml
target: {gravity: moon}
conditions:
  cases:
    - {omega: pi, theta_deg: 0}
durations: {sink: 0.4, drive: 1.5}
fidelity: {preset: standard, particle_radius: 0.0035}
seeds: 4
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
