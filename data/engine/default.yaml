# The walking engine's parameters as `rstep config --defaults` (the library defaults)
# or `rstep config --print FILE` writes them. Units SI. Every key is optional (an
# absent key keeps the library default); an unknown key is refused. docs/parameters.md
# gives each one's allowed values.
preview:                        # the preview controller and observer (eq. 5, 8)
  g: 9.8                        # m/s^2, gravity
  zc: 0.26                      # m, height of the LIPM's CoM over the ground
  dt: 0.01                      # s, control period (100 Hz)
  preview: 100                  # frames, preview length N: the future reference ZMP samples eq. (5) uses
  qe: 10                        # weight Qe of the integrated ZMP error
  qx: 1e-10                     # weight Qx of the state increment (C^T Qx C)
  r: 1e-10                      # weight R of the input (ZMP rate increment)
  ql: [1, 1000, 1]              # diagonal of the observer's state weight Ql (c, c', p); L = dlqr(A0^T, Cm^T, Ql, RO)^T
  ro: [1, 1]                    # diagonal of the observer's measurement weight RO (CoM, ZMP)
  rv: 1000                      # observer weight of the gyro's CoM velocity, the third output of engine.feedback: velocity (rstep)
  discretization: exact         # euler | exact: the LIPM's discretisation: the paper's Euler step (4) or the exact step (rstep)
step_modifier:                  # Algorithm 1
  enabled: true                 # reactive stepping (Algorithm 1) on; off: no step is ever modified
  kmax: 1                       # steps, how many future steps may absorb an error
  mmax: [0.05, 0.02]            # m, bound of the total modification |s_k| of one step (x, y)
  min_lead: 4                   # frames, a step absorbs only if it begins at least this many frames ahead (t0 >= min_lead)
  max_lead: 0                   # frames, a step further ahead than this does not absorb (0: N - 1)
  dead_band: 0                  # m, amounts |Ge(t0) e| at or below this are not applied (0: the paper; rstep)
  at_bound: defer               # defer | fill: an amount that would take |s_k| past mmax: deferred to a later step (the paper), or the step filled up to its bound (rstep)
walking:                        # the pattern and ZMP generators
  frame_period: 0.01            # s, control period; equals preview.dt
  step_duration: 0.25           # s, one step, touch-down to touch-down, at least 3 frames (two steps: one cycle)
  double_support_ratio: 0.2     # share of a step in double support (rstep: 0.2; the authors' 0.05 is one frame)
  start_duration: 0.25          # s, the ZMP from between the feet to the first support foot
  stop_duration: 0.25           # s, the ZMP from the last support foot back between the feet
  lateral_distance: 0.05        # m, nominal lateral distance of each ankle from the centre
  min_lateral_distance: 0.1     # m, smallest lateral distance of the ankles in the support foot's frame
  reach_x_min: -0.08            # m, reachable box of the landing ankle, support-foot frame: backward x
  reach_x_max: 0.13             # m, reachable box: forward x
  reach_y_max: 0.22             # m, reachable box: outward lateral distance
  reach_yaw_max: 0.5            # rad, largest outward yaw of the landing foot relative to the support foot
  step_height: 0.02             # m, swing foot height
  max_speed_forward: 0.3        # m/s, largest forward speed
  max_speed_backward: 0.12      # m/s, largest backward speed
  max_speed_sideways: 0.2       # m/s, largest sideways speed
  max_speed_turn: 1             # rad/s, largest turning speed
  max_accel_forward: 0.4        # m/s^2, rate limit of the requested vx
  max_accel_sideways: 0.4       # m/s^2, rate limit of vy
  max_accel_turn: 2             # rad/s^2, rate limit of vtheta
  request_time_constant: 0.1    # s, first-order filter on the request; 0: none
  zmp_margin: 0.005             # m, the reference ZMP keeps this distance from the sole's edges
  zmp_x_offset: 0               # m, centre of the ZMP's x travel in single support, foot frame
  zmp_x_travel_max: 0.16        # m, longest x travel of the ZMP in one single support (vx_ss = min(vx, travel / t_ss))
  zmp_y_transfer: 0.015         # m, inward offset of the ZMP from the ankle at the start and end of single support
  zmp_y_peak: 0                 # m, inward offset of the Bezier's inner control points
  veto_margin: 0.001            # m, a step is vetoed on an axis that cannot move by this much
