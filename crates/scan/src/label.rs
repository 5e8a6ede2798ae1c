//! Region-map labels: the class a cell gets per wheelset, as the paper draws them, their order
//! in legends, and the label of a set of coexisting attractors.

use crate::classify::{Attractor, Kind};
use crate::starts::Found;

/// The label a cell gets in a region map, per wheelset, as the paper draws them: "SHM and
/// 1-0-0" for motion without flange contact, "n-p-q" (with " AS" for an asymmetric orbit whose
/// p = q), "quasi-periodic", "chaotic", "unresolved", "diverged", "unstable equilibrium".
pub fn region_label(a: &Attractor, wheelset: usize) -> String {
    match a.kind {
        Kind::Stationary => "SHM and 1-0-0".into(),
        Kind::Periodic => {
            let w = &a.wheelsets[wheelset];
            match (a.n, w.p, w.q) {
                (Some(1), Some(0), Some(0)) => "SHM and 1-0-0".into(),
                (_, Some(p), Some(q)) if p == q && a.symmetric == Some(false) => {
                    format!("{} AS", w.symbol)
                }
                _ => w.symbol.clone(),
            }
        }
        Kind::QuasiPeriodic => "quasi-periodic".into(),
        Kind::Chaotic => "chaotic".into(),
        Kind::Unresolved => "unresolved".into(),
        Kind::Diverged => "diverged".into(),
        Kind::UnstableEquilibrium => "unstable equilibrium".into(),
    }
}

/// Sort key of a label: no contact first, then periodic classes by (n, p, q, S before AS),
/// then quasi-periodic, chaotic, unstable equilibrium, unresolved, diverged.
pub fn label_key(l: &str) -> (u8, Vec<u64>, String) {
    if l.starts_with("SHM") {
        return (0, vec![], l.into());
    }
    let head = l.split(' ').next().unwrap_or("");
    let nums: Vec<u64> = head.split('-').filter_map(|p| p.parse().ok()).collect();
    if nums.len() == 3 && head.split('-').count() == 3 {
        let mut k = nums;
        k.push(u64::from(l.ends_with(" AS")));
        return (1, k, l.into());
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
