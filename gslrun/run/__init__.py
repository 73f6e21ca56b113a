"""One case: launch the solver, settle a bed, run a wheel (write inputs, execute, read results).

A layer of gslrun (docs/reference/layout.md): its modules import only from
this layer and those below it (store, scene, model, law, io).
"""
