//! The project-wide class palette: one fixed colour (and fill) per hunting-class
//! label, the same on every map, never chosen by order of appearance.
//!
//! # Design
//!
//! Labels are the paper's n-p-q symbols ("1-2-2" = period 1 with 2 left and
//! 2 right flange impacts; a trailing " AS" marks an asymmetric orbit of a
//! symmetric class) and a few words. Families are told apart by lightness
//! and saturation, members of a family by hue:
//!
//! | family | colours |
//! |---|---|
//! | period 1, symmetric 1-1-1 … 1-5-5 | Okabe–Ito: blue, bluish green, orange, vermillion, reddish purple |
//! | period 1, asymmetric / one-sided (1-0-1, 1-1-0, 1-0-2, 1-2-0, 1-1-2, 1-2-1, 1-2-3, 1-3-2) | saturated: violet, yellow, cyan, brown, magenta, lime, dark blue, olive |
//! | "… AS" | the class's own colour tinted 45 % towards white (same hue, lighter) |
//! | n = 2 (2-2-2, 2-2-4, 2-4-2, 2-0-4, 2-4-0, 2-4-4, 2-3-1, 2-4-1) | light, desaturated tints (CIELAB L* 60–80, chroma 20–45) |
//! | n ≥ 3 (3-3-3, 3-4-4, 3-6-6, 4-8-8, 4-0-9, 5-10-10, 7-16-16) | dark, muted tones (L* 24–45) |
//! | "SHM and 1-0-0" (any k-0-0) | pale blue |
//! | quasi-periodic / chaotic | mid grey / dark grey |
//! | unresolved | light grey, hatched with thin grey lines |
//! | unstable equilibrium | pale peach, hatched |
//! | diverged | dark red |
//!
//! The labels of [`DOCUMENTED_LABELS`] have pairwise CIE76 colour differences
//! above 10 (a test measures it). Any other n-p-q gets a colour generated in
//! its family's lightness and chroma band with a hue hashed from the label,
//! so distinct labels may share a colour only beyond that set. A coexistence
//! set "A + B" (the attractors found in one cell) is drawn as diagonal
//! stripes of its members' colours ([`class_fill`]).
//!
//! The period-1 symmetric classes use the Okabe–Ito set, which stays
//! distinguishable under the common forms of colour-vision deficiency; with
//! 40 classes no palette can be, so families also differ in lightness.

/// An sRGB colour.
pub type Rgb = (u8, u8, u8);

/// How the cells of a class are filled, over its colour.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum ClassFill {
    /// Plain colour.
    #[default]
    Solid,
    /// Diagonal stripes ("/") of these colours in turn: a coexistence set,
    /// one stripe colour per member attractor.
    Stripes(Vec<Rgb>),
    /// Thin diagonal lines ("\") of this colour over the class colour.
    Hatch(Rgb),
}

/// The labels whose colours are fixed by the table (pairwise CIE76
/// ΔE > 10): the classes the project's maps show most often.
pub const DOCUMENTED_LABELS: [&str; 40] = [
    "SHM and 1-0-0",
    "1-1-1",
    "1-1-1 AS",
    "1-2-2",
    "1-2-2 AS",
    "1-3-3",
    "1-3-3 AS",
    "1-4-4",
    "1-5-5",
    "1-0-1",
    "1-1-0",
    "1-0-2",
    "1-2-0",
    "1-1-2",
    "1-2-1",
    "1-1-2 AS",
    "1-2-1 AS",
    "1-2-3",
    "1-3-2",
    "2-2-4",
    "2-4-2",
    "2-0-4",
    "2-4-0",
    "2-4-4",
    "2-4-4 AS",
    "2-2-2",
    "2-3-1",
    "2-4-1",
    "3-3-3",
    "3-4-4",
    "3-6-6",
    "4-8-8",
    "4-0-9",
    "5-10-10",
    "7-16-16",
    "quasi-periodic",
    "chaotic",
    "unresolved",
    "unstable equilibrium",
    "diverged",
];

