//! The MPC solver against independent references: a dense KKT solve of the linear-quadratic problem,
//! finite differences of its own cost, and convergence on the nonlinear quadrotor problem.

use cyb_core::control::mpc::layout::{MatXU, MatXX, NU, NX, Q, V};
use cyb_core::control::mpc::{
    Cost, Dynamics, InputBounds, InputVec, LinearDynamics, PositionCost, QuadrotorModel, Rk4Quadrotor,
    SolveStatus, Solver, SolverSettings, StageQuadratic, StageReference, StateJacobianShape, StateVec,
    TerminalQuadratic, TrackingCost, TrackingWeights,
};
use cyb_core::vehicle::{GRAVITY_MPS2, VehicleParams};
use nalgebra::{DMatrix, DVector, Vector3, Vector4};

const N: usize = 20;

/// A deterministic stream of numbers in [−1, 1).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
    }
}

/// `ℓ_k = (x − x_r,k)ᵀ Q (x − x_r,k) + (u − u_r,k)ᵀ R (u − u_r,k)`, terminal `(x − x_r,N)ᵀ Q_N (x − x_r,N)`.
struct Quadratic {
    q: MatXX,
    r: nalgebra::Matrix4<f32>,
    q_n: MatXX,
    x_ref: Vec<StateVec>,
    u_ref: Vec<InputVec>,
}

impl Cost for Quadratic {
    fn stage(&self, k: usize, x: &StateVec, u: &InputVec) -> f32 {
        let (dx, du) = (x - self.x_ref[k], u - self.u_ref[k]);
        dx.dot(&(self.q * dx)) + du.dot(&(self.r * du))
    }
    fn terminal(&self, k: usize, x: &StateVec) -> f32 {
        let dx = x - self.x_ref[k];
        dx.dot(&(self.q_n * dx))
    }
    fn quadratize_stage(&self, k: usize, x: &StateVec, u: &InputVec, out: &mut StageQuadratic) {
        out.gx = self.q * (x - self.x_ref[k]) * 2.0;
        out.gu = self.r * (u - self.u_ref[k]) * 2.0;
        out.hxx = self.q * 2.0;
        out.huu = self.r * 2.0;
        out.hux.fill(0.0);
    }
    fn quadratize_terminal(&self, k: usize, x: &StateVec, out: &mut TerminalQuadratic) {
        out.gx = self.q_n * (x - self.x_ref[k]) * 2.0;
        out.hxx = self.q_n * 2.0;
    }
}

/// A random linear-quadratic problem; with `shape = Quadrotor` its `A` has the quadrotor's zero
/// blocks and identity `∂p⁺/∂p`, so the solver takes its structured Riccati products.
fn linear_problem(seed: u64, shape: StateJacobianShape) -> (LinearDynamics, Quadratic, StateVec) {
    let mut rng = Lcg(seed);
    let mut a = MatXX::identity() + MatXX::from_fn(|_, _| 0.08 * rng.next());
    if shape == StateJacobianShape::Quadrotor {
        let (p, v) = (0..3, V..V + 3);
        for i in 0..NX {
            for j in 0..NX {
                let q_row = (Q..Q + 4).contains(&i);
                let zero = (p.contains(&j) && i != j) || (q_row && v.contains(&j));
                if zero {
                    a[(i, j)] = 0.0;
                }
            }
        }
        for i in p {
            a[(i, i)] = 1.0;
        }
    }
    let b = MatXU::from_fn(|_, _| 0.3 * rng.next());
    let c = StateVec::from_fn(|_, _| 0.05 * rng.next());
    let q = MatXX::from_diagonal(&StateVec::from_fn(|_, _| 1.5 + rng.next()));
    let r = nalgebra::Matrix4::from_diagonal(&InputVec::from_fn(|_, _| 0.6 + 0.5 * rng.next()));
    let q_n = q * 3.0;
    let x_ref = (0..=N).map(|_| StateVec::from_fn(|_, _| rng.next())).collect();
    let u_ref = (0..N).map(|_| InputVec::from_fn(|_, _| rng.next())).collect();
    let x0 = StateVec::from_fn(|_, _| rng.next());
    (LinearDynamics { a, b, c, shape }, Quadratic { q, r, q_n, x_ref, u_ref }, x0)
}

