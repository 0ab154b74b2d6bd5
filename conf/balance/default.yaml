# The paper's balance controller with two changes that keep the hand inside the workspace
# after a push (docs/models.md, "A catch that holds a push"):
defaults:
  - paper
  - _self_

# A pendulum feels the hand only through its acceleration, but a balancing hand's velocity
# follows the pendulum's so closely that the regression credits x and x_dot with part of the
# pendulum's own motion; the LQR designed on that model leaves the real hand to drift.
hand_state_terms: false
# The catch keeps the paper's weights; then the hand's weigh 16 times the paper's, the
# stiffest of the factors 4^n whose loop keeps 2 frames (1/30 s) of delay margin: a push the
# camera shows 0.12 s late moves the hand 0.22 m per rad/s (0.30 m at the paper's weights).
# From the take-over, such weights lean the pendulum out of the success band to brake a hand
# handed over at about 1 m/s.
hold:
  after_s: 1.0  # the catch's own hand excursion peaks within 0.7 s
  q: [1200.0, 25.0, 2000.0, 800.0]
