"""Checks of bench_casadi.py against an independent numpy model of docs/mpc.md.

Run with the casadi venv:  python -m unittest test_bench_casadi   (from tools/casadi/),
or with pytest if it is installed. Needs casadi and numpy only.
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import bench_casadi as bc  # noqa: E402

EXAMPLE = os.path.join(HERE, "example_instances.json")


# ----------------------------------------------------------- numpy model, written from the doc


def np_qmul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return np.array([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
                     w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2])


def np_rot(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def np_xdot(x, u, m, g):
    q = x[3:7]
    # The doc's z_b is the third column of R(q) for a unit q; for the RK4 stages (not
    # unit) it is the polynomial form, so use that rather than R(q)[:, 2].
    w, qx, qy, qz = q
    zb = np.array([2 * (qx * qz + w * qy), 2 * (qy * qz - w * qx), w * w - qx * qx - qy * qy + qz * qz])
    return np.concatenate([x[7:10], 0.5 * np_qmul(q, [0.0, *u[1:4]]),
                           zb * u[0] / m - np.array([0.0, 0.0, g])])


def np_step(x, u, m, g, dt):
    k1 = np_xdot(x, u, m, g)
    k2 = np_xdot(x + dt / 2 * k1, u, m, g)
    k3 = np_xdot(x + dt / 2 * k2, u, m, g)
    k4 = np_xdot(x + dt * k3, u, m, g)
    xn = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    xn[3:7] /= np.linalg.norm(xn[3:7])
    return xn


def np_cost(prob, inst, u_traj):
    """Single-shooting J(U): roll out from x0, then the doc's cost term by term."""
    wt, bd = prob["weights"], prob["bounds"]
    n = prob["N"]
    xs = [np.array(inst["x0"], dtype=float)]
    for k in range(n):
        xs.append(np_step(xs[-1], u_traj[k], prob["mass"], prob["g"], prob["dt"]))

    def l_state(k, x):
        e = x[0:3] - inst["p_ref"][k]
        vr = inst["v_ref"][k]
        if np.linalg.norm(vr) >= 0.1:
            t = vr / np.linalg.norm(vr)
            along = t @ e
            lp = wt["contour"] * np.sum((e - along * t) ** 2) + wt["lag"] * along ** 2
        else:
            lp = wt["contour"] * e @ e
        lv = wt["velocity"] * np.sum((x[7:10] - vr) ** 2)
        qr = inst["q_ref"][k]
        qe = np_qmul([qr[0], -qr[1], -qr[2], -qr[3]], x[3:7])
        la = wt["tilt"] * (qe[1] ** 2 + qe[2] ** 2) + wt["yaw"] * qe[3] ** 2
        return lp + lv + la

    umax = np.array([bd["thrust_max_n"], *bd["rate_max_radps"]])
    umin = np.array([bd["thrust_min_n"], *(-np.asarray(bd["rate_max_radps"]))])
    j = 0.0
    for k in range(n):
        u, ur = u_traj[k], inst["u_ref"][k]
        j += l_state(k, xs[k])
        j += wt["thrust"] * (u[0] - ur[0]) ** 2 + np.sum(np.asarray(wt["rate"]) * (u[1:] - ur[1:]) ** 2)
        j += wt["bound_penalty"] * np.sum(np.maximum(0, u - umax) ** 3 + np.maximum(0, umin - u) ** 3)
    j += wt["terminal_scale"] * l_state(n, xs[n])
    return j, np.array(xs)


class ModelTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.prob = bc.load_instances(EXAMPLE)
        cls.ocp = bc.Ocp(cls.prob)

    def test_discrete_map_matches_numpy(self):
        rng = np.random.default_rng(1)
        p = self.prob
        for _ in range(20):
            q = rng.normal(size=4)
            x = np.concatenate([rng.normal(size=3), q / np.linalg.norm(q), rng.normal(size=3)])
            u = np.array([rng.uniform(0, 20), *rng.normal(scale=3, size=3)])
            got = np.array(self.ocp.F(x, u)).ravel()
            want = np_step(x, u, p["mass"], p["g"], p["dt"])
            np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)

    def test_cost_matches_numpy_on_rollouts(self):
        rng = np.random.default_rng(2)
        for inst in self.prob["instances"]:
            for scale in (0.0, 0.5, 30.0):  # 30: inputs far outside the bounds
                u = inst["u_warm"] + rng.normal(scale=scale, size=inst["u_warm"].shape)
                want, xs_np = np_cost(self.prob, inst, u)
                xs = self.ocp.roll(inst["x0"], u)
                np.testing.assert_allclose(xs, xs_np, rtol=1e-10, atol=1e-10)
                got = self.ocp.cost(xs, u, self.ocp.params(inst))
                self.assertAlmostEqual(got, want, delta=1e-9 * max(1.0, abs(want)))

    def test_ipopt_optimum_is_stationary_and_improves_on_the_warm_start(self):
        solver = bc.make_solvers(self.ocp)["ipopt"]
        for i, inst in enumerate(self.prob["instances"]):
            p = self.ocp.params(inst)
            xw = self.ocp.roll(inst["x0"], inst["u_warm"])
            res = solver(x0=self.ocp.pack(xw, inst["u_warm"]), p=p, lbg=0, ubg=0)
            self.assertEqual(solver.stats()["return_status"], "Solve_Succeeded")
            _, u = self.ocp.unpack(res["x"])
            j_opt, _ = np_cost(self.prob, inst, u)
            j_warm, _ = np_cost(self.prob, inst, inst["u_warm"])
            self.assertAlmostEqual(float(res["f"]), j_opt, delta=1e-6 * max(1.0, j_opt))
            self.assertLessEqual(j_opt, j_warm)
            # Central-difference gradient of the single-shooting numpy cost: ~0 at the optimum.
            h = 1e-6
            grad = np.zeros(u.size)
            flat = u.reshape(-1)
            for j in range(flat.size):
                up, dn = flat.copy(), flat.copy()
                up[j] += h
                dn[j] -= h
                grad[j] = (np_cost(self.prob, inst, up.reshape(u.shape))[0]
                           - np_cost(self.prob, inst, dn.reshape(u.shape))[0]) / (2 * h)
            g_norm = np.linalg.norm(grad)
            self.assertLess(g_norm, 1e-3 * max(1.0, j_opt), f"instance {i}: |grad J| = {g_norm}")
            # And: no random nudge of the inputs lowers the numpy cost.
            rng = np.random.default_rng(i)
            for _ in range(5):
                d = rng.normal(scale=1e-3, size=u.shape)
                self.assertGreaterEqual(np_cost(self.prob, inst, u + d)[0], j_opt - 1e-9 * j_opt)

    def test_hover_thrust_corrects_upward(self):
        solver = bc.make_solvers(self.ocp)["ipopt"]
        inst = self.prob["instances"][0]  # starts 0.3 m below the hover point
        xw = self.ocp.roll(inst["x0"], inst["u_warm"])
        res = solver(x0=self.ocp.pack(xw, inst["u_warm"]), p=self.ocp.params(inst), lbg=0, ubg=0)
        _, u = self.ocp.unpack(res["x"])
        mg = self.prob["mass"] * self.prob["g"]
        self.assertGreater(u[0, 0], mg)
        self.assertLess(u[0, 0], self.prob["bounds"]["thrust_max_n"])
        np.testing.assert_allclose(u[0, 1:], 0.0, atol=1e-6)


def run_cli(*args):
    return subprocess.run([sys.executable, os.path.join(HERE, "bench_casadi.py"), *args],
                          capture_output=True, text=True, timeout=600)


class CliTest(unittest.TestCase):
    def test_json_output_is_one_object(self):
        r = run_cli(EXAMPLE, "--repeats", "1", "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        out = json.loads(r.stdout)
        self.assertEqual(set(out["solvers"]), {"ipopt", "sqp1"})
        for s in out["solvers"].values():
            for key in ("median_us", "p90_us", "min_us", "stats_t_wall_median_us",
                        "iterations_median", "costs", "u0"):
                self.assertIn(key, s)
            self.assertEqual(len(s["costs"]), 3)
            self.assertEqual([len(u) for u in s["u0"]], [4, 4, 4])
        self.assertEqual(out["solvers"]["sqp1"]["iterations_median"], 1)
        self.assertTrue(all(st == "Solve_Succeeded" for st in out["solvers"]["ipopt"]["return_status"]))

    def test_bad_input_exits_2_naming_file_and_field(self):
        with open(EXAMPLE, encoding="utf-8") as fh:
            good = json.load(fh)
        cases = []
        d = json.loads(json.dumps(good))
        del d["weights"]["yaw"]
        cases.append((d, "weights.yaw"))
        d = json.loads(json.dumps(good))
        d["instances"][1]["q_ref"].pop()
        cases.append((d, "instances[1].q_ref"))
        d = json.loads(json.dumps(good))
        d["instances"][2]["u_warm"][3] = [1, 2, 3]
        cases.append((d, "instances[2].u_warm[3]"))
        d = json.loads(json.dumps(good))
        d["model"]["horizon"] = "20"
        cases.append((d, "model.horizon"))
        with tempfile.TemporaryDirectory() as tmp:
            for doc, field in cases:
                path = os.path.join(tmp, "bad.json")
                with open(path, "w", encoding="utf-8") as fh:
                    json.dump(doc, fh)
                r = run_cli(path, "--json")
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertIn(path, r.stderr)
                self.assertIn(field, r.stderr)
                self.assertEqual(r.stdout, "")
            missing = os.path.join(tmp, "nope.json")
            r = run_cli(missing)
            self.assertEqual(r.returncode, 2)
            self.assertIn(missing, r.stderr)
            self.assertIn("not found", r.stderr)


if __name__ == "__main__":
    unittest.main()
