//! The one declaration of a model's variables. The model description, the
//! get/set dispatch and the FMU documentation are all generated from it.

use crate::units::Unit;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// Typed accessors into the model: getters may compute (outputs are
/// derived from the state), setters exist only for what a master may set.
pub enum Kind<M> {
    Real {
        get: fn(&M) -> f64,
        set: Option<fn(&mut M, f64)>,
        unit: &'static Unit,
        display_unit: Option<&'static str>,
        start: Option<f64>,
        min: Option<f64>,
        max: Option<f64>,
    },
    /// An Integer, or an Enumeration when `enumeration` is set (both are
    /// read and written with fmi2Get/SetInteger).
    Integer {
        get: fn(&M) -> i32,
        set: Option<fn(&mut M, i32)>,
        start: Option<i32>,
        min: Option<i32>,
        max: Option<i32>,
        enumeration: Option<&'static Enumeration>,
    },
    Boolean {
        get: fn(&M) -> bool,
        set: Option<fn(&mut M, bool)>,
        start: Option<bool>,
    },
}

/// An FMI enumeration type: its name and (item name, value, description).
#[derive(Debug)]
pub struct Enumeration {
    pub name: &'static str,
    pub items: &'static [(&'static str, i32, &'static str)],
}

impl Enumeration {
    pub fn item(&self, value: i32) -> Option<&'static str> {
        self.items.iter().find(|i| i.1 == value).map(|i| i.0)
    }
}

/// The inclusive minimum that stands for "strictly positive".
pub const POSITIVE_MIN: f64 = f64::MIN_POSITIVE;

/// Real numbers as short, exact-enough text (`1.3e9`, `0.016`).
pub fn format_real(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e7).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// A Real range as a reader wants it: `> 0`, `>= 0`, `in [a, b]`, `in (0, b]`.
pub fn range_text(min: Option<f64>, max: Option<f64>) -> Option<String> {
    let lo = |x: f64| {
        if x == POSITIVE_MIN {
            "(0".to_string()
        } else {
            format!("[{}", format_real(x))
        }
    };
    match (min, max) {
        (None, None) => None,
        (Some(x), None) if x == POSITIVE_MIN => Some("> 0".into()),
        (Some(x), None) => Some(format!(">= {}", format_real(x))),
        (None, Some(y)) => Some(format!("<= {}", format_real(y))),
        (Some(x), Some(y)) => Some(format!("in {}, {}]", lo(x), format_real(y))),
    }
}

/// One scalar variable of a model, declared once.
pub struct Variable<M> {
    pub name: &'static str,
    pub value_reference: u32,
    pub causality: Causality,
    pub variability: Variability,
    pub description: &'static str,
    pub kind: Kind<M>,
    /// Chosen by a discrete search over the parameters (auto-tuned gains):
    /// its initial value depends on every parameter (see [`Self::searched`]).
    pub searched: bool,
    /// The inputs (by name) an output depends on directly: its getter reads
    /// them, so setting one changes the output without a step (see
    /// [`Self::feedthrough`]). Empty for every other variable.
    pub feedthrough: &'static [&'static str],
}

/// FMI base type of a variable, as get/set functions see it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
}

impl BaseType {
    pub fn name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
            BaseType::String => "String",
        }
    }
}

impl<M> Variable<M> {
    const fn new(name: &'static str, value_reference: u32, kind: Kind<M>) -> Self {
        Variable {
            name,
            value_reference,
            causality: Causality::Output,
            variability: Variability::Continuous,
            description: "",
            kind,
            searched: false,
            feedthrough: &[],
        }
    }

    /// A Real variable read by `get`; writable through `set` when it is a
    /// parameter or an input.
    pub const fn real(
        name: &'static str,
        value_reference: u32,
        unit: &'static Unit,
        get: fn(&M) -> f64,
        set: Option<fn(&mut M, f64)>,
    ) -> Self {
        Self::new(
            name,
            value_reference,
            Kind::Real {
                get,
                set,
                unit,
                display_unit: None,
                start: None,
                min: None,
                max: None,
            },
        )
    }

    pub const fn integer(
        name: &'static str,
        value_reference: u32,
        get: fn(&M) -> i32,
        set: Option<fn(&mut M, i32)>,
    ) -> Self {
        Self::new(
            name,
            value_reference,
            Kind::Integer {
                get,
                set,
                start: None,
                min: None,
                max: None,
                enumeration: None,
            },
        )
    }

    pub const fn boolean(
        name: &'static str,
        value_reference: u32,
        get: fn(&M) -> bool,
        set: Option<fn(&mut M, bool)>,
    ) -> Self {
        Self::new(
            name,
            value_reference,
            Kind::Boolean {
                get,
                set,
                start: None,
            },
        )
    }

    pub const fn describe(mut self, text: &'static str) -> Self {
        self.description = text;
        self
    }

