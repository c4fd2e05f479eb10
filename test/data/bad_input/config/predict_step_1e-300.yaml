# item 5: 1e-300 s prediction steps (an int overflow)
timing:
  max_predict_step_s: 1e-300
