"""DVC's `report` stage: `python -m pipeline.dvc_report`.

The summary and metrics of the job in `outputs/`, its figures, Rerun recording and MLflow runs,
and its report, undated so that a second `dvc repro` leaves the files as they are.
"""

from __future__ import annotations

from pipeline.dvc_stages import OUTPUTS, UNROLLED_TRIALS, stage_config
from pipeline.errors import exit_on_input_error, exit_on_interrupt, interruptible
from pipeline.job import report
from pipeline.report import job_at, write_report
from pipeline.steps.summary import summarize


@exit_on_input_error
@exit_on_interrupt
@interruptible()
def main() -> None:
    """Summarise and report the job; SIGINT/SIGTERM stop it with one line, its runs KILLED."""
    config = stage_config()
    summarize(config, OUTPUTS, UNROLLED_TRIALS)
    report(config, OUTPUTS, UNROLLED_TRIALS)
    write_report([job_at(OUTPUTS)], OUTPUTS / "report", "dvc repro (params.yaml)",
                 stamped=False)


if __name__ == "__main__":
    main()
