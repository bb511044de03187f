//! Logging through the master's callback.
//!
//! Messages are formatted in Rust and handed to the C logger as the single argument of the
//! format `"%s"`, so a `%` inside a message (a percentage, a user's instance name) is never
//! read as a conversion.
//!
//! # Semantics (our reading of FMI 2.0 §2.1.5 and §2.2.4)
//! * Messages with status `fmi2Error`, `fmi2Fatal` or `fmi2Discard` are **always** passed to
//!   the logger, whatever `loggingOn` and the categories say (as Modelica's Reference-FMUs do):
//!   the master must learn why a call failed or why a flight ended, and `loggingOn` switches
//!   *debug* logging.
//! * Every other message (warnings, events, calls) is passed only while debug logging is on and
//!   its category is enabled.
//! * Numbers in messages go through [`num`]: no float noise (`0.001`, not
//!   `0.0009999999999998899`).
//! * `fmi2Instantiate(..., loggingOn)` switches debug logging for all categories except
//!   `logCalls` (which is noisy and must be asked for by name or with `logAll`).
//! * `fmi2SetDebugLogging(on, 0, NULL)` switches all categories except `logCalls`;
//!   `fmi2SetDebugLogging(true, n, cats)` enables exactly the named categories (`logAll`
//!   enables all); `fmi2SetDebugLogging(false, n, cats)` disables the named ones. An unknown
//!   category name is an `fmi2Error` and changes nothing.

use crate::fmi2::types::{fmi2ComponentEnvironment, fmi2Status, fmi2String};
use std::cell::RefCell;
use std::ffi::CString;

/// The log categories, declared in `LogCategories` (names after FMI 2.0 §2.2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events,
    StatusWarning,
    StatusDiscard,
    StatusError,
    StatusFatal,
    Calls,
    All,
}

impl Category {
    /// In the order of `LogCategories`.
    pub const ALL: [Category; 7] = [
        Category::Events,
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::StatusError,
        Category::StatusFatal,
        Category::Calls,
        Category::All,
    ];

    /// The category name.
    pub fn name(self) -> &'static str {
        match self {
            Category::Events => "logEvents",
            Category::StatusWarning => "logStatusWarning",
            Category::StatusDiscard => "logStatusDiscard",
            Category::StatusError => "logStatusError",
            Category::StatusFatal => "logStatusFatal",
            Category::Calls => "logCalls",
            Category::All => "logAll",
        }
    }

    /// The `description` attribute.
    pub fn description(self) -> &'static str {
        match self {
            Category::Events => "Model events: initialization, parameter changes, cycle completion",
            Category::StatusWarning => "Messages of calls that return fmi2Warning",
            Category::StatusDiscard => "Messages of calls that return fmi2Discard (always logged)",
            Category::StatusError => "Messages of calls that return fmi2Error (always logged)",
            Category::StatusFatal => "Messages of calls that return fmi2Fatal (always logged)",
            Category::Calls => "Every FMI function call (verbose)",
            Category::All => "Selects all categories in fmi2SetDebugLogging",
        }
    }

    fn bit(self) -> u32 {
        1 << self as u32
    }

    fn of_status(status: fmi2Status) -> Category {
        match status {
            fmi2Status::fmi2Warning => Category::StatusWarning,
            fmi2Status::fmi2Discard => Category::StatusDiscard,
            fmi2Status::fmi2Error => Category::StatusError,
            fmi2Status::fmi2Fatal => Category::StatusFatal,
            fmi2Status::fmi2OK | fmi2Status::fmi2Pending => Category::Events,
        }
    }
}

/// A number for a message: `x` rounded to 7 significant digits, written in the shortest form
/// that reads back as that rounded value, so the float noise of the master's arithmetic
/// (`t += h`, `h = t_next - t`) does not show: `0.0009999999999998899` is `0.001`,
/// `3.2609999999999997` is `3.261`. Magnitudes below 1e-4 or from 1e9 on are written with an
/// exponent (`1e-300`, not 300 zeros); NaN and infinities as `NaN`, `inf`, `-inf`.
///
/// Seven digits tell apart any two communication points of a run up to 1000 s with 0.1 ms
/// steps; messages comparing values that may differ by less (a communication point against the
/// instance's time) print them in full instead.
pub fn num(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    let rounded: f64 = format!("{x:.6e}").parse().expect("a formatted f64 parses");
    let magnitude = rounded.abs();
    if (1e-4..1e9).contains(&magnitude) {
        format!("{rounded}")
    } else {
        format!("{rounded:e}")
    }
}

