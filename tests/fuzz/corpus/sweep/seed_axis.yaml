world: ../../worlds/paper/fig9_noise.yaml
axes:
  noise.seed: [1, 18446744073709551615]
  dt: [0.001, 0.002]
  duration: [0.01]
