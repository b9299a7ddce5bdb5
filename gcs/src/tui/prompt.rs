//! The command prompt (`:`): the requests that need words, not a key.
//!
//! | typed | request |
//! |---|---|
//! | `set NAME VALUE` | [`Action::SetParam`] |
//! | `takeoff ALT` | a confirmation, then [`Action::Takeoff`] to ALT metres |
//! | `ctrl outer NAME`, `ctrl inner NAME` | [`Action::SelectController`] |

use super::action::Action;
use super::model::ui::Request;

/// The prompt's commands, for the help overlay: (syntax, what it does).
pub const PROMPT_COMMANDS: &[(&str, &str)] = &[
    (":set NAME VALUE", "set a parameter"),
    (":takeoff ALT", "take off to ALT m (asks first)"),
    (":ctrl outer|inner NAME", "switch a controller"),
];

/// What a typed command asks for.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Do it at once.
    Run(Action),
    /// Ask for a confirmation first.
    Confirm(Request),
}

/// Parses a typed command (module docs); the error says what was expected.
pub fn parse(input: &str) -> Result<Command, String> {
    let words: Vec<&str> = input.split_whitespace().collect();
    match words.as_slice() {
        ["set", name, value] => {
            Ok(Command::Run(Action::SetParam { name: (*name).to_string(), value: (*value).to_string() }))
        }
        ["set", ..] => Err("usage: set NAME VALUE".into()),
        ["takeoff", alt] => match alt.parse::<f32>() {
            Ok(a) if a.is_finite() && a > 0.0 => {
                Ok(Command::Confirm(Request::Takeoff { altitude_m: Some(a) }))
            }
            _ => Err(format!("'{alt}': expected a height above 0 m")),
        },
        ["takeoff", ..] => Err("usage: takeoff ALT".into()),
        ["ctrl", "outer", name] => {
            Ok(Command::Run(Action::SelectController { outer: Some((*name).to_string()), inner: None }))
        }
        ["ctrl", "inner", name] => {
            Ok(Command::Run(Action::SelectController { outer: None, inner: Some((*name).to_string()) }))
        }
        ["ctrl", ..] => Err("usage: ctrl outer|inner NAME".into()),
        [] => Err("type a command: set, takeoff or ctrl".into()),
        [other, ..] => Err(format!("unknown command '{other}': set, takeoff or ctrl")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn commands_parse_and_mistakes_say_what_was_expected() {
        assert_eq!(
            parse(" set INDI_RATE_K_X  40 "),
            Ok(Command::Run(Action::SetParam { name: "INDI_RATE_K_X".into(), value: "40".into() }))
        );
        assert_eq!(parse("takeoff 1.5"), Ok(Command::Confirm(Request::Takeoff { altitude_m: Some(1.5) })));
        assert_eq!(
            parse("ctrl inner pid"),
            Ok(Command::Run(Action::SelectController { outer: None, inner: Some("pid".into()) }))
        );
        assert!(parse("takeoff -1").unwrap_err().contains("above 0"));
        assert!(parse("takeoff nan").is_err());
        assert_eq!(parse("set X").unwrap_err(), "usage: set NAME VALUE");
        assert!(parse("arm").unwrap_err().starts_with("unknown command 'arm'"));
        assert!(parse("").is_err());
    }
}
