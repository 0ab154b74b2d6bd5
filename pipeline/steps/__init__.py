"""The stages as steps on a job directory: read inputs, call the stage, write outputs.

One module per step, so a DVC stage imports (and depends on) its own step's code only;
`sequence` defines the order of the steps once, for the in-process trial loop and dvc.yaml.
Layout of a job directory:

    demo/demonstration.csv, demo/balancing.csv   the recorded demonstrations (synthetic ones)
    ingest/demonstration.npz, ingest/balancing.npz
    trials/0/learner.json, trials/0/database.npz  the state before trial 1
    trials/K/model.json, plan.npz, record.npz, evaluation.json, learner.json, database.npz
"""