/// The default category set of `loggingOn = true`: everything but the per-call trace.
fn default_categories() -> u32 {
    Category::ALL
        .iter()
        .filter(|c| **c != Category::Calls)
        .map(|c| c.bit())
        .sum()
}

/// The master's variadic logger function.
pub type CLoggerFn = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);

/// One message kept by a memory sink.
#[derive(Clone, Debug, PartialEq)]
pub struct LogRecord {
    pub status: fmi2Status,
    pub category: &'static str,
    pub message: String,
}

/// Where messages go.
enum Sink {
    /// The master's callback and its environment pointer.
    C {
        logger: CLoggerFn,
        env: fmi2ComponentEnvironment,
    },
    /// Kept in memory (model tests).
    Memory(RefCell<Vec<LogRecord>>),
}

/// The logger of one instance.
pub struct Logger {
    sink: Sink,
    instance_name: CString,
    logging_on: bool,
    enabled: u32,
}

/// A C string for a message: an interior NUL would cut it short, so it is written out.
pub(crate) fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\\0")).expect("NULs replaced")
}

impl Logger {
    /// A logger that forwards to the master's callback.
    pub fn to_c(
        logger: CLoggerFn,
        env: fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Logger {
            sink: Sink::C { logger, env },
            instance_name: c_string(instance_name),
            logging_on,
            enabled: default_categories(),
        }
    }

    /// A logger that keeps messages in memory, for tests of models and of the layer.
    pub fn memory(instance_name: &str, logging_on: bool) -> Self {
        Logger {
            sink: Sink::Memory(RefCell::new(Vec::new())),
            instance_name: c_string(instance_name),
            logging_on,
            enabled: default_categories(),
        }
    }

    /// The instance name given to `fmi2Instantiate`.
    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// The messages a memory logger kept (empty for a C logger).
    pub fn records(&self) -> Vec<LogRecord> {
        match &self.sink {
            Sink::Memory(r) => r.borrow().clone(),
            Sink::C { .. } => Vec::new(),
        }
    }

    /// Whether a message of this status and category would be passed on.
    pub fn enabled(&self, status: fmi2Status, category: Category) -> bool {
        matches!(
            status,
            fmi2Status::fmi2Error | fmi2Status::fmi2Fatal | fmi2Status::fmi2Discard
        ) || (self.logging_on && self.enabled & category.bit() != 0)
    }

    /// Logs `message` with `status` in `category` if enabled.
    pub fn log(&self, status: fmi2Status, category: Category, message: &str) {
        if !self.enabled(status, category) {
            return;
        }
        match &self.sink {
            Sink::Memory(r) => r.borrow_mut().push(LogRecord {
                status,
                category: category.name(),
                message: message.to_owned(),
            }),
            Sink::C { logger, env } => {
                let cat = c_string(category.name());
                let msg = c_string(message);
                // SAFETY: the master promised a valid logger for the lifetime of the instance;
                // every pointer passed is a live NUL-terminated string, and the format "%s"
                // consumes exactly the one `char*` argument we pass.
                unsafe {
                    (*logger)(
                        *env,
                        self.instance_name.as_ptr(),
                        status,
                        cat.as_ptr(),
                        c"%s".as_ptr(),
                        msg.as_ptr(),
                    )
                }
            }
        }
    }

    /// Logs with the category of the status (`logStatusError` for `fmi2Error`, ...).
    pub fn status(&self, status: fmi2Status, message: &str) {
        self.log(status, Category::of_status(status), message)
    }

    /// An `fmi2Error` message (always logged).
    pub fn error(&self, message: &str) {
        self.status(fmi2Status::fmi2Error, message)
    }

    /// An `fmi2Warning` message.
    pub fn warning(&self, message: &str) {
        self.status(fmi2Status::fmi2Warning, message)
    }

    /// An informational message in `logEvents`.
    pub fn event(&self, message: &str) {
        self.log(fmi2Status::fmi2OK, Category::Events, message)
    }

