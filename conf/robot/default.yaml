# The simulated robot (§3): a hand on a horizontal slider holding the axis of a pendulum with
# distributed mass. Rod plus tip ball give an effective length I/(m*l_c) of about 0.290 m, so
# the ideal alpha2 = dt*g/l is about 0.56 at dt = 1/60 s, as in the paper's Eq. 1.
name: default
# A MuJoCo model of your own instead of the one built from these values: see robot=mjcf.
path: null
slider: slider
hinge: hinge
actuator: null
physics_hz: 600  # MuJoCo timestep 1/600 s, 10 substeps per 60 Hz control frame
hand:
  mass_kg: 1.5
  workspace_m: 0.5  # slider range is +-workspace_m
  accel_limit_m_s2: 30.0  # the planner and the balance controller never command more
servo:
  # PD plus feed-forward of the hand's own mass only (it ignores the pendulum's load), driving
  # a force actuator with a first-order lag: the hand lags its commands as a real arm's does,
  # a tracking error the learned models must absorb.
  kp: 1500.0
  kv: 70.0
  lag_s: 0.015
  force_limit_n: null  # actuator force limit; null: twice what the acceleration limit needs
  feedforward_mass_kg: null  # the hand mass the feed-forward assumes; null: hand.mass_kg
pendulum:
  rod_length_m: 0.31
  rod_mass_kg: 0.05
  tip_mass_kg: 0.10
  tip_radius_m: 0.02
  damping_nms: 0.003  # viscous joint damping [N m s]
  frictionloss_nm: 0.004  # dry friction [N m]
  air_density_kg_m3: 0.0  # MuJoCo's fluid drag on the moving bodies (quadratic in speed); 0 off
vision:
  delay_s: 0.12  # §3: event to response
  angle_noise_rad: 0.01
  position_noise_m: 0.003
  predict_forward: true  # Kalman prediction over the delay with the commands already sent
estimator:
  # §3: an idealized pendulum model in the Kalman filter, not changed during learning. Also the
  # robot's pendulum length elsewhere (balancing data, rescaling a demonstration to it); null:
  # the model's own, I / (m l_c) about the hinge.
  length_m: 0.29
  # Beyond the paper, on by default: from trial 2 on, calibrate the filter's length on the
  # robot's trials (g dt / a2 of Eq. 1 fitted to them, whichever model the planner uses;
  # `pipeline.steps.fit.estimator_length`), where that is more than calibrate_tolerance from
  # length_m: the designer's length stays unless the trials contradict it beyond the fit's own
  # scatter, since calibrating a right length to that scatter moves marginal catches into the
  # workspace limit (docs/robustness.md).
  calibrate_length: true
  calibrate_tolerance: 0.05  # relative to length_m
  # The filter pendulum's losses: theta_ddot gets -damping_per_s theta_dot - friction_rad_s2
  # sign(theta_dot). 0 and 0 are the paper's idealised pendulum, which decelerates the robot's
  # too little: its filter and prediction over the delay read theta_dot high, most near
  # upright (docs/models.md, "The estimator's bias").
  damping_per_s: 0.0
  friction_rad_s2: 0.0
  # Beyond the paper: from trial 2 on, fit both to the robot's trials (Eq. 1 with a
  # dry-friction term, u the hand signal below, over each whole trial; `stages.fit.fit_losses`)
  # in place of the values above, which makes the estimate near upright unbiased.
  calibrate_losses: true
  # The fit's window sums (frames): the friction's share of one frame's velocity change is
  # below the smoothed velocities' noise, and 6-frame windows (Eq. 1's) scatter it by 2-3 times
  # its value; 30 frames tell it apart from the damping on one trial.
  losses_window_frames: 30
  accel_noise: 4.0  # std of unmodelled hand acceleration [m/s^2]
  angular_accel_noise: 4.0  # std of unmodelled angular acceleration [rad/s^2]
  # The hand motion the filter's model is driven by. encoders: the accelerations the hand
  # really made, which the arm's own joint sensors report without the camera's delay (the
  # forward prediction over the 0.12 s delay then sees the servo's tracking errors); commands:
  # the commanded accelerations, which miss the servo's lag: on trials that end braking hard
  # their velocity estimate at the transition is too fast, and the balance controller does
  # not take over a pendulum inside the capture region.
  hand_from: encoders
disturbance:
  # Impulses on the pendulum while the balance controller runs (the sensitivity benchmark's
  # disturbance criterion, docs/robustness.md): at each time after it took over [s], the first
  # physics step at or after it adds the kick to theta_dot [rad/s]. Empty: none.
  times_s: []
  kicks_rad_s: []
