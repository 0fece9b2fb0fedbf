# The arm's tuned set with the supervisor (eq. 30-38) on (docs/controllers/rhonn.md)
defaults:
  - rhonn_schema
  - _self_
supervisor:
  enabled: true
