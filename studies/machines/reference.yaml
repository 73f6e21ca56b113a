# Solver figures measured on the machine gslrun was developed on: what
# `gslrun sweep --dry-run` estimates from until a study has finished runs of
# its own (then it uses their throughput: gslrun/batch/estimate.py).
# Measured 2026-12-15 03:11-03:27 UTC with scripts/mpi_scaling.py (`make
# scaling`) on this project's 2-core machine, nearly quiet by then (load
# average 1.6-2.8, mostly these runs): the paper grain on a 0.9 x 0.2 x
# 0.03 m bed segment, 115,643 grains, the wheel deck for 966 steps, twice at
# each rank count (docs/results/speed-and-cost.md, "Throughput and MPI scaling on this machine").
# Throughput: 2.34 and 2.24 M particle-steps per CPU second on 1 rank.
# Efficiency: 49.0 and 51.1 s wall on 1 rank, 25.4 and 25.5 s on 2 ranks,
# a speedup of 1.97. Memory: peak resident memory of a rank, 192.8 MB with
# 115,643 grains (1 rank) and 117.0 MB with 57,822 (2 ranks).
psteps_per_cpu_s: 2.29e6      # particle-steps per CPU second, 1 rank (mean of the two)
efficiency_2: 0.98            # CPU per particle-step at 1 rank over the same at 2 ranks
memory_base_mb: 41.0          # resident memory of one rank with no grains [MB]
memory_kb_per_grain: 1.34     # and per grain it owns [kB]
date: "2026-12-15"
command: "nice -n 19 .venv/bin/python scripts/mpi_scaling.py"
scene: "the paper grain on a 0.9 x 0.2 x 0.03 m bed, 115,643 grains"
machine: "a 2-core Intel Xeon, nearly quiet"
