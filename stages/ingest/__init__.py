"""Stage `ingest`: read a recorded demonstration, estimate velocities, segment the swing-up.

A demonstration is a CSV with header `t,theta,x` (s, rad with 0 upright and -pi hanging, m)
sampled at 60 Hz, positions only, as the vision system records them (§2). Velocities and the
hand acceleration are estimated with smoothing splines (penalty from the `smoothing` config);
the swing-up ends where the demonstration enters the capture region (§5).
"""

import lazy_loader

# The names of __init__.pyi, each module imported when a name of it is first used: a stage
# process loads its own stage's libraries only.
__getattr__, __dir__, __all__ = lazy_loader.attach_stub(__name__, __file__)
