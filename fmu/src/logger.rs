//! Messages to the importer through its `logger` callback, filtered by log category.

use crate::fmi2_types::{CallbackFunctions, Status};
use crate::fmi3_types::{fmi3InstanceEnvironment, Fmi3Status, LogMessageCallback};
use crate::variables::LogCategory;
use std::ffi::CString;

/// Where messages go: FMI 2's variadic logger with the instance name, or FMI 3's `logMessage`.
#[derive(Clone, Copy)]
enum Sink {
    Fmi2(CallbackFunctions),
    Fmi3 {
        log_message: LogMessageCallback,
        environment: fmi3InstanceEnvironment,
    },
}

/// The importer's callbacks (copied at instantiation) and which categories are switched on.
pub struct Logger {
    sink: Sink,
    instance_name: CString,
    enabled: [bool; LogCategory::ALL.len()],
}

// SAFETY: the callbacks struct holds C function pointers and the importer's opaque environment pointer,
// which the FMI standard lets the FMU use from whichever thread the importer calls it on; the FMU never
// dereferences the environment pointer itself.
unsafe impl Send for Logger {}

impl Logger {
    /// Warnings and errors are on from the start; the debug categories follow `logging_on`.
    pub fn new(callbacks: CallbackFunctions, instance_name: &str, logging_on: bool) -> Logger {
        Self::with_sink(Sink::Fmi2(callbacks), instance_name, logging_on)
    }

    /// The same for an FMI 3 instance: messages go to `logMessage` (if not NULL) with `environment`.
    pub fn fmi3(
        log_message: LogMessageCallback,
        environment: fmi3InstanceEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Logger {
        let sink = Sink::Fmi3 {
            log_message,
            environment,
        };
        Self::with_sink(sink, instance_name, logging_on)
    }

    fn with_sink(sink: Sink, instance_name: &str, logging_on: bool) -> Logger {
        let mut logger = Logger {
            sink,
            instance_name: to_c_string(instance_name),
            enabled: [false; LogCategory::ALL.len()],
        };
        logger.set_all(logging_on);
        logger.enabled[LogCategory::Warning as usize] = true;
        logger.enabled[LogCategory::Error as usize] = true;
        logger
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// `fmi2SetDebugLogging` with no categories: every category on or off.
    pub fn set_all(&mut self, on: bool) {
        self.enabled = [on; LogCategory::ALL.len()];
    }

    pub fn set(&mut self, category: LogCategory, on: bool) {
        self.enabled[category as usize] = on;
    }

    pub fn is_enabled(&self, category: LogCategory) -> bool {
        self.enabled[category as usize]
    }

    /// Sends `message` if its category is on and the importer gave a logger. Errors are always sent:
    /// the reason for an fmi2Error is no debug message, and a master that switched all categories off
    /// (`fmi2SetDebugLogging(c, fmi2False, 0, NULL)`) still needs it.
    pub fn log(&self, status: Status, category: LogCategory, message: &str) {
        if !self.is_enabled(category) && status != Status::Error {
            return;
        }
        let message = to_c_string(message);
        let category = to_c_string(category.name());
        match self.sink {
            Sink::Fmi2(callbacks) => {
                let Some(logger) = callbacks.logger else {
                    return;
                };
                // SAFETY: `logger` is the importer's non-NULL callback, valid for the instance's lifetime
                // (FMI 2.0, 2.1.5). Every string is a NUL-terminated CString alive across the call, and the
                // format "%s" with exactly one `char*` argument keeps a '%' in the message from being read
                // as a conversion.
                unsafe {
                    logger(
                        callbacks.component_environment,
                        self.instance_name.as_ptr(),
                        status,
                        category.as_ptr(),
                        c"%s".as_ptr(),
                        message.as_ptr(),
                    );
                }
            }
            Sink::Fmi3 {
                log_message: Some(log_message),
                environment,
            } => {
                // SAFETY: `log_message` is the importer's non-NULL callback with the signature of
                // fmi3LogMessageCallback, valid for the instance's lifetime (FMI 3.0, 2.3.1); both strings
                // are NUL-terminated CStrings alive across the call (FMI 3 messages are not formats).
                unsafe {
                    log_message(
                        environment,
                        Fmi3Status::from(status),
                        category.as_ptr(),
                        message.as_ptr(),
                    );
                }
            }
            Sink::Fmi3 {
                log_message: None, ..
            } => {}
        }
    }

    pub fn error(&self, message: &str) {
        self.log(Status::Error, LogCategory::Error, message);
    }

    pub fn warning(&self, message: &str) {
        self.log(Status::Warning, LogCategory::Warning, message);
    }

    pub fn event(&self, message: &str) {
        self.log(Status::Ok, LogCategory::Events, message);
    }
}

/// A C string of `text`, with any NUL byte replaced so that nothing is cut off silently.
pub fn to_c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\u{FFFD}")).expect("NUL bytes were replaced")
}
