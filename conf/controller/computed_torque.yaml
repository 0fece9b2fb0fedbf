# The ORACLE (true state and f, g): a reference, not a bound; arm (docs/controllers/baselines.md)
defaults:
  - computed_torque_schema
  - _self_
