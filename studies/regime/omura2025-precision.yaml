# Issue 35 item 4: the paper's study (studies/omura2025.yaml, the same wheel, soil,
# conditions, drives and fidelity, so its runs of seeds 1-3 have the same keys) with
# seeds added per condition until the steady GSL slip difference is known to +-0.02
# (95 % t half-width), at most 12 seeds. Swept by scripts/regime_campaign.sh; its
# baselines (reduced weight, equal mass) at the two hard conditions are in
# mass-10-e2.4e8.yaml.
name: omura2025-precision
material: ../materials/fjs1.yaml
wheel:            # the paper's wheel (Sec. 3.3); its mass is not given: inferred
  diameter: 0.150
  width: 0.080
  n_grousers: 24
  grouser_height: 0.0085
  grouser_thickness: 0.002
  mass: 10.0      # inferred, not measured: the paper's text gives none. The one lead is a press
                  # article on Kobayashi et al.'s 2007 parabolic-flight rig, whose 150 mm wheel the
                  # paper reuses: "a wheel 15 cm in diameter, weighing 10 kg", taken as the wheel's
                  # load. Why 10 kg and not heavier: docs/results/paper-regime.md#the-studys-wheel
target:
  gravity: moon   # 9.81 / 6 m/s2, as in the paper
conditions:
  grid:
    omega: [pi, 2 pi]            # rad/s
    theta_deg: [-10, -5, 0, 5, 10]
durations:        # in the target's time; every test time follows the scaling law
  sink: 0.4       # s at most: the wheel sinks under its weight, not turning, until settled
  drive: {pi: 1.5, 2 pi: 3.0}   # s of driving: what each omega needs to be steady over its seeds
                                # (docs/results/steady-state.md, "The verdicts over seeds, by drive")
fidelity:
  preset: standard      # 10 mm grains, the far field parked
  youngs_modulus: 2.4e8 # Pa, the same under both gravities; a DEM choice (assumed), not FJS-1's: at
                        # standard's 1e7 Pa this wheel's climbing slip is 0.12 low and the GSL pair's
                        # error is the grains' softness; 2.4e8 is the softest E whose Earth test is as
                        # stiff against its load as the lunar run at 4e7 Pa, where the slip stops moving
                        # with E (docs/results/paper-regime.md#stiffness-at-the-studys-wheel)
seeds: {precision: 0.02, max: 12, min: 3}   # rounds of seeds per condition (docs/how-to/run-a-study.md)
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
