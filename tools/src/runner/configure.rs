//! What a run sets on a loaded [`System`] besides the file's values:
//! `--set` values and the controllers' copies they move, the sampled
//! controllers' period (the run's step), and the check that every copy
//! equals its plant parameter.

use anyhow::Result;

use super::model_info::{VarInfo, VarType};
use super::system::System;
use super::values::Value;
use actuator_fmus::control::tuned_pid::SAMPLE_PERIOD;

/// The run's own settings of a loaded system: `--set` values (with the
/// copies they move), the sampled controllers' period, the copy check.
impl System {
    /// Apply `--set` values (see [`System::apply_sets`]), give sampled
    /// controllers the run's `step` ([`System::adopt_step`]) and check the
    /// controllers' copies ([`System::copy_mismatches`]): the lines to
    /// show the user, in order.
    pub fn configure(
        &mut self,
        sets: &[String],
        model_error: bool,
        step: f64,
    ) -> Result<Vec<String>> {
        self.model_error = model_error;
        let mut notes = self.apply_sets(sets)?;
        notes.extend(self.adopt_step(step));
        if !model_error {
            let differ = self.copy_mismatches();
            if !differ.is_empty() {
                notes.push(format!(
                    "warning: the controllers' models differ from the plant: {}. \
                     A --set of the plant's value sets its copies too; --model-error \
                     silences this for a deliberate model-error study",
                    differ.join("; ")
                ));
            }
        }
        Ok(notes)
    }

    /// Each `--set` after the file's own values. Unless `model_error`, a
    /// plant parameter's value also goes to every tied copy, with a line
    /// saying so.
    pub fn apply_sets(&mut self, sets: &[String]) -> Result<Vec<String>> {
        let mut notes = Vec::new();
        for text in sets {
            self.add_override(text)?;
            if self.model_error {
                continue;
            }
            let Some(&(i, ref var, value)) = self.parameters.last() else {
                continue;
            };
            let copies: Vec<(usize, VarInfo)> = self.copies_of(i, var.vr).cloned().collect();
            if copies.is_empty() {
                continue;
            }
            let names: Vec<String> = copies.iter().map(|(j, v)| self.path(*j, v)).collect();
            self.parameters
                .extend(copies.into_iter().map(|(j, v)| (j, v, value)));
            notes.push(format!(
                "--set {}: also sets {} to {} (the controller's copy; --model-error sets only what --set names)",
                text.trim(),
                names.join(", "),
                value.csv()
            ));
        }
        Ok(notes)
    }

    /// Give each sampled controller's `sample_period` the run's step when
    /// neither the file nor a `--set` gives it: such a controller refuses
    /// a doStep of another size. A line for the user when that changes
    /// the FMU's default.
    pub fn adopt_step(&mut self, step: f64) -> Option<String> {
        let mut changed = Vec::new();
        for i in 0..self.slaves.len() {
            let Ok(var) = self.slaves[i].var(SAMPLE_PERIOD) else {
                continue;
            };
            if var.causality != "parameter" || var.ty != VarType::Real {
                continue;
            }
            let var = var.clone();
            if self.given(i, var.vr).is_some() {
                continue;
            }
            if self.start_value(i, &var) != Some(Value::Real(step)) {
                changed.push(self.path(i, &var));
            }
            self.parameters.push((i, var, Value::Real(step)));
        }
        (!changed.is_empty()).then(|| {
            format!(
                "{} = {step} s, the run's step (the controllers refuse any other step; \
                 the system file does not set it)",
                changed.join(", ")
            )
        })
    }

    /// "ctrl.load_mass = 25 but plant.load_mass = 50" for each tied copy
    /// whose value differs from its plant parameter's.
    pub fn copy_mismatches(&self) -> Vec<String> {
        self.ties
            .iter()
            .filter_map(|t| {
                let value = |(i, var): &(usize, VarInfo)| {
                    self.given(*i, var.vr).or_else(|| self.start_value(*i, var))
                };
                let (a, b) = (value(&t.parameter), value(&t.copy));
                (a != b).then(|| {
                    let shown = |v: Option<Value>| v.map(|v| v.csv()).unwrap_or("?".into());
                    format!(
                        "{} = {} but {} = {}",
                        self.path(t.copy.0, &t.copy.1),
                        shown(b),
                        self.path(t.parameter.0, &t.parameter.1),
                        shown(a)
                    )
                })
            })
            .collect()
    }

    /// The copies tied to variable `vr` of slave `i`, if it is a plant
    /// parameter a controller copies.
    pub fn copies_of(&self, i: usize, vr: u32) -> impl Iterator<Item = &(usize, VarInfo)> {
        self.ties
            .iter()
            .filter(move |t| t.parameter.0 == i && t.parameter.1.vr == vr)
            .map(|t| &t.copy)
    }

    /// The plant parameter that variable `vr` of slave `i` copies, if any.
    pub fn original_of(&self, i: usize, vr: u32) -> Option<&(usize, VarInfo)> {
        self.ties
            .iter()
            .find(|t| t.copy.0 == i && t.copy.1.vr == vr)
            .map(|t| &t.parameter)
    }

    /// "component.variable" as the user names it.
    pub fn path(&self, i: usize, var: &VarInfo) -> String {
        format!("{}.{}", self.slaves[i].name, var.name)
    }

    /// The last value the file or a `--set` gives variable `vr` of slave `i`.
    fn given(&self, i: usize, vr: u32) -> Option<Value> {
        self.parameters
            .iter()
            .rev()
            .find(|(j, v, _)| *j == i && v.vr == vr)
            .map(|(_, _, value)| *value)
    }

    /// The start value the FMU declares for `var`.
    fn start_value(&self, i: usize, var: &VarInfo) -> Option<Value> {
        use fmi::fmi2::schema::ScalarVariableElement as E;
        use fmi::traits::FmiImport;
        let md = self.slaves[i].fmu.import.model_description();
        let sv = md
            .model_variables
            .variables
            .iter()
            .find(|v| v.value_reference == var.vr && v.name == var.name)?;
        match &sv.elem {
            E::Real(r) => r.start.map(Value::Real),
            E::Integer(x) => x.start.map(Value::Integer),
            E::Boolean(b) => b.start.map(Value::Boolean),
            _ => None,
        }
    }
}
