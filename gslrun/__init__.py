"""gslrun: granular-scaling-law studies of rover wheels, driving LIGGGHTS."""

# The one place the version is written: pyproject.toml reads it from here
# ([tool.setuptools.dynamic]), so the wheel's metadata, `gslrun --version` and
# every provenance record (gslrun/store/provenance.py) carry the same string.
__version__ = "0.1.0"
