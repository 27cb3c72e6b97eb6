# Fig. 6: online preview control with a push of 20% of the robot mass.
name: canonical-preview-push
duration: 10.0
mpc: {scheme: preview, T: 0.005, N: 300}
push: {fraction: 0.20, time: 2.5, direction: 1, model: impulse}
