# Pure model-based learning: the baseline the paper compares direct task-level learning with.
strategy: none
initial: 0.0
step: 0.0
min_step: 0.0
slope: 1.0
candidates: {}  # only adjust=auto chooses among candidates