/// Pale blue: stationary motion ("SHM and 1-0-0").
pub const STATIONARY: Rgb = (200, 225, 248);
/// Mid grey: quasi-periodic motion.
pub const QUASI_PERIODIC: Rgb = (150, 150, 150);
/// Dark grey: chaotic motion.
pub const CHAOTIC: Rgb = (80, 80, 80);
/// Light grey (hatched): the classifier could not decide.
pub const UNRESOLVED: Rgb = (205, 205, 205);
/// Pale peach (hatched): the motion stays near an unstable centred state.
pub const UNSTABLE_EQUILIBRIUM: Rgb = (240, 205, 180);
/// Dark red: the integration diverged (derailment, blow-up).
pub const DIVERGED: Rgb = (110, 10, 20);
/// The hatch lines over unresolved and unstable-equilibrium cells.
pub const HATCH: Rgb = (150, 150, 150);

/// How much an " AS" class is tinted towards white.
const AS_TINT: f64 = 0.45;

/// Fixed colours of the periodic classes, keyed by (n, p, q).
const TABLE: [((u64, u64, u64), Rgb); 28] = [
    // Period 1, symmetric: Okabe-Ito.
    ((1, 1, 1), (0, 114, 178)),
    ((1, 2, 2), (0, 158, 115)),
    ((1, 3, 3), (230, 159, 0)),
    ((1, 4, 4), (213, 94, 0)),
    ((1, 5, 5), (204, 121, 167)),
    // Period 1, asymmetric and one-sided: saturated.
    ((1, 0, 1), (136, 46, 172)),
    ((1, 1, 0), (240, 228, 66)),
    ((1, 0, 2), (0, 170, 200)),
    ((1, 2, 0), (140, 80, 30)),
    ((1, 1, 2), (238, 51, 119)),
    ((1, 2, 1), (140, 200, 0)),
    ((1, 2, 3), (20, 50, 140)),
    ((1, 3, 2), (110, 110, 0)),
    // Period 2: light, desaturated.
    ((2, 2, 2), (240, 160, 130)),
    ((2, 2, 4), (200, 180, 250)),
    ((2, 4, 2), (170, 150, 100)),
    ((2, 0, 4), (150, 140, 180)),
    ((2, 4, 0), (190, 130, 130)),
    ((2, 4, 4), (120, 160, 90)),
    ((2, 3, 1), (230, 180, 210)),
    ((2, 4, 1), (120, 160, 230)),
    // Period 3 and more: dark, muted.
    ((3, 3, 3), (110, 10, 80)),
    ((3, 4, 4), (10, 70, 20)),
    ((3, 6, 6), (70, 50, 90)),
    ((4, 8, 8), (70, 60, 10)),
    ((4, 0, 9), (20, 110, 100)),
    ((5, 10, 10), (120, 60, 70)),
    ((7, 16, 16), (0, 70, 100)),
];

/// A parsed class label.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Class {
    Stationary,
    Periodic { n: u64, p: u64, q: u64, asym: bool },
    QuasiPeriodic,
    Chaotic,
    UnstableEquilibrium,
    Unresolved,
    Diverged,
    Other(String),
}

fn parse_triple(l: &str) -> Option<(u64, u64, u64)> {
    let mut it = l.split('-').map(|p| p.trim().parse::<u64>());
    let a = it.next()?.ok()?;
    let b = it.next()?.ok()?;
    let c = it.next()?.ok()?;
    if it.next().is_some() {
        return None;
    }
    Some((a, b, c))
}

/// Parses one (non-set) label, case-insensitive and trimmed.
fn parse(label: &str) -> Class {
    let l = label.trim().to_ascii_lowercase();
    if l.contains("shm") || l == "stationary" || l == "stable" {
        return Class::Stationary;
    }
    if l.starts_with("quasi") || l == "qp" || l == "torus" {
        return Class::QuasiPeriodic;
    }
    if l.starts_with("chao") {
        return Class::Chaotic;
    }
    if l.starts_with("unstable") {
        return Class::UnstableEquilibrium;
    }
    if l.starts_with("unresolved") || l == "unknown" || l == "undetermined" {
        return Class::Unresolved;
    }
    if l.starts_with("diverg") || l.contains("derail") || l.contains("blow") {
        return Class::Diverged;
    }
    let (head, asym) = match l.strip_suffix(" as") {
        Some(h) => (h.trim_end(), true),
        None => (l.as_str(), false),
    };
    match parse_triple(head) {
        Some((_, 0, 0)) => Class::Stationary,
        Some((n, p, q)) => Class::Periodic { n, p, q, asym },
        None => Class::Other(l),
    }
}

