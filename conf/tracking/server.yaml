# Log to a running MLflow tracking server (docs/tracking.md), e.g.
# `tracking=server tracking.uri=http://127.0.0.1:5000`. The job checks the server's /health
# before any trial runs and stops with one line (exit status 2) if it does not answer.
enabled: true
uri: http://127.0.0.1:5000  # `mlflow server --host 127.0.0.1` listens here by default
experiment: swingup
rerun: true
skip_finished: true  # skip a job whose config and code (digest tags) already FINISHED in the experiment
