//! The current value of every variable, indexed by value reference, and which ones the master has set.

use crate::variables::{Var, VariableType, VARIABLES};
use serde::{Deserialize, Serialize};
use std::ffi::CString;

/// One variable's value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Value {
    Real(f64),
    Integer(i32),
    /// Kept as a C string so that `fmi2GetString` can hand out a pointer that stays valid until the next call.
    String(CString),
}

/// The values of all variables.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValueStore {
    values: Vec<Value>,
    set_by_master: Vec<bool>,
}

impl Default for ValueStore {
    fn default() -> Self {
        Self::new()
    }
}

impl ValueStore {
    /// Start values for parameters and inputs; zero for outputs until the first computation.
    pub fn new() -> ValueStore {
        let values = VARIABLES
            .iter()
            .map(|v| match v.kind {
                VariableType::Real { start, .. } => Value::Real(start.unwrap_or(0.0)),
                VariableType::Integer { start } => Value::Integer(start.unwrap_or(0)),
                VariableType::String { start } => Value::String(
                    CString::new(start.unwrap_or("")).expect("start strings have no NUL"),
                ),
            })
            .collect();
        ValueStore {
            values,
            set_by_master: vec![false; VARIABLES.len()],
        }
    }

    /// Whether a store read from a serialized state has the shape of this FMU's table, with finite Reals
    /// only (a store that this FMU wrote never holds anything else).
    pub fn matches_table(&self) -> bool {
        self.values.len() == VARIABLES.len()
            && self.set_by_master.len() == VARIABLES.len()
            && self
                .values
                .iter()
                .zip(VARIABLES)
                .all(|(value, v)| match (value, &v.kind) {
                    (Value::Real(x), VariableType::Real { .. }) => x.is_finite(),
                    (Value::Integer(_), VariableType::Integer { .. })
                    | (Value::String(_), VariableType::String { .. }) => true,
                    _ => false,
                })
    }

    pub fn get(&self, var: Var) -> &Value {
        &self.values[var as usize]
    }

    pub fn real(&self, var: Var) -> f64 {
        match self.values[var as usize] {
            Value::Real(x) => x,
            _ => unreachable!("{var:?} is not Real in the table"),
        }
    }

    pub fn integer(&self, var: Var) -> i32 {
        match self.values[var as usize] {
            Value::Integer(x) => x,
            _ => unreachable!("{var:?} is not Integer in the table"),
        }
    }

    pub fn string(&self, var: Var) -> &CString {
        match &self.values[var as usize] {
            Value::String(s) => s,
            _ => unreachable!("{var:?} is not String in the table"),
        }
    }

    /// Whether the master has set this variable since instantiation (or reset).
    pub fn is_set_by_master(&self, var: Var) -> bool {
        self.set_by_master[var as usize]
    }

    /// A value the master sets (the type was checked against the table by the caller).
    pub fn set_by_master(&mut self, var: Var, value: Value) {
        self.values[var as usize] = value;
        self.set_by_master[var as usize] = true;
    }

    /// A value the FMU computes or fills in (outputs, effective parameters); not marked as set.
    pub fn publish_real(&mut self, var: Var, value: f64) {
        debug_assert!(matches!(var.spec().kind, VariableType::Real { .. }));
        self.values[var as usize] = Value::Real(value);
    }

    pub fn publish_integer(&mut self, var: Var, value: i32) {
        debug_assert!(matches!(var.spec().kind, VariableType::Integer { .. }));
        self.values[var as usize] = Value::Integer(value);
    }
}
