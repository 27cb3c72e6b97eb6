# The canonical walk of DESIGN.md, scheme preview, no push.
name: canonical-preview
duration: 10.0
mpc: {scheme: preview}
walk: {steps: 6, step_length: 0.2, step_width: 0.2, single_support: 0.7, double_support: 0.1,
       start_time: 2.5, end_time: 10.0}
