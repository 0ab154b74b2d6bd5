"""Stage `plan`: trajectory optimisation of the hand motion on the learned model (§6.1).

The hand acceleration is a cubic spline through knots (scipy); the cost is Eq. 6, the
deviation of a rollout of the learned model from the (adjusted) demonstration plus effort; the
knots start from the demonstrated hand motion and are adjusted by a gradient-based least-squares
method (scipy.optimize.least_squares, trust-region Gauss-Newton/Levenberg-Marquardt) with the
exact Jacobian from forward sensitivities through the rollout, the system compressed to one row
per knot (plus one) first. Trial 1 imitates instead.
"""
