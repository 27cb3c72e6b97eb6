# The default scenario of deploy/run.sh: the canonical walk on the Simbody robot (walk-plant +
# walk-wbc) with a side push on the trunk at the start of the first single support.
# Scheme preview: on the robot the qp scheme does not yet finish the canonical walk even without a
# push (see services/wbc/wbc_service.hpp and the robot system tests); preview does. Push: 5% of the
# robot's mass from 0.5 m (impulse 9.1 N s over 10 ms); the robot survives 5% and falls at 10%.
name: main
duration: 10.0
mpc: {scheme: preview}
walk: {steps: 6, step_length: 0.2, step_width: 0.2, single_support: 0.7, double_support: 0.1,
       start_time: 2.5, end_time: 10.0}
push: {fraction: 0.05, time: 2.5, direction: 1, model: impulse, drop_height: 0.5, duration: 0.01}
plant: {type: robot, mode: lockstep, robot_mass: 58.0}
