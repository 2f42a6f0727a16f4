# The walking engine's parameters for the MuJoCo Nao with the robot profile real_nao
# (rstep walk --plant mujoco --profile real_nao --config data/engine/mujoco_real_nao.yaml):
# data/engine/mujoco.yaml (the stiff profile's set) except the keys marked "real_nao".
# docs/engine.md ("On the real_nao profile") has the sweep that chose them.
preview:
  qe: 0.4               # the authors' robot code instead of 10
  qx: 0.8               # idem, instead of 1e-10
  ql: [1.0, 1.0, 1.0]   # observer weights of the published example
  ro: [10.0, 1.0]       # real_nao: the CoM measurement (IMU tilt through soft joints) trusted less
sensors:
  delay_frames: 5       # real_nao: 3 frames of sensor delay + 2 of command latency
  tilt_source: support_sole
  com_filter_time: 0.05
  zmp_filter_time: 0.12
step_modifier:
  dead_band: 0.01
  max_lead: 30          # real_nao: steps at most 0.3 s ahead (Ge grows as exp(omega lead))
