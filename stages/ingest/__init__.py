"""Stage `ingest`: read a recorded demonstration, estimate velocities, segment the swing-up.

A demonstration is a CSV with header `t,theta,x` (s, rad with 0 upright and -pi hanging, m)
sampled at 60 Hz, positions only, as the vision system records them (§2). Velocities and the
hand acceleration are estimated with smoothing splines (penalty from the `smoothing` config);
the swing-up ends where the demonstration enters the capture region (§5).
"""
