//! [`write()`]: the rotor commands, written where the compiler cannot see them read, so the tick that
//! computes them is kept.

use cyb_core::types::{MAX_ROTORS, RotorCommands};

/// The last commands' throttles (stand-in for the ESC outputs), normalised to `[0, 1]`.
static mut MOTOR_THROTTLE: [f32; MAX_ROTORS] = [0.0; MAX_ROTORS];

/// The last commands' armed flag.
static mut MOTOR_ARMED: bool = false;

/// Writes `commands` out (module docs).
pub fn write(commands: &RotorCommands) {
    let throttle = (&raw mut MOTOR_THROTTLE).cast::<f32>();
    for (i, t) in commands.throttle.iter().enumerate() {
        // SAFETY: `i < MAX_ROTORS`, so the pointer stays inside `MOTOR_THROTTLE`; the images are
        // single-threaded and have no interrupt handlers, so nothing else accesses it.
        unsafe { core::ptr::write_volatile(throttle.add(i), *t) };
    }
    // SAFETY: as above, a valid bool that nothing else accesses.
    unsafe { core::ptr::write_volatile(&raw mut MOTOR_ARMED, commands.armed) };
}