swing:                          # the swing foot's path
  forward_fractions: [0, 0.25, 0.5, 0.75, 1]  # forward fractions of the spline's points P1..P5
  height_fractions: [0.25, 0.5, 1, 0.5, 0.35]  # height fractions of P1..P5 (of the step height)
  apex_is_step_height: true     # the swing's apex is the step height (false: the authors' h_peak x step height)
  ramp_fraction: 0.2            # share of the swing at each end over which the speed ramps
orientation:                    # the orientation controller (section V-C)
  gamma1: 0.7                   # decay per frame of the landed foot's angle
  gamma2: 0.1                   # m/rad, CoM lowering per radian of tilt
sensors:                        # sensor processing: delay, filters, ranges
  delay_frames: 3               # frames, sensor delay d: the measurements describe frame k-d
  pivot: support_foot           # support_foot | under_com: the point the target CoM is rotated about by the body angles (Fig. 1)
  tilt_source: torso            # torso | support_sole: the tilt of the measured CoM: the IMU's (the paper) or the support sole's (rstep)
  com_source: tilt              # tilt | kinematics: the measured CoM: the target tilted by the body angles (Fig. 1) or the legs' kinematics (rstep)
  com_filter_time: 0            # s, low-pass time constant of the CoM residual; 0: off (rstep)
  zmp_filter_time: 0            # s, low-pass time constant of the ZMP residual; 0: off (rstep)
  velocity_filter_time: 0       # s, low-pass time constant of the measured CoM velocity residual; 0: off (rstep)
  control_period: 0.01          # s, timestamp fallback step; equals preview.dt
  max_joint_angle: 3.141592653589793  # rad, a joint angle beyond this is invalid (its last value is used)
  max_body_angle: 1.5707963267948966  # rad, a body angle beyond this is invalid (lying down)
  max_hold_frames: 10           # frames, invalid body angles are held this long, then no CoM is measured
  max_angular_velocity: 8.726646259971647  # rad/s, gyroscope range
  max_acceleration: 19.6133     # m/s^2, accelerometer range
  max_fsr_force: 50             # N, range of one FSR
  min_foot_load: 1              # N, a loaded foot reading less than this in all is left out of the ZMP
arms:                           # the arms' rest pose and swing
  shoulder_pitch: 1.5708        # rad, rest ShoulderPitch
  shoulder_roll: 0.15           # rad, rest LShoulderRoll (right: negated)
  elbow_yaw: -1.2               # rad, rest LElbowYaw (right: negated)
  elbow_roll: -0.5              # rad, rest LElbowRoll (right: negated)
  wrist_yaw: 0                  # rad, rest LWristYaw (right: negated)
  swing_gain: 4                 # rad/m, ShoulderPitch = rest - gain x (opposite foot forward); 0: arms still
fall:                           # the fall guard (rstep)
  enabled: true                 # the fall guard: stop and hold the last command until reset()
  max_tilt: 0.8                 # rad, measured body tilt (norm of roll, pitch) beyond which the robot has fallen
  max_com_distance: 0.2         # m, observed CoM outside the support polygon beyond which the robot has fallen
engine:                         # the engine's own switches
  observer_feedback: true       # feed the observer with the measurements; false: open loop
  orientation_control: true     # apply the orientation controller (section V-C)
  ik_veto: true                 # veto modifications whose landing the inverse kinematics cannot reach
  saturate_observed_zmp: true   # hold the observer's ZMP inside the next frame's support polygon (rstep)
  anti_windup: freeze           # none | held_error | freeze: the integral of the ZMP error while the ZMP is held (rstep)
  zmp_hold: zmp                 # zmp | state: what the ZMP hold replaces in the observer's state: its ZMP, or the whole state (as if the frame's input had ended at the held ZMP) (rstep)
  step_adjustment: algorithm1   # algorithm1 | capture_point: how reactive stepping moves steps: Algorithm 1 or the capture-point baseline
  feedback: paper               # paper | authors | velocity: which measurement corrects the observer and which moves steps: eq. (8), the authors' robot code, or eq. (8) with the gyro's CoM velocity (rstep)
  authors_zmp_ratio: 0.25       # feedback: authors: the share of the ZMP error fed to the observer
  authors_velocity: false       # feedback: authors: the gyro's CoM velocity error also moves steps (rstep)
  step_observer_ql: [0, 0, 0]   # observer weights (diagonal) of a faster sagittal correction that only steps take; 0: off (rstep)
  com_iterations: 1             # passes, forward/inverse kinematics passes per frame for the CoM conversion
  torso_pitch: 0                # rad, torso pitch in the world frame (positive: leaning forward)
  horizon_margin: 10            # frames, the plan reaches this far beyond the preview
  modified_step_threshold: 0.001  # m, a step counts as modified once moved this much (counting only)
