"""Parameter sweeps of thermoflex scenes on Dask (docs/sweeps.md).

A sweep description (TOML) names a base scene, the scene keys to vary and how to combine
them, and the outputs to keep; :func:`load` reads it, :func:`run_sweep` runs its cases on a
Dask cluster (a LocalCluster on this machine by default) with ``thermoflex simulate`` as the
worker's program, and writes one result per case as it finishes, a table of all cases and
plots. The command line is ``thermoflex-sweep``.
"""

from .description import Sweep, SweepError, load
from .execute import run_sweep

__all__ = ["Sweep", "SweepError", "load", "run_sweep"]
