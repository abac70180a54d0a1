#!/usr/bin/env python3
"""Writes path.csv, the UR5's desired pose and twist for diagrams/ur5/pose_tracking.json.

The path starts at the pose of q0 (the diagram's parameter) and moves for 6 s:
  p_d(t) = p0 + r [cos(w t) - 1, sin(w t), 0.5 sin(w t)],  r = 0.1 m, w = 2 pi / 6 s,
  R_d(t) = Rz(a(t)) R0 Rx(b(t)),  a = 0.4 sin(w t), b = 0.5 sin(2 w t),
so omega_d = a' z + Rz(a) R0 x b' (base frame). Columns: t, x y z, qw qx qy qz (R_d's unit
quaternion, its sign kept continuous from row to row so that interpolating between rows is sound), vx vy vz, wx wy wz. R0, p0: the UR5's forward kinematics at q0 from UR's
DH table (the numbers of diagrams/robots/ur5.urdf). Run: python3 make_path.py > path.csv
"""
import math

Q0 = [0.3, -1.2, 1.5, -1.9, -1.5707963267948966, 0.2]
DH = [(0.089159, 0, math.pi / 2), (0, -0.425, 0), (0, -0.39225, 0),
      (0.10915, 0, math.pi / 2), (0.09465, 0, -math.pi / 2), (0.0823, 0, 0)]

def mul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(len(B))) for j in range(len(B[0]))] for i in range(len(A))]

def dh(theta, d, a, alpha):
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]]

def rz(a):
    return [[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]]

def rx(b):
    return [[1, 0, 0], [0, math.cos(b), -math.sin(b)], [0, math.sin(b), math.cos(b)]]

def quaternion(R):
    w = math.sqrt(max(0.0, 1 + R[0][0] + R[1][1] + R[2][2])) / 2
    x = math.copysign(math.sqrt(max(0.0, 1 + R[0][0] - R[1][1] - R[2][2])) / 2, R[2][1] - R[1][2])
    y = math.copysign(math.sqrt(max(0.0, 1 - R[0][0] + R[1][1] - R[2][2])) / 2, R[0][2] - R[2][0])
    z = math.copysign(math.sqrt(max(0.0, 1 - R[0][0] - R[1][1] + R[2][2])) / 2, R[1][0] - R[0][1])
    n = math.sqrt(w * w + x * x + y * y + z * z)
    return [w / n, x / n, y / n, z / n]

T = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
for q, (d, a, alpha) in zip(Q0, DH):
    T = mul(T, dh(q, d, a, alpha))
p0 = [T[i][3] for i in range(3)]
R0 = [row[:3] for row in T[:3]]

r, w, duration, dt = 0.1, 2 * math.pi / 6, 6.0, 0.01
print("t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz")
previous = None
for k in range(int(round(duration / dt)) + 1):
    t = k * dt
    p = [p0[0] + r * (math.cos(w * t) - 1), p0[1] + r * math.sin(w * t), p0[2] + 0.5 * r * math.sin(w * t)]
    v = [-r * w * math.sin(w * t), r * w * math.cos(w * t), 0.5 * r * w * math.cos(w * t)]
    a, da = 0.4 * math.sin(w * t), 0.4 * w * math.cos(w * t)
    b, db = 0.5 * math.sin(2 * w * t), w * math.cos(2 * w * t)
    Rd = mul(mul(rz(a), R0), rx(b))
    x_axis = [row[0] for row in mul(rz(a), R0)]
    omega = [db * x_axis[0], db * x_axis[1], da + db * x_axis[2]]
    quat = quaternion(Rd)
    if previous and sum(u * v for u, v in zip(quat, previous)) < 0:
        quat = [-c for c in quat]
    previous = quat
    row = [t] + p + quat + v + omega
    print(",".join("%.12g" % value for value in row))
