# The demonstration (§2). `path: null` records the synthetic demonstrator below (a human
# swinging up a *different* pendulum) to outputs; set `demo.path=FILE.csv` to use your own
# recording: a CSV with header t,theta,x in s, rad (theta = 0 upright, -pi hanging) and m, 60 Hz.
name: two_pump
path: null
balance_path: null  # 30 s of balancing data, same format; null records the demonstrator
# The swing-up can be Froude-rescaled to the robot's pendulum (§7: demonstrations with another
# pendulum): time by sqrt(L_robot / L_demo), hand positions by L_robot / L_demo, angles kept.
length_m: null  # the swing-up's pendulum [m] (I / (m l_c)); null: the demonstrator's length_m
rescale: false
rescale_to_m: null  # the pendulum to rescale to [m]; null: the robot's (robot.estimator.length_m)
demonstrator:
  pumps: 2
  length_m: 0.18  # the human's pendulum: an ideal point mass, no friction (a different one)
  hand_range_m: 0.4  # the human keeps the hand within this range
  balance_after_s: 2.0  # the human keeps balancing this long after the swing-up
  balance_data_s: 30.0
  balance_length_m: null  # balancing data are recorded with the robot's pendulum (§5); null: its
  # length (robot.estimator.length_m, or the model's)
  balance_push_rad_s: 0.3  # std of a push of the balanced pendulum every 2 s
  balance_hand_noise_m_s2: 6.0  # std of the human hand's wavering (0.2-3 Hz), which excites the fit
  angle_noise_rad: 0.01
  position_noise_m: 0.003
  pump_accel_m_s2: 6.5  # m/s^2; gentler than the hardest two-pump swing-up, whose second pump
  # is all but caught (a near miss): here the second pump stays well short, a real pump
