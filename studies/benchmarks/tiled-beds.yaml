# Tiled beds, the on arm (issue 37 item 3: beds at most 10 % of a study's solver CPU):
# every bed is made of copies of a 0.4 m block, periodic along x, poured and settled by
# the bed's own rule and settled again briefly between the end walls
# (fidelity.bed_block_length, gslrun/run/tiled_bed.py; cost in docs/results/speed-and-cost.md,
# "Tiled beds"). Its off arm, tiled-beds-off.yaml, pours every bed whole; the two are
# compared on their steady GSL means and their seed-to-seed spread:
#   gslrun sweep studies/benchmarks/tiled-beds-off.yaml -j 2 --output runs/tiled-beds-off
#   gslrun sweep studies/benchmarks/tiled-beds.yaml -j 2 --output runs/tiled-beds
#   python scripts/paired_runs.py runs/tiled-beds-off runs/tiled-beds
# The 10 kg wheel of studies/regime/mass-10-e2.4e8.yaml (its mass and source there), at the two
# conditions of that study, at standard's own E (1e7 Pa) to be cheap: the tiling is a
# question about the bed, asked where a bed costs least.
# 0.4 m divides both bed lengths: 0.8 m at pi (1.5 s) and 2.0 m at 2 pi (3 s, the cap of
# standard's max_bed_length); Earth tests' beds are as long (the GSL keeps the travel).
name: tiled-beds
material: ../materials/fjs1.yaml
wheel: {diameter: 0.150, width: 0.080, n_grousers: 24, grouser_height: 0.0085,
        grouser_thickness: 0.002, mass: 10.0}
target: {gravity: moon}
conditions:
  cases:
    - {omega: 2 pi, theta_deg: 10}
    - {omega: pi, theta_deg: -10}
durations: {sink: 0.4, drive: {pi: 1.5, 2 pi: 3.0}}  # the shipped study's drive (studies/omura2025.yaml)
fidelity: {preset: standard, bed_block_length: 0.4}  # m; assumed, the block this study tests
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
methods:
  gsl: {alpha: 6, beta: 1, gamma: 1}
