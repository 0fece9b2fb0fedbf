# Any single-actuator MJCF the suite has never seen (docs/own_plant.md):
#   python experiments/run.py plant=mjcf plant.mjcf=PATH plant.actuator=NAME
# sensor: a jointpos sensor of the joint the actuator moves; auto takes it, or adds one.
# timestep, integrator: null keeps the model's <option>; set them to replace it.
# The disturbance torque goes on the joint the actuator moves.
name: mjcf
mjcf: ???
actuator: ???
sensor: auto
relative_degree: 2
