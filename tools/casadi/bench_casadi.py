#!/usr/bin/env python3
"""CasADi reference solves of the onboard MPC's optimal-control problem.

Usage:  python bench_casadi.py INSTANCES.json [--repeats K] [--json]

The problem is the one docs/mpc.md defines, with the drag off:

* state x = [p(3), q(4) (w, x, y, z), v(3)], input u = [T, wx, wy, wz];
* x_{k+1} = F(x_k, u_k) = normalise_q(RK4(x_k, u_k, dt)): one classic RK4 step
  per stage, then the quaternion is divided by its norm;
* cost J = sum_k [l_k(x_k) + l^u_k(u_k) + beta(u_k)] + s_N l_N(x_N) with the
  contour/lag position split, velocity, tilt/yaw attitude, input tracking and
  the cubic bound penalty beta.

How it is posed here (the choices a CasADi user would make, not the firmware's):

* Multiple shooting: the decision vector is [X_0, U_0, X_1, U_1, ..., X_N]
  (interleaved per stage), with equality constraints X_0 = x0 and
  X_{k+1} = F(X_k, U_k).
* Bounds are SOFT, exactly as in the firmware: the cubic penalty beta is part of
  the cost and the NLP has no bounds on any variable (lbx/ubx are +-inf).
* The tangent t^ and the 0.1 m/s fallback depend on the reference only, so they
  are evaluated in numpy per instance and enter as a per-stage 3x3 position
  weight W_k = w_c I + (w_l - w_c) t^ t^T (or w_c I when ||v_ref|| < 0.1 m/s),
  a parameter like x0 and the references (p_ref, v_ref, q_ref, u_ref).
  Weights, bounds, mass, g, dt and N are constants baked into the NLP.
* Solver "ipopt": IPOPT with its defaults (exact Hessian, MUMPS), run to
  convergence.
* Solver "sqp1": CasADi's sqpmethod with max_iter 1, i.e. one SQP iteration (a
  real-time iteration), full step (no line search), QP solver qrqp (CasADi's
  own active-set solver). The Hessian is the Gauss-Newton one: every residual
  of the cost is affine in (X, U) (the attitude error q_ref* (x) q is linear
  in q), so the Hessian of J itself is the Gauss-Newton matrix plus the exact,
  positive semidefinite Hessian of the cubic penalty; what it drops is the
  dynamics' curvature (the lam_g term). It is passed to sqpmethod as its
  hess_lag function. Hitting the iteration limit is the expected outcome
  (return_status "Maximum_Iterations_Exceeded").
  Note that sqpmethod evaluates f, g and their Jacobians once more at the new
  iterate before it stops, so a "one-iteration" solve costs two first-order
  evaluations, one Hessian and one QP.
* Both are warm-started from the instance's u_warm and its rollout from x0
  (computed with a CasADi Function of F); multipliers start at zero.
* Timing: time.perf_counter() around the solver call alone (arguments are
  prepared beforehand), every instance, --repeats times, after one untimed
  warm-up call per solver. CasADi's own t_wall_total is read from stats().

Reported per solver: median, p90 and min wall time per solve [us] over all
instances and repeats, the median of stats()["t_wall_total"] [us], the median
iteration count. Per instance (lists in file order): "costs", the final J (the
NLP objective at the returned point); "rollout_costs", J re-evaluated on the
rollout of the returned inputs from x0 (these agree for IPOPT; the sqp1 iterate
need not be dynamically feasible after one step); "u0", the first input;
"instance_median_us", "instance_iterations", "return_status". "warm_costs" is
J of the warm start (u_warm and its rollout).

Exit codes: 0 ok, 2 bad input (missing file, missing field, wrong lengths),
1 solver failure.
"""

import argparse
import contextlib
import json
import math
import os
import sys
import time

import casadi as ca
import numpy as np

NX = 10
NU = 4
SLOW_REF_MPS = 0.1  # below this reference speed the position cost is isotropic


# --------------------------------------------------------------------------- input


class InputError(Exception):
    """Bad instance file; the message names the file and the field."""


def _field(obj, key, where):
    if not isinstance(obj, dict):
        raise InputError(f"{where}: expected an object")
    if key not in obj:
        raise InputError(f"{where}.{key}: missing field" if where else f"{key}: missing field")
    return obj[key]


