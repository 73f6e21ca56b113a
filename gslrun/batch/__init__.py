"""Many cases: the one run loop, beds got or settled, sweeps, seeds, estimates, the Slurm executor.

A layer of gslrun (docs/reference/layout.md): its modules import only from
this layer and those below it (plan, run, store, scene, model, law, io).
"""
