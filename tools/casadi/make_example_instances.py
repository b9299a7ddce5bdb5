#!/usr/bin/env python3
"""Write example_instances.json: three synthetic instances for bench_casadi.py.

Usage:  python make_example_instances.py [OUT.json]   (default: example_instances.json
        beside this script)

0. hover at (0, 0, 1), starting 0.3 m below it at rest; u_ref = (m g, 0, 0, 0);
1. a circle of radius 2 m at 1.5 rad/s, 1.5 m up, sampled every dt from t = 0, with
   flatness-consistent references: T_ref = m ||a + g e_z||, body z along a + g e_z,
   yaw 0, and omega_ref the body rate that carries q_ref[k] to q_ref[k+1] in one dt
   (forward difference through the quaternion log, exact for a constant rate over
   the step); the start is 0.1 m off the reference in x and y;
2. a vertical climb whose reference thrust is 50 N, above the 48 N bound, so the
   cubic penalty is active at the reference; it starts at rest, so stage 0 takes
   the slow-reference (isotropic) position cost.

u_warm = u_ref everywhere. Only numpy is needed.
"""

import json
import os
import sys

import numpy as np

MASS = 0.6
G = 9.81
DT = 0.05
N = 20

HEADER = {
    "source": "synthetic, written by tools/casadi/make_example_instances.py "
              "(hover, circle r=2 m at 1.5 rad/s, climb with T_ref above the bound)",
    "model": {"mass_kg": MASS, "gravity_mps2": G, "dt_s": DT, "horizon": N},
    "weights": {"contour": 200.0, "lag": 20.0, "velocity": 2.0, "tilt": 20.0, "yaw": 2.0,
                "thrust": 0.05, "rate": [0.5, 0.5, 0.2], "terminal_scale": 5.0,
                "bound_penalty": 1000.0},
    "bounds": {"thrust_min_n": 0.5, "thrust_max_n": 48.0, "rate_max_radps": [10.0, 10.0, 6.0]},
}


def quat_mul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ])


def quat_from_matrix(r):
    """Unit quaternion (w, x, y, z), w >= 0, of a rotation matrix (body -> world)."""
    tr = np.trace(r)
    if tr > 0:
        s = 2.0 * np.sqrt(1.0 + tr)
        q = [0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * np.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        q = [(r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s]
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * np.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        q = [(r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        q = [(r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s]
    q = np.array(q)
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


def attitude_for(acc, yaw=0.0):
    """q with body z along acc + g e_z and the given yaw; also the thrust m ||acc + g e_z||."""
    f = np.asarray(acc, dtype=float) + np.array([0.0, 0.0, G])
    thrust = MASS * np.linalg.norm(f)
    z_b = f / np.linalg.norm(f)
    x_c = np.array([np.cos(yaw), np.sin(yaw), 0.0])
    y_b = np.cross(z_b, x_c)
    y_b /= np.linalg.norm(y_b)
    x_b = np.cross(y_b, z_b)
    return quat_from_matrix(np.column_stack([x_b, y_b, z_b])), thrust


def body_rate(q0, q1, dt):
    """Constant body rate w with q1 = q0 (x) exp((0, w) dt / 2)."""
    d = quat_mul(np.array([q0[0], -q0[1], -q0[2], -q0[3]]), q1)
    if d[0] < 0:
        d = -d
    s = np.linalg.norm(d[1:])
    if s < 1e-15:
        return np.zeros(3)
    return 2.0 * np.arctan2(s, d[0]) / dt * d[1:] / s


def flat_refs(pos, vel, acc):
    """References from flat outputs sampled at k = 0..N (arrays of shape (N+1, 3))."""
    qs, ts = [], []
    for a in acc:
        q, t = attitude_for(a)
        qs.append(q)
        ts.append(t)
    u_ref = [[ts[k], *body_rate(qs[k], qs[k + 1], DT)] for k in range(N)]
    return {"p_ref": pos, "v_ref": vel, "q_ref": np.array(qs), "u_ref": np.array(u_ref)}


def hover():
    pos = np.tile([0.0, 0.0, 1.0], (N + 1, 1))
    vel = np.zeros((N + 1, 3))
    refs = flat_refs(pos, vel, np.zeros((N + 1, 3)))
    x0 = np.array([0.0, 0.0, 0.7, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    return x0, refs


def circle(radius=2.0, rate=1.5, height=1.5):
    t = DT * np.arange(N + 1)
    c, s = np.cos(rate * t), np.sin(rate * t)
    pos = np.column_stack([radius * c, radius * s, np.full_like(t, height)])
    vel = np.column_stack([-radius * rate * s, radius * rate * c, np.zeros_like(t)])
    acc = np.column_stack([-radius * rate ** 2 * c, -radius * rate ** 2 * s, np.zeros_like(t)])
    refs = flat_refs(pos, vel, acc)
    x0 = np.concatenate([pos[0] + [0.1, -0.1, 0.0], refs["q_ref"][0], vel[0]])
    return x0, refs


def climb(thrust_ref=50.0, z0=1.0):
    a_z = thrust_ref / MASS - G
    t = DT * np.arange(N + 1)
    pos = np.column_stack([np.zeros_like(t), np.zeros_like(t), z0 + 0.5 * a_z * t ** 2])
    vel = np.column_stack([np.zeros_like(t), np.zeros_like(t), a_z * t])
    acc = np.tile([0.0, 0.0, a_z], (N + 1, 1))
    refs = flat_refs(pos, vel, acc)
    x0 = np.array([0.0, 0.0, z0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    return x0, refs


def instance(x0, refs):
    r = lambda a: [[round(float(v), 12) for v in row] for row in a]  # noqa: E731
    return {
        "x0": [round(float(v), 12) for v in x0],
        "p_ref": r(refs["p_ref"]),
        "v_ref": r(refs["v_ref"]),
        "q_ref": r(refs["q_ref"]),
        "u_ref": r(refs["u_ref"]),
        "u_warm": r(refs["u_ref"]),
    }


def dump(doc):
    """JSON with one vector per line, readable and diffable."""
    lines = ["{"]
    for key in ("source", "model", "weights", "bounds"):
        lines.append(f"  {json.dumps(key)}: {json.dumps(doc[key])},")
    lines.append('  "instances": [')
    for i, inst in enumerate(doc["instances"]):
        lines.append("    {")
        keys = list(inst)
        for j, key in enumerate(keys):
            val = inst[key]
            end = "," if j + 1 < len(keys) else ""
            if val and isinstance(val[0], list):
                rows = ",\n        ".join(json.dumps(row) for row in val)
                lines.append(f"      {json.dumps(key)}: [\n        {rows}\n      ]{end}")
            else:
                lines.append(f"      {json.dumps(key)}: {json.dumps(val)}{end}")
        lines.append("    }" + ("," if i + 1 < len(doc["instances"]) else ""))
    lines.append("  ]")
    lines.append("}")
    return "\n".join(lines) + "\n"


def main(argv):
    out = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)),
                                                     "example_instances.json")
    doc = dict(HEADER)
    doc["instances"] = [instance(*hover()), instance(*circle()), instance(*climb())]
    json.loads(dump(doc))  # self-check
    with open(out, "w", encoding="utf-8") as fh:
        fh.write(dump(doc))
    print(f"wrote {out}")


if __name__ == "__main__":
    main(sys.argv)
