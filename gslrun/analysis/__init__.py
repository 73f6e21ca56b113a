"""From finished runs only, through the verified read: compare, predict, reports, plots, the benchmark.

A layer of gslrun (docs/reference/layout.md): its modules import only from
this layer and those below it (calibration, batch, plan, run, store, scene, model, law, io).
"""
