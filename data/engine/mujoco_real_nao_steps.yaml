# The walking engine's parameters for the MuJoCo Nao with the robot profile real_nao, with
# steps that take a faster correction (rstep walk --plant mujoco --profile real_nao --config
# data/engine/mujoco_real_nao_steps.yaml): data/engine/mujoco_real_nao_legs.yaml with the key
# marked "steps". Reactive stepping survives at least the push that the robot without it does,
# in every direction, and no longer makes the pendulum worse (docs/engine.md, "Steps that take
# a faster correction").
preview:
  qe: 0.4               # the authors' robot code instead of 10
  qx: 0.8               # idem, instead of 1e-10
  ql: [1.0, 1.0, 1.0]   # observer weights of the published example
  ro: [10.0, 1.0]       # real_nao: the CoM measurement (IMU tilt through soft joints) trusted less
sensors:
  delay_frames: 5       # real_nao: 3 frames of sensor delay + 2 of command latency
  tilt_source: support_sole
  com_source: kinematics  # legs: the CoM from the measured joint angles (the servos yield)
  com_filter_time: 0.05
  zmp_filter_time: 0.12
  velocity_filter_time: 0.03  # legs: the legs' CoM rate, low-passed
engine:
  feedback: velocity    # legs: the legs' CoM rate as a third observer output (weight preview.rv)
  step_observer_ql: [1.0, 100.0, 1.0]  # steps: Algorithm 1 also offered a faster sagittal correction
step_modifier:
  dead_band: 0.01
  max_lead: 30          # real_nao: steps at most 0.3 s ahead (Ge grows as exp(omega lead))
