//! [`Vehicle`]: the flight stack and its parameter table, as one thing the endpoint commands.
//!
//! The control loop applies the parameter table once per tick, atomically: [`Vehicle::tick`] takes a
//! [`ParamSnapshot`](cyb_params::ParamSnapshot) and, when its version differs from the one last
//! applied, retunes the stack from it (between solves and ticks, never inside one). A change the
//! stack refuses is reported and the previous tuning stays.

use cyb_core::scheduler::{FlightStack, StackConfig, StackError};
use cyb_core::time::TimeUs;
use cyb_core::trajectory::feasibility::FeasibilityLimits;
use cyb_core::types::RotorCommands;
use cyb_core::vehicle::VehicleParams;
use cyb_params::{Conflict, ParamTable};

/// What applying a new parameter version did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Applied {
    /// Nothing new.
    Unchanged,
    /// The stack was retuned (and switched, when the controller selection changed).
    Retuned,
    /// The stack refused; the named field or variant kept its previous value.
    Refused(&'static str),
}

/// The core field a conflict names.
fn conflict_field(c: &Conflict) -> &'static str {
    match c {
        Conflict::Indi(e) => e.field,
        Conflict::Allocation(e) => e.field,
        Conflict::NotCompiled { name, .. } => name,
    }
}

/// The flight stack and its parameters (module docs).
pub struct Vehicle {
    stack: FlightStack,
    params: ParamTable,
    /// The stack configuration the table's values are laid over (its fields the table lacks).
    base: StackConfig,
    applied_version: u32,
    /// What the last application refused, until the endpoint says it.
    unreported: Option<&'static str>,
}

impl Vehicle {
    /// A vehicle on `params` (whose defaults come from `vehicle`), with the controllers the table
    /// selects.
    pub fn new(vehicle: VehicleParams, params: ParamTable) -> Result<Self, StackError> {
        Self::with_base_config(vehicle, params, StackConfig::default())
    }

    /// [`Vehicle::new`] with the table's values laid over `base` rather than
    /// `StackConfig::default()`: the fields the table does not hold (`emulate_solve_delay`,
    /// `spatial_sampler`) are `base`'s, now and at every retune. The SITL turns
    /// `emulate_solve_delay` on this way, to hold each MPC command back by `MPC_SOLVE_US`.
    pub fn with_base_config(
        vehicle: VehicleParams,
        params: ParamTable,
        base: StackConfig,
    ) -> Result<Self, StackError> {
        let snap = params.snapshot();
        // The table refuses sets that break the INDI or allocation configuration, so its snapshot
        // always builds.
        let config = snap.stack_config_over(base).map_err(|e| StackError::Refused(conflict_field(&e)))?;
        let stack = FlightStack::new(vehicle, config, snap.selection())?;
        Ok(Self { stack, applied_version: snap.version(), params, base, unreported: None })
    }

    /// A vehicle around a stack its host built and configured itself (`cyb-sitl fly`, whose
    /// options may set what no parameter holds). `params` is the record of that configuration: it
    /// is applied over `base` only after it changes, so until then the stack flies exactly as
    /// built.
    pub fn from_stack(stack: FlightStack, params: ParamTable, base: StackConfig) -> Self {
        Self { stack, applied_version: params.version(), params, base, unreported: None }
    }

    /// Applies the parameter table if it changed since the last tick, then runs the stack.
    pub fn tick(&mut self, now: TimeUs) -> (RotorCommands, Applied) {
        let applied = self.apply_params();
        (self.stack.tick(now), applied)
    }

    /// Applies the table now if its version is new (module docs). The selection is switched first,
    /// then the tuning; a refusal of either leaves the stack as it was (the table refuses values the
    /// core's validators or this build would refuse, so that is a defect, reported, not a path). A
    /// refusal is kept for [`Vehicle::take_refusal`], so whoever ticks the vehicle, the endpoint
    /// says it.
    pub fn apply_params(&mut self) -> Applied {
        let applied = self.apply_new_version();
        if let Applied::Refused(what) = applied {
            self.unreported = Some(what);
        }
        applied
    }

    /// The last refusal not yet reported, once.
    pub fn take_refusal(&mut self) -> Option<&'static str> {
        self.unreported.take()
    }

    fn apply_new_version(&mut self) -> Applied {
        let snap = self.params.snapshot();
        if snap.version() == self.applied_version {
            return Applied::Unchanged;
        }
        self.applied_version = snap.version();
        let config = match snap.stack_config_over(self.base) {
            Ok(c) => c,
            Err(e) => return Applied::Refused(conflict_field(&e)),
        };
        let sel = snap.selection();
        let before = self.stack.selection();
        if (sel.outer, sel.inner) != (before.outer, before.inner)
            && let Err(e) = self.stack.select(sel.outer, sel.inner)
        {
            return Applied::Refused(match e {
                StackError::NotCompiled(n) | StackError::Refused(n) => n,
                StackError::Allocation(_) => "allocation",
            });
        }
        if let Err(field) = self.stack.retune(&config) {
            // Undo the switch, so the stack stays as one consistent configuration.
            if self.stack.select(before.outer, before.inner).is_err() {
                return Applied::Refused("the tuning, and undoing the controller switch");
            }
            return Applied::Refused(field);
        }
        Applied::Retuned
    }

    /// The limits uploaded trajectories are checked against.
    pub fn feasibility_limits(&self) -> FeasibilityLimits {
        self.params.snapshot().feasibility_limits()
    }

    /// The flight stack.
    pub fn stack(&self) -> &FlightStack {
        &self.stack
    }
    /// The flight stack, for sensor input and commands.
    pub fn stack_mut(&mut self) -> &mut FlightStack {
        &mut self.stack
    }
    /// The parameter table.
    pub fn params(&self) -> &ParamTable {
        &self.params
    }
    /// The parameter table, for sets (applied at the next tick).
    pub fn params_mut(&mut self) -> &mut ParamTable {
        &mut self.params
    }
}
