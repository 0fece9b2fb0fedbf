# @package _global_
# Where the supervisor helps: the disturbed arm with g_init 15x the true g.
# Why: docs/presets.md#experimentsupervisor_poor_init; results: docs/results/arm.md
name: supervisor_poor_init
defaults:
  - override /controller: rhonn_supervised
  - override /disturbance: sine
controller:
  g_init: 30.0
