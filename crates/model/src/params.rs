//! Parameters of the bogie: one field per symbol of the paper (section 3, the "criterion
//! parameters"), plus the quantities the paper leaves out (PARAMETERS.md), each a documented
//! default that a TOML file or `--set NAME=VALUE` overrides.
//!
//! Names are the paper's symbols (`K_py`, `m_t`, `lambda`, ...). `K_py` is an alias that sets the
//! three per-wheelset lateral stiffnesses `K_py1`, `K_py2`, `K_py3` at once (in a file it is
//! applied before the per-wheelset keys, so `K_py2` can refine it).

use crate::error::{cut, toml_value, ModelError};
use serde::{Deserialize, Serialize};

/// What values a parameter may take.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Range {
    /// > 0 and finite.
    Positive,
    /// >= 0 and finite.
    NonNegative,
    /// Any finite value.
    Finite,
    /// In [0, pi/2).
    Angle,
}

macro_rules! parameters {
    ($( $(#[$doc:meta])* $field:ident : $name:literal, $range:ident, [$lo:expr, $hi:expr], $default:expr; )*) => {
        /// The bogie's parameters. Field docs give symbol and unit.
        #[allow(non_snake_case)]
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct Params {
            $( $(#[$doc])* #[serde(rename = $name)] pub $field: f64, )*
        }

        /// A closed enum of the parameters: the axis of a scan or a continuation.
        #[allow(non_camel_case_types)]
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
        pub enum Param {
            $( #[serde(rename = $name)] $field, )*
            /// K_py1 = K_py2 = K_py3 together [N/m].
            #[serde(rename = "K_py")]
            K_py,
        }

        impl Param {
            /// Every parameter, in declaration order (the alias `K_py` last).
            pub const ALL: &'static [Param] = &[$(Param::$field,)* Param::K_py];

            /// The paper's symbol, as used in files and on the command line.
            pub fn name(self) -> &'static str {
                match self {
                    $( Param::$field => $name, )*
                    Param::K_py => "K_py",
                }
            }

            fn range(self) -> Range {
                match self {
                    $( Param::$field => Range::$range, )*
                    Param::K_py => Range::NonNegative,
                }
            }

            /// The physical range [lo, hi] (both included) in the parameter's unit: about two
            /// orders of magnitude around a locomotive bogie's values.
            pub fn physical(self) -> (f64, f64) {
                match self {
                    $( Param::$field => ($lo, $hi), )*
                    Param::K_py => Param::K_py1.physical(),
                }
            }
        }

        impl Params {
            /// The criterion parameters with new wheels (lambda = 0.056), at v = 100 m/s.
            pub fn criterion() -> Self {
                Params { $( $field: $default, )* }
            }

            /// The value of one parameter (`K_py` reads `K_py1`).
            pub fn get(&self, p: Param) -> f64 {
                match p {
                    $( Param::$field => self.$field, )*
                    Param::K_py => self.K_py1,
                }
            }

            fn put(&mut self, p: Param, value: f64) {
                match p {
                    $( Param::$field => self.$field = value, )*
                    Param::K_py => {
                        self.K_py1 = value;
                        self.K_py2 = value;
                        self.K_py3 = value;
                    }
                }
            }
        }
    };
}

parameters! {
    /// m_t, frame mass [kg]
    m_t: "m_t", Positive, [100.0, 1e6], 24_373.0;
    /// m_w, wheelset mass [kg]
    m_w: "m_w", Positive, [100.0, 1e5], 3_239.0;
    /// I_tx, frame roll moment of inertia [kg m^2]
    I_tx: "I_tx", Positive, [10.0, 1e7], 7_475.0;
    /// I_tz, frame yaw moment of inertia [kg m^2]
    I_tz: "I_tz", Positive, [100.0, 1e7], 52_561.0;
    /// I_wy, wheelset spin moment of inertia [kg m^2]
    I_wy: "I_wy", NonNegative, [0.0, 1e5], 4_051.0;
    /// I_wz, wheelset yaw moment of inertia [kg m^2]
    I_wz: "I_wz", Positive, [10.0, 1e5], 2_450.0;
    /// K_px, primary longitudinal stiffness per axle box [N/m]
    K_px: "K_px", NonNegative, [0.0, 1e10], 4.113e7;
    /// K_py1, primary lateral stiffness per axle box, leading wheelset [N/m]
    K_py1: "K_py1", NonNegative, [0.0, 1e10], 5.2e6;
    /// K_py2, primary lateral stiffness per axle box, middle wheelset [N/m]
    K_py2: "K_py2", NonNegative, [0.0, 1e10], 5.2e6;
    /// K_py3, primary lateral stiffness per axle box, trailing wheelset [N/m]
    K_py3: "K_py3", NonNegative, [0.0, 1e10], 5.2e6;
    /// K_pz, primary vertical stiffness per axle box [N/m]
    K_pz: "K_pz", NonNegative, [0.0, 1e10], 2.1e6;
    /// C_px, primary longitudinal damping per axle box [N s/m]
    C_px: "C_px", NonNegative, [0.0, 1e8], 0.0;
    /// C_py, primary lateral damping per axle box [N s/m]
    C_py: "C_py", NonNegative, [0.0, 1e8], 0.0;
    /// C_pz, primary vertical damping per axle box [N s/m]
    C_pz: "C_pz", NonNegative, [0.0, 1e8], 5.0e4;
    /// K_sx, secondary longitudinal stiffness per side [N/m]
    K_sx: "K_sx", NonNegative, [0.0, 1e10], 1.2336e5;
    /// K_sy, secondary lateral stiffness per side [N/m]
    K_sy: "K_sy", NonNegative, [0.0, 1e10], 5.36e5;
    /// K_sz, secondary vertical stiffness per side [N/m]
    K_sz: "K_sz", NonNegative, [0.0, 1e10], 2.326e6;
    /// C_sx, secondary longitudinal damping per side [N s/m]
    C_sx: "C_sx", NonNegative, [0.0, 1e8], 0.0;
    /// C_sy, secondary lateral damping per side [N s/m]
    C_sy: "C_sy", NonNegative, [0.0, 1e8], 9.0e4;
    /// C_sz, secondary vertical damping per side [N s/m]
    C_sz: "C_sz", NonNegative, [0.0, 1e8], 9.0e4;
    /// b1, half lateral spacing of the primary suspension [m]
    b1: "b1", Positive, [0.1, 5.0], 1.025;
    /// b2, half lateral spacing of the secondary suspension [m]
    b2: "b2", Positive, [0.1, 5.0], 1.025;
    /// l1, longitudinal distance from the middle to the outer wheelsets [m]
    l1: "l1", NonNegative, [0.0, 10.0], 2.15;
    /// h1, height of the frame's centre of mass above the wheelset axle plane [m]
    h1: "h1", Finite, [-5.0, 5.0], 0.032;
    /// h2, height of the secondary lateral suspension above the frame's centre of mass [m]
    h2: "h2", Finite, [-5.0, 5.0], 0.478;
    /// r0, nominal rolling radius [m]
    r0: "r0", Positive, [0.1, 2.0], 0.625;
    /// eta, flange clearance [m]
    eta: "eta", Positive, [1e-4, 0.1], 0.0091;
    /// b, half distance between the contact points of a wheelset [m]
    b: "b", Positive, [0.3, 2.0], 0.7465;
    /// mu, wheel-rail friction coefficient [-]
    mu: "mu", Positive, [1e-3, 1.0], 0.15;
    /// K_r, flange contact stiffness, Eq.(9) [N/m]
    K_r: "K_r", NonNegative, [0.0, 1e11], 146.0e6;
    /// lambda, equivalent conicity of the tread, Eq.(1) [-]
    lambda: "lambda", NonNegative, [0.0, 1.0], 0.056;
    /// W, axle load; N_z = W/2 per wheel, Eq.(8) [N] (assumption: 21 t axle load)
    W: "W", Positive, [1e3, 1e7], 2.06e5;
    /// f11, longitudinal Kalker creep coefficient, Eq.(3) [N] (assumption)
    f11: "f11", NonNegative, [0.0, 1e10], 1.64e7;
    /// f22, lateral Kalker creep coefficient, Eq.(3) [N] (assumption)
    f22: "f22", NonNegative, [0.0, 1e10], 1.54e7;
    /// f23, lateral/spin Kalker creep coefficient, Eq.(3) [N m] (assumption)
    f23: "f23", NonNegative, [0.0, 1e8], 5.0e4;
    /// f33, spin Kalker creep coefficient, Eq.(3) [N m^2] (assumption)
    f33: "f33", NonNegative, [0.0, 1e6], 1.4e2;
    /// delta0, contact angle of the centred wheelset, Eq.(1) [rad] (assumption: 1:20 cone)
    delta0: "delta0", Angle, [0.0, 0.5], 0.05;
    /// eps0, contact-angle parameter, Eq.(1) [-] (assumption)
    eps0: "eps0", Finite, [-1e3, 1e3], 0.0;
    /// sigma, roll-angle parameter of the wheelset, Eq.(1) [-] (assumption)
    sigma: "sigma", Finite, [-10.0, 10.0], 0.05;
    /// d_e, longitudinal offset of the frame's centre of mass from the middle wheelset [m] (assumption)
    d_e: "d_e", Finite, [-5.0, 5.0], 0.0;
    /// v, forward speed [m/s]
    v: "v", Positive, [0.01, 1000.0], 100.0;
}

/// Named parameter sets.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Preset {
    /// New wheels, lambda = 0.056.
    New,
    /// Worn wheels, lambda = 0.15 (everything else as `New`).
    Worn,
}

impl Preset {
    pub fn from_name(s: &str) -> Result<Self, ModelError> {
        match s {
            "new" => Ok(Preset::New),
            "worn" => Ok(Preset::Worn),
            _ => Err(ModelError::UnknownPreset {
                name: s.to_string(),
            }),
        }
    }
    pub fn name(self) -> &'static str {
        match self {
            Preset::New => "new",
            Preset::Worn => "worn",
        }
    }
}

impl Param {
    /// Looks a parameter up by its symbol; the error names the unknown key.
    pub fn from_name(s: &str) -> Result<Self, ModelError> {
        Param::ALL
            .iter()
            .copied()
            .find(|p| p.name() == s)
            .ok_or_else(|| ModelError::UnknownParameter {
                name: s.to_string(),
            })
    }

    /// Checks one value against the parameter's physical range (`physical`) as well as `check`.
    /// Input from a user goes through this (unless they ask to explore outside the ranges).
    pub fn check_physical(self, value: f64) -> Result<(), ModelError> {
        self.check(value)?;
        let (lo, hi) = self.physical();
        if (lo..=hi).contains(&value) {
            Ok(())
        } else {
            Err(ModelError::Unphysical {
                name: self.name().to_string(),
                value,
                lo,
                hi,
                unit: self.unit(),
            })
        }
    }

    /// The parameter's unit, as in its field doc.
    pub fn unit(self) -> &'static str {
        let n = self.name();
        match n {
            "m_t" | "m_w" => "kg",
            "I_tx" | "I_tz" | "I_wy" | "I_wz" => "kg m^2",
            "v" => "m/s",
            "W" | "f11" | "f22" => "N",
            "f23" => "N m",
            "f33" => "N m^2",
            "delta0" => "rad",
            _ if n.starts_with("K_") => "N/m",
            _ if n.starts_with("C_") => "N s/m",
            _ => self.display().1,
        }
    }

    /// Checks one value: finite, and of the sign (or in the interval) that keeps the equations
    /// meaningful; `check_physical` adds the physical range.
    pub fn check(self, value: f64) -> Result<(), ModelError> {
        let bad = |reason: &'static str| {
            Err(ModelError::InvalidParameter {
                name: self.name().to_string(),
                value,
                reason,
            })
        };
        if !value.is_finite() {
            return bad("must be a finite number");
        }
        match self.range() {
            Range::Positive if value <= 0.0 => bad("must be > 0"),
            Range::NonNegative if value < 0.0 => bad("must be >= 0"),
            Range::Angle if !(0.0..std::f64::consts::FRAC_PI_2).contains(&value) => {
                bad("must lie in [0, pi/2) rad")
            }
            _ => Ok(()),
        }
    }

    /// A display scale and unit for plots: stiffnesses in MN/m, speed in m/s.
    pub fn display(self) -> (f64, &'static str) {
        let n = self.name();
        if n.starts_with("K_") {
            (1e-6, "MN/m")
        } else if n.starts_with("C_") {
            (1e-3, "kN s/m")
        } else if n == "v" {
            (1.0, "m/s")
        } else if matches!(n, "m_t" | "m_w") {
            (1.0, "kg")
        } else if matches!(
            n,
            "b1" | "b2" | "l1" | "h1" | "h2" | "r0" | "eta" | "b" | "d_e"
        ) {
            (1.0, "m")
        } else {
            (1.0, "-")
        }
    }
}

