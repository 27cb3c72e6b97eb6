# Fig. 6 of the paper on the Simbody robot: scheme preview, a side push of 20% of the robot's mass
# at t = 2.5 s toward +y, perturbation model impactor (DESIGN.md).
# deploy/figures.sh runs it; deploy/launch.sh runs it alone.
name: robot-fig6-preview-impactor
duration: 10.0
mpc: {scheme: preview}
walk: {steps: 6, step_length: 0.2, step_width: 0.2, single_support: 0.7, double_support: 0.1,
       start_time: 2.5, end_time: 10.0}
push: {fraction: 0.20, time: 2.5, direction: 1, model: impactor}
plant: {type: robot, mode: lockstep, robot_mass: 58.0}
