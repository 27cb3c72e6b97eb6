name: k
mpc:
  ? {scheme: qp}
  : 1
