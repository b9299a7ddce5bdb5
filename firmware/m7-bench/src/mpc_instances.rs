//! The MPC problem instances embedded at build time (`build.rs`), and how a problem is posed from
//! them: [`dynamics`], [`settings`], [`cost`], [`x0`] and [`warm`] mirror
//! `cyb_tools::mpc_instances::InstanceFile`'s methods of the same names line for line, so the
//! firmware solves the problems the host benchmark solves.

use cyb_core::control::mpc::{
    DragModel, InputBounds, InputVec, MAX_HORIZON, PositionCost, QuadrotorModel, Rk4Quadrotor,
    SolverSettings, StageReference, StateVec, TrackingCost, TrackingWeights,
};
use nalgebra::{Vector3, Vector4};

/// Drag coefficients of the model.
pub struct DragSpec {
    pub rotor_drag_coeff: [f32; 2],
    pub body_drag_coeff: [f32; 3],
    pub thrust_coeff: f32,
    pub rotor_count: f32,
}

/// The prediction model (the file's `gravity_mps2` is the core's constant and not read).
pub struct ModelSpec {
    pub mass_kg: f32,
    pub dt_s: f32,
    pub drag: Option<DragSpec>,
}

/// The cost weights.
pub struct WeightSpec {
    pub contour: f32,
    pub lag: f32,
    pub velocity: f32,
    pub tilt: f32,
    pub yaw: f32,
    pub thrust: f32,
    pub rate: [f32; 3],
    pub terminal_scale: f32,
    pub bound_penalty: f32,
}

/// Input bounds.
pub struct BoundSpec {
    pub thrust_min_n: f32,
    pub thrust_max_n: f32,
    pub rate_max_radps: [f32; 3],
}

/// The file's header.
pub struct InstanceFile {
    /// How the instances were recorded.
    pub source: &'static str,
    /// `position_cost` is `quadratic` (else contour, MPCTC's).
    pub quadratic: bool,
    pub model: ModelSpec,
    pub weights: WeightSpec,
    /// The bounds the cubic penalty acts on.
    pub bounds: BoundSpec,
    /// The bounds the forward sweep clamps to.
    pub clamp_bounds: Option<BoundSpec>,
}

/// One problem.
pub struct Instance {
    pub x0: [f32; 10],
    pub p_ref: [[f32; 3]; HORIZON + 1],
    pub v_ref: [[f32; 3]; HORIZON + 1],
    pub q_ref: [[f32; 4]; HORIZON + 1],
    pub u_ref: [[f32; 4]; HORIZON],
    pub u_warm: [[f32; 4]; HORIZON],
}

// `HORIZON`, `FILE` and `INSTANCES`.
include!(concat!(env!("OUT_DIR"), "/mpc_instances.rs"));

fn input_bounds(b: &BoundSpec) -> InputBounds {
    let r = b.rate_max_radps;
    InputBounds {
        lower: InputVec::new(b.thrust_min_n, -r[0], -r[1], -r[2]),
        upper: InputVec::new(b.thrust_max_n, r[0], r[1], r[2]),
    }
}

/// The model, as the onboard solver poses it.
pub fn dynamics() -> Rk4Quadrotor {
    let m = &FILE.model;
    let drag = m.drag.as_ref().map(|d| DragModel {
        rotor_drag_coeff: d.rotor_drag_coeff,
        body_drag_coeff: Vector3::from(d.body_drag_coeff),
        thrust_coeff: d.thrust_coeff,
        rotor_count: d.rotor_count,
    });
    Rk4Quadrotor { model: QuadrotorModel { mass_kg: m.mass_kg, drag }, dt_s: m.dt_s }
}

/// The solver settings (clamping at `clamp_bounds`, penalising at `bounds`), with `horizon` stages
/// and `iterations` iterations.
pub fn settings(horizon: usize, iterations: u8) -> SolverSettings {
    let penalty = input_bounds(&FILE.bounds);
    let clamp = FILE.clamp_bounds.as_ref().map_or(penalty, input_bounds);
    // The margin that puts the penalty bounds where the file has them (thrust's range decides).
    let range = clamp.upper[0] - clamp.lower[0];
    let margin =
        if range > 0.0 { ((penalty.lower[0] - clamp.lower[0]) / range).clamp(0.0, 0.49) } else { 0.0 };
    SolverSettings {
        horizon,
        dt_s: FILE.model.dt_s,
        max_iterations: iterations,
        bounds: clamp,
        penalty_margin: margin,
        bound_penalty: FILE.weights.bound_penalty,
        ..SolverSettings::default()
    }
}

/// Writes the cost of instance `i` over its first `horizon` stages (the terminal at stage `horizon`)
/// into `cost`.
pub fn cost(cost: &mut TrackingCost<MAX_HORIZON>, i: usize, horizon: usize) {
    let w = &FILE.weights;
    let weights = TrackingWeights {
        contour: w.contour,
        lag: w.lag,
        velocity: w.velocity,
        tilt: w.tilt,
        yaw: w.yaw,
        thrust: w.thrust,
        rate: Vector3::from(w.rate),
        terminal_scale: w.terminal_scale,
    };
    let mode = if FILE.quadratic { PositionCost::Quadratic } else { PositionCost::Contour };
    *cost = TrackingCost::new(mode, weights);
    let inst = &INSTANCES[i];
    cost.set_references(horizon, |k| StageReference {
        position_m: Vector3::from(inst.p_ref[k]),
        velocity_mps: Vector3::from(inst.v_ref[k]),
        attitude_wxyz: Vector4::from(inst.q_ref[k]),
        input: if k < inst.u_ref.len() { InputVec::from(inst.u_ref[k]) } else { InputVec::zeros() },
    });
}

/// `x0` of instance `i`.
pub fn x0(i: usize) -> StateVec {
    StateVec::from_iterator(INSTANCES[i].x0.iter().copied())
}

/// The warm start of instance `i`.
pub fn warm(i: usize, k: usize) -> InputVec {
    InputVec::from(INSTANCES[i].u_warm[k.min(INSTANCES[i].u_warm.len() - 1)])
}
