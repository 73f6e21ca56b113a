# The paper's study (Omura & Ishigami, Table 3) with the assumed 3 kg wheel: a
# light wheel that rides on the grain tops (slip -0.15..+0.03), not the paper's
# regime of a wheel that sinks and slips (studies/omura2025.yaml is the paper's
# study at the inferred 10 kg wheel). Kept because the light-wheel results
# (docs/results/gsl-accuracy.md, the moonshot) were made with it: its run keys
# are those the paper study had at 3 kg. 10 lunar conditions, each predicted by an
# Earth-gravity test with alpha = 6, beta = gamma = 1.
name: omura2025-light-wheel
material: materials/fjs1.yaml
wheel:            # the paper's wheel (Sec. 3.3); its mass is not given: assumed
  diameter: 0.150
  width: 0.080
  n_grousers: 24
  grouser_height: 0.0085
  grouser_thickness: 0.002
  mass: 3.0       # assumed: not in the paper's text; the one lead (10 kg, a press report on
                  # Kobayashi et al.'s 2007 flights) may be the whole rig (docs/reference/material-file.md)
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
fidelity: standard
seeds: [1, 2, 3]   # independent packings and wheel drops; means over seeds carry their spread
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
