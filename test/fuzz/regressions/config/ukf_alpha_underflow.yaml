ukf:
  alpha: 1e-200
