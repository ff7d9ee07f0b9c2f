# A short floating pipe held at both ends, in a regular wave: the fast model of the tests.
name: tiny-pipe
environment:
  depth: 50
  waves: {type: regular, height: 0.5, period: 5.0}
section_types:
  pipe:
    structure: {type: pipe, outer_diameter: 0.5, wall_thickness: 0.03, density: 950,
                youngs_modulus: 1.0e9}
    hydrodynamics:
      shape: {type: circle, diameter: 0.5}
      approach: simplified
lines:
  - name: pipe
    section: pipe
    geometry: {type: straight, start: [0, 0, 0], end: [40, 0, 0]}
    elements: 8
    sub_elements: 2
supports:
  - {node: pipe.start, dofs: [ux, uy, uz, rx]}
  - {node: pipe.end, dofs: [uy, uz]}
springs:
  - {node: pipe.end, ux: 1.0e4}
analysis:
  static: {load_steps: 2}
  dynamic: {duration: 0.4, time_step: 0.1, ramp_duration: 5.0}
output:
  flush_interval: 0.05
