# A straight floating pipe moored at both ends by one chain each, both in the XZ plane (the
# pipe's own vertical plane): the chains give no first-order sideways stiffness at the start
# and a circular line is free to roll about its own axis.
name: pipe-straight-chains
environment:
  depth: 50
  seabed: {normal_stiffness: 2.0e4, friction: 0.5}
  waves: {type: regular, height: 1.5, period: 6.0, direction_deg: 0}
section_types:
  pipe:
    structure:
      type: given
      mass_per_length: 65
      ea: 6.4e7
      ei: 1.7e6
      gj: 1.3e6
    hydrodynamics:
      shape: {type: circle, diameter: 0.5}
      approach: simplified
      cd_y: 1.0
      cd_z: 1.0
      cd_x: 0.02
  chain:
    structure:
      type: given
      mass_per_length: 8.0    # 20 mm studless chain
      ea: 3.4e7               # 85.4 d^2 GN
    hydrodynamics:
      shape: {type: circle, diameter: 0.036}  # 1.8 d
      approach: simplified
      cd_y: 2.4
      cd_z: 2.4
lines:
  - name: pipe
    section: pipe
    geometry: {type: straight, start: [0, 0, 0], end: [100, 0, 0]}
    elements: 50
    sub_elements: 2
mooring_lines:
  - {name: c1, fairlead: pipe.start, anchor: [-80, 0, -50], length: 110, section: chain, elements: 20}
  - {name: c2, fairlead: pipe.end, anchor: [180, 0, -50], length: 110, section: chain, elements: 20}
analysis:
  dynamic:
    duration: 40
    time_step: 0.1
    output_interval: 0.5
