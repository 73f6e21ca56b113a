"""A study file and what it plans, checked against the scene; benchmark plans; a new study from an example.

A layer of gslrun (docs/reference/layout.md): its modules import only from
this layer and those below it (run, store, scene, model, law, io).
"""
