"""uprush: weakly compressible SPH of solitary-wave run-up (after Shadloo et al.)."""

__version__ = "0.5.33"
