"""Reading and writing without physics: numbers and units, YAML, CSV, atomic files, STL, tables, the shipped files.

A layer of gslrun (docs/reference/layout.md): its modules import only from
this layer and those below it (only gslrun.errors).
"""
