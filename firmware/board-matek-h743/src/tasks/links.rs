//! The MAVLink links' IO: bytes between UART1 / USB CDC-ACM and their pipes
//! (`crate::mavlink_link`).

use crate::mavlink_link::{UART_LINK, USB_LINK};
use embassy_stm32::peripherals::USB_OTG_FS;
use embassy_stm32::usart::{BufferedUartRx, BufferedUartTx};
use embassy_stm32::usb::Driver;
use embassy_usb::UsbDevice;
use embassy_usb::class::cdc_acm::{Receiver, Sender};
use embedded_io_async::{Read, Write};

/// The USB driver of the board's port.
pub type UsbDriver = Driver<'static, USB_OTG_FS>;

/// The CDC-ACM bulk packet size [bytes] (full speed).
pub const USB_PACKET_BYTES: usize = 64;

/// UART1 → its rx pipe.
#[embassy_executor::task]
pub async fn uart_rx(mut rx: BufferedUartRx<'static>) {
    let mut buf = [0u8; 64];
    loop {
        if let Ok(n) = rx.read(&mut buf).await {
            UART_LINK.rx.write_all(&buf[..n]).await;
        }
    }
}

/// UART1's tx pipe → UART1.
#[embassy_executor::task]
pub async fn uart_tx(mut tx: BufferedUartTx<'static>) {
    let mut buf = [0u8; 64];
    loop {
        let n = UART_LINK.tx.read(&mut buf).await;
        // A write error (none on a UART without flow control) loses those bytes only.
        let _ = tx.write_all(&buf[..n]).await;
    }
}

/// Runs the USB device (enumeration, control requests).
#[embassy_executor::task]
pub async fn usb_device(mut device: UsbDevice<'static, UsbDriver>) {
    device.run().await
}

/// USB CDC-ACM → its rx pipe.
#[embassy_executor::task]
pub async fn usb_rx(mut rx: Receiver<'static, UsbDriver>) {
    let mut buf = [0u8; USB_PACKET_BYTES];
    loop {
        rx.wait_connection().await;
        while let Ok(n) = rx.read_packet(&mut buf).await {
            USB_LINK.rx.write_all(&buf[..n]).await;
        }
    }
}

/// USB CDC-ACM's tx pipe → the host. While no host is connected the pipe fills and the flight task
/// drops (and counts) what does not fit.
#[embassy_executor::task]
pub async fn usb_tx(mut tx: Sender<'static, UsbDriver>) {
    // One byte short of a full packet, so no transfer needs a zero-length packet to end.
    let mut buf = [0u8; USB_PACKET_BYTES - 1];
    loop {
        tx.wait_connection().await;
        loop {
            let n = USB_LINK.tx.read(&mut buf).await;
            if tx.write_packet(&buf[..n]).await.is_err() {
                break;
            }
        }
    }
}
