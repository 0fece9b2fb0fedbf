# @package _global_
# The gains exactly as printed in section 4, no disturbance (docs/presets.md#experimentpaper_literal)
name: paper_literal
defaults:
  - override /controller: rhonn_literal
  - override /disturbance: none
