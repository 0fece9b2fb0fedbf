# HGO + feedback linearization on a fixed model, arm: the RHONN preset's poles (docs/controllers/baselines.md)
defaults:
  - hgo_fl_schema
  - _self_
