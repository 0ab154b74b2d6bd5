# No MLflow, no Rerun: summary.json, figures and trial files are still written.
enabled: false
uri: null
experiment: swingup
rerun: false
skip_finished: true  # unused: nothing is tracked
