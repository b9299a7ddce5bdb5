//! `cyb-m7-bench`: Cortex-M7 instruction counts of flight-core operations, for QEMU's `mps2-an500`.
//!
//! Build with `cargo build --release -p cyb-m7-bench --target thumbv7em-none-eabihf` and run under
//! `qemu-system-arm -M mps2-an500 -cpu cortex-m7 -nographic -semihosting-config
//! enable=on,target=native -icount shift=0 -kernel <elf>`; `cyb-m7-count` does both and prints the
//! table. See [`counter`] for how instructions are counted.
//!
//! Output, over semihosting, one tab-separated record per line:
//!
//! ```text
//! calibration <iterations> <expected instructions> <measured instructions>
//! row <operation> <median> <min> <max> <faults>     (instructions per call)
//! instances <count> <source>                         (the embedded MPC instances)
//! horizon <N> <median> <min> <max> <faults>          (instructions per MPCTC solve, over the instances)
//! size <component> <type> <bytes>                    (`size_of` of a component's state on the target)
//! stack <bytes used> <bytes available>               (high-water mark of the painted stack)
//! done
//! ```
//!
//! On any other target (the workspace's host builds) this is a stub `main` that says so: the
//! firmware's dependencies are ARM-only, so a host build compiles nothing else.

#![cfg_attr(target_arch = "arm", no_std, no_main)]

#[cfg(target_arch = "arm")]
mod counter;
#[cfg(target_arch = "arm")]
mod estimator_ops;
#[cfg(target_arch = "arm")]
mod inner_ops;
#[cfg(target_arch = "arm")]
mod mpc_instances;
#[cfg(target_arch = "arm")]
mod mpc_ops;
#[cfg(target_arch = "arm")]
mod nn_ops;
#[cfg(target_arch = "arm")]
mod stack;

#[cfg(not(target_arch = "arm"))]
fn main() {
    eprintln!(
        "cyb-m7-bench is Cortex-M7 firmware: build it with --target thumbv7em-none-eabihf and run \
         it with `cargo run --release -p cyb-tools --bin cyb-m7-count`"
    );
    std::process::exit(2);
}

#[cfg(target_arch = "arm")]
mod firmware {
    use crate::counter::{self, InstructionCounter, Summary};
    use crate::{estimator_ops, inner_ops, mpc_instances, mpc_ops, nn_ops, stack};
    use core::mem::size_of;
    use cortex_m_rt::entry;
    use cortex_m_semihosting::{debug, hprintln};
    use cyb_core::allocation::WlsAllocation;
    use cyb_core::control::inner::IndiController;
    use cyb_core::control::mpc::{MAX_HORIZON, Solver};
    use cyb_core::control::outer::MpcController;
    use cyb_core::estimation::Eskf;

    fn row(prefix: &str, name: &str, s: &Summary, faults: u32) {
        hprintln!("row\t{}{}\t{}\t{}\t{}\t{}", prefix, name, s.median, s.min, s.max, faults);
    }

    #[entry]
    fn main() -> ! {
        // cannot fail: `main` is the only place that takes the peripherals, once at reset
        let peripherals = cortex_m::Peripherals::take().expect("peripherals taken once");
        let counter = InstructionCounter::new(peripherals.SYST);

        for c in counter::calibrate(&counter) {
            hprintln!("calibration\t{}\t{}\t{}", c.iterations, c.expected, c.measured);
        }

        for r in estimator_ops::count(&counter) {
            row("ESKF ", r.name, &r.summary, r.not_applied);
        }

        for r in inner_ops::count(&counter) {
            row("", r.name, &r.summary, r.faults);
        }

        match nn_ops::count(&counter) {
            Some(rows) => {
                for r in &rows {
                    row("", r.name, &r.summary, r.faults);
                }
            }
            None => panic!("the baked nn policy does not load"),
        }

        hprintln!("instances\t{}\t{}", mpc_ops::INSTANCE_COUNT, mpc_instances::FILE.source);
        let mpc = mpc_ops::count(&counter);
        for h in &mpc.horizons {
            let s = &h.summary;
            hprintln!("horizon\t{}\t{}\t{}\t{}\t{}", h.horizon, s.median, s.min, s.max, h.faults);
        }
        for r in &mpc.rows {
            row("", r.name, &r.summary, r.faults);
        }

        // The state each component keeps between calls (its struct, on this target).
        hprintln!("size\tMPCTC\tMpcController\t{}", size_of::<MpcController>());
        hprintln!("size\tMPCTC\tSolver<{}>\t{}", MAX_HORIZON, size_of::<Solver<MAX_HORIZON>>());
        hprintln!("size\tESKF\tEskf\t{}", size_of::<Eskf>());
        hprintln!("size\tINDI\tIndiController\t{}", size_of::<IndiController>());
        hprintln!("size\tWLS\tWlsAllocation\t{}", size_of::<WlsAllocation>());
        hprintln!("size\tNN\tNnController\t{}", size_of::<cyb_core::control::outer::NnController>());

        let stack = stack::usage();
        hprintln!("stack\t{}\t{}", stack.used, stack.available);
        assert!(
            stack.used < stack.available,
            "stack overflow: the stack reached the statics (RAM budget in memory.x)"
        );

        hprintln!("done");
        debug::exit(debug::EXIT_SUCCESS);
        // `exit` returns only when semihosting is off; there is nothing left to do.
        loop {
            cortex_m::asm::wfi();
        }
    }

    #[panic_handler]
    fn panic(info: &core::panic::PanicInfo) -> ! {
        hprintln!("panic\t{}", info);
        debug::exit(debug::EXIT_FAILURE);
        loop {
            cortex_m::asm::wfi();
        }
    }
}
