# The fourth scheme (adaptive: footsteps and step timing, beyond the paper) on the Simbody robot:
# the canonical walk with a side push of 3% of the robot's mass toward +y at t = 2.5 s, impulse.
name: robot-adaptive-push
duration: 10.0
mpc: {scheme: adaptive}
walk: {steps: 6, step_length: 0.2, step_width: 0.2, single_support: 0.7, double_support: 0.1,
       start_time: 2.5, end_time: 10.0}
push: {fraction: 0.03, time: 2.5, direction: +y, model: impulse}
plant: {type: robot, mode: lockstep, robot_mass: 58.0}
