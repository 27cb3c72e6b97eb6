# Fig. 5: tracking a precomputed trajectory with a push of 4% of the robot mass.
name: canonical-tracking-push
duration: 10.0
mpc: {scheme: tracking, T: 0.005, N: 300}
push: {fraction: 0.04, time: 2.5, direction: 1, model: impulse}
