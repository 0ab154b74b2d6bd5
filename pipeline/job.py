"""The work function of one job: a validated config and a job directory in, results out.

Kept apart from the thin `@hydra.main` entry point (`pipeline.run`) so tests and tools call it
directly. Outputs are built in a staging folder and moved into place only when complete, so a
failed or interrupted job (SIGINT, SIGTERM) leaves nothing half-written. With tracking on, a
worker process (`pipeline.tracking.worker`) imports MLflow and Rerun and checks the store while
the trials run; a server is first checked for an answer here, before any trial, so an
unreachable one stops the job in seconds. A job whose config already has a FINISHED MLflow
parent run from the same code is skipped (`tracking.skip_finished`;
`pipeline.project.code_digest`) as soon as the worker knows it. MLflow runs are written only
after the trials, so a job interrupted mid-trial leaves no run at all; one interrupted while
logging leaves its runs KILLED.
"""

from __future__ import annotations

from pathlib import Path

from pipeline import atomic
from pipeline.config import Config
from pipeline.errors import interruptible
from pipeline.finish import report, tracking_worker
from pipeline.tracking.worker import Skipped


def run_job(config: Config, job_dir: Path, overlap_tracking: bool = True) -> dict | None:
    """Run the whole learning experiment of one config into `job_dir`; return the summary.

    Returns None, after printing one line, when the config already finished. With
    `overlap_tracking` MLflow is imported and the store opened by a worker process while the
    trials run (one job in its own process), else in this process (a sweep's job).
    """
    job_dir = Path(job_dir)
    with interruptible():
        try:
            with tracking_worker(config, overlap_tracking) as worker:
                poll = worker.poll if worker else None
                if poll:
                    poll()  # a verdict known already (in this process) skips before any step
                # Imported once the worker runs, so MLflow's import overlaps the steps' (1.2 s).
                from pipeline.steps.loop import run_trials

                # Hydra's own files (.hydra/, run.log) are in job_dir: merge, do not replace.
                with atomic.replaced_folder(job_dir, whole=False) as staging:
                    summary = run_trials(config, staging, poll)
                    report(staging, job_dir, worker)
        except Skipped as skip:
            print(skip.line)
            return None
    return summary
