//! The arm and kill switches, read from the RC channels.
//!
//! Each switch is a channel read with hysteresis: above [`SwitchMap::high_us`] it is up, below
//! [`SwitchMap::low_us`] down, in between it keeps its last position. What the pilot's moves
//! mean, in order of precedence:
//!
//! 1. **Kill** up: [`SwitchAction::Kill`] on the frame it goes up (the stack stops the motors at
//!    once); while it stays up, nothing arms.
//! 2. **Arm** going up (down → up) with the throttle stick low: [`SwitchAction::Arm`]; with the
//!    throttle not low: [`SwitchAction::ArmRefusedThrottle`]. An arm switch that is already up
//!    when the link comes up never arms: it has to be seen down first.
//! 3. **Arm** going down: [`SwitchAction::Disarm`].
//!
//! Channel numbers are 0-based (CRSF channel 1 = index 0). The defaults are the usual AETR layout
//! with the arm switch on AUX1 (channel 5) and the kill switch on AUX2 (channel 6).

use crate::rc::crsf::CHANNELS;

/// Which channels are the switches, and where their positions change.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SwitchMap {
    /// The arm switch's channel (0-based).
    pub arm_channel: usize,
    /// The kill switch's channel (0-based).
    pub kill_channel: usize,
    /// The throttle stick's channel (0-based).
    pub throttle_channel: usize,
    /// A switch above this is up [µs].
    pub high_us: u16,
    /// A switch below this is down [µs].
    pub low_us: u16,
    /// The throttle is low below this [µs].
    pub throttle_low_us: u16,
}

impl Default for SwitchMap {
    fn default() -> Self {
        Self {
            arm_channel: 4,
            kill_channel: 5,
            throttle_channel: 2,
            high_us: 1700,
            low_us: 1300,
            throttle_low_us: 1100,
        }
    }
}

/// Why a switch map cannot be used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SwitchMapError {
    /// A channel index past the 16 channels: the index.
    ChannelOutOfRange(usize),
    /// The arm and kill switch share a channel: the channel.
    SharedChannel(usize),
    /// `low_us` is not below `high_us`: both.
    NoHysteresis(u16, u16),
}

impl SwitchMap {
    /// Checks the map: channels in range and distinct, a real hysteresis band.
    pub fn validate(&self) -> Result<(), SwitchMapError> {
        for c in [self.arm_channel, self.kill_channel, self.throttle_channel] {
            if c >= CHANNELS {
                return Err(SwitchMapError::ChannelOutOfRange(c));
            }
        }
        if self.arm_channel == self.kill_channel {
            return Err(SwitchMapError::SharedChannel(self.arm_channel));
        }
        if self.low_us >= self.high_us {
            return Err(SwitchMapError::NoHysteresis(self.low_us, self.high_us));
        }
        Ok(())
    }
}

/// What a frame of channels asks of the flight stack.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SwitchAction {
    /// Arm.
    Arm,
    /// The arm switch went up with the throttle not low: nothing happens (report it).
    ArmRefusedThrottle,
    /// Disarm.
    Disarm,
    /// Stop the motors now.
    Kill,
}

/// A switch's position.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Position {
    Down,
    Up,
    /// Not seen outside the hysteresis band yet.
    Unknown,
}

/// The switches' positions between frames (module docs).
#[derive(Clone, Copy, Debug)]
pub struct Switches {
    map: SwitchMap,
    arm: Position,
    kill: Position,
}

impl Switches {
    /// Switches of a validated `map`, both positions unknown.
    pub fn new(map: SwitchMap) -> Result<Self, SwitchMapError> {
        map.validate()?;
        Ok(Self { map, arm: Position::Unknown, kill: Position::Unknown })
    }

    /// Forgets the positions (after a lost link), so an arm switch left up cannot arm.
    pub fn reset(&mut self) {
        self.arm = Position::Unknown;
        self.kill = Position::Unknown;
    }

    fn position(&self, was: Position, us: u16) -> Position {
        if us > self.map.high_us {
            Position::Up
        } else if us < self.map.low_us {
            Position::Down
        } else {
            was
        }
    }

