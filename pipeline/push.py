"""`python -m pipeline.push [OVERRIDE ...]`: does the balance hold a push? Beside another one.

Runs the job of conf/config.yaml with the overrides (tracking off) for each of `--seeds`, in a
temporary folder, and executes its successful trial again on the MuJoCo robot with one push on
theta_dot `--at` s after the take-over, for each of `--kicks` (the sensitivity benchmark's
disturbance, `robot.disturbance`): with the job's own balance policy and with each `--compare`
option's (e.g. `balance=paper`), fitted to the same balancing data and servo and run on the same
plan and vision noise. Writes `push.json` (every run's outcome and the hand's peak excursion
after the push), `push.md` (the table) and `push.png` (hand, angle and commands around the push
of `--plot-kick` on the first seed) into `--out`, built in a staging folder and moved into place
whole. A bad value stops with one line, exit status 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import tempfile
from datetime import UTC, datetime
from pathlib import Path

import numpy as np

from pipeline import atomic, io
from pipeline.config import Config, compose
from pipeline.errors import exit_on_input_error
from pipeline.machine import describe, machine
from pipeline.project import project_commit
from pipeline.report import table
from pipeline.seeds import TRIAL_SEED, rng_for
from pipeline.settings.execute import execution as execution_settings
from pipeline.settings.robot import robot as robot_settings
from pipeline.steps import layout
from pipeline.steps.fit import balance_policy
from pipeline.steps.loop import run_trials
from stages.errors import InputError
from stages.evaluate.evaluation import balanced_at_end
from stages.execute.trial import execute
from stages.robot import DisturbanceSettings
from stages.vocabulary import FRAME_DT, TrialRecord

OWN = "default"  # the job's own balance, in tables and legends


def pushed_runs(config: Config, compare: dict[str, Config], kicks: list[float], at_s: float
                ) -> tuple[list[dict], dict[str, dict[float, TrialRecord]]]:
    """One seed: each balance's run per kick (outcome, peak |x| after the push), and the
    records; `compare` holds the configs whose balance runs beside the job's own."""
    with tempfile.TemporaryDirectory(prefix="swingup-push-") as folder:
        job = Path(folder)
        k = run_trials(config, job)["trials_to_success"]
        if k is None:
            raise InputError(f"config seed={config.seed}: the job did not succeed within "
                             f"trials.max={config.trials.max}, expected a success to push")
        model = job / layout.model(k)
        own = io.load_balance(model)
        policies = {OWN: own} | {option: balance_policy(other, job, own.servo)
                                 for option, other in compare.items()}
        robot = robot_settings(config, io.load_estimator_length(model),
                               io.load_estimator_losses(model))
        accel = io.load_plan(job / layout.plan(k)).accel
        rows, records = [], {}
        for name, policy in policies.items():
            for kick in kicks:
                pushed = dataclasses.replace(robot, disturbance=DisturbanceSettings([at_s], [kick]))
                record = execute(pushed, accel, policy, execution_settings(config),
                                 rng_for(config, TRIAL_SEED, k))
                after = record.switch_frame + round(at_s / FRAME_DT)
                rows.append({"seed": config.seed, "balance": name, "kick_rad_s": kick,
                             "balanced_at_end": balanced_at_end(record, config.success.angle_rad),
                             "at_limit": bool(record.at_limit[after:].any()),
                             "peak_hand_m": float(np.abs(record.true_states[after:, 2]).max())})
                records.setdefault(name, {})[kick] = record
    return rows, records


