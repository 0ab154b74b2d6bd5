"""The LWR query's time against the size of its database."""

from __future__ import annotations

import time

import numpy as np

from pipeline.bench.timing import growth, timed
from stages.fit.lwr import LocallyWeightedRegression, input_spread
from stages.fit.nonparametric import LWR_PERIODIC
from stages.vocabulary import (
    FRAME_DT,
    GRAVITY,
    TaskModel,
)


def synthetic_rows(n: int, model: TaskModel, rng: np.random.Generator) -> tuple:
    """n LWR training points spread over the swing-up's states, targets from Eq. 1 plus noise."""
    low = np.array([-np.pi, -12.0, -0.45, -2.5, -30.0])
    inputs = rng.uniform(low, -low, size=(n, 5))
    theta = inputs[:, 0] + 0.5 * FRAME_DT * inputs[:, 1]
    change = (-model.alpha1 * inputs[:, 1]
              + model.alpha2 * (np.sin(theta) + inputs[:, 4] * np.cos(theta) / GRAVITY))
    return inputs, change + rng.normal(0.0, 0.05, n)


def bench_lwr(sizes: tuple[int, ...], queries: int) -> dict:
    """LWR single-query time (as the planner's rollout asks) at database sizes `sizes`.

    Bandwidths shrink with the data at the kernel-regression rate (Silverman's rule,
    spread * (4 / (d + 2) n)^(1 / (d + 4))), as cross-validation picks them on denser data; at
    a fixed bandwidth the neighbours of a query, and its time, grow in proportion to the data
    (reported too, as `lwr_fixed_query_ms_*`).
    """
    rng = np.random.default_rng(0)
    eq1 = TaskModel(kind="parametric", alpha1=0.007, alpha2=0.57, n_frames=0)
    result, points, fixed_points = {}, [], []
    dims = 5
    fixed = None
    for n in sizes:
        inputs, targets = synthetic_rows(n, eq1, rng)
        spread = input_spread(inputs, LWR_PERIODIC)
        rate = spread * (4.0 / ((dims + 2) * n)) ** (1.0 / (dims + 4))
        fixed = rate if fixed is None else fixed
        probe = synthetic_rows(queries, eq1, np.random.default_rng(1))[0]
        for bandwidths, store, label in ((rate, points, ""), (fixed, fixed_points, "fixed_")):
            estimator = LocallyWeightedRegression(bandwidths=tuple(bandwidths),
                                                  periodic=LWR_PERIODIC, ridge=1e-5,
                                                  affine_in=4)
            fit_begin = time.perf_counter()
            estimator.fit(inputs, targets)
            fit_s = time.perf_counter() - fit_begin

            def ask(e=estimator, probe=probe) -> int:
                """Every probe as a single query; the total neighbours within the cutoff."""
                return sum(int(e.local_fit(probe[i:i + 1]).support.size) for i in range(queries))

            seconds, _ = timed(ask, 3)
            neighbours = np.mean([len(f) for f in estimator.tree_.query_ball_point(
                estimator.embed(probe), estimator.cutoff)])
            key = f"{n // 1000}k"
            result[f"lwr_{label}query_ms_{key}"] = 1e3 * seconds / queries
            result[f"lwr_{label}neighbours_{key}"] = float(neighbours)
            if not label:
                result[f"lwr_fit_ms_{key}"] = 1e3 * fit_s
            store.append((n, seconds))
    result["lwr_query_size_exponent"] = growth(points, 1)
    result["lwr_fixed_bandwidth_query_size_exponent"] = growth(fixed_points, 1)
    return result
