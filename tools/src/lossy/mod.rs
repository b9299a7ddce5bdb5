//! A seeded, configurable lossy proxy for MAVLink link tests (`cyb-lossy-proxy`): UDP datagrams
//! ([`pump`]), or a TCP byte stream that stands in for a serial line ([`stream`], `--stream`).
//!
//! ```text
//! vehicle ──udpout:──► vehicle side ══[vehicle→gcs: drop, dup, delay, reorder]══► GCS side ──► GCS (udpin:)
//!         ◄────────── vehicle side ◄═[gcs→vehicle: drop, dup, delay, reorder]═══ GCS side ◄──
//! ```
//!
//! The vehicle sends to the proxy's vehicle-side socket; the proxy learns the vehicle's address from
//! the first datagram it receives there, and follows it if it changes. Each datagram is forwarded
//! from the GCS-side socket to the ground station; the ground station's replies, received on the
//! GCS-side socket, go back to the learned vehicle address through the vehicle-side socket. Replies
//! that fall due before any vehicle datagram arrived count as undeliverable.
//!
//! # The impairment model
//!
//! Each direction is impaired on its own, with the same settings ([`ImpairmentConfig`]) but its own
//! RNG stream derived from the seed, so a run is reproducible for a given seed and order of arrivals.
//! For every datagram received at `t_rx` (see [`impairment`] for the exact draws):
//!
//! - **drop** (`--drop P`): with probability `P` the datagram is discarded; nothing below applies.
//! - **duplicate** (`--duplicate P`): with probability `P` a second, identical copy is delivered.
//! - **reorder** (`--reorder P`, `--reorder-ms MS`, default 20): with probability `P` the datagram
//!   (both copies) is held back by an extra `MS`, so datagrams received up to `MS` later overtake it.
//! - **delay** (`--delay-ms MS`): every copy waits a fixed `MS`.
//! - **jitter** (`--jitter-ms MS`): every copy waits an extra uniform `[0, MS)`, drawn per copy, so
//!   jitter also reorders datagrams closer together than `MS`.
//! - **bit flips** (`--bit-flip P`): every received byte has one of its 8 bits inverted with
//!   probability `P` (a bit error rate of `P / 8`), from an RNG stream of its own ([`bit_flip`]),
//!   before the decision above; both copies of a duplicate carry the same flips.
//!
//! A copy is due at `t_rx + delay + jitter + (held back ? reorder_ms : 0)`. Copies wait in a
//! time-ordered queue ([`queue`]) that releases them by due time, and in arrival order when due
//! times are equal: with no reorder and no jitter, the order is always kept. Datagrams are never
//! split or merged, and altered only by bit flips. Each direction counts what happened
//! ([`counters`]).
//!
//! In stream mode the unit is a chunk of the stream instead of a datagram (at most
//! `--max-chunk-bytes`, or whatever one `read` returned): a dropped chunk is a gap in the
//! stream, a duplicated one repeats bytes, a held-back one lands after later bytes, and bit
//! flips are per byte as above ([`stream`]).

pub mod bit_flip;
pub mod config;
pub mod counters;
pub mod direction;
pub mod impairment;
pub mod link;
pub mod pump;
pub mod queue;
pub mod shutdown;
pub mod stream;

pub use config::ImpairmentConfig;
pub use counters::DirectionCounters;
pub use direction::Direction;
pub use pump::{Proxy, ProxyAddrs, ProxyConfig, ProxyError, RunningProxy};
pub use stream::{StreamProxy, StreamProxyConfig};
