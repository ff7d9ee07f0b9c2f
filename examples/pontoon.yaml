# A rectangular pontoon rolling in beam-sea regular waves.
name: pontoon-roll
description: >
  A 40 m long floating pontoon, 4 m wide and 2 m high, floating at half its height, in
  regular beam-sea waves. Frank close-fit added mass and damping of the rectangle (sway,
  heave, roll and their coupling) follow the immersion. Soft springs at its ends stand in
  for the moorings.
environment:
  depth: 30
  waves:
    type: regular
    height: 1.0
    period: 6.0
    direction_deg: 90         # toward +Y: broadside on the pontoon, which lies along X
section_types:
  pontoon:
    structure:
      type: given
      mass_per_length: 4100   # rho * 4 m * 1 m draft
      ea: 1.0e10
      ei: 1.0e10
      gj: 1.0e10
      roll_inertia: 6833      # m (b^2 + h^2) / 12
    hydrodynamics:
      shape: {type: rectangle, breadth: 4.0, height: 2.0}
      approach: full
      cd_y: 2.0
      cd_z: 2.0
lines:
  - name: pontoon
    section: pontoon
    geometry: {type: straight, start: [0, 0, 0], end: [40, 0, 0]}
    elements: 10
    sub_elements: 4
springs:
  - {node: pontoon.start, ux: 1.0e5, uy: 1.0e5}
  - {node: pontoon.end, ux: 1.0e5, uy: 1.0e5}
analysis:
  dynamic:
    duration: 60
    time_step: 0.05
    output_interval: 0.25
output:
  variables: [position, displacement, rotation, reaction, effective_tension, bending_moment,
              torsion, z_rel, immersed_area, hydro_force, wave_elevation]
