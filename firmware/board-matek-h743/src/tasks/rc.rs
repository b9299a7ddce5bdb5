//! The receiver on UART6: CRSF frames → switch moves → the flight task.

use crate::mailbox::{FAULTS, RC_EVENTS, RC_LINK_UP, RC_LOST_MS, RcEvent};
use crate::rc::crsf::{Frame, Parser};
use crate::rc::switches::Switches;
use core::sync::atomic::Ordering;
use embassy_stm32::usart::BufferedUartRx;
use embassy_time::{Duration, with_timeout};
use embedded_io_async::Read;

/// The CRSF baud rate.
pub const CRSF_BAUD: u32 = 420_000;

fn post(event: RcEvent) {
    if RC_EVENTS.try_send(event).is_err() {
        FAULTS.rc_refused.fetch_add(1, Ordering::Relaxed);
    }
}

/// Reads the receiver forever. A link silent for [`RC_LOST_MS`] posts [`RcEvent::Lost`] once and
/// forgets the switch positions, so an arm switch left up cannot arm when the link returns.
#[embassy_executor::task]
pub async fn receiver(mut uart: BufferedUartRx<'static>, mut switches: Switches) {
    let mut parser = Parser::new();
    let mut buf = [0u8; 64];
    let mut link_up = false;
    loop {
        let n = match with_timeout(Duration::from_millis(RC_LOST_MS), uart.read(&mut buf)).await {
            Ok(Ok(n)) => n,
            Ok(Err(_)) => {
                FAULTS.crsf_errors.fetch_add(1, Ordering::Relaxed);
                continue;
            }
            Err(_) => {
                if link_up {
                    link_up = false;
                    RC_LINK_UP.store(false, Ordering::Relaxed);
                    switches.reset();
                    post(RcEvent::Lost);
                }
                continue;
            }
        };
        for byte in &buf[..n] {
            match parser.push(*byte) {
                Some(Ok(Frame::RcChannels(channels))) => {
                    link_up = true;
                    RC_LINK_UP.store(true, Ordering::Relaxed);
                    if let Some(action) = switches.update(&channels) {
                        post(RcEvent::Switch(action));
                    }
                }
                Some(Ok(_)) | None => {}
                Some(Err(_)) => {
                    FAULTS.crsf_errors.fetch_add(1, Ordering::Relaxed);
                }
            }
        }
    }
}
