# The Nao V5 ("H25") as rstep models it: the one source of truth for its figures.
# Loaded by rstep::config::loadRobotDescription; docs/robot.md documents every field.
#
# SI units: metres, kilograms, radians, seconds. Frames: x forward, y left, z up. Every figure
# is for the LEFT side; the right side is the mirror image in the torso's x-z plane (y -> -y;
# roll and yaw joints keep their axis and mirror their range, see docs/robot.md).
# Source: ../shared/docs/nao.md ("nao.md") unless a comment says otherwise.

name: Nao V5 (H25)
control_period: 0.01            # nao.md: control and sensing at 100 Hz
encoder_resolution: 0.0017453292519943296  # nao.md: about 0.1 deg (magnetic rotary encoders)

torso:                          # nao.md masses table, "torso"; CoM in the torso frame
  mass: 1.04956
  com: [-0.00413, 0, 0.04342]

legs:
  hip_offset: [0, 0.050, -0.085]   # nao.md chain: torso origin -> HipYawPitch
  thigh_length: 0.100              # nao.md chain: HipPitch -> KneePitch
  tibia_length: 0.1029             # nao.md chain: KneePitch -> AnklePitch
  foot_height: 0.04519             # nao.md chain: AnkleRoll -> sole (URDF, older docs: 0.04511)
  # nao.md joints table (left leg); stall_torque: Aldebaran's motor tables (RE-Max 24, gear
  # ratio 201.3 for HipYawPitch, HipRoll, AnkleRoll, 130.85 for the pitch joints; without the
  # gearbox's efficiency), as B-Human's robot code documents them.
  joints:
    HipYawPitch: {axis: [0, 0.7071067811865476, -0.7071067811865476],
                  min: -1.14529, max: 0.740718, max_torque: 3.348, max_speed: 4.16, stall_torque: 11.97}
    HipRoll:     {axis: [1, 0, 0], min: -0.379435, max: 0.79046, max_torque: 3.348, max_speed: 4.16, stall_torque: 11.97}
    HipPitch:    {axis: [0, 1, 0], min: -1.53589, max: 0.48398, max_torque: 3.023, max_speed: 6.40, stall_torque: 7.78}
    KneePitch:   {axis: [0, 1, 0], min: -0.0923279, max: 2.11255, max_torque: 3.023, max_speed: 6.40, stall_torque: 7.78}
    AnklePitch:  {axis: [0, 1, 0], min: -1.18944, max: 0.922581, max_torque: 3.023, max_speed: 6.40, stall_torque: 7.78}
    AnkleRoll:   {axis: [1, 0, 0], min: -0.397761, max: 0.768992, max_torque: 3.348, max_speed: 4.16, stall_torque: 11.97}
  links:                           # nao.md masses table; CoM in the link's own frame
    pelvis: {mass: 0.06981, com: [-0.00781, -0.01114, 0.02661]}   # moves with HipYawPitch
    hip:    {mass: 0.14053, com: [-0.01549, 0.00029, -0.00515]}   # moves with HipRoll
    thigh:  {mass: 0.38968, com: [0.00138, 0.00221, -0.05373]}    # moves with HipPitch
    tibia:  {mass: 0.30142, com: [0.00453, 0.00225, -0.04936]}    # moves with KneePitch
    ankle:  {mass: 0.13416, com: [0.00045, 0.00029, 0.00685]}    # moves with AnklePitch
    foot:   {mass: 0.17184, com: [0.02542, 0.0033, -0.03239]}     # moves with AnkleRoll

arms:
  shoulder_offset: [0, 0.098, 0.100]   # nao.md chain: torso origin -> ShoulderPitch
  upper_arm_length: 0.105              # nao.md chain: upper arm
  elbow_offset_y: 0.015                # nao.md chain: elbow offset y
  lower_arm_length: 0.05595            # nao.md chain: lower arm
  hand_offset: [0.05775, 0, 0.01231]   # nao.md chain: hand offset x, z (as nao.md gives them)
  # Axes and ranges: NOT in nao.md; the manufacturer's joint documentation (axes as it names
  # them: ShoulderRoll and ElbowRoll about z, ElbowYaw and WristYaw about x). No motor figures.
  joints:
    ShoulderPitch: {axis: [0, 1, 0], min: -2.0857, max: 2.0857}
    ShoulderRoll:  {axis: [0, 0, 1], min: -0.3142, max: 1.3265}
    ElbowYaw:      {axis: [1, 0, 0], min: -2.0857, max: 2.0857}
    ElbowRoll:     {axis: [0, 0, 1], min: -1.5446, max: -0.0349}
    WristYaw:      {axis: [1, 0, 0], min: -1.8238, max: 1.8238}
  # Masses: nao.md (shoulder, biceps, elbow, forearm, wrist+hand). CoMs: NOT in nao.md; the
  # manufacturer's V5 mass table (its masses equal nao.md's); with them the model reproduces
  # nao.md's "CoM 0.021 m ahead of the torso origin, arms forward" (docs/robot.md).
  links:
    shoulder: {mass: 0.09304, com: [-0.00165, -0.02663, 0.00014]}  # moves with ShoulderPitch
    biceps:   {mass: 0.15777, com: [0.02455, 0.00563, 0.0033]}     # moves with ShoulderRoll
    elbow:    {mass: 0.06483, com: [-0.02744, 0, -0.00014]}        # moves with ElbowYaw
    forearm:  {mass: 0.07761, com: [0.02556, 0.00281, 0.00076]}    # moves with ElbowRoll
    hand:     {mass: 0.18533, com: [0.03434, -0.00088, 0.00308]}   # wrist+hand, WristYaw

head:
  neck_offset: [0, 0, 0.1265]          # nao.md chain: torso origin -> HeadYaw
  # Axes and ranges: NOT in nao.md; the manufacturer's joint documentation.
  joints:
    HeadYaw:   {axis: [0, 0, 1], min: -2.0857, max: 2.0857}
    HeadPitch: {axis: [0, 1, 0], min: -0.6720, max: 0.5149}
  links:                               # nao.md masses table
    neck: {mass: 0.07842, com: [-0.00001, 0, -0.02742]}   # moves with HeadYaw
    head: {mass: 0.60533, com: [-0.00112, 0, 0.05258]}    # moves with HeadPitch

feet:
  # nao.md: sole outline around the ankle point (another team measures front 0.114,
  # back 0.048, inner 0.038, outer 0.048).
  outline: {front: 0.104, back: 0.054, inner: 0.044, outer: 0.044}
  fsr:                                 # nao.md: FSRs of the left foot (x, y), sole level
    front_left:  [0.07025, 0.0299]
    front_right: [0.07025, -0.0231]
    rear_left:   [-0.03025, 0.0299]
    rear_right:  [-0.02965, -0.0191]

imu:
  position: [-0.008, 0.006, 0.027]     # nao.md: IMU in the torso at about this point
  accelerometer_range: 19.6133         # nao.md: up to 2 g (2 * 9.80665 m/s^2)
  gyroscope_range: 8.726646259971648   # nao.md: up to 500 deg/s
