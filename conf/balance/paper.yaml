# The paper's balance controller (§5): Eq. 3 with all five terms fitted to the balancing data,
# Eq. 5's LQR gain from the Eq. 4 weights throughout (tests/test_balance.py checks that the
# paper's Eq. 3 and these weights give its Eq. 5 gains).
# Eq. 4 weights on (theta, theta_dot, x, x_dot) and x_ddot for control.dlqr.
q: [1200.0, 25.0, 125.0, 50.0]
r: 1.5
# Design Eq. 5 for the robot's servo as the trials so far show it (`stages.fit.fit_servo`:
# commanded to realised hand acceleration, an ARX model in the controller's state; with
# a[k] = u[k] the gain is Eq. 5's). Beyond the paper, on here too: the LQR also knows the
# servo's lag, which otherwise makes the catch oscillate into the workspace limit on laggy
# hands (docs/robustness.md, docs/own-robot.md). false: Eq. 5 for a hand that does what it is
# told.
servo_model: true
# Eq. 3's terms in the hand's position x and velocity x_dot: fitted (true, the paper's) or held
# at zero (false).
hand_state_terms: true
# Other Eq. 4 weights once the catch is over (null: these throughout).
hold: null
