# frode simulate lambda-tracking: the default configuration, every field documented
# (docs/lambda-tracking.md). Absent keys keep these defaults; a test holds this file equal
# to LambdaTrackingConfig{}.
#
#   plant       y' = a1 y + a2 z + gamma sin y + b u + d0 sin(nu_d t),   z' = -q z + y
#   law         u = -k e,  e = y - y_r
#   adaptation  D^alpha k = f(e, lambda) if |e| >= lambda, else 0      (the paper's (14))

plant:                      # relative degree one, minimum phase, high-frequency gain b > 0
  a1: 1.0                   # > 0: unstable without control
  a2: 1.0
  b: 2.0                    # > 0, unknown to the controller (only its sign is used)
  q: 2.0                    # > 0: the zero dynamics z' = -q z are stable (minimum phase)
  gamma: 0.5                # gamma sin y, globally Lipschitz
  disturbance: 0.2          # d0
  disturbance_frequency: 3.0

reference:                  # y_r = offset + amplitude sin(frequency t): bounded, bounded y_r'
  offset: 0.0
  amplitude: 1.0
  frequency: 1.0

initial:
  y: 1.0
  z: 0.0
  k: 0.0                    # >= 0; k'(0) = 0 when alpha > 1

adaptation:
  alpha: 0.8                # Caputo order of k in (0, 2); alpha = 1 is run beside it
  lambda: 0.1               # the band radius
  gain: 1000.0              # g of f
  law: ilchmann             # ilchmann: f = g (|e| - lambda)|e|; quadratic: f = g |e|^2

claims:
  deadline: 10.0            # s: |e| < lambda entered by then and kept to T
  growth_tolerance: 0.01    # k bounded: max k on [T/2, T] <= (1 + tol) max k on [0, T/2]

simulation:
  h: 1.0e-3
  T: 20.0
  scheme: abm               # any frode scheme (frode solve --help lists them)
  history: auto             # auto: the solver's choice (soe with adaptive), direct, fft, soe
  adaptive: false           # error-controlled steps (h is then not the step); schemes abm,
                            # pi1-explicit, pi1-implicit, pi2-implicit; history auto = soe
  rtol: 1.0e-6              # adaptive: relative tolerance, in [1e-14, 1)
  atol: 1.0e-9              # adaptive: absolute tolerance, > 0