/// The members of a coexistence set "A + B + …" (one member for a plain label).
pub fn class_members(label: &str) -> Vec<&str> {
    label
        .split(" + ")
        .map(str::trim)
        .filter(|m| !m.is_empty())
        .collect()
}

fn fnv1a(s: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in s.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// sRGB of CIELAB (D65) `(l, a, b)`, clamped into the gamut channel by channel.
pub fn lab_to_rgb(l: f64, a: f64, b: f64) -> Rgb {
    let fy = (l + 16.0) / 116.0;
    let fx = fy + a / 500.0;
    let fz = fy - b / 200.0;
    let finv = |t: f64| {
        if t > 6.0 / 29.0 {
            t * t * t
        } else {
            3.0 * (6.0f64 / 29.0).powi(2) * (t - 4.0 / 29.0)
        }
    };
    let (x, y, z) = (0.95047 * finv(fx), finv(fy), 1.08883 * finv(fz));
    let r = 3.2406 * x - 1.5372 * y - 0.4986 * z;
    let g = -0.9689 * x + 1.8758 * y + 0.0415 * z;
    let bl = 0.0557 * x - 0.2040 * y + 1.0570 * z;
    let enc = |c: f64| {
        let c = c.clamp(0.0, 1.0);
        let v = if c <= 0.003_130_8 {
            12.92 * c
        } else {
            1.055 * c.powf(1.0 / 2.4) - 0.055
        };
        (v * 255.0).round().clamp(0.0, 255.0) as u8
    };
    (enc(r), enc(g), enc(bl))
}

/// A colour of lightness `l` and chroma `c` (CIELAB) with a hue hashed from `key`.
fn generated(key: &str, l: f64, c: f64) -> Rgb {
    let h = (fnv1a(key) % 360) as f64;
    let (s, co) = h.to_radians().sin_cos();
    lab_to_rgb(l, c * co, c * s)
}

fn tint(c: Rgb, t: f64) -> Rgb {
    let f = |v: u8| (f64::from(v) + (255.0 - f64::from(v)) * t).round() as u8;
    (f(c.0), f(c.1), f(c.2))
}

fn periodic_color(n: u64, p: u64, q: u64) -> Rgb {
    if let Some((_, c)) = TABLE.iter().find(|(k, _)| *k == (n, p, q)) {
        return *c;
    }
    let key = format!("{n}-{p}-{q}");
    match n {
        0 | 1 => generated(&key, 55.0, 60.0),
        2 => generated(&key, 70.0, 32.0),
        _ => generated(&key, 34.0, 35.0),
    }
}

fn single_color(label: &str) -> Rgb {
    match parse(label) {
        Class::Stationary => STATIONARY,
        Class::Periodic { n, p, q, asym } => {
            let c = periodic_color(n, p, q);
            if asym {
                tint(c, AS_TINT)
            } else {
                c
            }
        }
        Class::QuasiPeriodic => QUASI_PERIODIC,
        Class::Chaotic => CHAOTIC,
        Class::UnstableEquilibrium => UNSTABLE_EQUILIBRIUM,
        Class::Unresolved => UNRESOLVED,
        Class::Diverged => DIVERGED,
        Class::Other(l) => generated(&l, 60.0, 40.0),
    }
}

/// The fixed colour of a hunting-class label (see the module docs for the
/// palette); the same label gives the same colour on every map.
///
/// Matching is case-insensitive on the trimmed label: anything containing
/// "shm", "stationary", "stable" and any "k-0-0" are stationary;
/// "quasi…"/"qp"/"torus", "chao…", "unstable …", "unresolved"/"unknown",
/// "diverg…"/"…derail…"/"…blow…" are the neutral classes; "n-p-q" and
/// "n-p-q AS" are periodic. A coexistence set "A + B" has the colour of its
/// first member (its cells are striped, see [`class_fill`]); a label that is
/// none of these gets a hashed hue of mid lightness.
pub fn class_color(label: &str) -> Rgb {
    match class_members(label).first() {
        Some(first) => single_color(first),
        None => single_color(label),
    }
}

/// The fill of a label's cells: stripes of the members' colours for a
/// coexistence set "A + B + …" (each member coloured by [`class_color`]),
/// a hatch for unresolved and unstable-equilibrium cells, plain otherwise.
pub fn class_fill(label: &str) -> ClassFill {
    let members = class_members(label);
    if members.len() > 1 {
        return ClassFill::Stripes(members.iter().map(|m| single_color(m)).collect());
    }
    match parse(label) {
        Class::Unresolved | Class::UnstableEquilibrium => ClassFill::Hatch(HATCH),
        _ => ClassFill::Solid,
    }
}

/// Sort key of one label: rank, numbers, label.
fn single_order(label: &str) -> (u8, Vec<u64>, String) {
    let key = label.trim().to_string();
    match parse(label) {
        Class::Stationary => (0, vec![], key),
        Class::Periodic { n, p, q, asym } => (1, vec![n, p, q, u64::from(asym)], key),
        Class::QuasiPeriodic => (2, vec![], key),
        Class::Chaotic => (3, vec![], key),
        Class::UnstableEquilibrium => (4, vec![], key),
        Class::Unresolved => (5, vec![], key),
        Class::Diverged => (6, vec![], key),
        Class::Other(_) => (7, vec![], key),
    }
}

/// Legend sort key of a label: single classes before coexistence sets; a
/// single class by SHM first, then periodic by (n, p, q, S before AS), then
/// quasi-periodic, chaotic, unstable equilibrium, unresolved, diverged, other
/// labels; a set "A + B" by the keys of its members in turn.
pub fn class_order(label: &str) -> (bool, Vec<(u8, Vec<u64>, String)>) {
    let members = class_members(label);
    (
        members.len() > 1,
        members.into_iter().map(single_order).collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_orders() {
        let mut l = vec![
            "diverged",
            "1-2-2 + 1-1-1 AS",
            "unresolved",
            "2-4-4",
            "1-2-2 AS",
            "chaotic",
            "1-10-10",
            "1-2-2",
            "SHM and 1-0-0 + 1-2-2",
            "quasi-periodic",
            "1-1-2",
            "SHM and 1-0-0",
            "unstable equilibrium",
        ];
        l.sort_by_key(|s| class_order(s));
        assert_eq!(
            l,
            [
                "SHM and 1-0-0",
                "1-1-2",
                "1-2-2",
                "1-2-2 AS",
                "1-10-10",
                "2-4-4",
                "quasi-periodic",
                "chaotic",
                "unstable equilibrium",
                "unresolved",
                "diverged",
                "SHM and 1-0-0 + 1-2-2",
                "1-2-2 + 1-1-1 AS",
            ]
        );
    }

    #[test]
    fn fills() {
        assert_eq!(
            class_fill("SHM and 1-0-0 + 1-2-2"),
            ClassFill::Stripes(vec![STATIONARY, class_color("1-2-2")])
        );
        assert_eq!(class_color("1-2-2 + 1-1-1 AS"), class_color("1-2-2"));
        assert_eq!(class_fill("unresolved"), ClassFill::Hatch(HATCH));
        assert_eq!(class_fill("1-2-2"), ClassFill::Solid);
        assert_eq!(class_color("1-2-2 as"), tint(class_color("1-2-2"), AS_TINT));
        assert_eq!(class_color("3-0-0"), STATIONARY);
        // Generated colours stay in their family's lightness band.
        let lum = |c: Rgb| u32::from(c.0) + u32::from(c.1) + u32::from(c.2);
        assert!(lum(class_color("9-20-20")) < lum(class_color("2-6-6")));
        assert_eq!(lab_to_rgb(100.0, 0.0, 0.0), (255, 255, 255));
        assert_eq!(lab_to_rgb(0.0, 0.0, 0.0), (0, 0, 0));
    }
}
