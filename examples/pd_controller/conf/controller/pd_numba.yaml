# The same PD with its numba kernel (pd_controller.pd.CompiledPDController): the suite
# runs it inside its compiled loop.
#   python experiments/run.py --config-dir examples/pd_controller/conf controller=pd_numba
defaults:
  - pd_numba_schema
  - _self_
bandwidth: 50.0
b0: 2.0
derivative_filter: 200.0