/// Parses TOML text into a table; a syntax error becomes one line with its line number.
pub fn parse_toml(text: &str) -> Result<toml::Table, ModelError> {
    text.parse::<toml::Table>().map_err(|e| {
        let line = e
            .span()
            .map(|s| text[..s.start.min(text.len())].lines().count().max(1));
        let msg: Vec<&str> = e
            .message()
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect();
        ModelError::Syntax {
            what: match line {
                Some(l) => format!("line {l}: {}", msg.join(", ")),
                None => msg.join(", "),
            },
        }
    })
}

impl Params {
    /// A preset's parameters at speed `v`.
    pub fn preset(p: Preset) -> Self {
        let mut x = Params::criterion();
        if p == Preset::Worn {
            x.lambda = 0.15;
        }
        x
    }

    /// Sets one parameter after checking it; the error names the field and the value.
    pub fn set(&mut self, p: Param, value: f64) -> Result<(), ModelError> {
        p.check(value)?;
        self.put(p, value);
        Ok(())
    }

    /// Sets a parameter by name: `set_named("K_py", 7e6)`.
    pub fn set_named(&mut self, name: &str, value: f64) -> Result<(), ModelError> {
        self.set(Param::from_name(name)?, value)
    }

    /// Applies `NAME=VALUE` (the CLI's `--set`).
    pub fn apply_assignment(&mut self, s: &str) -> Result<(), ModelError> {
        let (name, value) = s.split_once('=').ok_or_else(|| ModelError::Syntax {
            what: format!("--set {:?}: expected NAME=VALUE", cut(s)),
        })?;
        let name = name.trim();
        let value: f64 = value.trim().parse().map_err(|_| ModelError::Syntax {
            what: format!(
                "--set {}: {:?} is not a number",
                cut(name),
                cut(value.trim())
            ),
        })?;
        self.set_named(name, value)
    }

