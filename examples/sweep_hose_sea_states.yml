# A sweep over the offloading-hose example: 3 significant wave heights x 3 peak periods x
# 3 headings = 27 cases of 10 minutes each. Run it with
#   floatline sweep examples/sweep_hose_sea_states.yml
# (add --scheduler tcp://HOST:8786 to use a running dask cluster). Running it again runs only
# the cases that are not complete. The file ends in .yml so that the checks of the example
# model files (examples/*.yaml) leave it alone.
name: hose-sea-states
description: >
  Extreme tension and curvature of the hose over a small scatter diagram and three headings.
model: hose.yaml
output_dir: ../out/hose-sea-states
case_name: "hs{hs}_tp{tp}_dir{direction_deg}"
overrides:
  analysis.dynamic.duration: 600
grid:
  environment.waves.spectrum.hs: [1.0, 2.0, 3.0]
  environment.waves.spectrum.tp: [6.0, 8.0, 10.0]
  environment.waves.direction_deg: [0, 45, 90]
statistics:
  variables: [position, effective_tension, curvature, bending_moment, z_rel]
  time_range: [40, null]      # after the start-up ramp (two peak periods)