def figure(records: dict[str, TrialRecord], at_s: float, workspace: float, title: str,
           path: Path) -> None:
    """Hand position, pendulum angle and commands from 0.5 s before the push to the end."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.0, 6.5), layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(3, 1, sharex=True)
    for name, record in records.items():
        t = record.t - record.t[record.switch_frame] - at_s
        shown = t >= -0.5
        axes[0].plot(t[shown], record.true_states[shown, 2], label=name)
        axes[1].plot(t[shown], record.true_states[shown, 0], label=name)
        axes[2].plot(t[:-1][shown[:-1]], record.commanded[shown[:-1]], linewidth=0.8)
    for limit in (-workspace, workspace):
        axes[0].axhline(limit, color="0.3", linestyle="--", linewidth=0.8)
    for ax, label in zip(axes, ("hand x (m)", "θ (rad)", "command (m/s²)"), strict=True):
        ax.axvline(0.0, color="0.6", linewidth=0.8)
        ax.set_ylabel(label)
    axes[1].set_ylim(-1.0, 1.0)
    axes[0].set_title(title, fontsize=9)
    axes[0].legend(fontsize=8, loc="lower left")
    axes[2].set_xlabel("time after the push (s)")
    atomic.atomic_write(path, lambda handle: fig.savefig(handle, format="png", dpi=100))


def markdown(results: dict) -> str:
    """push.md: what was run, and per seed, balance and kick the outcome and the peak."""
    def cell(row: dict) -> str:
        """Held within the workspace, held after touching the limit, or lost; the peak."""
        state = ("held" if not row["at_limit"] else "held, touched the limit") if (
            row["balanced_at_end"]) else "lost"
        return f"{state}, {row['peak_hand_m']:.2f} m"

    kicks = results["kicks_rad_s"]
    groups: dict[tuple[int, str], dict[float, dict]] = {}
    for row in results["runs"]:
        groups.setdefault((row["seed"], row["balance"]), {})[row["kick_rad_s"]] = row
    rows = [[str(seed), name, *(cell(by_kick[k]) for k in kicks)]
            for (seed, name), by_kick in groups.items()]
    return "\n\n".join([
        "# A push while balancing",
        f"`python -m pipeline.push {' '.join(results['argv'])}`: each seed's successful trial "
        f"run again with a push on θ̇ {results['at_s']:g} s after the take-over; the hand's "
        f"peak |x| after the push (workspace ±{results['workspace_m']:g} m).",
        f"Run {results['date']} at commit {results['commit'] or 'unknown'} on "
        f"{describe(results['machine'])}.",
        table(["seed", "balance", *(f"{k:g} rad/s" for k in kicks)], rows),
        "![Hand, angle and commands around the push](push.png)",
    ]) + "\n"


@exit_on_input_error
def main(argv: list[str] | None = None) -> None:
    """Push each seed's successful trial, write push.json, push.md and push.png."""
    parser = argparse.ArgumentParser(prog="python -m pipeline.push",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("overrides", nargs="*", help="Hydra overrides of conf/config.yaml")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0])
    parser.add_argument("--kicks", type=float, nargs="+", default=[1.0, 1.5, 2.0])
    parser.add_argument("--at", type=float, default=2.0, help="s after the take-over")
    parser.add_argument("--compare", nargs="*", default=["balance=paper"])
    parser.add_argument("--plot-kick", type=float, default=1.5)
    parser.add_argument("--out", type=Path, default=Path("outputs/push"))
    args = parser.parse_args(argv)
    if args.plot_kick not in args.kicks:
        raise InputError(f"--plot-kick {args.plot_kick:g}: expected one of --kicks "
                         f"({' '.join(f'{k:g}' for k in args.kicks)})")
    # Every config composed (and so checked) before any job runs.
    jobs = {seed: (compose(["tracking=off", *args.overrides, f"seed={seed}"]),
                   {option: compose(["tracking=off", *args.overrides, f"seed={seed}", option])
                    for option in args.compare})
            for seed in args.seeds}
    runs, plotted = [], None
    for config, compare in jobs.values():
        rows, records = pushed_runs(config, compare, args.kicks, args.at)
        runs += rows
        plotted = plotted or (config, {name: r[args.plot_kick] for name, r in records.items()})
    config, records = plotted
    results = {"date": datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"),
               "commit": project_commit(), "machine": machine(),
               "argv": sys.argv[1:] if argv is None else argv, "kicks_rad_s": args.kicks,
               "at_s": args.at, "workspace_m": config.robot.hand.workspace_m, "runs": runs}
    with atomic.replaced_folder(args.out) as staging:
        io.write_json(staging / "push.json", results)
        figure(records, args.at, config.robot.hand.workspace_m,
               f"seed {config.seed}: a push of {args.plot_kick:g} rad/s on θ̇", staging / "push.png")
        atomic.write_text(staging / "push.md", markdown(results))
    print(markdown(results).split("\n\n")[3])
    print(f"-> {args.out / 'push.md'}")


if __name__ == "__main__":
    main()
