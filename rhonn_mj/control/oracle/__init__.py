"""The oracle: the ONLY place in the suite where a controller receives the plant's truth.

A controller here declares ``needs_truth = True`` and is handed the plant's truth channel
(the true normal-form state, f and g, the disturbance included) by
:func:`rhonn_mj.control.registry.make_controller`; no controller outside this folder is.
Its results are a reference (exact feedback linearization at its error poles), marked
as the oracle in every table, never a baseline.
"""