fn wide_bounds() -> InputBounds {
    InputBounds { lower: InputVec::repeat(-1e3), upper: InputVec::repeat(1e3) }
}

/// The equality-constrained QP `min ½ zᵀ H z + gᵀ z  s.t.  C z = d` over `z = [u_0, x_1, …, u_{N−1}, x_N]`,
/// solved densely in f64 through its KKT system.
fn dense_kkt_solve(
    dynamics: &LinearDynamics,
    cost: &Quadratic,
    x0: &StateVec,
) -> (Vec<InputVec>, Vec<StateVec>) {
    let nz = N * (NU + NX);
    let (u_at, x_at) = (|k: usize| k * (NU + NX), |k: usize| k * (NU + NX) + NU); // x_at(k) is x_{k+1}
    let f64m = |m: f32| m as f64;
    let mut h = DMatrix::<f64>::zeros(nz, nz);
    let mut g = DVector::<f64>::zeros(nz);
    for k in 0..N {
        for i in 0..NU {
            for j in 0..NU {
                h[(u_at(k) + i, u_at(k) + j)] = 2.0 * f64m(cost.r[(i, j)]);
            }
            g[u_at(k) + i] = -2.0 * f64m((cost.r * cost.u_ref[k])[i]);
        }
        let qk = if k + 1 == N { &cost.q_n } else { &cost.q };
        for i in 0..NX {
            for j in 0..NX {
                h[(x_at(k) + i, x_at(k) + j)] = 2.0 * f64m(qk[(i, j)]);
            }
            g[x_at(k) + i] = -2.0 * f64m((qk * cost.x_ref[k + 1])[i]);
        }
    }
    let nc = N * NX;
    let mut c = DMatrix::<f64>::zeros(nc, nz);
    let mut d = DVector::<f64>::zeros(nc);
    for k in 0..N {
        for i in 0..NX {
            c[(k * NX + i, x_at(k) + i)] = 1.0;
            for j in 0..NU {
                c[(k * NX + i, u_at(k) + j)] = -f64m(dynamics.b[(i, j)]);
            }
            if k > 0 {
                for j in 0..NX {
                    c[(k * NX + i, x_at(k - 1) + j)] = -f64m(dynamics.a[(i, j)]);
                }
            }
            d[k * NX + i] = f64m(dynamics.c[i]) + if k == 0 { f64m((dynamics.a * x0)[i]) } else { 0.0 };
        }
    }
    let mut kkt = DMatrix::<f64>::zeros(nz + nc, nz + nc);
    kkt.view_mut((0, 0), (nz, nz)).copy_from(&h);
    kkt.view_mut((nz, 0), (nc, nz)).copy_from(&c);
    kkt.view_mut((0, nz), (nz, nc)).copy_from(&c.transpose());
    let mut rhs = DVector::<f64>::zeros(nz + nc);
    rhs.rows_mut(0, nz).copy_from(&(-g));
    rhs.rows_mut(nz, nc).copy_from(&d);
    let sol = kkt.lu().solve(&rhs).expect("the KKT system is regular");
    let us = (0..N).map(|k| InputVec::from_fn(|i, _| sol[u_at(k) + i] as f32)).collect();
    let xs = (0..N).map(|k| StateVec::from_fn(|i, _| sol[x_at(k) + i] as f32)).collect();
    (us, xs)
}

