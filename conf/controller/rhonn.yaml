# The paper's controller with the arm's tuned set, the schema's defaults (docs/controllers/rhonn.md)
defaults:
  - rhonn_schema
  - _self_
