# The quick benchmark (`gslrun bench --quick`): tiny scenes and short runs,
# the whole pipeline in about a minute. Read by gslrun/plan/benchplan.py.
base: tiny
reference:                # the tiny scene at a smaller time step
  preset: tiny
  name: tiny-fine
  rayleigh_fraction: 0.1
conditions:
  - {name: quick, gravity: moon, omega: pi, theta_deg: 0}
durations: {sink: 0.2, drive: 0.4}
knobs:
  rayleigh_fraction: [0.35]
presets: [tiny]
stability:
  durations: {sink: 0.1, drive: 0.2}
  dt_fractions: [0.25, 3.0]   # 3 t_R must blow up, and be caught
  stiffnesses: []
spread:
  replicas: 2
  seeds: [1, 2]
  scenes:
    - {name: tiny}
frozen:
  windows: [0.3]
