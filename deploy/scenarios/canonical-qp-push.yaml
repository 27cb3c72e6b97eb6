# The canonical walk with the qp scheme and the paper's Fig. 8 push: 33% of the robot mass hits
# the trunk from the side at t = 2.5 s after a 0.5 m fall.
name: canonical-qp-push
duration: 10.0
mpc: {scheme: qp, T: 0.1, N: 16, inset: 0.04}
push: {fraction: 0.33, time: 2.5, direction: 1, model: impulse, drop_height: 0.5}
