//! A seeded, configurable lossy UDP proxy for MAVLink link tests (`cyb-lossy-proxy`).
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
//!
//! A copy is due at `t_rx + delay + jitter + (held back ? reorder_ms : 0)`. Copies wait in a
//! time-ordered queue ([`queue`]) that releases them by due time, and in arrival order when due
//! times are equal: with no reorder and no jitter, the order is always kept. Datagrams are never
//! altered, split or merged. Each direction counts what happened ([`counters`]).

pub mod config;
pub mod counters;
pub mod direction;
pub mod impairment;
pub mod link;
pub mod pump;
pub mod queue;
pub mod shutdown;

pub use config::ImpairmentConfig;
pub use counters::DirectionCounters;
pub use direction::Direction;
pub use pump::{Proxy, ProxyAddrs, ProxyConfig, ProxyError, RunningProxy};
