"""Keyed case folders: every key, the case store, its lock, checksums and provenance records.

A layer of gslrun (docs/reference/layout.md): its modules import only from
this layer and those below it (scene, model, law, io).
"""
