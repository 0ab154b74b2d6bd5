# MLflow store and Rerun recordings. `uri: null` is a SQLite store at outputs/mlflow.db under
# the project root (artifacts in outputs/mlartifacts); give a server URI to log elsewhere.
enabled: true
uri: null
experiment: swingup
rerun: true
skip_finished: true  # skip a job whose config and code (digest tags) already FINISHED in the experiment
