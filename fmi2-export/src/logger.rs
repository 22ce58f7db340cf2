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
    /// loggingOn for every category not switched by name.
    debug_logging: bool,
    /// Categories fmi2SetDebugLogging switched by name, on or off (FMI 2.0
    /// section 2.1.5: a call with categories applies loggingOn to those,
    /// one without them to all).
    switched: Vec<(&'static str, bool)>,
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
            switched: Vec::new(),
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
        if categories.is_empty() {
            self.debug_logging = on;
            self.switched.clear();
        }
        for c in categories {
            match self.switched.iter_mut().find(|(name, _)| *name == c) {
                Some(entry) => entry.1 = on,
                None => self.switched.push((c, on)),
            }
        }
    }

    fn category_on(&self, category: &str) -> bool {
        self.switched
            .iter()
            .find(|(name, _)| *name == category)
            .map_or(self.debug_logging, |&(_, on)| on)
    }

    /// Errors and fatal errors are always reported; warnings and debug
    /// messages follow loggingOn and the enabled categories.
    pub fn log(&self, level: Level, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        let category = level.category();
        let always = matches!(level, Level::Error | Level::Fatal);
        let wanted = always || self.category_on(category);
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

    /// Whether debug messages (category logAll) are wanted.
    pub fn debug_enabled(&self) -> bool {
        self.category_on(Level::Debug.category())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// FMI 2.0 section 2.1.5: fmi2SetDebugLogging with categories switches
    /// those, without categories all of them; errors are always reported.
    #[test]
    fn debug_logging_switches_the_named_categories_or_all() {
        let warning = Level::Warning.category();
        let debug = Level::Debug.category();
        let mut l = Logger::silent("x");
        assert!(!l.category_on(warning) && !l.debug_enabled());
        l.set_debug_logging(true, vec![warning]);
        assert!(l.category_on(warning) && !l.debug_enabled());
        l.set_debug_logging(true, vec![debug]);
        assert!(l.category_on(warning) && l.debug_enabled());
        l.set_debug_logging(false, vec![warning]);
        assert!(!l.category_on(warning) && l.debug_enabled());
        l.set_debug_logging(true, vec![]);
        assert!(l.category_on(warning) && l.debug_enabled());
        l.set_debug_logging(false, vec![debug]);
        assert!(l.category_on(warning) && !l.debug_enabled());
        l.set_debug_logging(false, vec![]);
        assert!(!l.category_on(warning) && !l.debug_enabled());
        assert!(!l.category_on(Level::Error.category()));
    }
}
