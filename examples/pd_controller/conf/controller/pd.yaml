# The example PD on the paper's arm (pd_controller.pd.PDController, plain numpy: it runs
# on the suite's Python reference loop). The values are the schema's defaults, stated
# here to show a preset of a plug-in kind: its schema is `pd_schema`, which rhonn_mj
# stores for every plug-in it finds (controller/<kind>_schema).
#   python experiments/run.py --config-dir examples/pd_controller/conf controller=pd
defaults:
  - pd_schema
  - _self_
bandwidth: 50.0          # omega [rad/s]: both error poles at -50 (the RHONN arm preset's)
b0: 2.0                  # the arm's g
derivative_filter: 200.0 # N [rad/s] (the RHONN arm preset's observer poles)
