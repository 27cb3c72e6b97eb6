walk: {~: 3}
