//! Region-map labels: the class a cell gets per wheelset, as the paper draws them, their order
//! in legends, and the label of a set of coexisting attractors.

use crate::classify::{Attractor, Kind};
use crate::starts::Found;

/// The class a cell gets in a region map, per wheelset, as the paper draws it. Its text
/// ([`std::fmt::Display`]) is what maps, legends and `boundaries.csv` show, and
/// [`RegionLabel::parse`] reads that text back: the one place where labels are written and
/// read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RegionLabel {
    /// "SHM and 1-0-0": the centred state, or motion without flange contact.
    NoContact,
    /// "n-p-q" (n sigma_t points a period, p left and q right impacts), with " AS" when the
    /// orbit is asymmetric although p = q (for p != q the asymmetry is in the counts).
    Periodic {
        n: u64,
        p: u64,
        q: u64,
        asymmetric: bool,
    },
    QuasiPeriodic,
    Chaotic,
    UnstableEquilibrium,
    Unresolved,
    Diverged,
}

impl RegionLabel {
    /// The label of attractor `a` for `wheelset`.
    pub fn of(a: &Attractor, wheelset: usize) -> Self {
        match a.kind {
            Kind::Stationary => RegionLabel::NoContact,
            Kind::Periodic => {
                let w = &a.wheelsets[wheelset];
                match (a.n, w.p, w.q) {
                    (Some(1), Some(0), Some(0)) => RegionLabel::NoContact,
                    (Some(n), Some(p), Some(q)) => RegionLabel::Periodic {
                        n: n as u64,
                        p: p as u64,
                        q: q as u64,
                        asymmetric: p == q && a.symmetric == Some(false),
                    },
                    _ => RegionLabel::Unresolved,
                }
            }
            Kind::QuasiPeriodic => RegionLabel::QuasiPeriodic,
            Kind::Chaotic => RegionLabel::Chaotic,
            Kind::Unresolved => RegionLabel::Unresolved,
            Kind::Diverged => RegionLabel::Diverged,
            Kind::UnstableEquilibrium => RegionLabel::UnstableEquilibrium,
        }
    }

    /// Reads a label's text back ("SHM and 1-0-0", "1-2-2 AS", "chaotic", ...); None for text
    /// that is no label.
    pub fn parse(text: &str) -> Option<Self> {
        if text.starts_with("SHM") {
            return Some(RegionLabel::NoContact);
        }
        let named = [
            ("quasi-periodic", RegionLabel::QuasiPeriodic),
            ("chaotic", RegionLabel::Chaotic),
            ("unstable equilibrium", RegionLabel::UnstableEquilibrium),
            ("unresolved", RegionLabel::Unresolved),
            ("diverged", RegionLabel::Diverged),
        ];
        if let Some((_, l)) = named.iter().find(|(t, _)| *t == text) {
            return Some(*l);
        }
        let (symbol, asymmetric) = match text.strip_suffix(" AS") {
            Some(s) => (s, true),
            None => (text, false),
        };
        let parts: Vec<&str> = symbol.split('-').collect();
        let nums: Vec<u64> = parts.iter().filter_map(|s| s.parse().ok()).collect();
        match (parts.len(), nums.as_slice()) {
            (3, &[n, p, q]) => Some(RegionLabel::Periodic {
                n,
                p,
                q,
                asymmetric,
            }),
            _ => None,
        }
    }

    /// Symmetric motion: no contact, or period-n with p = q and not marked AS.
    pub fn is_symmetric(&self) -> bool {
        match *self {
            RegionLabel::NoContact => true,
            RegionLabel::Periodic {
                p, q, asymmetric, ..
            } => p == q && !asymmetric,
            _ => false,
        }
    }
}

