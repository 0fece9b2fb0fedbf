# PID on the arm: the schema's defaults, poles at the RHONN arm preset's (docs/controllers/baselines.md)
defaults:
  - pid_schema
  - _self_
