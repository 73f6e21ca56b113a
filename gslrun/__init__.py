"""gslrun: granular-scaling-law studies of rover wheels, driving LIGGGHTS."""

__version__ = "0.1.0"
