# The walking engine's parameters for the MuJoCo Nao with the robot profile simrobot2016, the
# paper's simulator (rstep walk --plant mujoco --profile simrobot2016 --config
# data/engine/mujoco_simrobot2016.yaml): data/engine/mujoco.yaml with the authors' feedback
# structure and a wider dead band (the keys marked "simrobot2016"). The IMU-tilt CoM error only
# moves steps and enters the observer once a step absorbed it; this robot has no FSR data, so
# nothing else corrects the observer (docs/experiments.md, "The paper's simulator").
preview:
  qe: 0.4               # the authors' robot code instead of 10
  qx: 0.8               # idem, instead of 1e-10
  ql: [1.0, 1.0, 1.0]   # observer weights of the published example
  ro: [1.0, 1.0]
sensors:
  tilt_source: support_sole   # the sole's tilt (IMU + measured leg angles), not the torso's
  com_filter_time: 0.05       # s, low-pass of the CoM residual
  zmp_filter_time: 0.12       # s, of the ZMP residual
step_modifier:
  dead_band: 0.02       # m, simrobot2016: the CoM error never reaches the observer, so a steady
                        # one (1 cm walking sideways) would move every step (docs/engine.md)
engine:
  feedback: authors     # simrobot2016: the authors' robot code's structure (docs/engine.md)
