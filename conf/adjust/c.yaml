# §6.3 direct task-level learning for the nonparametric model (usable with both): when
# model-based learning stops making progress, a binary search on c, which scales the
# demonstrated velocities at time t by 1 + c t / T (T the swing-up's length). The target runs
# along the demonstrated path at that pace (time tau = t + c t^2 / 2T) and reaches the
# demonstrated transition state earlier and faster (c > 0) or later and slower (c < 0): the
# whole demonstration is adjusted, not only its end, so the plan stays where the model is
# valid. c must stay above -0.5 (there the pace reaches zero before the path's end); the search
# halves its way toward that floor, never onto it.
strategy: c
initial: 0.3  # the paper's c = 0.3 (below 0.5); its sign follows undershoot (+) or overshoot (-)
step: 0.15  # halved each time the outcome flips between undershoot and overshoot
candidates: {}  # only adjust=auto chooses among candidates
