//! `cyb-sitl run`: the simulated vehicle in real time, on MAVLink links.
//!
//! The vehicle boots on the ground, disarmed, and waits for commands: arm, takeoff, a trajectory
//! upload and start, hold, land. Every physics step (1 kHz) the loop delivers the sensor samples
//! due, ticks the [`Vehicle`] (which applies any new parameter version first), steps the simulator,
//! and polls the [`Endpoint`]; received bytes are read every step too. Fault requests
//! (CYB_FAULT_INJECT, MAV_CMD_INJECT_FAILURE) are answered here, before the endpoint
//! ([`fault_requests`]); every fault change goes out as a STATUSTEXT, and a link-loss fault drops
//! every byte in and out. The loop sleeps to keep sim
//! time on the wall clock and never bursts to catch up by more than [`MAX_CATCH_UP_STEPS`].

pub mod fault_requests;
pub mod link;
pub mod param_file;
pub mod signing;
pub mod signing_store;
pub(crate) mod sim_state;

use crate::PositionSource;
use crate::sensor_feed::{SensorFeed, feed_truth};
use cyb_core::scheduler::StackConfig;
use cyb_core::time::TimeUs;
use cyb_core::variants::EstimatorKind;
use cyb_core::vehicle::VehicleParams;
use cyb_endpoint::services::signing::SigningPolicy;
use cyb_endpoint::{Endpoint, EndpointConfig, Vehicle};
use cyb_params::{ParamId, ParamTable};
use cyb_protocol::dialect::MavSeverity;
use cyb_protocol::framing::Encoder;
use cyb_protocol::signing::SecretKey;
use cyb_sim::{FaultSpec, NoticeKind, SensorsConfig, SimConfig, Simulator};
use link::{Link, LinkSpec};
use std::io::Write;
use std::time::{Duration, Instant};

/// Interval of the SITL's own SIM_STATE stream [µs] (50 Hz).
pub const SIM_STATE_INTERVAL_US: u64 = 20_000;

/// Most physics steps run in one go when the host fell behind; past it sim time slips.
pub const MAX_CATCH_UP_STEPS: u32 = 50;

/// What `cyb-sitl run` was asked for.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Links to open.
    pub links: Vec<LinkSpec>,
    /// Also create a pseudo-terminal serial port.
    pub serial_pty: bool,
    /// Noise seed.
    pub seed: u64,
    /// Position source of the estimator.
    pub position_source: PositionSource,
    /// The simulated position source is not fed to the stack: position fixes come over MAVLink
    /// only (ODOMETRY, ATT_POS_MOCAP), as on a board.
    pub external_position: bool,
    /// Estimator (reboot-time choice, like the parameter `CTL_ESTIMATOR`).
    pub estimator: Option<EstimatorKind>,
    /// Our MAVLink system id.
    pub system_id: u8,
    /// Stop after this many seconds of sim time (for tests); run for ever when `None`.
    pub duration_s: Option<f64>,
    /// Sim seconds per wall second (1 = real time).
    pub speed: f64,
    /// Where the parameter table persists (loaded at boot, saved after every change).
    pub param_file: Option<std::path::PathBuf>,
    /// The stack settings no parameter holds; the table's values replace the rest. By default
    /// `emulate_solve_delay` is on, so each MPC command takes effect `MPC_SOLVE_US` after its solve
    /// starts, as on the board.
    pub stack: StackConfig,
    /// Where the signing key persists; by default `<param_file>.signing` beside the parameter
    /// file, none without one.
    pub signing_store: Option<std::path::PathBuf>,
    /// A key to sign with from boot (replacing a stored one, and stored).
    pub key: Option<SecretKey>,
    /// Which unsigned frames a keyed vehicle still takes.
    pub signing_policy: SigningPolicy,
    /// Faults injected at boot (`--fault`), each with its own window (docs/faults.md).
    pub faults: Vec<FaultSpec>,
    /// The battery's state of charge at boot, 0 to 1.
    pub battery_soc: f64,
    /// Run the flight stack and its endpoint in this firmware ELF (`cyb-pil-fw`) on the emulated
    /// Cortex-M7 instead of in this process ([`crate::pil::run`]).
    pub pil: Option<std::path::PathBuf>,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            links: vec![LinkSpec::UdpOut("127.0.0.1:14550".into())],
            serial_pty: false,
            seed: 1,
            position_source: PositionSource::MoCap,
            external_position: false,
            estimator: None,
            system_id: 1,
            duration_s: None,
            speed: 1.0,
            param_file: None,
            stack: StackConfig { emulate_solve_delay: true, ..StackConfig::default() },
            signing_store: None,
            key: None,
            signing_policy: SigningPolicy::default(),
            faults: Vec::new(),
            battery_soc: 1.0,
            pil: None,
        }
    }
}

