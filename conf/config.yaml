# The composed experiment. `params.yaml` at the top level is this file composed (a test keeps
# them equal), so `dvc exp run -S model=...` works through DVC's Hydra composition.
defaults:
  - robot: default
  - demo: one_pump
  - demo/video: default
  - model: parametric
  - planner: default
  - adjust: delta_theta
  - adjust/stall: default
  - balance: default
  - tracking: sqlite
  - _self_

seed: 0  # vision noise of the demonstration and of every trial derive from it

adjust:
  # How a running task-level search moves, whichever parameter it searches: secant (beyond the
  # paper) sizes each move by the realised miss of the arrival energy at the plan's end (a
  # secant through the last two trials, regula falsi once a value above and one below bracket
  # the aim), between the strategy's min_step and initial; bisection is §6.3's (the paper's
  # Table 1): +-initial, steps of `step` until the outcome flips, then halving.
  update: secant
  # An arrival-energy miss (e: 0 hanging, 1 upright at rest) below this is no measure of how
  # far to move: the secant then moves by min_step the way the trial's verdict says.
  tolerance: 0.01

trials:
  max: 8  # trials of fit -> plan -> execute -> evaluate before giving up

capture:
  # §5: the balance controller takes over within 0.5 rad of upright with an upward angular
  # velocity below 3 rad/s. As written it also admits states moving away from upright, which
  # LQR catches only by running the hand into the workspace limit, so we also require the
  # pendulum to be moving towards upright (theta * theta_dot <= 0).
  angle_rad: 0.5
  velocity_rad_s: 3.0

smoothing:
  # Smoothing-spline penalties (scipy make_smoothing_spline `lam`, same for theta and x) used to
  # estimate velocities and accelerations from 60 Hz positions. Explicit, because generalised
  # cross-validation can pick a near-straight line for a trial recording, and on balancing
  # data a one-step regression on cross-validated smoothing is biased badly by the errors in
  # its inputs.
  swing: 1.0e-5  # demonstrations: light, to keep the fast swing's velocities
  # (robot trials are smoothed as the task model needs: `model.trial_smoothing`)
  balance: 1.0e-3  # balancing data for Eq. 3: heavier, as the balancing hand moves slowly

feasibility:
  # Before trial 1 a job warns when the (rescaled) demonstration asks the hand for more than
  # the robot gives, and demo.demonstrator.pumps=auto takes the fewest pumps that fit: the
  # hand's acceleration limit must keep this share of the work the demonstrated hand does on
  # the pendulum (its accelerations clipped at the limit), and its travel must fit the
  # workspace. The share lies between what demonstrations that never learn keep and what
  # those that learn keep (docs/own-robot.md, "Can the robot follow the demonstration?").
  work_share: 0.65

success:
  hold_s: 5.0  # balanced this long ...
  angle_rad: 0.35  # ... within this angle of upright, the hand inside the workspace

# What DVC's stages depend on for each key naming a user's file (pipeline/config/user_files.py):
# the file, or where the key is null the stages' entry point, on which they depend anyway.
# Derived, never set: a null interpolates into oc.select's key as "None", which only
# `unset.None` matches; any path finds nothing there and falls back to itself.
dvc_deps:
  unset: {None: pipeline/dvc_stages.py}
  demo_path: "${oc.select:'dvc_deps.unset.${demo.path}','${demo.path}'}"
  demo_balance_path: "${oc.select:'dvc_deps.unset.${demo.balance_path}','${demo.balance_path}'}"
  demo_video_path: "${oc.select:'dvc_deps.unset.${demo.video.path}','${demo.video.path}'}"
  robot_path: "${oc.select:'dvc_deps.unset.${robot.path}','${robot.path}'}"

hydra:
  job:
    chdir: false
    config:
      override_dirname:
        # A URI's slashes would nest the job folders; +sweep=NAME is the same for every job.
        exclude_keys: [tracking.uri, sweep]
  run:
    dir: outputs/runs/${now:%Y-%m-%d_%H-%M-%S}
  sweep:
    dir: outputs/multirun/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}_${hydra.job.override_dirname}
  callbacks:
    tracking_store:
      _target_: pipeline.hydra_app.CreateTrackingStore
