# The paper's controller with the arm's tuned working set: the schema's defaults
# (rhonn_mj.control.rhonn.controller.RHONNControllerConfig, README deviation 2).
#   python experiments/run.py controller=rhonn
defaults:
  - rhonn_schema
  - _self_
