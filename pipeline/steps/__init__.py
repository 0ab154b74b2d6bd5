"""The stages as steps on a job directory: read inputs, call the stage, write outputs.

One module per step (`demonstrate`, `ingest`, `fit`, `plan`, `execute`, `evaluate`), imported
by the in-process loop (`loop`) and, one at a time, by DVC's stage of that step; `sequence`
declares the steps once, in their order, with what each reads and writes; `layout` spells the
job directory's paths, `skip` a trial that does not run, `summary` summary.json.
"""
