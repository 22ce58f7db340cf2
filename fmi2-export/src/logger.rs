//! Messages to the master through the fmi2CallbackLogger it gave us.

use std::ffi::CString;

use fmi_sys::fmi2::{
    fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi2Status_fmi2Error,
    fmi2Status_fmi2Fatal, fmi2Status_fmi2OK, fmi2Status_fmi2Warning,
};

/// Log categories declared in every model description.
pub const CATEGORIES: &[(&str, &str)] = &[
    (
        "logStatusWarning",
        "Warnings: a call succeeded with a caveat",
    ),
    (
        "logStatusError",
        "Errors: a call was rejected or failed (always logged)",
    ),
    (
        "logStatusFatal",
        "Fatal errors: the instance cannot be used any more",
    ),
    ("logAll", "Every FMI call, for debugging (needs loggingOn)"),
];

/// Severity of a message, mapped to fmi2Status and to a log category.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    Debug,
    Warning,
    Error,
    Fatal,
}

impl Level {
    fn status(self) -> fmi2Status {
        match self {
            Level::Debug => fmi2Status_fmi2OK,
            Level::Warning => fmi2Status_fmi2Warning,
            Level::Error => fmi2Status_fmi2Error,
            Level::Fatal => fmi2Status_fmi2Fatal,
        }
    }

    fn category(self) -> &'static str {
        match self {
            Level::Debug => "logAll",
            Level::Warning => "logStatusWarning",
            Level::Error => "logStatusError",
            Level::Fatal => "logStatusFatal",
        }
    }
}

/// The master's logger and what it asked to see.
pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    debug_logging: bool,
    /// Categories enabled by fmi2SetDebugLogging; empty = all.
    enabled: Vec<&'static str>,
}

// The callback and environment are the master's; FMI lets one instance be
// used from one thread at a time, which is all Send promises here.
unsafe impl Send for Logger {}

impl Logger {
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: &str,
        debug_logging: bool,
    ) -> Self {
        Logger {
            callback,
            environment,
            instance_name: CString::new(instance_name.replace('\0', "")).unwrap_or_default(),
            debug_logging,
            enabled: Vec::new(),
        }
    }

    /// A logger that drops every message (in-process use without a master).
    pub fn silent(instance_name: &str) -> Self {
        Self::new(None, std::ptr::null_mut(), instance_name, false)
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("")
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: Vec<&'static str>) {
        self.debug_logging = on;
        self.enabled = categories;
    }

    /// Errors and fatal errors are always reported; warnings and debug
    /// messages follow loggingOn and the enabled categories.
    pub fn log(&self, level: Level, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        let category = level.category();
        let always = matches!(level, Level::Error | Level::Fatal);
        let category_on = self.enabled.is_empty() || self.enabled.contains(&category);
        let wanted = always || (self.debug_logging && category_on);
        if !wanted {
            return;
        }
        let message = CString::new(message.replace('\0', " ")).unwrap_or_default();
        let category = CString::new(category).unwrap_or_default();
        // The message goes through "%s" so a '%' in it is never a format directive.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                level.status(),
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }

    pub fn debug_enabled(&self) -> bool {
        self.debug_logging
    }
}
