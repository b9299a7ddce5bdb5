//! The two status LEDs (PE3 blue, PE4 green) and what they show. The firmware drives a pin high
//! to light its LED; that polarity is not checked on a board yet (`docs/board.md`).
//!
//! | pattern | meaning |
//! |---|---|
//! | green slow blink (1 Hz) | disarmed, sensors running |
//! | green steady | armed |
//! | blue on | an RC link is up (a CRSF frame in the last 0.5 s) |
//! | both fast blink (5 Hz) | start-up failed: a sensor did not answer (`docs/board.md`) |

use embassy_stm32::gpio::Output;

/// What the LEDs show.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Disarmed.
    Disarmed,
    /// Armed.
    Armed,
    /// Start-up failed.
    Fault,
}

/// The two LEDs.
pub struct Leds<'d> {
    blue: Output<'d>,
    green: Output<'d>,
}

impl<'d> Leds<'d> {
    /// The LEDs on their pins, both off.
    pub fn new(mut blue: Output<'d>, mut green: Output<'d>) -> Self {
        blue.set_low();
        green.set_low();
        Self { blue, green }
    }

    /// Shows `status` and the RC link at `now_ms` [ms since boot] (module docs).
    pub fn show(&mut self, status: Status, rc_link_up: bool, now_ms: u64) {
        let slow = (now_ms / 500).is_multiple_of(2);
        let fast = (now_ms / 100).is_multiple_of(2);
        match status {
            Status::Disarmed => {
                self.green.set_level(slow.into());
                self.blue.set_level(rc_link_up.into());
            }
            Status::Armed => {
                self.green.set_high();
                self.blue.set_level(rc_link_up.into());
            }
            Status::Fault => {
                self.green.set_level(fast.into());
                self.blue.set_level(fast.into());
            }
        }
    }
}
