//! MPC problem-instance files (`tools/mpc-instances/*.json`; the format is in `docs/mpc.md`): written
//! by `cyb-mpc-instances` from a SITL flight, read by the host benchmark (and, in the same format, by
//! the CasADi benchmark and the Cortex-M7 counter).

use cyb_core::control::mpc::MAX_HORIZON;
use cyb_core::control::mpc::layout::{InputVec, NX, StateVec};
use cyb_core::control::mpc::{
    DragModel, InputBounds, PositionCost, QuadrotorModel, Rk4Quadrotor, SolverSettings, StageReference,
    TrackingCost, TrackingWeights,
};
use cyb_core::control::outer::MpcProblem;
use nalgebra::{Vector3, Vector4};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The prediction model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelSpec {
    /// Mass [kg].
    pub mass_kg: f32,
    /// Gravity [m/s²].
    pub gravity_mps2: f32,
    /// Stage length [s].
    pub dt_s: f32,
    /// Stages.
    pub horizon: usize,
    /// Drag terms, when the model has them (the CasADi side poses the drag-free problem only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drag: Option<DragSpec>,
}

/// Drag coefficients of the model (see `docs/mpc.md`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DragSpec {
    /// Rotor drag, body x and y [N/(m/s)/(rad/s)].
    pub rotor_drag_coeff: [f32; 2],
    /// Body drag, body x, y, z [N/(m/s)²].
    pub body_drag_coeff: [f32; 3],
    /// Thrust coefficient of one rotor [N·s²].
    pub thrust_coeff: f32,
    /// Rotors.
    pub rotor_count: f32,
}

/// The cost weights.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeightSpec {
    /// `w_c`.
    pub contour: f32,
    /// `w_l`.
    pub lag: f32,
    /// `w_v`.
    pub velocity: f32,
    /// `w_tilt`.
    pub tilt: f32,
    /// `w_yaw`.
    pub yaw: f32,
    /// `w_T`.
    pub thrust: f32,
    /// `w_ω`.
    pub rate: [f32; 3],
    /// `s_N`.
    pub terminal_scale: f32,
    /// `w_b`.
    pub bound_penalty: f32,
}

/// Input bounds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BoundSpec {
    /// Thrust lower bound [N].
    pub thrust_min_n: f32,
    /// Thrust upper bound [N].
    pub thrust_max_n: f32,
    /// Body-rate bounds, symmetric [rad/s].
    pub rate_max_radps: [f32; 3],
}

/// One problem.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Instance {
    /// Initial state.
    pub x0: Vec<f32>,
    /// Reference positions, stages `0 ..= N`.
    pub p_ref: Vec<[f32; 3]>,
    /// Reference velocities.
    pub v_ref: Vec<[f32; 3]>,
    /// Reference attitudes `(w, x, y, z)`.
    pub q_ref: Vec<[f32; 4]>,
    /// Reference inputs, stages `0 .. N`.
    pub u_ref: Vec<[f32; 4]>,
    /// The warm start.
    pub u_warm: Vec<[f32; 4]>,
}

/// A whole instance file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InstanceFile {
    /// How the instances were recorded.
    pub source: String,
    /// `contour` (MPCTC) or `quadratic` (NMPC).
    #[serde(default = "contour_name")]
    pub position_cost: String,
    /// The model.
    pub model: ModelSpec,
    /// The weights.
    pub weights: WeightSpec,
    /// The bounds the cubic penalty acts on (the only bounds of the CasADi problem).
    pub bounds: BoundSpec,
    /// The bounds the onboard forward sweep clamps to (wider than `bounds` by the penalty margin).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clamp_bounds: Option<BoundSpec>,
    /// The problems.
    pub instances: Vec<Instance>,
}

fn contour_name() -> String {
    "contour".to_string()
}

fn bounds_of(b: &InputBounds) -> BoundSpec {
    BoundSpec {
        thrust_min_n: b.lower[0],
        thrust_max_n: b.upper[0],
        rate_max_radps: [b.upper[1], b.upper[2], b.upper[3]],
    }
}

fn input_bounds(b: &BoundSpec) -> InputBounds {
    let r = b.rate_max_radps;
    InputBounds {
        lower: InputVec::new(b.thrust_min_n, -r[0], -r[1], -r[2]),
        upper: InputVec::new(b.thrust_max_n, r[0], r[1], r[2]),
    }
}

