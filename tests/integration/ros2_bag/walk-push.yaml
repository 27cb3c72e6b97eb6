# The canonical walk (scheme qp) with a small side push, so that a recording holds every stream of
# the reduced plant's run, injector/perturbation included.
name: ros2-bag-walk-push
duration: 10.0
mpc: {scheme: qp}
walk: {steps: 6, step_length: 0.2, step_width: 0.2, single_support: 0.7, double_support: 0.1,
       start_time: 2.5, end_time: 10.0}
push: {fraction: 0.02, time: 2.5, direction: 1, model: impulse, drop_height: 0.5}
