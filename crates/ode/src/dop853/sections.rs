//! Poincaré sections: setting them and their signs at a start, the crossing of a terminal
//! section that cuts a trial step (located on its dense output), and the crossings of the
//! other sections within an accepted step, queued in time order. Their state is [`Sections`].

use super::crossing::{theta_tol, Crossing, Cut};
use super::dense::{dense_value, Dense};
use super::state::State;
use crate::events::{crossing, illinois, Pending, PendingKind, Queue, Section, GRID};
use crate::tableau as tb;
use crate::{OdeError, Settings};

/// The sections watched and their signs.
#[derive(Debug, Clone)]
pub(super) struct Sections {
    pub(super) list: Vec<Section>,
    pub(super) has_terminal: bool,
    /// Section functions at the start of the next step (0 = just landed on it).
    pub(super) g_prev: Vec<f64>,
}

impl Sections {
    /// None.
    #[inline]
    pub(super) fn new() -> Self {
        Sections {
            list: Vec::new(),
            has_terminal: false,
            g_prev: Vec::new(),
        }
    }

    /// Watches `sections` from now on (replacing any before), with their signs at the state
    /// `x` with derivative `f`; room in `queue` for the reports of one step.
    #[inline]
    pub(super) fn set(
        &mut self,
        sections: Vec<Section>,
        x: &[f64],
        f: &[f64],
        settings: &Settings,
        queue: &mut Queue,
    ) -> Result<(), OdeError> {
        for s in &sections {
            s.check(x.len())?;
        }
        self.has_terminal = sections.iter().any(|s| s.terminal);
        self.g_prev = vec![0.0; sections.len()];
        // A section can cross at most once per sample interval; plus a switch and Done.
        queue.reserve_total(4 * sections.len() + 2);
        self.list = sections;
        self.init_signs(x, f, settings);
        Ok(())
    }

    /// The section functions at the state `x` with derivative `f`, 0 for a section the state
    /// lies on (within `event_tol` in t).
    #[inline]
    pub(super) fn init_signs(&mut self, x: &[f64], f: &[f64], settings: &Settings) {
        let tol = 2.0 * settings.event_tol;
        for (gp, s) in self.g_prev.iter_mut().zip(&self.list) {
            let g = s.g(x);
            *gp = if g.abs() <= tol * f[s.index].abs() {
                0.0
            } else {
                g
            };
        }
    }

    /// The earliest crossing of a terminal section (in its direction) within the trial step
    /// ending at `x_new` with dense-output coefficients `cont`, tested at the step's end and
    /// its interior sample points, located on the dense output; it replaces `best` where it
    /// comes first.
    #[inline]
    pub(super) fn find_terminal_cut(
        &self,
        cont: &[f64],
        x_new: &[f64],
        tol: f64,
        best: &mut Option<Crossing>,
    ) {
        let mut consider = |c: Crossing| {
            if best.is_none_or(|b| c.theta < b.theta) {
                *best = Some(c);
            }
        };
        for (s, sec) in self.list.iter().enumerate() {
            if !sec.terminal {
                continue;
            }
            let c = &cont[sec.index * tb::N_CONT..(sec.index + 1) * tb::N_CONT];
            let mut gl = self.g_prev[s];
            for j in 1..GRID.len() {
                let gr = if j == GRID.len() - 1 {
                    sec.g(x_new)
                } else {
                    dense_value(c, GRID[j]) - sec.value
                };
                if let Some(rising) = crossing(gl, gr) {
                    if sec.direction.accepts(rising) {
                        let (lo, hi) = (GRID[j - 1], GRID[j]);
                        let theta =
                            illinois(|th| dense_value(c, th) - sec.value, lo, gl, hi, gr, tol);
                        consider(Crossing {
                            cut: Cut::Section(s),
                            theta,
                            bracket: (lo, hi),
                            rising,
                        });
                        break;
                    }
                }
                gl = gr;
            }
        }
    }

    /// Queues the crossings of the sections (but the one the step was cut on) within the
    /// accepted step that ended at `st` and that `dense` covers, located on its dense output;
    /// updates the section signs. (Not called where no section is watched.) Inlined into its
    /// one caller, the step, as it was as a method of the stepper.
    #[inline(always)]
    pub(super) fn locate_events(
        &mut self,
        dense: &Dense,
        st: &State,
        settings: &Settings,
        cut_section: Option<usize>,
        queue: &mut Queue,
    ) {
        let tol = theta_tol(settings, dense.h);
        for (s, sec) in self.list.iter().enumerate() {
            let g_end = sec.g(&st.x);
            if Some(s) == cut_section {
                self.g_prev[s] = 0.0;
                continue;
            }
            let c = &dense.cont[sec.index * tb::N_CONT..(sec.index + 1) * tb::N_CONT];
            let mut gl = self.g_prev[s];
            for j in 1..GRID.len() {
                let gr = if j == GRID.len() - 1 {
                    g_end
                } else {
                    dense_value(c, GRID[j]) - sec.value
                };
                if let Some(rising) = crossing(gl, gr) {
                    if sec.direction.accepts(rising) {
                        let theta = illinois(
                            |th| dense_value(c, th) - sec.value,
                            GRID[j - 1],
                            gl,
                            GRID[j],
                            gr,
                            tol,
                        );
                        let t = if theta >= 1.0 {
                            st.t
                        } else {
                            dense.t_old + theta * dense.h
                        };
                        queue.push(
                            Pending {
                                t,
                                kind: PendingKind::Event {
                                    section: s,
                                    rising,
                                    at_state: false,
                                },
                            },
                            st.dir,
                        );
                    }
                }
                gl = gr;
            }
            self.g_prev[s] = g_end;
        }
    }
}
