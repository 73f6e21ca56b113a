"""Pure physics and statistics: the granular scaling law, metrics of a series, steady state, convergence.

A layer of gslrun (docs/reference/layout.md): its modules import only from
this layer and those below it (io).
"""
