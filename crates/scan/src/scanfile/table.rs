//! One table of a scan file, its keys pulled out one by one with their types, defaults and
//! ranges checked (the message names the key); whatever is left at the end is an unknown key.

use super::error::{key_err, SpecError};
use huntmap_model::error::{cut, short, toml_value};

/// Pulls keys out of one table; whatever is left at the end is an unknown key.
pub(super) struct Table {
    prefix: String,
    t: toml::Table,
}

impl Table {
    pub(super) fn new(prefix: &str, t: toml::Table) -> Self {
        Table {
            prefix: prefix.to_string(),
            t,
        }
    }
    pub(super) fn key(&self, k: &str) -> String {
        if self.prefix.is_empty() {
            k.to_string()
        } else {
            format!("{}.{k}", self.prefix)
        }
    }
    pub(super) fn take(&mut self, k: &str) -> Option<toml::Value> {
        self.t.remove(k)
    }
    pub(super) fn number(&mut self, k: &str, default: Option<f64>) -> Result<f64, SpecError> {
        match self.take(k) {
            None => default.ok_or_else(|| key_err(&self.key(k), "missing")),
            Some(toml::Value::Float(f)) => Ok(f),
            Some(toml::Value::Integer(i)) => Ok(i as f64),
            Some(toml::Value::Datetime(d)) => Err(key_err(
                &self.key(k),
                format!("{d} is a date, not a number"),
            )),
            Some(v) => Err(key_err(
                &self.key(k),
                format!("{} is not a number", toml_value(&v)),
            )),
        }
    }
    pub(super) fn positive(&mut self, k: &str, default: f64) -> Result<f64, SpecError> {
        let v = self.number(k, Some(default))?;
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(key_err(
                &self.key(k),
                format!("{} must be a positive number", short(v)),
            ))
        }
    }
    pub(super) fn nonneg(&mut self, k: &str, default: f64) -> Result<f64, SpecError> {
        let v = self.number(k, Some(default))?;
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(key_err(
                &self.key(k),
                format!("{} must be a number >= 0", short(v)),
            ))
        }
    }
    pub(super) fn count(&mut self, k: &str, default: Option<usize>) -> Result<usize, SpecError> {
        match self.take(k) {
            None => default.ok_or_else(|| key_err(&self.key(k), "missing")),
            Some(toml::Value::Integer(i)) if i >= 0 => Ok(i as usize),
            Some(v) => Err(key_err(
                &self.key(k),
                format!("{} is not a whole number >= 0", toml_value(&v)),
            )),
        }
    }
    pub(super) fn string(&mut self, k: &str, default: Option<&str>) -> Result<String, SpecError> {
        match self.take(k) {
            None => default
                .map(str::to_string)
                .ok_or_else(|| key_err(&self.key(k), "missing")),
            Some(toml::Value::String(s)) => Ok(s),
            Some(v) => Err(key_err(
                &self.key(k),
                format!("{} is not a string", toml_value(&v)),
            )),
        }
    }
    pub(super) fn boolean(&mut self, k: &str, default: bool) -> Result<bool, SpecError> {
        match self.take(k) {
            None => Ok(default),
            Some(toml::Value::Boolean(b)) => Ok(b),
            Some(v) => Err(key_err(
                &self.key(k),
                format!("{} is not true or false", toml_value(&v)),
            )),
        }
    }
    pub(super) fn table(&mut self, k: &str, required: bool) -> Result<Table, SpecError> {
        let key = self.key(k);
        match self.take(k) {
            None if required => Err(key_err(&key, "missing table")),
            None => Ok(Table::new(&key, toml::Table::new())),
            Some(toml::Value::Table(t)) => Ok(Table::new(&key, t)),
            Some(v) => Err(key_err(&key, format!("{} is not a table", toml_value(&v)))),
        }
    }
    /// Refuses whatever keys were not taken.
    pub(super) fn done(self) -> Result<(), SpecError> {
        match self.t.keys().next() {
            Some(k) => Err(key_err(&cut(&self.key(k)), "unknown key")),
            None => Ok(()),
        }
    }
}