    /// Applies the keys of a TOML table (a parameter file, or a scan's `[params]`):
    /// `K_py` first, then the rest. Unknown keys and non-numbers are refused by name.
    pub fn apply_table(&mut self, table: &toml::Table) -> Result<(), ModelError> {
        let mut keys: Vec<&String> = table.keys().collect();
        keys.sort_by_key(|k| (k.as_str() != "K_py", k.as_str() == "preset"));
        for key in keys {
            if key == "preset" {
                continue;
            }
            let value = match &table[key] {
                toml::Value::Float(f) => *f,
                toml::Value::Integer(i) => *i as f64,
                toml::Value::Datetime(d) => {
                    return Err(ModelError::Syntax {
                        what: format!("{} = {d}: is a date, not a number", cut(key)),
                    })
                }
                other => {
                    return Err(ModelError::Syntax {
                        what: format!("{} = {}: expected a number", cut(key), toml_value(other)),
                    })
                }
            };
            self.set_named(key, value)?;
        }
        Ok(())
    }

    /// Reads a parameter file: optional `preset = "new"|"worn"` and any parameter keys.
    pub fn from_toml_str(text: &str) -> Result<Self, ModelError> {
        let table: toml::Table = text
            .parse()
            .map_err(|e: toml::de::Error| ModelError::Syntax {
                what: e.message().to_string(),
            })?;
        let mut p = match table.get("preset") {
            None => Params::criterion(),
            Some(toml::Value::String(s)) => Params::preset(Preset::from_name(s)?),
            Some(other) => {
                return Err(ModelError::Syntax {
                    what: format!(
                        "preset = {}: expected \"new\" or \"worn\"",
                        toml_value(other)
                    ),
                })
            }
        };
        p.apply_table(&table)?;
        Ok(p)
    }

