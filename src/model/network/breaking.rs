//! Threads breaking during a run (issue 19: "a thread that breaks is removed during the run
//! and reported as an event").
//!
//! **What is removed: the segment, not the whole thread.** A real thread fails at one
//! cross-section; its two pieces stay fixed at their ends, lose their tension at once (the
//! pieces are in series with the break) and recoil, carrying their mass. The bead model's
//! smallest piece of a thread is a segment, so the discrete break is the removal of the
//! segment stretched past its kind's breaking strain: the rest of the thread stays, with its
//! beads and their momentum, slack and free to recoil. Removing the whole thread would delete
//! beads that carry mass and momentum (the energy and the momentum the pieces take away
//! would vanish) and would be wrong for a thread of many segments hanging from its ends. A
//! massless thread has one segment: there the two choices are the same.
//!
//! **When**: after every step, with the new positions, before the forces of the next step
//! are evaluated (both solvers, so that at equal steps they break the same segment on the
//! same step). In one step a thread breaks at most once — at its most strained segment past
//! the breaking strain: once it broke there its other segments carry no tension. The strain
//! compared is the elastic one, (ℓ − ℓ₀)/ℓ₀ (a viscous tension does not break silk in this
//! model: the breaking strains quoted are from quasi-static tests, Gosline et al. 1999).

use super::beads::BeadModel;

/// A segment that broke: which, when, and at what strain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Break {
    /// Time, s (the end of the step it was detected on).
    pub t: f64,
    /// The web thread it belongs to (index in the web's thread list).
    pub thread: usize,
    /// The bead segment removed (index in [`BeadModel::segments`]).
    pub segment: usize,
    /// Its strain (ℓ − ℓ₀)/ℓ₀ when it broke (above its kind's breaking strain).
    pub strain: f64,
}

impl BeadModel {
    /// Whether any silk of the model can break.
    pub fn can_break(&self) -> bool {
        self.silks.iter().any(|s| s.breaking_strain.is_some())
    }

    /// The segments that break now, given each segment's current length `length(s)` (m) and
    /// which are already `broken`: per thread, the intact segment of largest strain among
    /// those past their breaking strain, in segment order. Marks them in `broken`.
    pub fn breaking(
        &self,
        t: f64,
        length: impl Fn(usize) -> f64,
        broken: &mut [bool],
    ) -> Vec<Break> {
        let mut found: Vec<Break> = Vec::new();
        for (s, seg) in self.segments.iter().enumerate() {
            if broken[s] || self.silk(s).breaking_strain.is_none() {
                continue;
            }
            let strain = (length(s) - seg.natural_length) / seg.natural_length;
            if !self.silk(s).breaks(strain) {
                continue;
            }
            match found.iter_mut().find(|b| b.thread == seg.thread) {
                Some(b) if b.strain < strain => {
                    b.segment = s;
                    b.strain = strain;
                }
                Some(_) => {}
                None => found.push(Break {
                    t,
                    thread: seg.thread,
                    segment: s,
                    strain,
                }),
            }
        }
        // A thread already broken elsewhere carries no tension: it cannot break again.
        found.retain(|b| {
            !self
                .segments
                .iter()
                .enumerate()
                .any(|(s, seg)| seg.thread == b.thread && broken[s])
        });
        found.sort_by_key(|b| b.segment);
        for b in &found {
            broken[b.segment] = true;
        }
        found
    }
}
