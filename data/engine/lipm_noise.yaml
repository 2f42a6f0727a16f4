# The walking engine's parameters for the LIPM robot with measurement noise and delay
# (rstep walk --plant lipm --com-noise 0.001 --zmp-noise 0.002 --delay 3 --config this file):
# the library defaults except the keys below. docs/engine.md ("Sensor noise on the LIPM robot")
# has the measurements that chose them.
preview:
  ro: [30.0, 30.0]     # observer measurement weights: with ro = (1, 1) 1 mm / 2 mm of noise
                       # fells the robot within 2 s, reactive stepping or not
step_modifier:
  mmax: [0.2, 0.15]    # m: Algorithm 1's bounds widened from the paper's 5 cm / 2 cm
