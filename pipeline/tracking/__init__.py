"""Experiment tracking of a finished job: MLflow runs and Rerun recordings.

`store` finds or creates the MLflow store and earlier finished runs, `params` turns a config
and trial summaries into MLflow params and metrics, `runs` logs a job's parent and nested runs,
`recording` writes its Rerun recordings (with `video_view`, a video demonstration's), `worker`
runs the logging of a single job in a second process. Import from those modules.
"""
