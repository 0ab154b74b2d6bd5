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
step: 0.15  # bisection: halved each time the outcome flips between undershoot and overshoot
# secant: the smallest move (initial is the largest); about the c that moves the realised
# arrival energy across the catch's band
min_step: 0.05
# secant: the realised arrival energy's change per unit of c it assumes until two trials
# measure one (the target's own end energy moves about a tenth of it: c paces the whole swing)
slope: 1.0
candidates: {}  # only adjust=auto chooses among candidates
