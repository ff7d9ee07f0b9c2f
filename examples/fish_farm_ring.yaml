# Fish-farm floater ring in waves and current, moored by eight lines to a 40 m deep seabed.
name: fish-farm-ring
description: >
  A 25 m radius floater ring made of two concentric HDPE pipes (500 mm, SDR 17), modelled as
  one ring with the buoyancy of both pipes (equivalent diameter 0.5 * sqrt(2) = 0.707 m) and
  twice their stiffness. Brackets, walkway and the hanging net add mass. Eight mooring lines
  run 80 m outward to anchors on a 40 m deep seabed.
environment:
  depth: 40
  seabed: {normal_stiffness: 2.0e4, friction: 0.5}
  waves:
    type: regular
    height: 1.5
    period: 5.0
    direction_deg: 0
  current: {speed: 0.5, direction_deg: 0}
section_types:
  floater:
    structure:
      type: given
      mass_per_length: 225    # 2 x 42 kg/m HDPE, 40 kg/m brackets and walkway, 100 kg/m net
      ea: 8.0e7               # 2 x E A, E = 0.9 GPa, A = 0.0443 m^2
      ei: 2.2e6               # 2 x E I, I = 1.23e-3 m^4
      gj: 1.7e6
    hydrodynamics:
      shape: {type: circle, diameter: 0.707}
      approach: full          # Frank close-fit added mass and damping vs immersion
      cd_y: 1.0
      cd_z: 1.0
      cd_x: 0.02
  mooring:
    structure:
      type: given
      mass_per_length: 25     # chain and rope
      ea: 5.0e7
    hydrodynamics:
      shape: {type: circle, diameter: 0.06}
      approach: simplified
      cd_y: 1.2
      cd_z: 1.2
lines:
  - name: ring
    section: floater
    geometry: {type: ring, centre: [0, 0, 0], radius: 25}
    elements: 48
    sub_elements: 3
mooring_lines:
  - {name: m1, fairlead: "ring[0]",  anchor: [105.0, 0.0, -40], length: 100, section: mooring}
  - {name: m2, fairlead: "ring[6]",  anchor: [74.25, 74.25, -40], length: 100, section: mooring}
  - {name: m3, fairlead: "ring[12]", anchor: [0.0, 105.0, -40], length: 100, section: mooring}
  - {name: m4, fairlead: "ring[18]", anchor: [-74.25, 74.25, -40], length: 100, section: mooring}
  - {name: m5, fairlead: "ring[24]", anchor: [-105.0, 0.0, -40], length: 100, section: mooring}
  - {name: m6, fairlead: "ring[30]", anchor: [-74.25, -74.25, -40], length: 100, section: mooring}
  - {name: m7, fairlead: "ring[36]", anchor: [0.0, -105.0, -40], length: 100, section: mooring}
  - {name: m8, fairlead: "ring[42]", anchor: [74.25, -74.25, -40], length: 100, section: mooring}
analysis:
  static: {load_steps: 10}
  dynamic:
    duration: 60
    time_step: 0.05
    integrator: {type: hht, alpha: -0.1}
    output_interval: 0.25
