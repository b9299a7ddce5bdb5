//! `cyb-footprint-stack`: the baseline image, the flight stack alone.
//!
//! At reset it builds a [`FlightStack`] for the reference vehicle from the parameter table's
//! snapshot (its `stack_config()` and `selection()`, what `Vehicle::new` builds), moves it into a
//! static, then loops: read the clock, feed every sensor, tick, write the rotor commands. The
//! snapshot passes through `black_box`, so the selection is run-time data, as when the table is
//! loaded from flash, and every compiled-in controller and estimator stays in the image; the table
//! itself is a temporary of the start-up code.
//!
//! Linked only to be measured by `cyb-footprint` (crate docs); a host build is a stub `main`.
//!
//! [`FlightStack`]: cyb_core::scheduler::FlightStack

#![cfg_attr(target_arch = "arm", no_std, no_main)]

#[cfg(not(target_arch = "arm"))]
fn main() {
    eprintln!(
        "cyb-footprint-stack is Cortex-M7 firmware, linked only to be measured: run \
         `cargo run --release -p cyb-tools --bin cyb-footprint`"
    );
    std::process::exit(2);
}

#[cfg(target_arch = "arm")]
mod firmware {
    use core::hint::black_box;
    use cortex_m_rt::entry;
    use cyb_core::scheduler::FlightStack;
    use cyb_core::vehicle::VehicleParams;
    use cyb_footprint_fw::sensor_feed::SensorFeed;
    use cyb_footprint_fw::{halt, motor_out};
    use cyb_params::ParamTable;

    #[entry]
    fn main() -> ! {
        let vehicle = black_box(VehicleParams::reference());
        let snap = black_box(ParamTable::new(&vehicle).snapshot());
        let Ok(config) = snap.stack_config() else { halt() };
        let Ok(stack) = FlightStack::new(vehicle, config, snap.selection()) else { halt() };
        // `None` only on a second call; `main` runs once.
        let Some(stack) = cortex_m::singleton!(: FlightStack = stack) else { halt() };

        let mut feed = SensorFeed::new();
        loop {
            let now = feed.clock();
            feed.feed(now, stack);
            motor_out::write(&stack.tick(now));
        }
    }
}
