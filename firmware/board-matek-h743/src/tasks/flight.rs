//! The flight task: the IMU paces the whole flight stack.
//!
//! On each data-ready pulse of the ICM-42688-P (1 kHz) it reads the sample, hands the stack the
//! newest barometer and compass samples and the pilot's switch moves, lets the MAVLink endpoint
//! handle what arrived, ticks the vehicle (ESKF predict and updates, the outer loop when due, INDI,
//! allocation), sends the DShot frames, samples the ESCs' eRPM replies into the stack's rotor
//! feedback (`crate::dshot::input`) and lets the endpoint send what is due.
//!
//! It runs on the interrupt executor at a higher priority than everything else, so the IO tasks
//! never delay it. The outer step's own update (the MPC solve) is handed out as a job to the
//! [`outer`](super::outer) task in thread mode, which this task pre-empts; the command comes back
//! before a later tick (`docs/board.md`, "Tasks and priorities").
//!
//! Without a data-ready pulse for [`IMU_TIMEOUT_MS`] the stack ticks anyway without a new sample,
//! so its failsafes (a repeating IMU, a stale estimate) see the fault and act.

use crate::dshot::output::DshotOutput;
use crate::imu::icm42688::Icm42688;
use crate::irqs::Irqs;
use crate::mailbox::{ARMED, BARO, FAULTS, MAG, RC_EVENTS, RcEvent};
use crate::mavlink_link::MavlinkLinks;
use crate::rc::switches::SwitchAction;
use crate::tasks::outer::OuterSlots;
use core::sync::atomic::Ordering;
use cyb_core::frames::Vec3;
use cyb_core::scheduler::FlightStack;
use cyb_core::time::TimeUs;
use cyb_core::types::ImuSample;
use cyb_endpoint::Vehicle;
use embassy_stm32::exti::ExtiInput;
use embassy_stm32::gpio::Output;
use embassy_stm32::mode::Async;
use embassy_stm32::spi::Spi;
use embassy_stm32::spi::mode::Master;
use embassy_time::{Duration, Instant, with_timeout};

/// How long the flight task waits for a data-ready pulse before ticking without one [ms].
pub const IMU_TIMEOUT_MS: u64 = 3;

/// The IMU on its bus.
pub type Imu = Icm42688<Spi<'static, Async, Master>, Output<'static>>;

/// The board clock as the core counts time.
pub fn now() -> TimeUs {
    TimeUs(Instant::now().as_micros())
}

/// Applies one pilot command (`crate::rc::switches`; a lost RC link lands).
fn apply_rc(stack: &mut FlightStack, now: TimeUs, event: RcEvent) {
    let refused = match event {
        RcEvent::Switch(SwitchAction::Arm) => stack.arm(now).is_err(),
        // Disarm is only allowed on the ground; in the air the arm switch lands instead.
        RcEvent::Switch(SwitchAction::Disarm) => {
            stack.disarm(now, false).is_err() && stack.land(now).is_err()
        }
        RcEvent::Switch(SwitchAction::Kill) => {
            stack.kill(now);
            false
        }
        RcEvent::Switch(SwitchAction::ArmRefusedThrottle) => true,
        RcEvent::Lost => stack.mode().is_armed() && stack.land(now).is_err(),
    };
    if refused {
        FAULTS.rc_refused.fetch_add(1, Ordering::Relaxed);
    }
}

/// The task (module docs).
#[embassy_executor::task]
pub async fn flight(
    mut imu: Imu,
    mut data_ready: ExtiInput<'static, Async>,
    mut motors: DshotOutput<'static, Irqs>,
    vehicle: &'static mut Vehicle,
    mut links: MavlinkLinks,
    outer: &'static OuterSlots,
) {
    loop {
        let pulse =
            with_timeout(Duration::from_millis(IMU_TIMEOUT_MS), data_ready.wait_for_rising_edge()).await;
        let now = now();
        if pulse.is_ok() {
            match imu.read().await {
                Ok(r) => vehicle.stack_mut().on_imu(&ImuSample {
                    time: now,
                    gyro_radps: Vec3::new(r.gyro_radps[0], r.gyro_radps[1], r.gyro_radps[2]),
                    accel_mps2: Vec3::new(r.accel_mps2[0], r.accel_mps2[1], r.accel_mps2[2]),
                }),
                Err(_) => {
                    FAULTS.imu_errors.fetch_add(1, Ordering::Relaxed);
                }
            }
        } else {
            FAULTS.imu_timeouts.fetch_add(1, Ordering::Relaxed);
        }
        let stack = vehicle.stack_mut();
        if let Some(baro) = BARO.try_take() {
            stack.on_baro(&baro);
        }
        if let Some(mag) = MAG.try_take() {
            stack.on_mag(&mag);
        }
        while let Ok(event) = RC_EVENTS.try_receive() {
            apply_rc(stack, now, event);
        }
        links.receive(now, vehicle);
        if let Some(solved) = outer.solved.try_take() {
            vehicle.stack_mut().return_outer_job(solved, now);
        }
        let (commands, _applied) = vehicle.tick(now);
        if let Some(job) = vehicle.stack_mut().take_outer_job() {
            outer.job.signal(job);
        }
        motors.write(&commands).await;
        motors.feed_rotor_feedback(vehicle.stack_mut());
        links.poll(now, vehicle);
        ARMED.store(commands.armed, Ordering::Relaxed);
    }
}
