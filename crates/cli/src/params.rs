//! Parameters from the command line: `--preset`, `--params FILE`, `--set NAME=VALUE`.

use clap::Args;
use huntmap_model::{ModelError, Param, Params, Preset};

#[derive(Args, Debug, Clone)]
pub struct ParamArgs {
    /// Parameter preset: new (lambda = 0.056) or worn (lambda = 0.15).
    #[arg(long)]
    pub preset: Option<String>,
    /// TOML file of parameter overrides (keys are the paper's symbols; may hold `preset`).
    #[arg(long = "params", value_name = "FILE")]
    pub params_file: Option<String>,
    /// Override one parameter, e.g. --set K_py=7e6 (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Accept parameter values outside their physical ranges (still finite and of the right
    /// sign), to explore the model beyond a real bogie.
    #[arg(long)]
    pub unchecked: bool,
}

impl ParamArgs {
    /// Builds the parameters: preset, then the file, then each --set in order.
    pub fn resolve(&self) -> Result<Params, String> {
        let mut p = Params::preset(
            Preset::from_name(self.preset.as_deref().unwrap_or("new"))
                .map_err(|e| e.to_string())?,
        );
        if let Some(path) = &self.params_file {
            let text =
                std::fs::read_to_string(path).map_err(|e| format!("--params {path}: {e}"))?;
            let table = huntmap_model::params::parse_toml(&text)
                .map_err(|e| format!("--params {path}: {e}"))?;
            if let Some(v) = table.get("preset") {
                if self.preset.is_none() {
                    let name = v.as_str().ok_or_else(|| {
                        format!("--params {path}: preset = {v}: expected \"new\" or \"worn\"")
                    })?;
                    p = Params::preset(
                        Preset::from_name(name).map_err(|e| format!("--params {path}: {e}"))?,
                    );
                }
            }
            p.apply_table(&table)
                .map_err(|e| format!("--params {path}: {e}"))?;
        }
        for s in &self.set {
            p.apply_assignment(s).map_err(|e| e.to_string())?;
        }
        p.validate().map_err(|e| e.to_string())?;
        if !self.unchecked {
            p.check_physical().map_err(|e| e.to_string())?;
        }
        Ok(p)
    }

    /// Checks a value of `axis` given on the command line (a range's end): its sign, and its
    /// physical range unless --unchecked.
    pub fn check(&self, axis: Param, value: f64) -> Result<(), ModelError> {
        if self.unchecked {
            axis.check(value)
        } else {
            axis.check_physical(value)
        }
    }
}
