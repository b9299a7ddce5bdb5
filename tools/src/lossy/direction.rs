//! The two directions of the proxied link; each has its own queue, counters and RNG stream.

/// One direction of the link.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Datagrams the vehicle sends, forwarded to the ground station.
    VehicleToGcs,
    /// The ground station's replies, forwarded to the learned vehicle address.
    GcsToVehicle,
}

impl Direction {
    /// Both directions, in the order the counters are printed.
    pub const BOTH: [Direction; 2] = [Direction::VehicleToGcs, Direction::GcsToVehicle];

    /// Position in [`Direction::BOTH`]; also the direction's PCG stream number.
    pub fn index(self) -> usize {
        match self {
            Direction::VehicleToGcs => 0,
            Direction::GcsToVehicle => 1,
        }
    }

    /// The label in printed counters: `vehicle->gcs` or `gcs->vehicle`.
    pub fn label(self) -> &'static str {
        match self {
            Direction::VehicleToGcs => "vehicle->gcs",
            Direction::GcsToVehicle => "gcs->vehicle",
        }
    }
}
