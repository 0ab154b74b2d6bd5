"""`python -m pipeline.report SOURCE --out DIR`: our numbers beside the paper's, in Markdown.

SOURCE is a folder of job directories (searched recursively for `summary.json`) or the name of
an MLflow experiment (its parent runs' `summary.json` and learning figure artifacts); the
report is `DIR/report.md` with PNG images (see `pipeline.report.document`).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from pipeline.errors import exit_on_input_error
from pipeline.report.document import write_report
from pipeline.report.jobs import load_jobs


@exit_on_input_error
def main(argv: list[str] | None = None) -> None:
    """Build the report of SOURCE into --out and print where it is."""
    parser = argparse.ArgumentParser(
        prog="python -m pipeline.report",
        description="Markdown report of finished jobs beside the paper's numbers.")
    parser.add_argument("source", help="a folder of job directories, or an MLflow experiment")
    parser.add_argument("--out", required=True, type=Path, help="the report's folder")
    parser.add_argument("--tracking-uri", default=None,
                        help="MLflow tracking URI (default: the project's SQLite store)")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as downloads:
        jobs = load_jobs(args.source, args.tracking_uri, Path(downloads))
        path = write_report(jobs, args.out, args.source)
    print(f"report of {len(jobs)} jobs -> {path}")


if __name__ == "__main__":
    main()
