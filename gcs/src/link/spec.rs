//! Link strings, as MAVProxy and rust-mavlink spell them.
//!
//! | string | meaning |
//! |---|---|
//! | `udpin:HOST:PORT` | listen on HOST:PORT; talk to whoever sends (the PX4-style SITL port is `udpin:0.0.0.0:14550`) |
//! | `udpout:HOST:PORT` | send to HOST:PORT from an ephemeral port; hear its replies |
//! | `tcpout:HOST:PORT` | connect to a TCP server |
//! | `tcpin:HOST:PORT` | accept one TCP client |
//! | `serial:PATH:BAUD` | a serial port (a USB CDC device, a radio, a pseudo-terminal) at BAUD bit/s |

use std::fmt;

/// The default link: where a PX4-style SITL sends.
pub const DEFAULT_LINK: &str = "udpin:0.0.0.0:14550";

/// A parsed link string (module docs).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum LinkSpec {
    /// Listen on this address.
    UdpIn(String),
    /// Send to this address.
    UdpOut(String),
    /// Connect to this TCP server.
    TcpOut(String),
    /// Accept a TCP client on this address.
    TcpIn(String),
    /// A serial device at a baud rate.
    Serial {
        /// Device path, e.g. `/dev/ttyACM0`.
        path: String,
        /// Bit rate [bit/s].
        baud: u32,
    },
}

const ALLOWED: &str =
    "udpin:HOST:PORT, udpout:HOST:PORT, tcpin:HOST:PORT, tcpout:HOST:PORT or serial:PATH:BAUD";

impl LinkSpec {
    /// Parses a link string; the error names the string and lists what is allowed.
    pub fn parse(s: &str) -> Result<Self, String> {
        let bad = |why: &str| format!("link '{s}': {why}; expected {ALLOWED}");
        let (kind, rest) = s.split_once(':').ok_or_else(|| bad("no kind"))?;
        if kind == "serial" {
            let (path, baud) = rest.rsplit_once(':').ok_or_else(|| bad("no baud rate"))?;
            let baud: u32 = baud
                .parse()
                .ok()
                .filter(|&b| b > 0)
                .ok_or_else(|| bad(&format!("baud rate '{baud}' is not a positive whole number")))?;
            if path.is_empty() {
                return Err(bad("no device path"));
            }
            return Ok(LinkSpec::Serial { path: path.to_string(), baud });
        }
        let (host, port) = rest.rsplit_once(':').ok_or_else(|| bad("no port"))?;
        if host.is_empty() {
            return Err(bad("no host"));
        }
        port.parse::<u16>().map_err(|_| bad(&format!("port '{port}' is not 0 to 65535")))?;
        let addr = rest.to_string();
        match kind {
            "udpin" => Ok(LinkSpec::UdpIn(addr)),
            "udpout" | "udp" => Ok(LinkSpec::UdpOut(addr)),
            "tcpout" | "tcp" => Ok(LinkSpec::TcpOut(addr)),
            "tcpin" => Ok(LinkSpec::TcpIn(addr)),
            _ => Err(bad(&format!("unknown kind '{kind}'"))),
        }
    }
}

impl fmt::Display for LinkSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LinkSpec::UdpIn(a) => write!(f, "udpin:{a}"),
            LinkSpec::UdpOut(a) => write!(f, "udpout:{a}"),
            LinkSpec::TcpOut(a) => write!(f, "tcpout:{a}"),
            LinkSpec::TcpIn(a) => write!(f, "tcpin:{a}"),
            LinkSpec::Serial { path, baud } => write!(f, "serial:{path}:{baud}"),
        }
    }
}

impl std::str::FromStr for LinkSpec {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::parse(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_parses_and_prints_back() {
        for s in [
            "udpin:0.0.0.0:14550",
            "udpout:127.0.0.1:14550",
            "tcpout:localhost:5760",
            "tcpin:0.0.0.0:5760",
            "serial:/dev/ttyACM0:921600",
            "udpin:[::1]:14550",
        ] {
            assert_eq!(LinkSpec::parse(s).unwrap().to_string(), s);
        }
        assert_eq!(LinkSpec::parse(DEFAULT_LINK).unwrap(), LinkSpec::UdpIn("0.0.0.0:14550".into()));
        assert_eq!(
            LinkSpec::parse("serial:/dev/pts/3:57600").unwrap(),
            LinkSpec::Serial { path: "/dev/pts/3".into(), baud: 57600 }
        );
    }

    #[test]
    fn bad_strings_say_what_is_wrong_and_what_is_allowed() {
        for (s, why) in [
            ("udpin", "no kind"),
            ("udpin:14550", "no port"),
            ("udpin:host:99999", "port '99999'"),
            ("ftp:host:21", "unknown kind 'ftp'"),
            ("serial:/dev/ttyACM0", "no baud rate"),
            ("serial:/dev/ttyACM0:fast", "baud rate 'fast'"),
            ("serial::57600", "no device path"),
        ] {
            let e = LinkSpec::parse(s).unwrap_err();
            assert!(e.contains(s) && e.contains(why) && e.contains("serial:PATH:BAUD"), "{s}: {e}");
        }
    }
}
