# The arm's tuned set with the supervisory controller (eq. 30-38) on.
#   python experiments/run.py experiment=paper_sim2
defaults:
  - rhonn_schema
  - _self_
supervisor:
  enabled: true