    /// Checks every field (for values that did not come through `set`, e.g. deserialised).
    pub fn validate(&self) -> Result<(), ModelError> {
        for &p in Param::ALL {
            if p != Param::K_py {
                p.check(self.get(p))?;
            }
        }
        Ok(())
    }

    /// Checks every field against its physical range (`Param::check_physical`).
    pub fn check_physical(&self) -> Result<(), ModelError> {
        for &p in Param::ALL {
            if p != Param::K_py {
                p.check_physical(self.get(p))?;
            }
        }
        Ok(())
    }

    /// Nominal spin velocity Omega = v / r0 [rad/s].
    pub fn omega(&self) -> f64 {
        self.v / self.r0
    }

    /// Primary lateral stiffness of wheelset i (0, 1, 2).
    pub fn k_py(&self, i: usize) -> f64 {
        [self.K_py1, self.K_py2, self.K_py3][i]
    }

    /// Longitudinal position of wheelset i relative to the frame's centre of mass [m]:
    /// l1 - d_e, -d_e, -(l1 + d_e) (the l_b of Eq.(11) with its sign).
    pub fn x_wheelset(&self, i: usize) -> f64 {
        [self.l1 - self.d_e, -self.d_e, -(self.l1 + self.d_e)][i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_differ_in_lambda_alone() {
        let (n, w) = (Params::preset(Preset::New), Params::preset(Preset::Worn));
        assert_eq!(n.lambda, 0.056);
        assert_eq!(w.lambda, 0.15);
        for &p in Param::ALL {
            if p != Param::lambda {
                assert_eq!(n.get(p), w.get(p), "{}", p.name());
            }
        }
    }

    #[test]
    fn names_round_trip() {
        for &p in Param::ALL {
            assert_eq!(Param::from_name(p.name()).unwrap(), p);
        }
    }

    #[test]
    fn toml_overrides_and_alias_order() {
        let p = Params::from_toml_str("preset = \"worn\"\nK_py2 = 2.6e6\nK_py = 7e6\nv = 120\n")
            .unwrap();
        assert_eq!((p.K_py1, p.K_py2, p.K_py3), (7e6, 2.6e6, 7e6));
        assert_eq!(p.lambda, 0.15);
        assert_eq!(p.v, 120.0);
    }

    #[test]
    fn bad_input_is_refused_by_name() {
        let cases = [
            ("m_t = -1", "m_t"),
            ("m_w = 0", "m_w"),
            ("K_px = -3", "K_px"),
            ("mu = 0", "mu"),
            ("eta = -0.001", "eta"),
            ("v = 0", "v"),
            ("v = nan", "v"),
            ("K_py = inf", "K_py"),
            ("Kpy = 5", "Kpy"),
            ("K_py1 = \"a\"", "K_py1"),
            ("preset = \"old\"", "old"),
        ];
        for (text, name) in cases {
            let e = Params::from_toml_str(text).unwrap_err().to_string();
            assert!(e.contains(name), "{text:?} -> {e}");
            assert!(!e.contains('\n'), "one line: {e}");
        }
        // Outside the physical ranges: masses, stiffnesses, geometry, mu, lambda, v.
        let unphysical = [
            ("m_w", 1e308),
            ("m_t", 5e-324),
            ("K_r", 1e308),
            ("I_wz", 1e9),
            ("C_sy", 1e12),
            ("eta", 2.0),
            ("mu", 3.0),
            ("lambda", 5.0),
            ("v", 1e5),
            ("h2", -100.0),
        ];
        for (name, value) in unphysical {
            let p = Param::from_name(name).unwrap();
            assert!(
                p.check(value).is_ok(),
                "{name} = {value} has the right sign"
            );
            let e = p.check_physical(value).unwrap_err().to_string();
            assert!(e.contains(name) && e.contains("range"), "{e}");
            assert!(e.len() < 200, "short: {e}");
        }
        assert!(Params::criterion().check_physical().is_ok());
        assert!(Params::preset(Preset::Worn).check_physical().is_ok());
        let mut p = Params::criterion();
        let e = p.apply_assignment("K_py=abc").unwrap_err().to_string();
        assert!(e.contains("K_py"), "{e}");
        assert!(p.apply_assignment("K_py=7e6").is_ok());
        assert_eq!(p.K_py3, 7e6);
    }
}
