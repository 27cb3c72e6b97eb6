# Fig. 8 of the paper for the fourth scheme (adaptive: footsteps and step timing) on the Simbody
# robot at its measured limit: a side push of 10% of the robot's mass at t = 2.5 s toward +y,
# perturbation model impulse. Its run.png draws the CoM, the CoP, the limits, the walk's feet and the
# adapted ones, lateral and sagittal. deploy/figures.sh runs it; deploy/launch.sh runs it alone.
name: robot-fig8-adaptive-impulse
duration: 10.0
mpc: {scheme: adaptive}
walk: {steps: 6, step_length: 0.2, step_width: 0.2, single_support: 0.7, double_support: 0.1,
       start_time: 2.5, end_time: 10.0}
push: {fraction: 0.10, time: 2.5, direction: +y, model: impulse}
plant: {type: robot, mode: lockstep, robot_mass: 58.0}
