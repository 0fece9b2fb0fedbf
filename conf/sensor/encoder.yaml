# An optical encoder: 16384 edges/rev, 1 ms delay, no noise (docs/results/sensors.md)
name: encoder
noise_std: 0.0
quantization: 0.00038349519697141029   # 2 pi / 16384 rad
delay: 0.001
delay_mode: suite
