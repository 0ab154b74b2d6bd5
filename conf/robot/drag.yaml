# The default robot with a structural mismatch to Eq. 1: air drag on the swinging pendulum
# (MuJoCo's fluid model on the bodies' equivalent inertia boxes), quadratic in the angular
# velocity, where Eq. 1's only loss term, a1 theta_dot, is linear. A medium of 10 kg/m^3
# brakes the pendulum with about 0.07 N m at 10 rad/s (gravity's torque at horizontal is
# 0.38 N m) and with almost nothing at the speeds of balancing. Fitted to the two-pump swing,
# a1 averages the drag over fast pumps and the slow final rise, the plans it gives undershoot,
# and the new data leave a1 and a2 where they were: model-based learning stalls (the paper's
# Figure 7 and Table 1) until direct task-level learning shifts the target.
defaults:
  - default
  - _self_

name: drag
pendulum:
  air_density_kg_m3: 10.0