#[test]
fn linear_quadratic_solution_equals_the_dense_kkt_solution() {
    for (seed, shape) in [
        (1, StateJacobianShape::Dense),
        (2, StateJacobianShape::Dense),
        (3, StateJacobianShape::Quadrotor),
        (4, StateJacobianShape::Quadrotor),
    ] {
        let (dynamics, cost, x0) = linear_problem(seed, shape);
        let settings =
            SolverSettings { bounds: wide_bounds(), regularization: 0.0, ..SolverSettings::default() };
        let mut solver = Solver::<N>::new(settings).unwrap();
        let report = solver.solve(&x0, &dynamics, &cost);
        assert!(report.status.is_usable(), "{report:?}");
        let (us, xs) = dense_kkt_solve(&dynamics, &cost, &x0);
        let sol = solver.solution();
        let mut worst = 0.0f32;
        for k in 0..N {
            worst = worst.max((sol.u[k] - us[k]).amax()).max((sol.x[k] - xs[k]).amax());
        }
        assert!(worst < 1e-4, "seed {seed}: largest difference to the dense KKT solution {worst:e}");
        // A second iteration from the optimum has nothing left to do.
        let again = solver.solve(&x0, &dynamics, &cost);
        assert!(again.kkt < 1e-3, "{again:?}");
    }
}

#[test]
fn kkt_residual_is_the_gradient_of_the_reduced_cost() {
    let (dynamics, cost, x0) = linear_problem(7, StateJacobianShape::Dense);
    let settings = SolverSettings { bounds: wide_bounds(), ..SolverSettings::default() };
    let mut solver = Solver::<N>::new(settings).unwrap();
    solver.set_inputs(|k| InputVec::repeat(0.1 * k as f32));
    let total = |u: &[InputVec]| {
        let mut x = x0;
        let mut j = 0.0f64;
        for (k, uk) in u.iter().enumerate() {
            j += cost.stage(k, &x, uk) as f64;
            x = dynamics.step(&x, uk);
        }
        j + cost.terminal(N, &x) as f64
    };
    let u0: Vec<InputVec> = solver.solution().u.to_vec();
    let mut largest = 0.0f64;
    for k in 0..N {
        for j in 0..NU {
            let (mut up, mut um) = (u0.clone(), u0.clone());
            up[k][j] += 1e-2;
            um[k][j] -= 1e-2;
            largest = largest.max(((total(&up) - total(&um)) / 2e-2).abs());
        }
    }
    let report = solver.solve(&x0, &dynamics, &cost);
    assert!(
        ((report.kkt as f64) - largest).abs() < 1e-2 * largest.max(1.0),
        "KKT {} against finite differences {largest}",
        report.kkt
    );
}

/// Weights of moderate stiffness, fixed here so the tests do not move with the tuned defaults.
fn moderate_weights() -> TrackingWeights {
    TrackingWeights {
        contour: 200.0,
        lag: 20.0,
        velocity: 2.0,
        tilt: 20.0,
        yaw: 2.0,
        thrust: 0.05,
        rate: Vector3::new(0.5, 0.5, 0.2),
        terminal_scale: 5.0,
    }
}

fn hover_reference(at: Vector3<f32>, mass: f32) -> StageReference {
    StageReference {
        position_m: at,
        velocity_mps: Vector3::zeros(),
        attitude_wxyz: Vector4::new(1.0, 0.0, 0.0, 0.0),
        input: InputVec::new(mass * GRAVITY_MPS2, 0.0, 0.0, 0.0),
    }
}

fn displaced_state() -> StateVec {
    let mut x = StateVec::zeros();
    x.copy_from_slice(&[0.2, -0.15, 0.85, 0.99, 0.05, -0.06, 0.05, 0.5, 0.3, -0.2]);
    let n = x.fixed_rows::<4>(Q).norm();
    x.fixed_rows_mut::<4>(Q).unscale_mut(n);
    x
}

