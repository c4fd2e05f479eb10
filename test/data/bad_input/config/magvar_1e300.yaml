# item 5: an absurd magnetic variation
compass:
  magnetic_variation_deg: 1e300
