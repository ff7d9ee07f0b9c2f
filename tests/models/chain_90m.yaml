# A single 90 m chain from a buoy-like spring-held point at the surface to an anchor 40 m out
# in 50 m of water: 90 m is the taut limit (drop + span = 50 + 40 m) of an inextensible line.
name: chain-90m
environment:
  depth: 50
  seabed: {normal_stiffness: 2.0e4, friction: 0.5}
section_types:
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
  - name: top
    section: chain
    element_type: bar
    geometry: {type: straight, start: [0, 0, 0], end: [1, 0, 0]}
    elements: 1
supports:
  - {node: top.start, dofs: all}
  - {node: top.end, dofs: all}
mooring_lines:
  - {name: m, fairlead: top.start, anchor: [40, 0, -50], length: 90, section: chain, elements: 30}
