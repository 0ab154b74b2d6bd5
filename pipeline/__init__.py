"""swingup pipeline: shared vocabulary, configuration, trial loop, I/O, tracking and entry points.

Importing this package is cheap: heavy dependencies (MLflow, Rerun, Hydra, MuJoCo) are imported
lazily by the modules that need them, because every DVC stage is its own process.
"""
