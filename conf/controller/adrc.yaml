# Linear ADRC on the arm: the schema's defaults, the RHONN arm preset's bandwidths (see docs/controllers/baselines.md)
defaults:
  - adrc_schema
  - _self_
