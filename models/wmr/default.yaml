# frode simulate wmr: the default configuration, every field documented (docs/wmr.md).
# Absent keys keep these defaults; a test holds this file equal to WmrConfig{}.
#
#   robot        x' = v cos th, y' = v sin th, th' = w                    (the paper's (9))
#   errors       e1, e2 in the robot frame, e3 = wrap(th_r - th), sigma = e3 + atan(c e2)
#   inputs       v = v_r cos e3 + u_v,   w = w_r + u_w
#   law          u_i = Sat_L(beta_bar_i (D^alpha e~_i + delta_i e~_i)),  e~_i = e_i - I^alpha omega_i
#   channels     [longitudinal (e1, u_v), heading (sigma, u_w)]

reference:
  path: circle          # circle, figure8 or line
  speed: 0.5            # m/s, v_r of the circle and the line
  radius: 1.0           # m, circle
  size: 1.5             # m, figure eight x = A sin(W t), y = (A/2) sin(2 W t)
  period: 20.0          # s, figure eight, W = 2 pi / period
  heading: 0.0          # rad, the line's initial heading
  step_time: 5.0        # s, the line's heading step ...
  step: 0.5             # rad, ... of this size, |step| < pi

initial:                # the robot's pose minus the reference's at t = 0 (world frame)
  dx: -0.3              # m
  dy: 0.2               # m
  dtheta: 0.3           # rad

measurement:            # omega_i = A_i cos(nu_i t + phi_i) on each channel's error
  amplitude: [0.01, 0.01]
  frequency: [2.0, 3.0]
  phase: [0.0, 0.0]
  c1: [0.01, 0.01]      # |omega_i| <= c1_i
  c2: [0.01, 0.01]      # |I^{alpha_m} omega_i| <= c2_i
  rule: trapezoid       # of the sampled I^{alpha_m} omega: rectangle or trapezoid

controller:             # u_i = Sat_L(beta_bar_i (D^alpha e~_i + delta_i e~_i)), e~ = e - I^alpha omega
  alpha: 0.5            # in (0, 1); beta_bar h^(1-alpha) / Gamma(2-alpha) < 1 keeps the sampled loop smooth
  delta: [5.0, 5.0]
  beta_bar: [8.0, 12.0] # above the thresholds u_max / (delta eps) = 5.6 / 7.6
  epsilon: 0.05         # eps of the channel regions
  lateral_gain: 1.0     # c of sigma = e3 + atan(c e2), 1/m

actuator:
  saturation: tanh      # Sat_L of the corrective inputs: none, tanh, arctan or clip
  level: [1.5, 2.5]     # L_v (m/s), L_w (rad/s)
  v_max: 2.5            # m/s, the robot's limits the run is judged against
  w_max: 3.5            # rad/s

bounds:                 # the operating region the a-priori u_max assume
  e1_max: 0.4           # m
  e2_max: 0.4           # m

claims:
  position_band: 0.1    # m: |p_r - p| enters this band by the deadline and stays
  heading_band: 0.1     # rad: |e3| likewise
  deadline: 10.0        # s

simulation:
  h: 1.0e-3             # sampling period, s
  T: 20.0               # s
  history: auto         # of the FOGPSS operators: direct, fft, soe or auto
  adaptive: false       # refused: the wmr loop is only sampled, at the fixed period h
                        # (docs/wmr.md, "Adaptive steps")
  rtol: 1.0e-6          # adaptive: relative tolerance, in [1e-14, 1)
  atol: 1.0e-9          # adaptive: absolute tolerance, > 0
