//! `cyb-footprint-endpoint`: the baseline image plus the MAVLink endpoint.
//!
//! At reset it builds the reference vehicle's [`ParamTable`] and a [`Vehicle`] on it (the same
//! flight stack as `cyb-footprint-stack`, the table passing through `black_box` there too), an
//! [`Endpoint`] with the default configuration and a [`Receiver`], all in statics, and an
//! [`Encoder`]. Then it loops: read the clock, feed every sensor, push the bytes waiting on the
//! [`Uart`] into the receiver and hand each message to the endpoint, tick the vehicle, write the
//! rotor commands, poll the endpoint; every message either emits is encoded and written to the
//! UART.
//!
//! It also holds `CYB_FOOTPRINT_SIZES`, the target's `size_of` of the endpoint's big types
//! ([`cyb_footprint_fw::type_sizes`]), for `cyb-footprint` to read from the ELF.
//!
//! Linked only to be measured (crate docs); a host build is a stub `main`.
//!
//! [`ParamTable`]: cyb_params::ParamTable
//! [`Vehicle`]: cyb_endpoint::Vehicle
//! [`Endpoint`]: cyb_endpoint::Endpoint
//! [`Receiver`]: cyb_protocol::framing::Receiver
//! [`Encoder`]: cyb_protocol::framing::Encoder
//! [`Uart`]: cyb_footprint_fw::uart::Uart

#![cfg_attr(target_arch = "arm", no_std, no_main)]

#[cfg(not(target_arch = "arm"))]
fn main() {
    eprintln!(
        "cyb-footprint-endpoint is Cortex-M7 firmware, linked only to be measured: run \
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
    use cyb_endpoint::services::upload::UploadReceiver;
    use cyb_endpoint::{Endpoint, EndpointConfig, Vehicle};
    use cyb_footprint_fw::sensor_feed::SensorFeed;
    use cyb_footprint_fw::size_record;
    use cyb_footprint_fw::type_sizes::SizeRecord;
    use cyb_footprint_fw::uart::Uart;
    use cyb_footprint_fw::{halt, motor_out};
    use cyb_params::ParamTable;
    use cyb_protocol::MavMessage;
    use cyb_protocol::framing::{Encoder, Receiver};

    /// The target's `size_of` of the endpoint's big types, read back by `cyb-footprint`.
    #[unsafe(no_mangle)]
    #[used]
    static CYB_FOOTPRINT_SIZES: [SizeRecord; 7] = [
        size_record!(Endpoint),
        size_record!(Vehicle),
        size_record!(ParamTable),
        size_record!(Receiver),
        size_record!(UploadReceiver),
        size_record!(FlightStack),
        size_record!(MavMessage),
    ];

    /// Bytes moved from the UART to the receiver per loop.
    const RX_CHUNK_BYTES: usize = 64;

    #[entry]
    fn main() -> ! {
        // `#[used]` does not survive the linker's section garbage collection: take the address.
        black_box(&CYB_FOOTPRINT_SIZES);

        let params = black_box(VehicleParams::reference());
        let table = black_box(ParamTable::new(&params));
        let Ok(vehicle) = Vehicle::new(params, table) else { halt() };
        // Each `None` only on a second call; `main` runs once.
        let Some(vehicle) = cortex_m::singleton!(: Vehicle = vehicle) else { halt() };
        let config = EndpointConfig::default();
        let Some(endpoint) = cortex_m::singleton!(: Endpoint = Endpoint::new(config)) else { halt() };
        let Some(receiver) = cortex_m::singleton!(: Receiver = Receiver::new()) else { halt() };
        let mut encoder = Encoder::new(config.system_id, config.component_id);

        let uart = Uart::new();
        let mut send = |m: &MavMessage| uart.write(encoder.encode(m).raw_bytes());
        let mut feed = SensorFeed::new();
        let mut chunk = [0u8; RX_CHUNK_BYTES];
        loop {
            let now = feed.clock();
            feed.feed(now, vehicle.stack_mut());
            let n = uart.read(&mut chunk);
            receiver.push(&chunk[..n]);
            while let Some((header, msg)) = receiver.next() {
                endpoint.handle(now, &header, &msg, vehicle, &mut send);
            }
            let (commands, _applied) = vehicle.tick(now);
            motor_out::write(&commands);
            endpoint.poll(now, vehicle, &mut send);
        }
    }
}