impl InstanceFile {
    /// The file for `problems`, solved with `dynamics`, `cost` and `settings`.
    pub fn from_problems(
        source: &str,
        problems: &[MpcProblem],
        dynamics: &Rk4Quadrotor,
        cost: &TrackingCost<MAX_HORIZON>,
        settings: &SolverSettings,
    ) -> Self {
        let w = cost.weights();
        let drag = dynamics.model.drag.map(|d| DragSpec {
            rotor_drag_coeff: d.rotor_drag_coeff,
            body_drag_coeff: d.body_drag_coeff.into(),
            thrust_coeff: d.thrust_coeff,
            rotor_count: d.rotor_count,
        });
        let instances = problems
            .iter()
            .map(|p| {
                let h = p.horizon;
                let refs = &p.references[..=h];
                Instance {
                    x0: p.x0.iter().copied().collect(),
                    p_ref: refs.iter().map(|r| r.position_m.into()).collect(),
                    v_ref: refs.iter().map(|r| r.velocity_mps.into()).collect(),
                    q_ref: refs.iter().map(|r| r.attitude_wxyz.into()).collect(),
                    u_ref: refs[..h].iter().map(|r| r.input.into()).collect(),
                    u_warm: p.warm_inputs[..h].iter().map(|u| (*u).into()).collect(),
                }
            })
            .collect();
        InstanceFile {
            source: source.to_string(),
            position_cost: match cost.mode() {
                PositionCost::Contour => "contour".into(),
                PositionCost::Quadratic => "quadratic".into(),
            },
            model: ModelSpec {
                mass_kg: dynamics.model.mass_kg,
                gravity_mps2: cyb_core::vehicle::GRAVITY_MPS2,
                dt_s: dynamics.dt_s,
                horizon: settings.horizon,
                drag,
            },
            weights: WeightSpec {
                contour: w.contour,
                lag: w.lag,
                velocity: w.velocity,
                tilt: w.tilt,
                yaw: w.yaw,
                thrust: w.thrust,
                rate: w.rate.into(),
                terminal_scale: w.terminal_scale,
                bound_penalty: settings.bound_penalty,
            },
            bounds: bounds_of(&settings.penalty_bounds()),
            clamp_bounds: Some(bounds_of(&settings.bounds)),
            instances,
        }
    }

    /// Reads and checks a file; the error names the file and what is wrong.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let file: InstanceFile =
            serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        file.check().map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(file)
    }

    fn check(&self) -> Result<(), String> {
        let n = self.model.horizon;
        if n == 0 || n > MAX_HORIZON {
            return Err(format!("model.horizon {n}: must be 1 to 20"));
        }
        for (i, inst) in self.instances.iter().enumerate() {
            let lens = [
                ("x0", inst.x0.len(), NX),
                ("p_ref", inst.p_ref.len(), n + 1),
                ("v_ref", inst.v_ref.len(), n + 1),
                ("q_ref", inst.q_ref.len(), n + 1),
                ("u_ref", inst.u_ref.len(), n),
                ("u_warm", inst.u_warm.len(), n),
            ];
            for (field, got, want) in lens {
                if got != want {
                    return Err(format!("instances[{i}].{field}: {got} entries, expected {want}"));
                }
            }
        }
        if self.instances.is_empty() {
            return Err("instances: empty".into());
        }
        Ok(())
    }

    /// The model, as the onboard solver poses it.
    pub fn dynamics(&self) -> Rk4Quadrotor {
        let drag = self.model.drag.as_ref().map(|d| DragModel {
            rotor_drag_coeff: d.rotor_drag_coeff,
            body_drag_coeff: Vector3::from(d.body_drag_coeff),
            thrust_coeff: d.thrust_coeff,
            rotor_count: d.rotor_count,
        });
        Rk4Quadrotor { model: QuadrotorModel { mass_kg: self.model.mass_kg, drag }, dt_s: self.model.dt_s }
    }

    /// The solver settings (clamping at `clamp_bounds`, penalising at `bounds`), with `horizon`
    /// stages and `iterations` iterations.
    pub fn settings(&self, horizon: usize, iterations: u8) -> SolverSettings {
        let penalty = input_bounds(&self.bounds);
        let clamp = self.clamp_bounds.as_ref().map_or(penalty, input_bounds);
        // The margin that puts the penalty bounds where the file has them (thrust's range decides).
        let range = clamp.upper[0] - clamp.lower[0];
        let margin =
            if range > 0.0 { ((penalty.lower[0] - clamp.lower[0]) / range).clamp(0.0, 0.49) } else { 0.0 };
        SolverSettings {
            horizon,
            dt_s: self.model.dt_s,
            max_iterations: iterations,
            bounds: clamp,
            penalty_margin: margin,
            bound_penalty: self.weights.bound_penalty,
            ..SolverSettings::default()
        }
    }

    /// The cost of instance `i` over its first `horizon` stages (the terminal at stage `horizon`).
    pub fn cost(&self, i: usize, horizon: usize) -> TrackingCost<MAX_HORIZON> {
        let w = &self.weights;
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
        let mode =
            if self.position_cost == "quadratic" { PositionCost::Quadratic } else { PositionCost::Contour };
        let mut cost = TrackingCost::new(mode, weights);
        let inst = &self.instances[i];
        cost.set_references(horizon, |k| StageReference {
            position_m: Vector3::from(inst.p_ref[k]),
            velocity_mps: Vector3::from(inst.v_ref[k]),
            attitude_wxyz: Vector4::from(inst.q_ref[k]),
            input: if k < inst.u_ref.len() { InputVec::from(inst.u_ref[k]) } else { InputVec::zeros() },
        });
        cost
    }

    /// `x0` of instance `i`.
    pub fn x0(&self, i: usize) -> StateVec {
        StateVec::from_iterator(self.instances[i].x0.iter().copied())
    }
    /// The warm start of instance `i`.
    pub fn warm(&self, i: usize, k: usize) -> InputVec {
        InputVec::from(self.instances[i].u_warm[k.min(self.instances[i].u_warm.len() - 1)])
    }
}