    /// `fmi2SetDebugLogging`: see the module documentation for the semantics.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        let mut mask = 0;
        for name in categories {
            let cat = Category::ALL
                .iter()
                .find(|c| c.name() == *name)
                .ok_or_else(|| {
                    let known: Vec<_> = Category::ALL.iter().map(|c| c.name()).collect();
                    format!(
                        "unknown log category {name:?}; the categories are {}",
                        known.join(", ")
                    )
                })?;
            mask |= if *cat == Category::All {
                Category::ALL.iter().map(|c| c.bit()).sum()
            } else {
                cat.bit()
            };
        }
        match (on, categories.is_empty()) {
            (_, true) => {
                self.logging_on = on;
                self.enabled = default_categories();
            }
            (true, false) => {
                self.logging_on = true;
                self.enabled = mask;
            }
            (false, false) => self.enabled &= !mask,
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_are_always_logged_debug_messages_only_when_on() {
        let mut log = Logger::memory("x", false);
        log.warning("w1");
        log.error("e1");
        // Discards and fatals too, with debug logging off or their category disabled.
        log.status(fmi2Status::fmi2Discard, "d1");
        log.status(fmi2Status::fmi2Fatal, "f1");
        log.set_debug_logging(true, &["logEvents"]).unwrap();
        log.status(fmi2Status::fmi2Discard, "d2");
        log.set_debug_logging(false, &[]).unwrap();
        log.set_debug_logging(true, &[]).unwrap();
        log.warning("w2");
        log.log(fmi2Status::fmi2OK, Category::Calls, "c1");
        log.set_debug_logging(true, &["logCalls"]).unwrap();
        log.warning("w3");
        log.log(fmi2Status::fmi2OK, Category::Calls, "c2");
        log.set_debug_logging(true, &["logAll"]).unwrap();
        log.event("e2");
        log.set_debug_logging(false, &["logEvents"]).unwrap();
        log.event("e3");
        log.warning("w4");
        let msgs: Vec<_> = log.records().into_iter().map(|r| r.message).collect();
        assert_eq!(msgs, ["e1", "d1", "f1", "d2", "w2", "c2", "e2", "w4"]);
        let err = log.set_debug_logging(true, &["logNonsense"]).unwrap_err();
        assert!(err.contains("logNonsense"), "{err}");
        log.warning("w5");
        assert_eq!(
            log.records().last().unwrap().message,
            "w5",
            "unknown category changed nothing"
        );
    }

    /// Numbers in messages: the noise of the master's arithmetic is gone, seven significant
    /// digits stay, tiny and huge magnitudes get an exponent.
    #[test]
    fn numbers_in_messages_carry_no_float_noise() {
        let h = 3.262 - 3.261; // 0.0009999999999998899 in f64
        assert_ne!(format!("{h}"), "0.001");
        let cases = [
            (h, "0.001"),
            (0.1 + 0.2, "0.3"),
            (3.26 + 0.001, "3.261"), // 3.2609999999999997
            (3.2605, "3.2605"),
            (-20.0, "-20"),
            (1234567.8, "1234568"),
            (0.000123456789, "0.0001234568"),
            (1.5e-7, "1.5e-7"),
            (1e-300, "1e-300"),
            (6.02e23, "6.02e23"),
            (0.0, "0"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (f64::NEG_INFINITY, "-inf"),
        ];
        for (x, want) in cases {
            assert_eq!(num(x), want, "{x:?}");
        }
    }

    /// A real variadic C logger formats what it receives with `vsnprintf`: the message comes
    /// through verbatim, so it was passed as an argument of "%s", not as the format.
    #[test]
    fn percent_signs_reach_the_master_verbatim() {
        let env = crate::c_logger::CapturingEnv::new();
        let log = Logger::to_c(crate::c_logger::logger(), env.env(), "inst%n", true);
        log.error("100% of %s and %n are literal\0here");
        let records = env.borrow();
        assert_eq!(records.len(), 1);
        assert_eq!(records[0].2, "100% of %s and %n are literal\\0here");
        assert_eq!(records[0].1, "logStatusError");
        assert_eq!(records[0].0, fmi2Status::fmi2Error);
    }
}
