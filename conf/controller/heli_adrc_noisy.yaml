# Linear ADRC on the helicopter yaw rig for a noisy sensor (sensor=cheap): the poles of
# the RHONN preset heli_rho3_noisy (its counterpart in the comparison), omega_c = 5,
# omega_o = 50 rad/s, b0 = 40 as heli_adrc. Read heli_adrc.yaml first.
#   python experiments/run.py -m experiment=heli_course controller=heli_adrc_noisy \
#       sensor=cheap plant=heli_yaw_light,heli_yaw,heli_yaw_heavy recording=off
defaults:
  - adrc_schema
  - _self_
controller_bandwidth: 5.0    # omega_c [rad/s]
observer_bandwidth: 50.0     # omega_o [rad/s]
b0: 40.0
