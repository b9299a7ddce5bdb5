//! `cyb-board-matek-h743`: the flight firmware's entry point.
//!
//! At reset: clocks ([`clocks`]), the sensors (each checked: a missing one lights the fault
//! pattern and the vehicle never arms), the DShot outputs, the links and the receiver, the vehicle
//! (`cyb_endpoint::Vehicle` on the reference vehicle's parameter table) and the endpoint. Then two
//! executors:
//!
//! - the **interrupt executor** on `UART5`'s vector (a UART the board does not wire), priority 6
//!   (the highest in use), runs the flight task: IMU → ESKF → outer loop when due → INDI →
//!   allocation → DShot, paced by the IMU's data-ready line;
//! - the **thread-mode executor** (lowest priority, sleeps in `wfe` when idle) runs the IO tasks:
//!   barometer, compass, receiver, MAVLink on UART1 and USB, LEDs.
//!
//! The peripherals' own interrupts (DMA, UART, USB, EXTI) stay at embassy-stm32's default level 0,
//! the most urgent on Cortex-M (a lower number pre-empts a higher one): their handlers only move a
//! few bytes and wake tasks, so they never hold the flight task up for long. The two executors'
//! levels order the tasks.
//!
//! On a host this is a stub `main` (the firmware only means something on the Cortex-M7).
//!
//! [`clocks`]: cyb_board_matek_h743::clocks

#![cfg_attr(target_arch = "arm", no_std, no_main)]

#[cfg(not(target_arch = "arm"))]
fn main() {
    eprintln!(
        "cyb-board-matek-h743 is STM32H743 firmware: build it with `cargo build --release -p \
         cyb-board-matek-h743 --target thumbv7em-none-eabihf` (docs/board.md)"
    );
    std::process::exit(2);
}

#[cfg(target_arch = "arm")]
mod firmware {
    use core::sync::atomic::Ordering;
    use cortex_m_rt::entry;
    use cyb_board_matek_h743::alignment::Alignment;
    use cyb_board_matek_h743::baro::dps310::Dps310;
    use cyb_board_matek_h743::dshot::input::ErpmInput;
    use cyb_board_matek_h743::dshot::output::DshotOutput;
    use cyb_board_matek_h743::imu::icm42688::Icm42688;
    use cyb_board_matek_h743::irqs::Irqs;
    use cyb_board_matek_h743::leds::Leds;
    use cyb_board_matek_h743::mag::qmc5883l::Qmc5883l;
    use cyb_board_matek_h743::mailbox::SENSOR_FAULT;
    use cyb_board_matek_h743::mavlink_link::MavlinkLinks;
    use cyb_board_matek_h743::rc::switches::{SwitchMap, Switches};
    use cyb_board_matek_h743::tasks::{flight, links, outer, rc, slow_sensors, status_leds};
    use cyb_board_matek_h743::{clocks, halt};
    use cyb_core::vehicle::VehicleParams;
    use cyb_endpoint::{Endpoint, EndpointConfig, Vehicle};
    use cyb_params::ParamTable;
    use cyb_protocol::framing::Receiver;
    use embassy_executor::{Executor, InterruptExecutor, SendSpawner, Spawner};
    use embassy_stm32::exti::ExtiInput;
    use embassy_stm32::gpio::{Level, Output, OutputType, Pull, Speed};
    use embassy_stm32::interrupt::{InterruptExt, Priority};
    use embassy_stm32::time::Hertz;
    use embassy_stm32::timer::simple_pwm::{PwmPin, SimplePwm};
    use embassy_stm32::usart::{BufferedUart, Config as UartConfig};
    use embassy_stm32::{i2c, interrupt, spi, usb};
    use static_cell::StaticCell;

    /// The ICM-42688-P's mounting (`docs/board.md`, "Parameters to check").
    const IMU_ALIGNMENT: Alignment = Alignment::Pitch180;

    /// The compass module's mounting (arrow forward, face up).
    const MAG_ALIGNMENT: Alignment = Alignment::Identity;

    /// MAVLink on UART1 [baud].
    const MAVLINK_UART_BAUD: u32 = 115_200;

    /// SPI clock of the IMU (the chip allows 24 MHz; the kernel clock 120 MHz divides to 15 MHz).
    const IMU_SPI_HZ: u32 = 20_000_000;

    static EXECUTOR_HIGH: InterruptExecutor = InterruptExecutor::new();
    static EXECUTOR_LOW: StaticCell<Executor> = StaticCell::new();

    #[interrupt]
    unsafe fn UART5() {
        // SAFETY: UART5's vector is the interrupt executor's and nothing else's (module docs).
        unsafe { EXECUTOR_HIGH.on_interrupt() }
    }