def _number(value, where):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"{where}: expected a number, got {json.dumps(value)[:40]}")
    value = float(value)
    if not math.isfinite(value):
        raise InputError(f"{where}: not a finite number")
    return value


def _vector(value, n, where):
    if not isinstance(value, list):
        raise InputError(f"{where}: expected an array of {n} numbers")
    if len(value) != n:
        raise InputError(f"{where}: expected {n} numbers, got {len(value)}")
    return np.array([_number(v, f"{where}[{i}]") for i, v in enumerate(value)])


def _matrix(value, rows, cols, where):
    if not isinstance(value, list):
        raise InputError(f"{where}: expected an array of {rows} arrays of {cols} numbers")
    if len(value) != rows:
        raise InputError(f"{where}: expected {rows} rows, got {len(value)}")
    return np.array([_vector(r, cols, f"{where}[{i}]") for i, r in enumerate(value)])


def load_instances(path):
    """Read and validate an instance file (format of docs/mpc.md)."""
    try:
        with open(path, encoding="utf-8") as fh:
            doc = json.load(fh)
    except FileNotFoundError:
        raise InputError("file not found") from None
    except OSError as err:
        raise InputError(f"cannot read: {err.strerror}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise InputError(f"not valid JSON: {err}") from None
    if not isinstance(doc, dict):
        raise InputError("top level: expected an object")

    model = _field(doc, "model", "")
    mass = _number(_field(model, "mass_kg", "model"), "model.mass_kg")
    g = _number(_field(model, "gravity_mps2", "model"), "model.gravity_mps2")
    dt = _number(_field(model, "dt_s", "model"), "model.dt_s")
    horizon = _field(model, "horizon", "model")
    if isinstance(horizon, bool) or not isinstance(horizon, int) or horizon < 1:
        raise InputError("model.horizon: expected a positive integer")
    if mass <= 0:
        raise InputError("model.mass_kg: must be > 0")
    if dt <= 0:
        raise InputError("model.dt_s: must be > 0")

    w = _field(doc, "weights", "")
    weights = {}
    for key in ("contour", "lag", "velocity", "tilt", "yaw", "thrust", "terminal_scale",
                "bound_penalty"):
        weights[key] = _number(_field(w, key, "weights"), f"weights.{key}")
    weights["rate"] = _vector(_field(w, "rate", "weights"), 3, "weights.rate")
    for key, val in weights.items():
        if np.any(np.asarray(val) < 0):
            raise InputError(f"weights.{key}: must be >= 0")

    b = _field(doc, "bounds", "")
    bounds = {
        "thrust_min_n": _number(_field(b, "thrust_min_n", "bounds"), "bounds.thrust_min_n"),
        "thrust_max_n": _number(_field(b, "thrust_max_n", "bounds"), "bounds.thrust_max_n"),
        "rate_max_radps": _vector(_field(b, "rate_max_radps", "bounds"), 3,
                                  "bounds.rate_max_radps"),
    }
    if bounds["thrust_min_n"] > bounds["thrust_max_n"]:
        raise InputError("bounds.thrust_min_n: greater than bounds.thrust_max_n")
    if np.any(bounds["rate_max_radps"] < 0):
        raise InputError("bounds.rate_max_radps: must be >= 0")

    raw = _field(doc, "instances", "")
    if not isinstance(raw, list) or not raw:
        raise InputError("instances: expected a non-empty array")
    n = horizon
    instances = []
    for i, inst in enumerate(raw):
        at = f"instances[{i}]"
        parsed = {
            "x0": _vector(_field(inst, "x0", at), NX, f"{at}.x0"),
            "p_ref": _matrix(_field(inst, "p_ref", at), n + 1, 3, f"{at}.p_ref"),
            "v_ref": _matrix(_field(inst, "v_ref", at), n + 1, 3, f"{at}.v_ref"),
            "q_ref": _matrix(_field(inst, "q_ref", at), n + 1, 4, f"{at}.q_ref"),
            "u_ref": _matrix(_field(inst, "u_ref", at), n, NU, f"{at}.u_ref"),
            "u_warm": _matrix(_field(inst, "u_warm", at), n, NU, f"{at}.u_warm"),
        }
        if np.linalg.norm(parsed["x0"][3:7]) == 0:
            raise InputError(f"{at}.x0: quaternion part is zero")
        instances.append(parsed)

    return {
        "source": doc.get("source", ""),
        "mass": mass, "g": g, "dt": dt, "N": n,
        "weights": weights, "bounds": bounds, "instances": instances,
    }


# --------------------------------------------------------------------------- model


def quat_mul(a, b):
    """Hamilton product of (w, x, y, z) quaternions given as 4-element sequences."""
    aw, ax, ay, az = a[0], a[1], a[2], a[3]
    bw, bx, by, bz = b[0], b[1], b[2], b[3]
    return [
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ]


def continuous_dynamics(x, u, mass, g):
    """xdot for the drag-free model of docs/mpc.md (CasADi SX in and out)."""
    q = [x[3], x[4], x[5], x[6]]
    v = x[7:10]
    thrust = u[0]
    qdot = quat_mul(q, [0, u[1], u[2], u[3]])
    qw, qx, qy, qz = q
    z_b = ca.vertcat(2 * (qx * qz + qw * qy),
                     2 * (qy * qz - qw * qx),
                     qw * qw - qx * qx - qy * qy + qz * qz)
    vdot = z_b * thrust / mass - ca.vertcat(0, 0, g)
    return ca.vertcat(v, 0.5 * ca.vertcat(*qdot), vdot)


def discrete_map(mass, g, dt):
    """F(x, u) = normalise_q(RK4(x, u, dt)) as a CasADi Function."""
    x = ca.SX.sym("x", NX)
    u = ca.SX.sym("u", NU)
    k1 = continuous_dynamics(x, u, mass, g)
    k2 = continuous_dynamics(x + 0.5 * dt * k1, u, mass, g)
    k3 = continuous_dynamics(x + 0.5 * dt * k2, u, mass, g)
    k4 = continuous_dynamics(x + dt * k3, u, mass, g)
    xn = x + (dt / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
    qn = xn[3:7] / ca.norm_2(xn[3:7])
    return ca.Function("F", [x, u], [ca.vertcat(xn[0:3], qn, xn[7:10])], ["x", "u"], ["x_next"])


def state_cost(x, p_ref, v_ref, q_ref, w_pos, wt):
    """l_k(x): contour/lag position (through W_k), velocity, tilt-first attitude."""
    e = x[0:3] - p_ref
    l_pos = ca.dot(e, ca.mtimes(w_pos, e))
    dv = x[7:10] - v_ref
    l_vel = wt["velocity"] * ca.dot(dv, dv)
    q_ref_conj = [q_ref[0], -q_ref[1], -q_ref[2], -q_ref[3]]
    q_e = quat_mul(q_ref_conj, [x[3], x[4], x[5], x[6]])
    l_att = wt["tilt"] * (q_e[1] ** 2 + q_e[2] ** 2) + wt["yaw"] * q_e[3] ** 2
    return l_pos + l_vel + l_att


def input_cost(u, u_ref, wt, bd):
    """l^u_k(u) + beta(u): input tracking plus the cubic bound penalty."""
    du = u - u_ref
    l_u = wt["thrust"] * du[0] ** 2
    for i in range(3):
        l_u += wt["rate"][i] * du[1 + i] ** 2
    u_max = [bd["thrust_max_n"]] + [float(r) for r in bd["rate_max_radps"]]
    u_min = [bd["thrust_min_n"]] + [-float(r) for r in bd["rate_max_radps"]]
    beta = 0
    for j in range(NU):
        beta += ca.fmax(0, u[j] - u_max[j]) ** 3 + ca.fmax(0, u_min[j] - u[j]) ** 3
    return l_u + wt["bound_penalty"] * beta


# Per-stage parameter block: p_ref(3), v_ref(3), q_ref(4), W (3x3, column-major).
STAGE_P = 3 + 3 + 4 + 9


def position_weight(v_ref, wt):
    """W = w_c I + (w_l - w_c) t t^T, or w_c I when the reference is slow."""
    speed = float(np.linalg.norm(v_ref))
    w = wt["contour"] * np.eye(3)
    if speed >= SLOW_REF_MPS:
        t = np.asarray(v_ref) / speed
        w = w + (wt["lag"] - wt["contour"]) * np.outer(t, t)
    return w


class Ocp:
    """The multiple-shooting NLP, built once per instance file."""

    def __init__(self, prob):
        self.prob = prob
        n = prob["N"]
        wt, bd = prob["weights"], prob["bounds"]
        self.N = n
        self.F = discrete_map(prob["mass"], prob["g"], prob["dt"])
        # Rollout x_0..x_N of an input sequence, as one Function (mapaccum of F).
        acc = self.F.mapaccum("F_acc", n)
        x0s = ca.SX.sym("x0", NX)
        us = ca.SX.sym("U", NU, n)
        self.rollout = ca.Function("rollout", [x0s, us], [ca.horzcat(x0s, acc(x0s, us))],
                                   ["x0", "U"], ["X"])

        # Parameters.
        p_x0 = ca.SX.sym("p_x0", NX)
        p_stage = ca.SX.sym("p_stage", STAGE_P, n + 1)
        p_uref = ca.SX.sym("p_uref", NU, n)
        self.np_ = NX + STAGE_P * (n + 1) + NU * n
        params = ca.veccat(p_x0, p_stage, p_uref)

        # Decision variables, interleaved: X_0, U_0, X_1, U_1, ..., X_N.
        xs = [ca.SX.sym(f"X{k}", NX) for k in range(n + 1)]
        us_ = [ca.SX.sym(f"U{k}", NU) for k in range(n)]
        parts = []
        for k in range(n):
            parts += [xs[k], us_[k]]
        parts.append(xs[n])
        w = ca.vertcat(*parts)
        self.nw = w.numel()
        # Index arrays to scatter/gather X and U in the interleaved vector.
        stride = NX + NU
        self.ix = np.array([k * stride + i for k in range(n + 1) for i in range(NX)])
        self.iu = np.array([k * stride + NX + i for k in range(n) for i in range(NU)])

        def stage_ref(k):
            col = p_stage[:, k]
            return col[0:3], col[3:6], col[6:10], ca.reshape(col[10:19], 3, 3)

        cost = 0
        for k in range(n):
            pr, vr, qr, wp = stage_ref(k)
            cost += state_cost(xs[k], pr, vr, qr, wp, wt)
            cost += input_cost(us_[k], p_uref[:, k], wt, bd)
        pr, vr, qr, wp = stage_ref(n)
        cost += wt["terminal_scale"] * state_cost(xs[n], pr, vr, qr, wp, wt)

        cons = [xs[0] - p_x0]
        for k in range(n):
            cons.append(xs[k + 1] - self.F(xs[k], us_[k]))
        g = ca.vertcat(*cons)
        self.ng = g.numel()

        self.nlp = {"x": w, "p": params, "f": cost, "g": g}
        self.cost_fn = ca.Function("J", [w, params], [cost], ["w", "p"], ["J"])

        # Gauss-Newton Hessian for sqpmethod: Hessian of the objective only (the
        # residuals are affine in w; the cubic penalty's Hessian is exact and PSD),
        # the dynamics' curvature lam_g^T d2g/dw2 is dropped.
        lam_f = ca.SX.sym("lam_f")
        lam_g = ca.SX.sym("lam_g", self.ng)
        hess_j, _ = ca.hessian(cost, w)
        self.hess_gn = ca.Function("hess_gn", [w, params, lam_f, lam_g], [lam_f * hess_j],
                                   ["x", "p", "lam_f", "lam_g"], ["hess"])

    def params(self, inst):
        """Numeric parameter vector for one instance (tangent split done here)."""
        n = self.N
        stage = np.zeros((STAGE_P, n + 1))
        for k in range(n + 1):
            stage[0:3, k] = inst["p_ref"][k]
            stage[3:6, k] = inst["v_ref"][k]
            stage[6:10, k] = inst["q_ref"][k]
            stage[10:19, k] = position_weight(inst["v_ref"][k], self.prob["weights"]) \
                .reshape(-1, order="F")
        # veccat stacks each symbol column-major.
        p = np.concatenate([inst["x0"], stage.reshape(-1, order="F"),
                            inst["u_ref"].T.reshape(-1, order="F")])
        assert p.size == self.np_
        return p

    def pack(self, x_traj, u_traj):
        """(N+1)x10 states and Nx4 inputs -> interleaved decision vector."""
        w = np.zeros(self.nw)
        w[self.ix] = np.asarray(x_traj).reshape(-1)
        w[self.iu] = np.asarray(u_traj).reshape(-1)
        return w

    def unpack(self, w):
        w = np.asarray(w).reshape(-1)
        return w[self.ix].reshape(self.N + 1, NX), w[self.iu].reshape(self.N, NU)

    def roll(self, x0, u_traj):
        """States x_0..x_N, shape (N+1, 10), from x0 and an N x 4 input sequence."""
        return np.array(self.rollout(x0, np.asarray(u_traj).T)).T

    def cost(self, x_traj, u_traj, p):
        return float(self.cost_fn(self.pack(x_traj, u_traj), p))


# --------------------------------------------------------------------------- solvers


def make_solvers(ocp):
    ipopt = ca.nlpsol("ipopt", "ipopt", ocp.nlp, {
        "ipopt.print_level": 0,
        "ipopt.sb": "yes",
        "print_time": False,
        "record_time": True,  # fills stats()["t_wall_total"]
    })
    sqp1 = ca.nlpsol("sqp1", "sqpmethod", ocp.nlp, {
        "max_iter": 1,
        "max_iter_ls": 0,  # full step: a real-time iteration
        "hess_lag": ocp.hess_gn,
        "qpsol": "qrqp",
        "qpsol_options": {"print_iter": False, "print_header": False, "print_info": False,
                          "error_on_fail": False},
        "print_time": False,
        "print_header": False,
        "print_iteration": False,
        "print_status": False,
        "error_on_fail": False,  # reaching max_iter is the expected outcome
        "record_time": True,
    })
    return {"ipopt": ipopt, "sqp1": sqp1}


ACCEPTED_STATUS = {
    "ipopt": {"Solve_Succeeded", "Solved_To_Acceptable_Level"},
    "sqp1": {"Maximum_Iterations_Exceeded", "Solve_Succeeded"},
}


def run(prob, repeats):
    ocp = Ocp(prob)
    solvers = make_solvers(ocp)
    zeros_g = ca.DM.zeros(ocp.ng)

    cases = []
    for inst in prob["instances"]:
        p = ocp.params(inst)
        x_warm = ocp.roll(inst["x0"], inst["u_warm"])
        w0 = ocp.pack(x_warm, inst["u_warm"])
        cases.append({
            "inst": inst,
            "p": p,
            "warm_cost": ocp.cost(x_warm, inst["u_warm"], p),
            "args": {"x0": ca.DM(w0), "p": ca.DM(p), "lbg": zeros_g, "ubg": zeros_g},
        })

    report = {"warm_costs": [c["warm_cost"] for c in cases], "solvers": {}}
    for name, solver in solvers.items():
        solver(**cases[0]["args"])  # untimed warm-up (first-call allocations)
        times, stat_times, iters, statuses = [], [], [], []
        per_inst = [[] for _ in cases]
        results = [None] * len(cases)
        for _ in range(repeats):
            for i, case in enumerate(cases):
                args = case["args"]
                t0 = time.perf_counter()
                res = solver(**args)
                t1 = time.perf_counter()
                st = solver.stats()
                times.append((t1 - t0) * 1e6)
                per_inst[i].append((t1 - t0) * 1e6)
                if "t_wall_total" in st:
                    stat_times.append(st["t_wall_total"] * 1e6)
                iters.append(st.get("iter_count", float("nan")))
                statuses.append(st.get("return_status", "?"))
                results[i] = res
        bad = sorted({s for s in statuses if s not in ACCEPTED_STATUS[name]})
        costs, rollout_costs, u0s = [], [], []
        for case, res in zip(cases, results):
            _, u_opt = ocp.unpack(res["x"])
            costs.append(float(res["f"]))
            x_roll = ocp.roll(case["inst"]["x0"], u_opt)
            rollout_costs.append(ocp.cost(x_roll, u_opt, case["p"]))
            u0s.append([float(v) for v in u_opt[0]])
        t = np.array(times)
        report["solvers"][name] = {
            "median_us": float(np.median(t)),
            "p90_us": float(np.percentile(t, 90)),
            "min_us": float(np.min(t)),
            "stats_t_wall_median_us": float(np.median(stat_times)) if stat_times else None,
            "iterations_median": float(np.median(iters)),
            "solves": len(times),
            "instance_median_us": [float(np.median(v)) for v in per_inst],
            "instance_iterations": iters[-len(cases):],
            "return_status": statuses[-len(cases):],
            "unexpected_status": bad,
            "costs": costs,
            "rollout_costs": rollout_costs,
            "u0": u0s,
        }
    return report


# --------------------------------------------------------------------------- output


def print_table(path, prob, report, repeats):
    n_inst = len(prob["instances"])
    print(f"CasADi {ca.__version__}: {path}: {n_inst} instance(s), N={prob['N']}, "
          f"{repeats} repeat(s), wall time per solve [us]")
    print(f"{'solver':<7} {'median':>10} {'p90':>10} {'min':>10} {'t_wall(st)':>11} {'iters':>6}")
    for name, s in report["solvers"].items():
        st = "-" if s["stats_t_wall_median_us"] is None else f"{s['stats_t_wall_median_us']:.1f}"
        print(f"{name:<7} {s['median_us']:>10.1f} {s['p90_us']:>10.1f} {s['min_us']:>10.1f} "
              f"{st:>11} {s['iterations_median']:>6g}")
    print()
    print(f"{'inst':>4} {'J warm':>12} {'J ipopt':>12} {'J sqp1':>12} {'J sqp1 roll':>12} "
          f"{'ipopt it':>8} {'ipopt us':>9} {'sqp1 us':>8}  ipopt u0 [T wx wy wz]")
    ip, sq = report["solvers"]["ipopt"], report["solvers"]["sqp1"]
    for i in range(n_inst):
        u0 = " ".join(f"{v:8.4f}" for v in ip["u0"][i])
        print(f"{i:>4} {report['warm_costs'][i]:>12.6g} {ip['costs'][i]:>12.6g} "
              f"{sq['costs'][i]:>12.6g} {sq['rollout_costs'][i]:>12.6g} "
              f"{ip['instance_iterations'][i]:>8g} {ip['instance_median_us'][i]:>9.0f} "
              f"{sq['instance_median_us'][i]:>8.0f}  {u0}")
    for name, s in report["solvers"].items():
        if s["unexpected_status"]:
            print(f"warning: {name}: unexpected return status {s['unexpected_status']}")


@contextlib.contextmanager
def stdout_to_stderr():
    """Send anything written to fd 1 (CasADi/IPOPT prints) to stderr meanwhile."""
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        os.dup2(2, 1)
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)


def main(argv=None):
    ap = argparse.ArgumentParser(description="Solve MPC instances with CasADi (IPOPT and "
                                             "one-iteration SQP) and time the solves.")
    ap.add_argument("instances", help="instance file in the format of docs/mpc.md")
    ap.add_argument("--repeats", type=int, default=5, help="timed solves per instance (5)")
    ap.add_argument("--json", action="store_true", help="one JSON object on stdout")
    args = ap.parse_args(argv)
    if args.repeats < 1:
        ap.error("--repeats must be >= 1")

    try:
        prob = load_instances(args.instances)
    except InputError as err:
        print(f"bench_casadi: {args.instances}: {err}", file=sys.stderr)
        return 2

    try:
        if args.json:
            with stdout_to_stderr():
                report = run(prob, args.repeats)
        else:
            report = run(prob, args.repeats)
    except RuntimeError as err:
        print(f"bench_casadi: {args.instances}: solver error: {err}", file=sys.stderr)
        return 1

    if args.json:
        out = {
            "casadi_version": ca.__version__,
            "file": args.instances,
            "horizon": prob["N"],
            "instances": len(prob["instances"]),
            "repeats": args.repeats,
            "warm_costs": report["warm_costs"],
            "solvers": report["solvers"],
        }
        json.dump(out, sys.stdout)
        sys.stdout.write("\n")
    else:
        print_table(args.instances, prob, report, args.repeats)
    bad = any(s["unexpected_status"] for s in report["solvers"].values())
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
