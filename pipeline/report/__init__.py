"""The report of finished jobs: our numbers beside the paper's (Atkeson & Schaal 1997).

`jobs` reads finished jobs (job folders or an MLflow experiment), `configurations` groups them,
`claims` measures the paper's results on them, `tables` and `figures` show our runs, `document`
writes report.md, `markdown` holds the table and number formatting; `python -m pipeline.report`
is `__main__`. This module only re-exports them.
"""

from pipeline.report.claims import CLAIMS, Claim, claims_table
from pipeline.report.configurations import CHOICES, Configuration, group, matching, pooled
from pipeline.report.document import write_report
from pipeline.report.figures import FIGURES, success_figure
from pipeline.report.jobs import Job, job_at, jobs_from_folder, jobs_from_mlflow, load_jobs
from pipeline.report.markdown import table
from pipeline.report.tables import choice_tables, success_table, table_1, variants_text

__all__ = ["CHOICES", "CLAIMS", "FIGURES", "Claim", "Configuration", "Job", "choice_tables",
           "claims_table", "group", "job_at", "jobs_from_folder", "jobs_from_mlflow",
           "load_jobs", "matching", "pooled", "success_figure", "success_table", "table",
           "table_1", "variants_text", "write_report"]
