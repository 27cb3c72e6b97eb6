# The canonical walk of DESIGN.md on the Simbody robot (walk-plant + walk-wbc), scheme adaptive (footsteps and step timing, beyond the paper), no push.
name: robot-canonical-adaptive
duration: 10.0
mpc: {scheme: adaptive}
walk: {steps: 6, step_length: 0.2, step_width: 0.2, single_support: 0.7, double_support: 0.1,
       start_time: 2.5, end_time: 10.0}
plant: {type: robot, mode: lockstep, robot_mass: 58.0}
