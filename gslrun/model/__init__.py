"""The frozen inputs of a run: the soil, the fidelity presets, the wheel, one run's own numbers.

A layer of gslrun (docs/reference/layout.md): its modules import only from
this layer and those below it (law, io).
"""
