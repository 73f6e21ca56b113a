# Tiled beds, the off arm (issue 37 item 3): tiled-beds.yaml with every bed poured whole,
# as every shipped study pours them (no bed_block_length). Same wheel, conditions, drive,
# preset and seeds; the two arms are compared on their steady GSL means and their
# seed-to-seed spread (docs/results/speed-and-cost.md, "Tiled beds").
#   gslrun sweep studies/benchmarks/tiled-beds-off.yaml -j 2
# The 10 kg wheel of studies/regime/mass-10-e2.4e8.yaml (its mass and source there), at
# standard's own E (1e7 Pa) to be cheap.
name: tiled-beds-off
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 10.0}
target: {gravity: moon}
conditions:
  cases:
    - {omega: 2 pi, theta_deg: 10}
    - {omega: pi, theta_deg: -10}
durations: {sink: 0.4, drive: {pi: 1.5, 2 pi: 3.0}}  # the shipped study's drive (studies/omura2025.yaml)
fidelity: standard
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
