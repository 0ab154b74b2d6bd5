# The paper's balance controller with a change that keeps the hand inside the workspace after
# a push (docs/models.md, "A catch that holds a push"):
defaults:
  - paper
  - _self_

# A pendulum feels the hand only through its acceleration, but a balancing hand's velocity
# follows the pendulum's so closely that the regression credits x and x_dot with part of the
# pendulum's own motion; the LQR designed on that model leaves the real hand to drift.
hand_state_terms: false
