# The clean MuJoCo reading (one physics timestep old, see rhonn_mj.plant.mujoco_plant).
name: ideal
noise_std: 0.0
quantization: 0.0
delay: 0.0
delay_mode: suite