    /// Spawns a task, or halts with the fault pattern when its pool is exhausted (a task spawned
    /// twice: a programming error found at the first start on the bench).
    macro_rules! spawn {
        ($spawner:expr, $task:expr) => {
            match $task {
                Ok(token) => $spawner.spawn(token),
                Err(_) => halt(),
            }
        };
    }

    #[entry]
    fn main() -> ! {
        let p = embassy_stm32::init(clocks::config());

        // The flight task: the IMU, its data-ready line, the motors.
        let mut spi_config = spi::Config::default();
        spi_config.frequency = Hertz(IMU_SPI_HZ);
        spi_config.mode = spi::MODE_3;
        let imu_spi = spi::Spi::new(p.SPI1, p.PA5, p.PD7, p.PA6, p.DMA1_CH2, p.DMA1_CH3, Irqs, spi_config);
        let imu_cs = Output::new(p.PC15, Level::High, Speed::VeryHigh);
        let imu = Icm42688::new(imu_spi, imu_cs, IMU_ALIGNMENT);
        let data_ready = ExtiInput::new(p.PB2, p.EXTI2, Pull::None, Irqs);
        let rate = Hertz(cyb_board_matek_h743::dshot::frame::DSHOT600_BIT_RATE_HZ);
        let mode = DshotOutput::<Irqs>::COUNTING_MODE;
        let tim3 = SimplePwm::new(
            p.TIM3,
            None,
            None,
            Some(PwmPin::new(p.PB0, OutputType::PushPull)),
            Some(PwmPin::new(p.PB1, OutputType::PushPull)),
            rate,
            mode,
        );
        let tim5 = SimplePwm::new(
            p.TIM5,
            Some(PwmPin::new(p.PA0, OutputType::PushPull)),
            Some(PwmPin::new(p.PA1, OutputType::PushPull)),
            None,
            None,
            rate,
            mode,
        );
        let erpm = ErpmInput::new(p.TIM6, p.TIM7, p.DMA2_CH0, p.DMA2_CH1);
        let motors = DshotOutput::new(tim3, tim5, p.DMA1_CH0, p.DMA1_CH1, erpm, Irqs);

        // The barometer (I2C2) and the compass (I2C1).
        let mut i2c_config = i2c::Config::default();
        i2c_config.frequency = Hertz(400_000);
        let i2c2 = i2c::I2c::new(p.I2C2, p.PB10, p.PB11, p.DMA1_CH6, p.DMA1_CH7, Irqs, i2c_config);
        let i2c1 = i2c::I2c::new(p.I2C1, p.PB6, p.PB7, p.DMA1_CH4, p.DMA1_CH5, Irqs, i2c_config);

        // The receiver (UART6) and the radio (UART1).
        static CRSF_TX: StaticCell<[u8; 64]> = StaticCell::new();
        static CRSF_RX: StaticCell<[u8; 256]> = StaticCell::new();
        static MAV_TX: StaticCell<[u8; 512]> = StaticCell::new();
        static MAV_RX: StaticCell<[u8; 512]> = StaticCell::new();
        let mut crsf_config = UartConfig::default();
        crsf_config.baudrate = rc::CRSF_BAUD;
        let Ok(crsf) = BufferedUart::new(
            p.USART6,
            p.PC7,
            p.PC6,
            CRSF_TX.init([0; 64]),
            CRSF_RX.init([0; 256]),
            Irqs,
            crsf_config,
        ) else {
            halt()
        };
        let mut mav_config = UartConfig::default();
        mav_config.baudrate = MAVLINK_UART_BAUD;
        let Ok(radio) = BufferedUart::new(
            p.USART1,
            p.PA10,
            p.PA9,
            MAV_TX.init([0; 512]),
            MAV_RX.init([0; 512]),
            Irqs,
            mav_config,
        ) else {
            halt()
        };
        let (_crsf_tx, crsf_rx) = crsf.split();
        let (radio_tx, radio_rx) = radio.split();
        let Ok(switches) = Switches::new(SwitchMap::default()) else { halt() };

        // USB CDC-ACM.
        static EP_OUT: StaticCell<[u8; 256]> = StaticCell::new();
        static CONFIG_DESC: StaticCell<[u8; 256]> = StaticCell::new();
        static BOS_DESC: StaticCell<[u8; 256]> = StaticCell::new();
        static CONTROL: StaticCell<[u8; 64]> = StaticCell::new();
        static CDC_STATE: StaticCell<embassy_usb::class::cdc_acm::State> = StaticCell::new();
        let mut usb_config = usb::Config::default();
        // The board powers the MCU from USB too; VBUS is not wired to PA9 (UART1 TX).
        usb_config.vbus_detection = false;
        let driver =
            usb::Driver::new_fs(p.USB_OTG_FS, Irqs, p.PA12, p.PA11, EP_OUT.init([0; 256]), usb_config);
        let mut device_config = embassy_usb::Config::new(0x1209, 0x0001);
        device_config.manufacturer = Some("Cybflight");
        device_config.product = Some("cyb-board-matek-h743");
        device_config.max_power = 100;
        let mut builder = embassy_usb::Builder::new(
            driver,
            device_config,
            CONFIG_DESC.init([0; 256]),
            BOS_DESC.init([0; 256]),
            &mut [],
            CONTROL.init([0; 64]),
        );
        let cdc = embassy_usb::class::cdc_acm::CdcAcmClass::new(
            &mut builder,
            CDC_STATE.init(embassy_usb::class::cdc_acm::State::new()),
            links::USB_PACKET_BYTES as u16,
        );
        let usb_device = builder.build();
        let (usb_tx, usb_rx) = cdc.split();

        // The LEDs.
        let leds =
            Leds::new(Output::new(p.PE3, Level::Low, Speed::Low), Output::new(p.PE4, Level::Low, Speed::Low));

        // The vehicle and the endpoint, in statics (tens of KiB).
        static VEHICLE: StaticCell<Vehicle> = StaticCell::new();
        static ENDPOINT: StaticCell<Endpoint> = StaticCell::new();
        static UART_RECEIVER: StaticCell<Receiver> = StaticCell::new();
        static USB_RECEIVER: StaticCell<Receiver> = StaticCell::new();
        let params = VehicleParams::reference();
        let table = ParamTable::new(&params);
        let Ok(vehicle) = Vehicle::new(params, table) else { halt() };
        let vehicle = VEHICLE.init(vehicle);
        // The MPC solves run in the outer task, which the flight task pre-empts.
        vehicle.stack_mut().set_outer_offload(true);
        static OUTER_SLOTS: StaticCell<outer::OuterSlots> = StaticCell::new();
        let outer_slots: &'static outer::OuterSlots = OUTER_SLOTS.init_with(outer::OuterSlots::new);
        let endpoint_config = EndpointConfig::default();
        let links = MavlinkLinks::new(
            &endpoint_config,
            ENDPOINT.init(Endpoint::new(endpoint_config)),
            UART_RECEIVER.init(Receiver::new()),
            USB_RECEIVER.init(Receiver::new()),
        );

        interrupt::UART5.set_priority(Priority::P6);
        let high: SendSpawner = EXECUTOR_HIGH.start(interrupt::UART5);
        let executor = EXECUTOR_LOW.init(Executor::new());
        executor.run(move |low: Spawner| {
            spawn!(low, outer::outer_solver(outer_slots));
            spawn!(low, status_leds::status_leds(leds));
            spawn!(low, links::uart_rx(radio_rx));
            spawn!(low, links::uart_tx(radio_tx));
            spawn!(low, links::usb_device(usb_device));
            spawn!(low, links::usb_rx(usb_rx));
            spawn!(low, links::usb_tx(usb_tx));
            spawn!(low, rc::receiver(crsf_rx, switches));
            let parts = Bringup { imu, data_ready, motors, vehicle, links, outer_slots, i2c1, i2c2 };
            spawn!(low, start(low, high, parts));
        })
    }

