# The learning experiment in the paper's order: the demonstration, its ingestion, then for each
# trial fit -> plan -> execute -> evaluate (unrolled, each trial depending on the previous one),
# then the report (summary, metrics, figures, Rerun recording, MLflow runs).
# Stages read params.yaml, the composed conf/ (`dvc exp run -S model=...` recomposes it).
vars:
  - trial_chain:
      "1": {prev: 0}
      "2": {prev: 1}
      "3": {prev: 2}
      "4": {prev: 3}
      "5": {prev: 4}
      "6": {prev: 5}
      "7": {prev: 6}
      "8": {prev: 7}

stages:
  demonstrate:
    cmd: python -m pipeline.dvc_stages demonstrate
    deps:
      - pipeline/dvc_stages.py
      - pipeline/steps.py
      - pipeline/io.py
      - pipeline/config.py
      - stages/vocabulary.py
      - stages/task.py
      - stages/ingest/demonstrator.py
      - stages/execute/world.py
    params:
      - seed
      - capture  # the designed swing-up ends inside it
      - demo.path
      - demo.balance_path
      - demo.demonstrator
      - robot  # the balancing data's pendulum is the robot's
    outs:
      - outputs/demo

  ingest:
    cmd: python -m pipeline.dvc_stages ingest
    deps:
      - pipeline/dvc_stages.py
      - pipeline/steps.py
      - pipeline/io.py
      - pipeline/config.py
      - stages/vocabulary.py
      - stages/task.py
      - stages/ingest/__init__.py
      - stages/ingest/recording.py
      - stages/ingest/smoothing.py
      - stages/ingest/froude.py
      - stages/ingest/demonstration.py
      - stages/ingest/balancing.py
      - stages/execute/world.py
      - outputs/demo
    params:
      - capture.angle_rad
      - capture.velocity_rad_s
      - smoothing.swing
      - smoothing.balance
      - demo.length_m
      - demo.rescale
      - demo.rescale_to_m
      - demo.demonstrator.length_m
      - robot  # a demonstration is rescaled to the robot's pendulum
    outs:
      - outputs/ingest
      - outputs/trials/0

  fit:
    foreach: ${trial_chain}
    do:
      cmd: python -m pipeline.dvc_stages fit ${key}
      deps:
        - pipeline/dvc_stages.py
        - pipeline/steps.py
        - pipeline/io.py
        - pipeline/config.py
        - stages/vocabulary.py
        - stages/task.py
        - stages/fit
        - stages/ingest/__init__.py
        - stages/ingest/smoothing.py  # the training rows' offline smoothing
        - outputs/ingest/balancing.npz
        - outputs/trials/${item.prev}/database.npz
        - outputs/trials/${item.prev}/learner.json
      params:
        - model.kind
        - model.angle_at
        - model.window_frames
        - model.hand_from
        - model.lwr.bandwidths
        - model.lwr.oversmoothing
        - model.lwr.ridge
        - model.lwr.cutoff
        - model.lwr.search.multipliers
        - model.lwr.search.folds
        - model.lwr.search.sweeps
        - model.lwr.search.split
        - model.lwr.search.rule
        - balance.q
        - balance.r
        - balance.servo_model
        - robot.estimator  # its length calibrated on the trials
        - trials.max
      outs:
        - outputs/trials/${key}/model.json

  plan:
    foreach: ${trial_chain}
    do:
      cmd: python -m pipeline.dvc_stages plan ${key}
      deps:
        - pipeline/dvc_stages.py
        - pipeline/steps.py
        - pipeline/io.py
        - pipeline/config.py
        - stages/vocabulary.py
        - stages/task.py
        - stages/plan
        - stages/fit
        - stages/execute/world.py
        - outputs/ingest/demonstration.npz
        - outputs/trials/${item.prev}/learner.json
        - outputs/trials/${item.prev}/database.npz
        - outputs/trials/${key}/model.json
      params:
        - planner
        - robot  # the hand's limits, from the robot's model
        - capture
        - trials.max
      outs:
        - outputs/trials/${key}/plan.npz

  execute:
    foreach: ${trial_chain}
    do:
      cmd: python -m pipeline.dvc_stages execute ${key}
      deps:
        - pipeline/dvc_stages.py
        - pipeline/steps.py
        - pipeline/io.py
        - pipeline/config.py
        - stages/vocabulary.py
        - stages/task.py
        - stages/execute
        - outputs/trials/${item.prev}/learner.json
        - outputs/trials/${key}/plan.npz
        - outputs/trials/${key}/model.json
      params:
        - seed
        - robot
        - capture
        - success.hold_s
        - trials.max
      outs:
        - outputs/trials/${key}/record.npz

  evaluate:
    foreach: ${trial_chain}
    do:
      cmd: python -m pipeline.dvc_stages evaluate ${key}
      deps:
        - pipeline/dvc_stages.py
        - pipeline/steps.py
        - pipeline/io.py
        - pipeline/config.py
        - stages/vocabulary.py
        - stages/task.py
        - stages/evaluate
        - stages/fit
        - stages/plan  # adjust=auto plans the trial again for each candidate
        - outputs/ingest/demonstration.npz
        - outputs/trials/${item.prev}/learner.json
        - outputs/trials/${item.prev}/database.npz
        - outputs/trials/${key}/record.npz
        - outputs/trials/${key}/plan.npz
        - outputs/trials/${key}/model.json
      params:
        - adjust
        - success
        - capture
        - planner
        - robot.hand
        - model.trial_smoothing
        - model.after_plan_s
        - model.hand_from
        - model.auto_residual_ratio  # hand_from = auto decides on trial 1
        - model.angle_at
        - model.window_frames
        - trials.max
      outs:
        - outputs/trials/${key}/evaluation.json
        - outputs/trials/${key}/learner.json
        - outputs/trials/${key}/database.npz

  # Outputs are not cached: the run-cache never restores this stage without running it, so
  # MLflow logging and the Rerun recording are never skipped. The recording,
  # outputs/swingup.rrd, is no output: its bytes differ from run to run, which would change
  # dvc.lock every time.
  report:
    cmd: python -m pipeline.dvc_stages report
    deps:
      - pipeline/dvc_stages.py
      - pipeline/steps.py
      - pipeline/io.py
      - pipeline/config.py
      - stages/vocabulary.py
      - stages/task.py
      - pipeline/job.py
      - pipeline/figures.py
      - pipeline/tracking.py
      - pipeline/report.py
      - outputs/ingest/demonstration.npz
      - outputs/trials/1/evaluation.json
      - outputs/trials/2/evaluation.json
      - outputs/trials/3/evaluation.json
      - outputs/trials/4/evaluation.json
      - outputs/trials/5/evaluation.json
      - outputs/trials/6/evaluation.json
      - outputs/trials/7/evaluation.json
      - outputs/trials/8/evaluation.json
      - outputs/trials/8/learner.json
    params:
      - tracking
    outs:
      - outputs/summary.json:
          cache: false
      - outputs/figures:
          cache: false
      - outputs/plots:
          cache: false
      - outputs/report:
          cache: false
    metrics:
      - outputs/metrics.json:
          cache: false

plots:
  - outputs/plots/learning.csv:
      x: trial
      y: max_height
      title: Highest point reached per trial (0 hanging, 1 upright)
  - task_parameters:
      x: trial
      y:
        outputs/plots/learning.csv: [delta_theta, c, terminal_velocity]
      title: Direct task-level learning per trial (Δθ rad, c, terminal velocity rad/s)
  - model_parameters:
      x: trial
      y:
        outputs/plots/learning.csv: [alpha1, alpha2]
      title: Eq. 1 parameters a1, a2 per trial (Table 1)
  - outputs/plots/theta.csv:
      x: t
      title: Pendulum angle (rad) against time, demonstration and trials
  - outputs/plots/x.csv:
      x: t
      title: Hand position (m) against time, demonstration and trials
  - outputs/figures/learning.png
