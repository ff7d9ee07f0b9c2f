# Offloading hose from a moving vessel end (forced motion) to a buoy, in irregular waves.
name: offloading-hose
description: >
  A 200 m floating oil hose (0.6 m outer diameter, filled with crude) runs from a tanker's
  stern manifold, which heaves and surges with the vessel, to a mooring buoy held by springs.
environment:
  depth: 60
  waves:
    type: irregular
    spectrum: {type: jonswap, hs: 2.0, tp: 8.0}
    n_components: 60
    seed: 7
    direction_deg: 0
  current: {speed: 0.3, direction_deg: 30}
section_types:
  hose:
    structure:
      type: given
      mass_per_length: 210     # hose wall and crude [kg/m]
      ea: 2.0e8
      ei: 4.0e5
      gj: 3.0e5
    hydrodynamics:
      shape: {type: circle, diameter: 0.6}
      approach: simplified
      cm_y: 1.0
      cm_z: 1.0
      cd_y: 1.2
      cd_z: 1.2
      cd_x: 0.02
lines:
  - name: hose
    section: hose
    geometry: {type: straight, start: [0, 0, 0], end: [200, 0, 0]}
    elements: 40
    sub_elements: 4
forced_motions:
  - node: hose.start
    dofs: all        # the manifold holds the hose end rigidly
    motion:
      type: harmonic
      ux: {amplitude: 1.0, period: 9.0}
      uz: {amplitude: 0.8, period: 8.0, phase_deg: 90}
# The buoy: horizontal mooring stiffness, and its water-plane stiffness rho g A_wp
# (3 m diameter: 1025 * 9.81 * 7.07 = 71 kN/m) as a vertical spring.
springs:
  - node: hose.end
    ux: 5.0e4
    uy: 5.0e4
    uz: 7.1e4
attachments:
  - node: hose.end
    mass: 3000
    force: [0, 0, 29420]   # the buoy's buoyancy at its mean draft carries its weight
analysis:
  static: {load_steps: 5}
  dynamic:
    duration: 60
    time_step: 0.1
    integrator: {type: hht, alpha: -0.1}
    output_interval: 0.5
