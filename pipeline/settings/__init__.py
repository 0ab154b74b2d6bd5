"""Each stage's settings built from its config node: where config meets the stages.

A module per stage package (`ingest`, `fit`, `plan`, `execute`, `evaluate`), one small function
per settings value, so that a step imports the settings it builds and their stage's code only;
`robot` and `task` hold what several stages share. Values derived from other inputs are
computed here, once: the hand's limits from the robot's model, the catch's hand motion from the
balance policy, the robot's pendulum length, the rescaling ratio of a demonstration.
"""
