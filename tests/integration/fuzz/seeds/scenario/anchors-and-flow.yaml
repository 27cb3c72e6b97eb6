# Flow mappings, anchors and aliases, a document marker: YAML that the loader must either read
# or refuse with a ScenarioError.
---
name: &n fuzz-seed
duration: 4.0
mpc: &m {scheme: preview, T: 0.1, N: 16, rq: 1.0e-6, dt: 0.005, inset: 0.02, midpoints: false}
lipm: {gravity: 9.81, com_height: 0.8}
walk:
  steps: 2
  step_length: 0.2
  first_stance: left
push: {fraction: 0.1, time: 1.0, direction: -1, model: impactor, drop_height: 0.5, duration: 0.01}
plant: {type: lipm, mode: lockstep, robot_mass: 58.0}