impl std::fmt::Display for RegionLabel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RegionLabel::NoContact => write!(f, "SHM and 1-0-0"),
            RegionLabel::Periodic {
                n,
                p,
                q,
                asymmetric,
            } => write!(f, "{n}-{p}-{q}{}", if *asymmetric { " AS" } else { "" }),
            RegionLabel::QuasiPeriodic => write!(f, "quasi-periodic"),
            RegionLabel::Chaotic => write!(f, "chaotic"),
            RegionLabel::UnstableEquilibrium => write!(f, "unstable equilibrium"),
            RegionLabel::Unresolved => write!(f, "unresolved"),
            RegionLabel::Diverged => write!(f, "diverged"),
        }
    }
}

/// The label a cell gets in a region map, per wheelset ([`RegionLabel::of`] as text).
pub fn region_label(a: &Attractor, wheelset: usize) -> String {
    RegionLabel::of(a, wheelset).to_string()
}

/// Sort key of a label (or of a set label, by its first member): no contact first, then
/// periodic classes by (n, p, q, S before AS), then quasi-periodic, chaotic, unstable
/// equilibrium, unresolved, diverged.
pub fn label_key(l: &str) -> (u8, Vec<u64>, String) {
    if l.starts_with("SHM") {
        return (0, vec![], l.into());
    }
    // The first member's n-p-q (its head word); AS where the text ends so.
    let head = l.split(' ').next().unwrap_or("");
    if let Some(RegionLabel::Periodic { n, p, q, .. }) = RegionLabel::parse(head) {
        return (1, vec![n, p, q, u64::from(l.ends_with(" AS"))], l.into());
    }
    let rank = [
        "quasi-periodic",
        "chaotic",
        "unstable equilibrium",
        "unresolved",
        "diverged",
    ]
    .iter()
    .position(|k| *k == l)
    .unwrap_or(5);
    (2 + rank as u8, vec![], l.into())
}

/// The label of a cell's set of distinct attractors for one wheelset: the distinct labels in
/// [`label_key`] order joined by " + " ("SHM and 1-0-0 + 1-2-2"); a single label alone.
pub fn set_label(found: &[Found], wheelset: usize) -> String {
    let mut labels: Vec<String> = found
        .iter()
        .map(|f| region_label(f.attractor, wheelset))
        .collect();
    labels.sort_by_key(|l| label_key(l));
    labels.dedup();
    labels.join(" + ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_read_back_as_written() {
        for text in [
            "SHM and 1-0-0",
            "1-2-2",
            "1-2-2 AS",
            "1-0-2",
            "10-16-16",
            "quasi-periodic",
            "chaotic",
            "unstable equilibrium",
            "unresolved",
            "diverged",
        ] {
            let l = RegionLabel::parse(text).unwrap_or_else(|| panic!("{text}"));
            assert_eq!(l.to_string(), text);
        }
        for text in ["1-2", "1-2-x", "SHM", "1-2-2 + 1-1-1", "hunting"] {
            assert_eq!(RegionLabel::parse(text).is_some(), text == "SHM", "{text}");
        }
        // Symmetry: p = q without AS; a one-sided count is asymmetric by itself.
        let sym = |t: &str| RegionLabel::parse(t).unwrap().is_symmetric();
        assert!(sym("1-2-2") && sym("SHM and 1-0-0"));
        assert!(!sym("1-2-2 AS") && !sym("1-0-2") && !sym("chaotic"));
    }

    #[test]
    fn order_is_n_then_p_then_q() {
        let mut v = vec![
            "chaotic",
            "2-0-4",
            "1-2-2 AS",
            "1-2-2",
            "SHM and 1-0-0",
            "1-1-1",
            "unresolved",
            "1-0-2",
            "unstable equilibrium",
            "10-1-1",
        ];
        v.sort_by_key(|l| label_key(l));
        assert_eq!(
            v,
            vec![
                "SHM and 1-0-0",
                "1-0-2",
                "1-1-1",
                "1-2-2",
                "1-2-2 AS",
                "2-0-4",
                "10-1-1",
                "chaotic",
                "unstable equilibrium",
                "unresolved"
            ]
        );
    }
}
