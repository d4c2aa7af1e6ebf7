//! Messages to the importer through its `logger` callback, filtered by log category.

use crate::fmi2_types::{CallbackFunctions, Status};
use crate::variables::LogCategory;
use std::ffi::CString;

/// The importer's callbacks (copied at instantiation) and which categories are switched on.
pub struct Logger {
    callbacks: CallbackFunctions,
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
        let mut logger = Logger {
            callbacks,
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
        let Some(logger) = self.callbacks.logger else {
            return;
        };
        let message = to_c_string(message);
        let category = to_c_string(category.name());
        // SAFETY: `logger` is the importer's non-NULL callback, valid for the instance's lifetime (FMI 2.0,
        // 2.1.5). Every string is a NUL-terminated CString alive across the call, and the format "%s" with
        // exactly one `char*` argument keeps a '%' in the message from being read as a conversion.
        unsafe {
            logger(
                self.callbacks.component_environment,
                self.instance_name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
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
