//! Poincaré sections: setting them and their signs at a start, the crossing of a terminal
//! section that cuts a trial step (located on its dense output), and the crossings of the
//! other sections within an accepted step, queued in time order.

use super::dense::dense_value;
use super::surfaces::{Crossing, Cut};
use super::Dop853;
use crate::events::{crossing, illinois, Pending, PendingKind, Section, GRID};
use crate::tableau as tb;
use crate::OdeError;
use huntmap_system::VectorField;

impl<F: VectorField> Dop853<F> {
    /// Builder form of [`Dop853::set_sections`].
    pub fn with_sections(mut self, sections: Vec<Section>) -> Result<Self, OdeError> {
        self.set_sections(sections)?;
        Ok(self)
    }

    /// Watches these sections from now on (replacing any before). A section on which the
    /// current state lies (within `event_tol` in t) does not fire at the start.
    pub fn set_sections(&mut self, sections: Vec<Section>) -> Result<(), OdeError> {
        for s in &sections {
            s.check(self.n)?;
        }
        self.has_terminal = sections.iter().any(|s| s.terminal);
        self.g_prev = vec![0.0; sections.len()];
        // A section can cross at most once per sample interval; plus a switch and Done.
        self.queue.reserve_total(4 * sections.len() + 2);
        self.sections = sections;
        self.init_section_signs();
        Ok(())
    }

    /// The sections watched.
    pub fn sections(&self) -> &[Section] {
        &self.sections
    }

    pub(super) fn init_section_signs(&mut self) {
        let tol = 2.0 * self.settings.event_tol;
        for (gp, s) in self.g_prev.iter_mut().zip(&self.sections) {
            let g = s.g(&self.x);
            *gp = if g.abs() <= tol * self.f[s.index].abs() {
                0.0
            } else {
                g
            };
        }
    }
    /// The earliest crossing of a terminal section (in its direction) within the trial step,
    /// tested at the step's end and its interior sample points, located on the dense output;
    /// it replaces `best` where it comes first.
    pub(super) fn find_terminal_cut(&self, tol: f64, best: &mut Option<Crossing>) {
        let mut consider = |c: Crossing| {
            if best.is_none_or(|b| c.theta < b.theta) {
                *best = Some(c);
            }
        };
        for (s, sec) in self.sections.iter().enumerate() {
            if !sec.terminal {
                continue;
            }
            let c = &self.cont[sec.index * tb::N_CONT..(sec.index + 1) * tb::N_CONT];
            let mut gl = self.g_prev[s];
            for j in 1..GRID.len() {
                let gr = if j == GRID.len() - 1 {
                    sec.g(&self.x_new)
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
                            lo,
                            hi,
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
    /// accepted step, located on its dense output; updates the section signs.
    pub(super) fn locate_section_events(&mut self, cut_section: Option<usize>) {
        if self.sections.is_empty() {
            return;
        }
        let tol = self.theta_tol(self.h_dense);
        for (s, sec) in self.sections.iter().enumerate() {
            let g_end = sec.g(&self.x);
            if Some(s) == cut_section {
                self.g_prev[s] = 0.0;
                continue;
            }
            let c = &self.cont[sec.index * tb::N_CONT..(sec.index + 1) * tb::N_CONT];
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
                            self.t
                        } else {
                            self.t_old + theta * self.h_dense
                        };
                        self.queue.push(
                            Pending {
                                t,
                                kind: PendingKind::Event {
                                    section: s,
                                    rising,
                                    at_state: false,
                                },
                            },
                            self.dir,
                        );
                    }
                }
                gl = gr;
            }
            self.g_prev[s] = g_end;
        }
    }
}