    /// Reads one frame of channels [µs] (module docs).
    pub fn update(&mut self, channels_us: &[u16; CHANNELS]) -> Option<SwitchAction> {
        // `validate` keeps every channel index below CHANNELS.
        let kill = self.position(self.kill, channels_us[self.map.kill_channel]);
        let arm = self.position(self.arm, channels_us[self.map.arm_channel]);
        let throttle_low = channels_us[self.map.throttle_channel] < self.map.throttle_low_us;
        let (was_kill, was_arm) = (self.kill, self.arm);
        self.kill = kill;
        self.arm = arm;
        if kill == Position::Up {
            return (was_kill != Position::Up).then_some(SwitchAction::Kill);
        }
        match (was_arm, arm) {
            (Position::Down, Position::Up) if throttle_low => Some(SwitchAction::Arm),
            (Position::Down, Position::Up) => Some(SwitchAction::ArmRefusedThrottle),
            (Position::Up, Position::Down) => Some(SwitchAction::Disarm),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channels(arm: u16, kill: u16, throttle: u16) -> [u16; CHANNELS] {
        let mut c = [1500; CHANNELS];
        c[4] = arm;
        c[5] = kill;
        c[2] = throttle;
        c
    }

    #[test]
    fn arming_needs_a_down_to_up_move_with_the_throttle_low() {
        let mut s = Switches::new(SwitchMap::default()).expect("default map");
        // Already up at link-up: no arm.
        assert_eq!(s.update(&channels(2000, 1000, 1000)), None);
        // Down: a disarm (harmless when not armed), then up arms.
        assert_eq!(s.update(&channels(1000, 1000, 1000)), Some(SwitchAction::Disarm));
        assert_eq!(s.update(&channels(2000, 1000, 1000)), Some(SwitchAction::Arm));
        assert_eq!(s.update(&channels(2000, 1000, 1000)), None);
        // Inside the hysteresis band: still up.
        assert_eq!(s.update(&channels(1500, 1000, 1000)), None);
        assert_eq!(s.update(&channels(1000, 1000, 1000)), Some(SwitchAction::Disarm));
        assert_eq!(s.update(&channels(2000, 1000, 1600)), Some(SwitchAction::ArmRefusedThrottle));
    }

    #[test]
    fn kill_wins_and_blocks_arming_while_up() {
        let mut s = Switches::new(SwitchMap::default()).expect("default map");
        assert_eq!(s.update(&channels(1000, 1000, 1000)), None);
        assert_eq!(s.update(&channels(2000, 2000, 1000)), Some(SwitchAction::Kill));
        assert_eq!(s.update(&channels(1000, 2000, 1000)), None);
        assert_eq!(s.update(&channels(2000, 2000, 1000)), None);
        // Kill down again, arm still up: it was seen going up only while killed, so no arm.
        assert_eq!(s.update(&channels(2000, 1000, 1000)), None);
        assert_eq!(s.update(&channels(1000, 1000, 1000)), Some(SwitchAction::Disarm));
    }

    #[test]
    fn a_reset_forgets_an_arm_switch_left_up() {
        let mut s = Switches::new(SwitchMap::default()).expect("default map");
        s.update(&channels(1000, 1000, 1000));
        s.reset();
        assert_eq!(s.update(&channels(2000, 1000, 1000)), None);
    }

    #[test]
    fn bad_maps_are_refused() {
        let m = SwitchMap { arm_channel: 16, ..SwitchMap::default() };
        assert_eq!(Switches::new(m).err(), Some(SwitchMapError::ChannelOutOfRange(16)));
        let m = SwitchMap { kill_channel: 4, ..SwitchMap::default() };
        assert_eq!(m.validate(), Err(SwitchMapError::SharedChannel(4)));
        let m = SwitchMap { low_us: 1700, ..SwitchMap::default() };
        assert_eq!(m.validate(), Err(SwitchMapError::NoHysteresis(1700, 1700)));
    }
}