    /// What [`start`] brings up and hands to the tasks.
    struct Bringup {
        imu: flight::Imu,
        data_ready: ExtiInput<'static, embassy_stm32::mode::Async>,
        motors: DshotOutput<'static, Irqs>,
        vehicle: &'static mut Vehicle,
        links: MavlinkLinks,
        outer_slots: &'static outer::OuterSlots,
        i2c1: slow_sensors::Bus,
        i2c2: slow_sensors::Bus,
    }

    /// Brings the sensors up (each needs `await`s), then starts the flight task on the high
    /// executor and the slow sensors here. A sensor that does not answer leaves the fault pattern
    /// on and the flight task unstarted: the motors never receive a frame, so the ESCs never arm.
    #[embassy_executor::task]
    async fn start(low: Spawner, high: SendSpawner, parts: Bringup) {
        let Bringup { mut imu, data_ready, motors, vehicle, links, outer_slots, i2c1, i2c2 } = parts;
        let mut baro = Dps310::new(i2c2);
        let mut mag = Qmc5883l::new(i2c1, MAG_ALIGNMENT);
        let imu_ok = imu.init().await.is_ok();
        let baro_ok = baro.init().await.is_ok();
        let mag_ok = mag.init().await.is_ok();
        if !(imu_ok && baro_ok && mag_ok) {
            SENSOR_FAULT.store(true, Ordering::Relaxed);
            return;
        }
        spawn!(low, slow_sensors::barometer(baro));
        spawn!(low, slow_sensors::compass(mag));
        spawn!(high, flight::flight(imu, data_ready, motors, vehicle, links, outer_slots));
    }
}
