#!/usr/bin/python3
"""The reference of examples/trade_stem_in_current.sh: the planar inextensible elastica of the
upright reference stem (xmlcases/stem_in_current.xml) in a uniform current, flow-normal drag
q0 cos^2(theta) plus net buoyancy, by shooting on the tip angle (RK4 from the free tip to the
clamp, bisection), the method of tests/hydro/elastica.hpp. Writes OUT.csv with the rows
time_s,x_m,z_m (one row: the tip at rest, relative to the clamp at the origin).
Usage: elastica_reference.py OUT.csv [--speed U] [--cd CD]"""
import argparse
import math

p = argparse.ArgumentParser()
p.add_argument("out")
p.add_argument("--speed", type=float, default=0.1)
p.add_argument("--cd", type=float, default=1.95)
a = p.parse_args()

L, D, E, RHO_S, RHO, G = 0.25, 0.01, 0.82e6, 290.0, 1000.0, 9.81
EI = E * math.pi * D**4 / 64
A = math.pi * D**2 / 4
q0 = 0.5 * RHO * a.cd * D * a.speed**2
fz = (RHO - RHO_S) * A * G  # net buoyancy per length, up


def rate(y):
    th, m, fx_, fz_ = y[0], y[1], y[2], y[3]
    c, s = math.cos(th), math.sin(th)
    qx, qz = q0 * c**3, -q0 * c * c * s + fz
    return (m / EI, -(c * fx_ - s * fz_), -qx, -qz, s, c)


def shoot(theta_tip, steps=2000):
    y = [theta_tip, 0.0, 0.0, 0.0, 0.0, 0.0]
    h = -L / steps
    for _ in range(steps):
        k1 = rate(y)
        k2 = rate([y[i] + 0.5 * h * k1[i] for i in range(6)])
        k3 = rate([y[i] + 0.5 * h * k2[i] for i in range(6)])
        k4 = rate([y[i] + h * k3[i] for i in range(6)])
        y = [y[i] + h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]) for i in range(6)]
    return y


lo, hi = 0.0, math.pi / 2
glo = shoot(lo)[0]
for _ in range(60):
    mid = 0.5 * (lo + hi)
    gm = shoot(mid)[0]
    if (gm < 0) == (glo < 0):
        lo, glo = mid, gm
    else:
        hi = mid
y = shoot(0.5 * (lo + hi))
with open(a.out, "w") as f:
    f.write("time_s,x_m,z_m\n")
    f.write(f"0,{-y[4]!r},{-y[5]!r}\n")
print(f"elastica: tip ({-y[4]:.6f}, {-y[5]:.6f}) m, clamp angle error {abs(y[0]):.1e} rad")
