name: [not, a, string]
duration: .nan
mpc: {scheme: unknown, N: -3}
walk: {steps: 1e400, first_stance: up}
