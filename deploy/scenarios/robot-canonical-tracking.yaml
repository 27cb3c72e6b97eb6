# The canonical walk of DESIGN.md on the Simbody robot (walk-plant + walk-wbc), scheme tracking, no push.
name: robot-canonical-tracking
duration: 10.0
mpc: {scheme: tracking}
walk: {steps: 6, step_length: 0.2, step_width: 0.2, single_support: 0.7, double_support: 0.1,
       start_time: 2.5, end_time: 10.0}
plant: {type: robot, mode: lockstep, robot_mass: 58.0}
