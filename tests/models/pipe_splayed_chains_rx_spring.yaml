# The four-slack-chain pipe with a roll (rx) spring at its middle node.
# +-45 deg, in 50 m of water. Regular beam-quartering waves. Test model of the
# "every run finishes right or stops with the reason" issue.
name: pipe-splayed-chains-rx-spring
environment:
  depth: 50
  seabed: {normal_stiffness: 2.0e4, friction: 0.5}
  waves: {type: regular, height: 1.5, period: 6.0, direction_deg: 30}
  current: {speed: 0.3, direction_deg: 30}
section_types:
  pipe:
    structure:
      type: given
      mass_per_length: 65     # HDPE 500 mm SDR 11
      ea: 6.4e7               # E = 1 GPa, A = 0.064 m^2
      ei: 1.7e6               # I = 1.68e-3 m^4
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
      mass_per_length: 8.0    # 20 mm studless chain, 19.9 d^2 t/m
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
  - {name: c1, fairlead: pipe.start, anchor: [-56.6, -56.6, -50], length: 110, section: chain, elements: 20}
  - {name: c2, fairlead: pipe.start, anchor: [-56.6, 56.6, -50], length: 110, section: chain, elements: 20}
  - {name: c3, fairlead: pipe.end, anchor: [156.6, -56.6, -50], length: 110, section: chain, elements: 20}
  - {name: c4, fairlead: pipe.end, anchor: [156.6, 56.6, -50], length: 110, section: chain, elements: 20}
analysis:
  dynamic:
    duration: 40
    time_step: 0.1
    output_interval: 0.5
springs:
  - {node: "pipe[25]", rx: 1.0e4}
