# The walking engine's parameters for the simulated Nao in MuJoCo (rstep walk --plant mujoco,
# rstep experiment push|pendulum|beam): the library defaults (default.yaml) except the keys
# below. The same file serves every MuJoCo experiment. docs/engine.md ("On the simulated Nao")
# says how these were found and what they do and do not achieve.
preview:
  qe: 0.4               # the authors' robot code (algorithm.md section 8) instead of 10
  qx: 0.8               # idem, instead of 1e-10
  ql: [1.0, 1.0, 1.0]   # observer weights of the published example (the default puts 1000 on c')
  ro: [1.0, 1.0]
sensors:
  tilt_source: support_sole   # the sole's tilt (IMU + measured leg angles), not the torso's
  com_filter_time: 0.05       # s, low-pass of the CoM residual
  zmp_filter_time: 0.12       # s, of the ZMP residual (breaks the loop through the servos; docs/engine.md)
step_modifier:
  dead_band: 0.01          # m: the observer's steady errors on this plant (servo compliance,
                           # slip) would otherwise move every step (docs/engine.md)
