//! Units as FMI 2.0 `<UnitDefinitions>` describes them: a name, the
//! exponents of the SI base units, and display units. A model crate keeps
//! its own table of [`Unit`] constants; only [`NONE`] is defined here.

/// A display unit: `display = factor * value + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DisplayUnit {
    pub name: &'static str,
    pub factor: f64,
    pub offset: f64,
}

impl DisplayUnit {
    /// A display unit that only scales (`mm` = 1e3 `m`).
    pub const fn scaled(name: &'static str, factor: f64) -> Self {
        DisplayUnit {
            name,
            factor,
            offset: 0.0,
        }
    }
}

/// An SI unit as FMI 2.0 `<Unit>` describes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    /// Unit name as it appears in the `unit` attribute.
    pub name: &'static str,
    /// Physical quantity, used for the generated `<SimpleType>`.
    pub quantity: &'static str,
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub exponents: [i8; 8],
    pub display: &'static [DisplayUnit],
}

impl Unit {
    pub const fn new(
        name: &'static str,
        quantity: &'static str,
        exponents: [i8; 8],
        display: &'static [DisplayUnit],
    ) -> Self {
        Unit {
            name,
            quantity,
            exponents,
            display,
        }
    }

    /// True for [`NONE`].
    pub fn is_none(&self) -> bool {
        self.name.is_empty()
    }

    /// The display unit with this name, if the unit has one.
    pub fn display_unit(&self, name: &str) -> Option<&DisplayUnit> {
        self.display.iter().find(|d| d.name == name)
    }
}

/// No unit at all: for a variable whose physical meaning is set by what a
/// master connects it to (a signal generator may drive an angle, a force or
/// a torque). The model description omits its `unit` and `declaredType`, so
/// a unit-checking master accepts it on any input.
pub const NONE: Unit = Unit::new("", "", [0; 8], &[]);
