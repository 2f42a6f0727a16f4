# The walking engine's parameters: every key with the library default (rstep walk --config).
# Units SI. Every key is optional; an unknown key is refused. docs/engine.md, docs/walking.md,
# docs/sensors.md and docs/parameters.md give each one's meaning and range.
preview:
  g: 9.8                # m/s^2
  zc: 0.26              # m, CoM height of the LIPM
  dt: 0.01              # s, control period
  preview: 100          # frames, N
  qe: 10.0              # weight of the integrated ZMP error
  qx: 1.0e-10           # weight of the state increment (through C)
  r: 1.0e-10            # weight of the input (ZMP rate)
  ql: [1.0, 1000.0, 1.0]   # observer state weights (c, c', p); docs/engine.md: why 1000
  ro: [1.0, 1.0]           # observer measurement weights (CoM, ZMP)
  rv: 1000.0               # observer weight of the gyro CoM velocity (feedback: velocity)
  discretization: exact    # euler (paper eq. 4) | exact
step_modifier:
  enabled: true         # reactive stepping (Algorithm 1)
  kmax: 1               # steps that may absorb an error
  mmax: [0.05, 0.02]    # m, bound of the sum of modifications of one step (x, y)
  min_lead: 4           # frames, smallest T_k - now
  max_lead: 0           # frames, largest T_k - now (0: N - 1)
  dead_band: 0.0        # m, amounts |Ge e| at or below are not applied (0: the paper)
walking:
  frame_period: 0.01    # s
  step_duration: 0.25   # s
  double_support_ratio: 0.2
  start_duration: 0.25  # s
  stop_duration: 0.25   # s
  lateral_distance: 0.05       # m, ankle from the centre
  min_lateral_distance: 0.10   # m
  reach_x_min: -0.08    # m
  reach_x_max: 0.13     # m
  reach_y_max: 0.22     # m
  reach_yaw_max: 0.5    # rad
  step_height: 0.02     # m
  max_speed_forward: 0.30     # m/s
  max_speed_backward: 0.12    # m/s
  max_speed_sideways: 0.20    # m/s
  max_speed_turn: 1.0         # rad/s
  max_accel_forward: 0.4      # m/s^2
  max_accel_sideways: 0.4     # m/s^2
  max_accel_turn: 2.0         # rad/s^2
  request_time_constant: 0.1  # s
  zmp_margin: 0.005     # m
  zmp_x_offset: 0.0     # m
  zmp_x_travel_max: 0.16      # m
  zmp_y_transfer: 0.015       # m
  zmp_y_peak: 0.0       # m
  veto_margin: 0.001    # m
swing:
  forward_fractions: [0.0, 0.25, 0.5, 0.75, 1.0]
  height_fractions: [0.25, 0.5, 1.0, 0.5, 0.35]
  apex_is_step_height: true
  ramp_fraction: 0.2
orientation:
  gamma1: 0.7
  gamma2: 0.1           # m/rad
sensors:
  delay_frames: 3       # frames (rstep walk sets it to its --delay)
  pivot: support_foot   # support_foot | under_com
  tilt_source: torso    # torso (IMU angles) | support_sole (IMU + leg kinematics)
  com_filter_time: 0.0  # s, low-pass of the CoM residual (0: off)
  zmp_filter_time: 0.0  # s, low-pass of the ZMP residual (0: off)
  velocity_filter_time: 0.0  # s, low-pass of the gyro CoM velocity residual (0: off)
  control_period: 0.01  # s
  max_joint_angle: 3.141592653589793      # rad
  max_body_angle: 1.5707963267948966      # rad
  max_hold_frames: 10                     # frames
  max_angular_velocity: 8.726646259971647 # rad/s (500 deg/s)
  max_acceleration: 19.6133               # m/s^2
  max_fsr_force: 50.0   # N
  min_foot_load: 1.0    # N
arms:
  shoulder_pitch: 1.5708  # rad
  shoulder_roll: 0.15     # rad (left; right negated)
  elbow_yaw: -1.2         # rad
  elbow_roll: -0.5        # rad
  wrist_yaw: 0.0          # rad
  swing_gain: 4.0         # rad/m
fall:                   # the fall guard: stop and hold the last command until reset()
  enabled: true
  max_tilt: 0.8         # rad, measured body tilt (norm of roll, pitch)
  max_com_distance: 0.2 # m, observed CoM outside the support polygon
engine:
  observer_feedback: true
  orientation_control: true
  ik_veto: true
  saturate_observed_zmp: true
  anti_windup: freeze     # none | held_error | freeze: the integral while the ZMP is held
  step_adjustment: algorithm1  # algorithm1 (the paper) | capture_point (the baseline)
  feedback: paper         # paper (eq. 8) | authors (ZMP error to the observer, CoM error to steps) | velocity (eq. 8 + gyro CoM velocity)
  authors_zmp_ratio: 0.25 # feedback: authors: the share of the ZMP error fed to the observer
  com_iterations: 1
  torso_pitch: 0.0        # rad
  horizon_margin: 10      # frames
  modified_step_threshold: 0.001  # m
