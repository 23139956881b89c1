"""shadowvol: shadow volumes, silhouettes, shadowed renders and accessibility of STEP B-spline models.

The package holds the compiled module (shadowvol.shadowvol, built from python/shadowvol_module.cpp:
the `shadowvol` command's silhouettes, volume, render and access as functions, re-exported here so
that `import shadowvol; shadowvol.access(...)` works as it did) and shadowvol.batch, the batch over
a part library (`python3 -m shadowvol.batch`, docs/batch.md).
"""
from .shadowvol import *  # noqa: F401,F403 (the module's functions)
from .shadowvol import Error, __version__  # noqa: F401 (not picked up by the star import)
