"""`python -m pipeline.bench`: the speed of planning, simulation and whole jobs, side by side.

The yardsticks are what a user would otherwise reach for, measured in the same process on the
same problem: CasADi with IPOPT (multiple shooting, exact AD Hessians) for the plan, and bare
`mujoco.mj_step` for the simulation. Timings are medians over repeats after a warm-up, a
method and its yardstick alternately (so both see the same load). Writes
`outputs/bench.json` (or `--output`) and prints a table. CasADi is a benchmark-only extra:
`pip install -e '.[bench]'`.

    python -m pipeline.bench            # the full benchmark (minutes)
    python -m pipeline.bench --readme   # the same, its table written into README.md
    python -m pipeline.bench --quick    # fewer repeats, smaller growth runs, no sweep or DVC

The plan problems are real ones: trial 1 (imitation) runs through the pipeline's own steps,
and the bench times the planning of trial 2 on the model fitted to it. IPOPT solves the
identical problem: the same Eq. 1 model, Eq. 6 residuals (state, transition, effort and
workspace terms), horizon, knot parameterisation of the hand acceleration, bounds and seed.

A module per measure: `planning` (plans against IPOPT, the horizon's growth), `lwr`,
`simulation`, `jobs` (whole jobs and a sweep), `dvc`, `imports`; `timing` the medians, `table`
the Markdown table, `cli` the command.
"""