#[test]
fn iterations_converge_on_the_nonlinear_quadrotor_problem() {
    let vehicle = VehicleParams::default();
    let dynamics = Rk4Quadrotor { model: QuadrotorModel::of_vehicle(&vehicle, true), dt_s: 0.05 };
    let mut cost = TrackingCost::<N>::new(PositionCost::Contour, moderate_weights());
    let target = hover_reference(Vector3::new(0.0, 0.0, 1.0), vehicle.mass_kg);
    cost.set_references(N, |_| target);
    let x0 = displaced_state();

    let settings = SolverSettings { max_iterations: 30, kkt_tolerance: 1e-2, ..SolverSettings::default() };
    let mut solver = Solver::<N>::new(settings).unwrap();
    solver.set_inputs(|_| target.input);
    let report = solver.solve(&x0, &dynamics, &cost);
    assert_eq!(report.status, SolveStatus::Converged, "{report:?}");
    assert!(report.cost < 0.5 * report.initial_cost && report.iterations > 3, "{report:?}");
    let converged = report.cost;

    // Real-time iterations from a cold start, one per call on the same problem, reach the same
    // optimum (not monotonically: a full step may overshoot into the bound penalty first).
    let mut rti = Solver::<N>::new(SolverSettings::default()).unwrap();
    rti.set_inputs(|_| target.input);
    let mut costs = Vec::new();
    for _ in 0..12 {
        costs.push(rti.solve(&x0, &dynamics, &cost).cost);
    }
    assert!(
        (costs[11] - converged).abs() < 1e-4 * converged.max(1.0),
        "RTI costs {costs:?} against {converged}"
    );
    // The plan brings the vehicle back towards the reference.
    let last = rti.solution().state(N);
    assert!((last.fixed_rows::<3>(0) - Vector3::new(0.0, 0.0, 1.0)).norm() < 0.2, "{last:?}");
    assert!(last.fixed_rows::<3>(V).norm() < 0.5);
}

#[test]
fn bounds_hold_and_bad_input_keeps_the_plan() {
    let vehicle = VehicleParams::default();
    let dynamics = Rk4Quadrotor { model: QuadrotorModel::of_vehicle(&vehicle, false), dt_s: 0.05 };
    let mut cost = TrackingCost::<N>::new(PositionCost::Contour, moderate_weights());
    // A target 30 m up: the thrust wants far more than the bound.
    let target = hover_reference(Vector3::new(0.0, 0.0, 30.0), vehicle.mass_kg);
    cost.set_references(N, |_| target);
    let settings = SolverSettings::default();
    let mut solver = Solver::<N>::new(settings).unwrap();
    solver.set_inputs(|_| target.input);
    let x0 = displaced_state();
    for _ in 0..5 {
        assert!(solver.solve(&x0, &dynamics, &cost).status.is_usable());
    }
    let b = &settings.bounds;
    for u in &solver.solution().u {
        for j in 0..NU {
            assert!(u[j] >= b.lower[j] && u[j] <= b.upper[j], "{u:?}");
        }
    }
    assert!(
        solver.solution().u[0][0] > 0.9 * b.upper[0],
        "full thrust to climb: {:?}",
        solver.solution().u[0]
    );

    let kept = solver.solution().u;
    let mut bad = x0;
    bad[0] = f32::NAN;
    let report = solver.solve(&bad, &dynamics, &cost);
    assert_eq!(report.status, SolveStatus::NonFinite);
    assert_eq!(solver.solution().u, kept);
    // A finite state whose rollout overflows f32 fails inside the iteration, and still keeps it.
    let mut wild = x0;
    wild[V] = 1e20;
    let report = solver.solve(&wild, &dynamics, &cost);
    assert_eq!(report.status, SolveStatus::NonFinite);
    assert_eq!(solver.solution().u, kept);
}

#[test]
fn shift_moves_the_plan_by_fractional_stages() {
    let mut solver = Solver::<N>::new(SolverSettings::default()).unwrap();
    solver.set_inputs(|k| InputVec::repeat(k as f32));
    solver.shift(0.25, &InputVec::repeat(100.0));
    let u = &solver.solution().u;
    assert!((u[0][0] - 0.25).abs() < 1e-6 && (u[10][2] - 10.25).abs() < 1e-5);
    assert!((u[N - 1][0] - (19.0 + 0.25 * (100.0 - 19.0))).abs() < 1e-4, "{:?}", u[N - 1]);
    // Settings with a shorter horizon solve fewer stages; a bad one is refused and changes nothing.
    let mut s = *solver.settings();
    s.horizon = 0;
    assert_eq!(solver.set_settings(s).unwrap_err().field, "horizon");
    s.horizon = 8;
    solver.set_settings(s).unwrap();
    assert_eq!(solver.solution().horizon, 8);
}
