# The canonical walk on the Simbody robot, scheme preview, with walk-wbc's CoP tracking (plant.cop_tracking: on;
# README, "CoP tracking"), no push.
name: robot-cop-tracking-preview
duration: 10.0
mpc: {scheme: preview}
walk: {steps: 6, step_length: 0.2, step_width: 0.2, single_support: 0.7, double_support: 0.1,
       start_time: 2.5, end_time: 10.0}
plant: {type: robot, mode: lockstep, robot_mass: 58.0, cop_tracking: on}