/// The simulator `options` ask for: their seed and battery, and the outdoor sensor timing with
/// GNSS.
pub(crate) fn sim_config(options: &RunOptions) -> SimConfig {
    let mut sim_config = SimConfig { seed: options.seed, ..SimConfig::default() };
    sim_config.battery.initial_soc = options.battery_soc;
    if options.position_source == PositionSource::Gnss {
        let d = SensorsConfig::outdoor();
        sim_config.sensors.mocap = d.mocap;
        sim_config.sensors.gnss.timing = d.gnss.timing;
    }
    sim_config
}

/// Runs the vehicle until `duration_s` (or for ever). Prints one line per link on stdout.
pub fn run(options: &RunOptions) -> Result<(), String> {
    if let Some(elf) = &options.pil {
        return crate::pil::run::run(options, elf);
    }
    let mut sim = Simulator::new(sim_config(options)).map_err(|e| e.to_string())?;
    let rotor_count = sim.rotor_speeds_radps().len();
    for spec in &options.faults {
        let fault = spec.to_fault(sim.time(), rotor_count).map_err(|e| format!("--fault: {e}"))?;
        sim.faults_mut().inject(TimeUs::ZERO, fault).map_err(|e| format!("--fault: {e}"))?;
    }
    let vehicle_params: VehicleParams = sim.config().vehicle;
    let mut table = ParamTable::new(&vehicle_params);
    let stdout = std::io::stdout();
    let mut storage = match &options.param_file {
        Some(path) => {
            let mut file = param_file::ParamFile::open(path)?;
            let report = table.load(&mut file);
            let _ = writeln!(stdout.lock(), "params: {} ({report})", file.path().display());
            Some(file)
        }
        None => None,
    };
    if let Some(kind) = options.estimator {
        let index = EstimatorKind::ALL.iter().position(|k| *k == kind).unwrap_or(0);
        table.set(ParamId::CtlEstimator, index as f32).map_err(|e| e.to_string())?;
    }
    let mut vehicle =
        Vehicle::with_base_config(vehicle_params, table, options.stack).map_err(|e| e.to_string())?;
    let uses_truth = vehicle.stack().selection().estimator == EstimatorKind::Truth;
    let config = EndpointConfig {
        system_id: options.system_id,
        signing_policy: options.signing_policy,
        ..EndpointConfig::default()
    };
    let mut endpoint = Endpoint::new(config);
    let mut encoder = Encoder::new(config.system_id, config.component_id);
    let store = options.signing_store.clone().or_else(|| {
        options.param_file.as_ref().map(|p| {
            let mut s = p.clone().into_os_string();
            s.push(".signing");
            std::path::PathBuf::from(s)
        })
    });
    let (mut signing, line) = signing::VehicleSigning::boot(
        store.map(|p| signing_store::SigningStore::new(&p)),
        options.key,
        &mut endpoint,
    )?;
    let _ = writeln!(stdout.lock(), "{line}");

    let mut links = Vec::new();
    for spec in &options.links {
        let l = Link::open(spec)?;
        let _ = writeln!(stdout.lock(), "link: {}", l.name());
        links.push(l);
    }
    if options.serial_pty {
        let (l, path) = Link::open_pty()?;
        let _ = writeln!(stdout.lock(), "serial: {path}");
        links.push(l);
    }
    let _ = writeln!(
        stdout.lock(),
        "cyb-sitl: vehicle {}/{} on the ground, disarmed ({} parameters)",
        config.system_id,
        config.component_id,
        cyb_params::COUNT
    );
    let _ = stdout.lock().flush();

    let mut feed = SensorFeed::new(&sim);
    let period_us = sim.physics_period_us();
    let start = Instant::now();
    let mut inbox = Vec::new();
    let mut crashed = false;
    let mut autosave = param_file::AutoSave::new(vehicle.params().version());
    loop {
        let target_us = (start.elapsed().as_secs_f64() * options.speed * 1e6) as u64;
        let mut steps = 0;
        while sim.time().0 + period_us <= target_us.max(sim.time().0 + 1) && steps < MAX_CATCH_UP_STEPS {
            let now = sim.time();
            let sign_10us = signing::wall_clock_10us();
            endpoint.signing_mut().observe_clock(sign_10us);
            for l in links.iter_mut() {
                let trusted = l.is_trusted();
                l.receive(|f| inbox.push((f, trusted)));
            }
            // A link-loss fault drops every byte in and out (the received ones here, the sent
            // ones below).
            let link_up = !sim.faults().link_lost(now);
            if !link_up {
                inbox.clear();
            }
            for (f, trusted) in inbox.drain(..) {
                // Fault requests are the SITL host's, not the firmware's; once keyed, only a
                // signed one is taken (an unsigned one goes on to the endpoint, which refuses it).
                if fault_requests::is_request(config.system_id, &f.message)
                    && endpoint
                        .signing_mut()
                        .admit(Some(f.raw_bytes()), f.header.system_id, f.header.component_id, &f.message)
                        .is_ok()
                    && let Some(done) =
                        fault_requests::handle(&mut sim, config.system_id, &f.header, &f.message)
                {
                    for reply in &done.replies {
                        let frame = signing.encode(&mut encoder, reply, sign_10us);
                        for l in links.iter_mut() {
                            l.send(frame.raw_bytes());
                        }
                    }
                    if let Some(why) = done.refusal {
                        endpoint.say(MavSeverity::MAV_SEVERITY_WARNING, format_args!("{why}"));
                    }
                    continue;
                }
                endpoint.handle_frame(now, &f, trusted, &mut vehicle, &mut |out| {
                    let frame = signing.encode(&mut encoder, out, sign_10us);
                    for l in links.iter_mut() {
                        l.send(frame.raw_bytes());
                    }
                });
                if let Err(e) = signing.take_change(&mut endpoint) {
                    endpoint.say(MavSeverity::MAV_SEVERITY_ERROR, format_args!("{e}"));
                }
            }
            let simulated_fixes = !options.external_position;
            feed.feed(&mut sim, vehicle.stack_mut(), |stack, fix| {
                if simulated_fixes {
                    stack.on_odometry(fix)
                }
            });
            if uses_truth {
                let truth = sim.truth();
                feed_truth(&sim, vehicle.stack_mut(), &truth);
            }
            let (commands, _) = vehicle.tick(now);
            sim.step(&commands);
            for notice in sim.faults_mut().drain_notices() {
                let severity = match notice.what {
                    NoticeKind::Started => MavSeverity::MAV_SEVERITY_WARNING,
                    _ => MavSeverity::MAV_SEVERITY_NOTICE,
                };
                endpoint.say(severity, format_args!("{notice}"));
                let _ = writeln!(stdout.lock(), "{:.2} s: {notice}", now.as_secs_f64());
            }
            endpoint.poll(now, &mut vehicle, &mut |out| {
                if !link_up {
                    return;
                }
                let frame = signing.encode(&mut encoder, out, sign_10us);
                for l in links.iter_mut() {
                    l.send(frame.raw_bytes());
                }
            });
            if link_up && now.0.is_multiple_of(SIM_STATE_INTERVAL_US) {
                let frame = signing.encode(&mut encoder, &sim_state::sim_state(&sim), sign_10us);
                for l in links.iter_mut() {
                    l.send(frame.raw_bytes());
                }
            }
            if let Some(c) = sim.crash()
                && !crashed
            {
                crashed = true;
                let _ = writeln!(stdout.lock(), "crash at {:.2} s: {c}", now.as_secs_f64());
                let _ = stdout.lock().flush();
                // A crashed vehicle is disarmed and stays where it is; the links keep running.
                vehicle.stack_mut().kill(now);
            }
            if let Some(file) = storage.as_mut()
                && autosave.due(now.0, vehicle.params().version())
            {
                let version = vehicle.params().version();
                match vehicle.params().save(file) {
                    Ok(_) => autosave.saved(version),
                    Err(e) => {
                        endpoint.say(MavSeverity::MAV_SEVERITY_ERROR, format_args!("param save: {e}"));
                        autosave.saved(version);
                    }
                }
            }
            steps += 1;
        }
        if let Some(d) = options.duration_s
            && sim.time().as_secs_f64() >= d
        {
            return Ok(());
        }
        let ahead_us = sim.time().0 as f64 / options.speed - start.elapsed().as_secs_f64() * 1e6;
        if ahead_us > 200.0 {
            std::thread::sleep(Duration::from_micros(ahead_us.min(5_000.0) as u64));
        }
    }
}
