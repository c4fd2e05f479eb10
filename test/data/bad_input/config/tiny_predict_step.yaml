# item 5: 1e-9 s prediction steps (a hang)
timing:
  max_predict_step_s: 1e-9
