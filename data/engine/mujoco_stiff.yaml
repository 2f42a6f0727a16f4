# The walking engine's parameters for the MuJoCo Nao with the robot profile stiff, the default
# (rstep walk --plant mujoco, rstep experiment push|pendulum|beam and envelope --plant mujoco
# without --config): data/engine/mujoco.yaml with the authors' feedback structure (the key
# marked "stiff"). The IMU-tilt CoM error moves steps and enters the observer only once a step
# absorbed it; a quarter of the FSR ZMP error corrects the observer every frame. Chosen on the
# envelope and experiments C, D and E against mujoco.yaml's eq. (8) (docs/engine.md, "The
# authors' feedback structure"); mujoco.yaml keeps the paper's feedback.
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
engine:
  feedback: authors     # stiff: the authors' robot code's structure (docs/engine.md)
