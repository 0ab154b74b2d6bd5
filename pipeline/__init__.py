"""swingup's orchestration: config, stage settings, the step sequence, files, tracking, CLIs.

It imports the stages (`stages/`); nothing there imports it. MLflow, Rerun, matplotlib and
Hydra's composition are imported only by the modules and functions that use them, because
every DVC stage is its own process.
"""
