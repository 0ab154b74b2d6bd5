# The balance controller: the paper's (conf/balance/paper.yaml).
defaults:
  - paper
  - _self_
