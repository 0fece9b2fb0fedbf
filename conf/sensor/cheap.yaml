# A cheap noisy sensor: 5 mrad noise, 10 bits a turn, 5 ms delay (docs/results/sensors.md)
name: cheap
noise_std: 0.005
quantization: 0.0061359231515425647   # 2 pi / 1024 rad
delay: 0.005
delay_mode: mujoco
