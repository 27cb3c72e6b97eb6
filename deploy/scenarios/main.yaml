# The default scenario of deploy/run.sh: the canonical walk on the Simbody robot (walk-plant +
# walk-wbc), scheme qp (the constrained QP (15), fed back the model's CoM acceleration: scenario
# mpc.acceleration auto), with a side push on the trunk at the start of the first single support:
# 2% of the robot's mass from 0.5 m (impulse 3.6 N s over 10 ms) toward +y. On the robot qp
# survives 1, 2 and 4% and falls at 3, 3.5 and 5% (README, "Pushes on the robot").
name: main
duration: 10.0
mpc: {scheme: qp}
walk: {steps: 6, step_length: 0.2, step_width: 0.2, single_support: 0.7, double_support: 0.1,
       start_time: 2.5, end_time: 10.0}
push: {fraction: 0.02, time: 2.5, direction: 1, model: impulse, drop_height: 0.5, duration: 0.01}
plant: {type: robot, mode: lockstep, robot_mass: 58.0}
