//! `cyb signing …`: make a key, provision it on the vehicle with SETUP_SIGNING, switch signing
//! off; and the global `--key FILE` (docs/signing.md).
//!
//! A key file holds the 32-byte key as 64 hexadecimal digits (a newline after them is fine).

use super::Global;
use super::error::{CliError, CliResult};
use super::output::{Output, Tone};
use super::session;
use crate::client::status_text::Assembler;
use crate::client::{Filter, Subscription};
use cyb_protocol::MavMessage;
use cyb_protocol::MessageData;
use cyb_protocol::dialect::{SETUP_SIGNING_DATA, STATUSTEXT_DATA};
use cyb_protocol::signing::{SecretKey, timestamp_of_unix_us};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// How long the vehicle's word on a SETUP_SIGNING is waited for.
const SETUP_ANSWER: Duration = Duration::from_secs(2);

/// `cyb signing …`
#[derive(Debug, clap::Subcommand)]
pub enum SigningCommand {
    /// Write a new random key to FILE (64 hex digits, readable by its owner only); never
    /// overwrites.
    Keygen {
        /// The key file to create.
        file: PathBuf,
    },
    /// Send the key in FILE to the vehicle (SETUP_SIGNING). The vehicle takes it on a trusted link
    /// (its USB serial port; the SITL's --serial-pty), or on any link when signed with its current
    /// key (--key).
    Setup {
        /// The key file.
        file: PathBuf,
    },
    /// Switch signing off on the vehicle (SETUP_SIGNING with the all-zero key): on a trusted link,
    /// or with --key holding its current key.
    Off,
}

/// A key file and its key (`--key FILE`).
#[derive(Clone, Debug)]
pub struct KeyFile {
    /// Where it was read from.
    pub path: PathBuf,
    /// The key.
    pub key: SecretKey,
}

impl KeyFile {
    /// Reads `path`; the error names the file and says what is allowed.
    pub fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("key file {}: {e}", path.display()))?;
        let key = SecretKey::from_hex(&text).map_err(|e| format!("key file {}: {e}", path.display()))?;
        Ok(Self { path: path.to_path_buf(), key })
    }

    /// For clap.
    pub fn parse(s: &str) -> Result<Self, String> {
        Self::read(Path::new(s))
    }
}

/// Runs `cyb signing …`.
pub async fn run(g: &Global, out: &Output, c: &SigningCommand) -> CliResult {
    match c {
        SigningCommand::Keygen { file } => keygen(out, file),
        SigningCommand::Setup { file } => {
            let k = KeyFile::read(file).map_err(CliError::input)?;
            setup(g, out, k.key, now_10us(), "key set").await
        }
        SigningCommand::Off => setup(g, out, SecretKey::new([0; 32]), 0, "off").await,
    }
}

fn now_10us() -> u64 {
    let unix_us = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_micros() as u64)
        .unwrap_or(0);
    timestamp_of_unix_us(unix_us)
}

fn keygen(out: &Output, file: &Path) -> CliResult {
    let mut bytes = [0u8; 32];
    getrandom::fill(&mut bytes)
        .map_err(|e| CliError::input(format!("no random bytes from the system: {e}")))?;
    let key = SecretKey::new(bytes);
    let mut options = std::fs::OpenOptions::new();
    options.write(true).create_new(true);
    #[cfg(unix)]
    std::os::unix::fs::OpenOptionsExt::mode(&mut options, 0o600);
    let mut f = options.open(file).map_err(|e| {
        CliError::input(format!("key file {}: {e} (keygen never overwrites)", file.display()))
    })?;
    let mut text = key.to_hex().to_vec();
    text.push(b'\n');
    std::io::Write::write_all(&mut f, &text)
        .map_err(|e| CliError::input(format!("key file {}: {e}", file.display())))?;
    if out.json {
        out.json_value(&json!({"ok": true, "key_file": file.display().to_string()}));
    } else {
        out.note(format!("key written to {} (keep it secret; give it to cyb --key)", file.display()));
    }
    Ok(())
}

/// Sends SETUP_SIGNING and waits for the vehicle's STATUSTEXT about it. The replies are read
/// unverified: after a rotation the vehicle signs with the new key, which --key does not hold.
async fn setup(g: &Global, out: &Output, key: SecretKey, t_10us: u64, done: &str) -> CliResult {
    let client = session::connect_with(g, out, false).await?;
    let target = client.target()?;
    let mut texts = client.subscribe(Filter::Ids(vec![STATUSTEXT_DATA::ID]), 64).await?;
    let m = MavMessage::SETUP_SIGNING(SETUP_SIGNING_DATA {
        initial_timestamp: t_10us,
        target_system: target.system,
        target_component: target.component,
        secret_key: *key.bytes(),
    });
    client.send(m).await?;
    let answer = wait_answer(&mut texts).await;
    match answer {
        Some(t) if t.starts_with("signing:") => {
            if out.json {
                out.json_value(&json!({"ok": true, "signing": done, "vehicle": t}));
            } else {
                out.note(format!("signing: {}", out.tone(Tone::Good, done)));
            }
            Ok(())
        }
        Some(t) => Err(CliError::refused(format!("vehicle: {t}"))),
        None => Err(CliError::link(format!(
            "no answer to SETUP_SIGNING within {:.0} s (is --link the vehicle's trusted link, or --key its current key?)",
            SETUP_ANSWER.as_secs_f64()
        ))),
    }
}

async fn wait_answer(texts: &mut Subscription) -> Option<String> {
    let mut assembler = Assembler::default();
    let deadline = tokio::time::Instant::now() + SETUP_ANSWER;
    while let Ok(Some(i)) = tokio::time::timeout_at(deadline, texts.recv()).await {
        if let MavMessage::STATUSTEXT(t) = i.message
            && let Some(text) = assembler.push(&t)
            && (text.text.starts_with("signing:") || text.text.starts_with("SETUP_SIGNING"))
        {
            return Some(text.text);
        }
    }
    None
}