    /// A fixed parameter with its start value (Real).
    pub const fn parameter(mut self, value: f64) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        self.set_start(value)
    }

    /// A fixed Integer or Boolean parameter with its start value.
    pub const fn parameter_int(mut self, value: i32) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        if let Kind::Integer { start, .. } = &mut self.kind {
            *start = Some(value);
        }
        self
    }

    pub const fn parameter_bool(mut self, value: bool) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        if let Kind::Boolean { start, .. } = &mut self.kind {
            *start = Some(value);
        }
        self
    }

    /// A parameter a master may change between steps.
    pub const fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    /// A continuous Real input with its start value.
    pub const fn input(mut self, value: f64) -> Self {
        self.causality = Causality::Input;
        self.variability = Variability::Continuous;
        self.set_start(value)
    }

    /// A continuous output (computed, no start value).
    pub const fn output(mut self) -> Self {
        self.causality = Causality::Output;
        self.variability = Variability::Continuous;
        self
    }

    /// A discrete output: changes only at communication points.
    pub const fn discrete_output(mut self) -> Self {
        self.causality = Causality::Output;
        self.variability = Variability::Discrete;
        self
    }

    /// A value derived from parameters at initialisation.
    pub const fn calculated(mut self) -> Self {
        self.causality = Causality::CalculatedParameter;
        self.variability = Variability::Fixed;
        self
    }

    /// A value picked by a search (the best of many candidate designs): it
    /// jumps from one design to another as parameters change, so perturbing
    /// one parameter at a time cannot show what it depends on. Its initial
    /// unknown then lists every parameter.
    pub const fn searched(mut self) -> Self {
        self.searched = true;
        self
    }

    /// An output computed from these inputs at fmi2GetXXX (direct
    /// feedthrough): `<ModelStructure><Outputs>` lists them as its
    /// dependencies. Outputs that declare none depend on no input directly.
    pub const fn feedthrough(mut self, inputs: &'static [&'static str]) -> Self {
        self.feedthrough = inputs;
        self
    }

    pub const fn display(mut self, name: &'static str) -> Self {
        if let Kind::Real { display_unit, .. } = &mut self.kind {
            *display_unit = Some(name);
        }
        self
    }

    /// Closed physical range `[lo, hi]`; enforced on every set and written
    /// to min/max in the model description exactly as enforced.
    pub const fn range(self, lo: f64, hi: f64) -> Self {
        self.bounds(Some(lo), Some(hi))
    }

    /// Values `>= lo` only.
    pub const fn at_least(self, lo: f64) -> Self {
        self.bounds(Some(lo), None)
    }

    /// Values `>= 0` only.
    pub const fn non_negative(self) -> Self {
        self.at_least(0.0)
    }

    /// Values `> 0` only. FMI 2.0's min is inclusive, so this is min =
    /// [`POSITIVE_MIN`], the smallest positive normal double: what the model
    /// description says is exactly what the runtime enforces.
    pub const fn positive(self) -> Self {
        self.at_least(POSITIVE_MIN)
    }

    /// Values in `(0, hi]`.
    pub const fn positive_at_most(self, hi: f64) -> Self {
        self.bounds(Some(POSITIVE_MIN), Some(hi))
    }

    const fn bounds(mut self, lo: Option<f64>, hi: Option<f64>) -> Self {
        if let Kind::Real { min, max, .. } = &mut self.kind {
            *min = lo;
            *max = hi;
        }
        self
    }

    /// Make an Integer variable an Enumeration of `e`.
    pub const fn enumeration(mut self, e: &'static Enumeration) -> Self {
        if let Kind::Integer { enumeration, .. } = &mut self.kind {
            *enumeration = Some(e);
        }
        self
    }

    pub const fn range_int(mut self, lo: i32, hi: i32) -> Self {
        if let Kind::Integer { min, max, .. } = &mut self.kind {
            *min = Some(lo);
            *max = Some(hi);
        }
        self
    }

    const fn set_start(mut self, value: f64) -> Self {
        if let Kind::Real { start, .. } = &mut self.kind {
            *start = Some(value);
        }
        self
    }

    pub fn base_type(&self) -> BaseType {
        match self.kind {
            Kind::Real { .. } => BaseType::Real,
            Kind::Integer { .. } => BaseType::Integer,
            Kind::Boolean { .. } => BaseType::Boolean,
        }
    }

    /// True for variables whose value the master provides before initialisation.
    pub fn is_known_at_start(&self) -> bool {
        matches!(self.causality, Causality::Parameter | Causality::Input)
    }

    /// The unit of a Real variable; None for other types and for unit-less
    /// Reals ([`crate::units::NONE`]).
    pub fn unit(&self) -> Option<&'static Unit> {
        match self.kind {
            Kind::Real { unit, .. } if !unit.is_none() => Some(unit),
            _ => None,
        }
    }

    /// Start value formatted for display (docs, errors).
    pub fn start_text(&self) -> Option<String> {
        match self.kind {
            Kind::Real { start, .. } => start.map(format_real),
            Kind::Integer {
                start, enumeration, ..
            } => start.map(|v| match enumeration.and_then(|e| e.item(v)) {
                Some(item) => format!("{v} ({item})"),
                None => v.to_string(),
            }),
            Kind::Boolean { start, .. } => start.map(|v| v.to_string()),
        }
    }
}

/// A Real variable stored in a model field: `real_var!(Model, "name", vr, UNIT, a.b)`.
#[macro_export]
macro_rules! real_var {
    ($m:ty, $name:literal, $vr:literal, $unit:expr, $($f:ident).+) => {
        $crate::Variable::<$m>::real(
            $name,
            $vr,
            &$unit,
            |m: &$m| m.$($f).+,
            Some(|m: &mut $m, v: f64| m.$($f).+ = v),
        )
    };
}

/// A Real variable computed from the model (outputs, calculated parameters).
#[macro_export]
macro_rules! real_out {
    ($m:ty, $name:literal, $vr:literal, $unit:expr, $get:expr) => {
        $crate::Variable::<$m>::real($name, $vr, &$unit, $get, None)
    };
}
