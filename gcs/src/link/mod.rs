//! Links to a vehicle: the link strings ([`LinkSpec`]) and the byte transports behind them
//! ([`Transport`]). A transport moves whole datagrams (UDP) or a byte stream (TCP, serial); framing
//! is the vehicle client's job, so every transport carries any MAVLink traffic.

pub mod spec;
mod transport;

pub use spec::LinkSpec;
pub use transport::Transport;
