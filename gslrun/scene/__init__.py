"""Physics turned into deck numbers: the templates rendered, the MPI grid, how fine a preset is.

A layer of gslrun (docs/reference/layout.md): its modules import only from
this layer and those below it (model, law, io).
"""
