"""The paper's stages, each a plain function from typed inputs to typed outputs.

Stages never import Hydra, MLflow or Rerun: they see dataclasses from `stages.vocabulary`.
"""
