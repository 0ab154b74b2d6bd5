# Generated from conf/ by `python -m pipeline.dvc_params`; do not edit.
seed: 0
robot:
  name: default
  path: null
  slider: slider
  hinge: hinge
  actuator: null
  physics_hz: 600
  hand:
    mass_kg: 1.5
    workspace_m: 0.5
    accel_limit_m_s2: 30.0
  servo:
    kp: 1500.0
    kv: 70.0
    lag_s: 0.015
    force_limit_n: null
    feedforward_mass_kg: null
  pendulum:
    rod_length_m: 0.31
    rod_mass_kg: 0.05
    tip_mass_kg: 0.1
    tip_radius_m: 0.02
    damping_nms: 0.003
    frictionloss_nm: 0.004
    air_density_kg_m3: 0.0
  vision:
    delay_s: 0.12
    angle_noise_rad: 0.01
    position_noise_m: 0.003
    predict_forward: true
  estimator:
    length_m: 0.29
    calibrate_length: true
    calibrate_tolerance: 0.05
    damping_per_s: 0.0
    friction_rad_s2: 0.0
    calibrate_losses: true
    losses_window_frames: 30
    accel_noise: 4.0
    angular_accel_noise: 4.0
    hand_from: encoders
  disturbance:
    times_s: []
    kicks_rad_s: []
demo:
  name: one_pump
  path: null
  balance_path: null
  length_m: null
  rescale: false
  rescale_to_m: null
  demonstrator:
    pumps: 1
    length_m: 0.18
    hand_range_m: 0.4
    balance_after_s: 2.0
    balance_data_s: 30.0
    balance_length_m: null
    balance_push_rad_s: 0.3
    balance_hand_noise_m_s2: 6.0
    angle_noise_rad: 0.01
    position_noise_m: 0.003
    pump_accel_m_s2: null
  video:
    path: null
    hand_color: '#2ca02c'
    tip_color: '#ff7f0e'
    marker_distance_m: 0.18
    start_s: null
    end_s: null
    hue_tolerance_deg: 12.0
    min_saturation: 0.5
    min_value: 0.5
    min_area_px: 20
    max_lost_fraction: 0.1
    max_distance_variation: 0.15
model:
  kind: parametric
  angle_at: mid_frame
  window_frames: 6
  trial_smoother: spline
  trial_smoothing: 1.0e-06
  trial_jerk_psd:
  - 1000.0
  - 10000.0
  after_plan_s: 0.0
  hand_from: auto
  auto_residual_ratio: 2.0
  lwr:
    inputs:
    - theta
    - theta_dot
    - x
    - x_dot
    - u
    bandwidths: null
    oversmoothing: 2.0
    ridge: 1.0e-05
    cutoff: 4.0
    local_form: control_affine
    required:
    - u
    search:
      multipliers:
      - 0.25
      - 0.5
      - 1.0
      - 2.0
      - 4.0
      - .inf
      folds: 5
      sweeps: 2
      split: trials
      rule: one_standard_error
planner:
  knot_spacing_frames: 6
  weights:
    theta: 10.0
    theta_dot: 0.3
    x: 3.0
    x_dot: 0.3
  control_weight: 0.0005
  transition_weights:
    theta: 2000.0
    theta_dot: 50.0
    x: 20.0
    x_dot: 50.0
  workspace_margin_m: 0.05
  workspace_weight: 1000000.0
  braking_fraction: 0.5
  catch_horizon_s: 3.0
  max_iterations: 200
  support:
    weight: 100.0
    min_relative: 0.5
  step_weight: 0.0
  arrival:
    target: catchable
    parameter: c
    low: -0.45
    high: 0.3
    step: 0.05
    wait_s: 1.5
adjust:
  strategy: delta_theta
  update: secant
  initial: 0.5
  step: 0.2
  min_step: 0.1
  slope: 0.3
  tolerance: 0.01
  candidates: {}
  stall:
    min_height_gain: 0.02
    min_parameter_change: 0.01
    min_plan_change: 0.02
tracking:
  enabled: true
  uri: null
  experiment: swingup
  rerun: true
  skip_finished: true
trials:
  max: 8
capture:
  angle_rad: 0.5
  velocity_rad_s: 3.0
balance:
  q:
  - 1200.0
  - 25.0
  - 125.0
  - 50.0
  r: 1.5
  servo_model: true
  hand_state_terms: false
  hold:
    after_s: 1.0
    q:
    - 1200.0
    - 25.0
    - 2000.0
    - 800.0
smoothing:
  swing: 1.0e-05
  balance: 0.001
success:
  hold_s: 5.0
  angle_rad: 0.35
feasibility:
  work_share: 0.65
dvc_deps:
  unset:
    None: pipeline/dvc_stages.py
  demo_path: pipeline/dvc_stages.py
  demo_balance_path: pipeline/dvc_stages.py
  demo_video_path: pipeline/dvc_stages.py
  robot_path: pipeline/dvc_stages.py
