"""DVC's `report` stage: `python -m pipeline.dvc_report`.

The summary and metrics of the job in `outputs/`, its figures, Rerun recording and MLflow runs,
and its report, undated so that a second `dvc repro` leaves the files as they are.
"""

from __future__ import annotations

from pipeline.dvc_stages import OUTPUTS, UNROLLED_TRIALS, stage_config
from pipeline.errors import exit_on_input_error, exit_on_interrupt, interruptible
from pipeline.finish import report, tracking_worker
from pipeline.report import job_at, write_report
from pipeline.steps import layout
from pipeline.steps.summary import summarize
from pipeline.tracking.worker import Skipped


@exit_on_input_error
@exit_on_interrupt
@interruptible()
def main() -> None:
    """Summarise and report the job; SIGINT/SIGTERM stop it with one line, its runs KILLED."""
    config = stage_config()
    with tracking_worker(config) as worker:  # MLflow's import overlaps the figures
        summarize(config, OUTPUTS, UNROLLED_TRIALS)
        try:
            report(OUTPUTS, worker=worker)
        except Skipped as skip:  # a second `dvc repro` of a logged config: no new runs
            print(skip.line)
    write_report([job_at(OUTPUTS)], OUTPUTS / layout.REPORT, "dvc repro (params.yaml)",
                 stamped=False)


if __name__ == "__main__":
    main()
