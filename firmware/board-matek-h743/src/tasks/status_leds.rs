//! The LEDs, refreshed at 20 Hz from what the other tasks publish.

use crate::leds::{Leds, Status};
use crate::mailbox::{ARMED, RC_LINK_UP, SENSOR_FAULT};
use core::sync::atomic::Ordering;
use embassy_time::{Duration, Instant, Ticker};

/// Shows the status forever.
#[embassy_executor::task]
pub async fn status_leds(mut leds: Leds<'static>) {
    let mut ticker = Ticker::every(Duration::from_millis(50));
    loop {
        ticker.next().await;
        let status = if SENSOR_FAULT.load(Ordering::Relaxed) {
            Status::Fault
        } else if ARMED.load(Ordering::Relaxed) {
            Status::Armed
        } else {
            Status::Disarmed
        };
        leds.show(status, RC_LINK_UP.load(Ordering::Relaxed), Instant::now().as_millis());
    }
}
