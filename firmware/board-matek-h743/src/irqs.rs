//! The interrupt bindings of every peripheral the firmware drives with interrupts or DMA.
//!
//! DMA streams: DMA1 0 and 1 burst the DShot frames into TIM3 and TIM5; 2 and 3 serve SPI1 (the
//! IMU); 4 and 5 I2C1 (the compass); 6 and 7 I2C2 (the barometer). DMA2 0 and 1 sample GPIOA and
//! GPIOB for the eRPM replies, paced by TIM6 and TIM7 (`dshot::input`); DMA2 2 … 7 are free. The
//! stream numbers are free choices: the H7's DMAMUX routes any request to any stream.

use embassy_stm32::{bind_interrupts, dma, exti, i2c, peripherals, usart, usb};

bind_interrupts!(
    /// The bindings (module docs).
    pub struct Irqs {
        DMA1_STREAM0 => dma::InterruptHandler<peripherals::DMA1_CH0>;
        DMA1_STREAM1 => dma::InterruptHandler<peripherals::DMA1_CH1>;
        DMA1_STREAM2 => dma::InterruptHandler<peripherals::DMA1_CH2>;
        DMA1_STREAM3 => dma::InterruptHandler<peripherals::DMA1_CH3>;
        DMA1_STREAM4 => dma::InterruptHandler<peripherals::DMA1_CH4>;
        DMA1_STREAM5 => dma::InterruptHandler<peripherals::DMA1_CH5>;
        DMA1_STREAM6 => dma::InterruptHandler<peripherals::DMA1_CH6>;
        DMA1_STREAM7 => dma::InterruptHandler<peripherals::DMA1_CH7>;
        DMA2_STREAM0 => dma::InterruptHandler<peripherals::DMA2_CH0>;
        DMA2_STREAM1 => dma::InterruptHandler<peripherals::DMA2_CH1>;
        EXTI2 => exti::InterruptHandler<embassy_stm32::interrupt::typelevel::EXTI2>;
        I2C1_EV => i2c::EventInterruptHandler<peripherals::I2C1>;
        I2C1_ER => i2c::ErrorInterruptHandler<peripherals::I2C1>;
        I2C2_EV => i2c::EventInterruptHandler<peripherals::I2C2>;
        I2C2_ER => i2c::ErrorInterruptHandler<peripherals::I2C2>;
        USART1 => usart::BufferedInterruptHandler<peripherals::USART1>;
        USART6 => usart::BufferedInterruptHandler<peripherals::USART6>;
        OTG_FS => usb::InterruptHandler<peripherals::USB_OTG_FS>;
    }
);
