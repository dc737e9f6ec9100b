#!/usr/bin/env python3
"""How many pi2-implicit steps any mesh needs for an error of 1e-8 at T on relaxation
D^0.5 y = -y, y(0) = 1, T = 10 (docs/performance.md, "Adaptive step size and non-uniform
meshes"): the principal-error model of the hat rule against its optimum.

The hat rule's defect on an interval of length tau at s is -tau^3 f''(s) / 12; a defect at s
reaches y(T) with the weight w(s) = g(T - s), g(t) = t^(a-1) E_{a,a}(-t^a) = -y'(t) the
fundamental solution of D^a g = -g (the kernel (T - s)^(a-1) / Gamma(a) damped by the
equation). So error(T) = int w |f''| tau(s)^2 / 12 ds and N = int ds / tau(s); the mesh that
minimises N at a given error has tau ~ (w |f''|)^(-1/3) (Lagrange), giving
N_opt = (int (w |f''| / 12)^(1/3) ds)^(3/2) / sqrt(error). For a = 1/2, y = erfcx(sqrt t).

    python3 bench/adaptive_mesh_bound.py
"""
from mpmath import mp, erfc, exp, sqrt, quad, pi, mpf, gamma

mp.dps = 20
T, EPS, A = mpf(10), mpf('1e-8'), mpf('0.5')
PIECES = [0, 1e-6, 1e-3, 0.1, 1, 5, 9, 9.9, T]


def y(t):
    return exp(t) * erfc(sqrt(t))


def dy(t):  # y' = y - 1 / sqrt(pi t)
    return y(t) - 1 / sqrt(pi * t)


def ddy(t):
    return dy(t) + 1 / (2 * sqrt(pi) * t**1.5)


def damped(s):  # the influence of a defect at s on y(T)
    return -dy(T - s)


def kernel(s):  # the same without the equation's damping
    return 1 / sqrt(pi * (T - s))


def n_optimal(weight):
    integral = quad(lambda s: (weight(s) * abs(ddy(s)) / 12) ** (mpf(1) / 3), PIECES)
    return float(integral**1.5 / sqrt(EPS))


def n_graded(weight, r):  # t_n = T (n/N)^r: tau(s) = r T^(1/r) s^(1 - 1/r) / N
    integral = quad(lambda s: weight(s) * abs(ddy(s)) / 12 * (r * T ** (1 / r) * s ** (1 - 1 / r)) ** 2,
                    PIECES)
    return float(sqrt(integral / EPS))


def n_budget(beta):  # the adaptive controller: |defect| = tol Phi, phi = c s^-beta
    c = gamma(1 + A - beta) / (gamma(1 - beta) * T ** (A - beta))
    tau = lambda s: sqrt(12 * c * s**(-beta) / abs(ddy(s)))  # at tol = 1
    steps = quad(lambda s: 1 / tau(s), PIECES)
    error = quad(lambda s: damped(s) * abs(ddy(s)) / 12 * tau(s) ** 2, PIECES)
    return float(steps * sqrt(error / EPS)), float(error)


if __name__ == "__main__":
    print("optimal mesh for the error at T:      %6.0f steps" % n_optimal(damped))
    for r in (1.5, 2.0, 3.0):
        print("graded r = %.1f:                       %6.0f steps" % (r, n_graded(damped, r)))
    for beta in (0.0, 0.25, 0.5, 0.8):
        n, ratio = n_budget(mpf(beta))
        print("adaptive, budget s^-%.2f:             %6.0f steps (error at T = %.3f tol)" % (beta, n, ratio))
    print("optimal without the damping (kernel): %6.0f steps" % n_optimal(kernel))
