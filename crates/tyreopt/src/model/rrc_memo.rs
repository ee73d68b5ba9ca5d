//! A per-[`super::Compiled`] memo of the surrogate RRC tables: the RBF evaluation of a tyre's
//! RRC over the speed grid is most of what preparing a fitment costs, and it depends only on
//! the surrogate, the tyre's RRC inputs and the per-tyre load (the speed grid and the mean
//! moving speed are the compiled mission's). Fitments that repeat a tyre at the same load (the
//! same fitment evaluated again, a catalogue ranked with repeats, the steer tyre of a
//! rear-tyre sweep) read the table back instead of evaluating the surrogate again.
//!
//! The key holds every input of the table exactly (floats by their bits, the surrogate by its
//! `Arc`, which the key keeps alive so its address cannot be reused), so a hit returns exactly
//! what the computation would: results are bit for bit the same with or without the memo.

use crate::tyre::rrc_surrogate::{OutsidePolicy, RrcSurrogate};
use crate::tyre::{RrcChoice, SpeedTable};
use std::sync::{Arc, Mutex};

/// How many tables the memo keeps (replaced round-robin): enough for a fitment's axles.
const SLOTS: usize = 8;

/// Every input of one surrogate-based RRC table.
#[derive(Debug, Clone)]
pub(super) struct RrcKey {
    /// The surrogate evaluated.
    pub surrogate: Arc<RrcSurrogate>,
    /// 0 for `Surrogate`, 1 for `Anchored`.
    pub kind: u8,
    /// The outside policy (`Surrogate` only; `Error` for `Anchored`).
    pub policy: OutsidePolicy,
    /// Load, pressure, diameter, width, groove, new groove, and for `Anchored` the label RRC,
    /// its test load and test pressure (0 otherwise), as bits.
    pub bits: [u64; 9],
}

impl RrcKey {
    fn same(&self, o: &RrcKey) -> bool {
        Arc::ptr_eq(&self.surrogate, &o.surrogate)
            && self.kind == o.kind
            && self.policy == o.policy
            && self.bits == o.bits
    }
}

/// A table and what [`super::Compiled`]'s `rrc_table` returns with it: the model used, the
/// new-over-life ratio, whether the anchored model fell back.
pub(super) type RrcValue = (SpeedTable, RrcChoice, f64, bool);

/// The memo: a few (key, table) slots behind a lock (a thread that finds it taken computes
/// the table itself).
#[derive(Default)]
pub(super) struct RrcMemo {
    slots: Mutex<Slots>,
}

#[derive(Default)]
struct Slots {
    entries: Vec<(RrcKey, RrcValue)>,
    next: usize,
}

impl RrcMemo {
    /// The table for `key`, from the memo or from `compute` (then remembered; errors are not).
    pub fn get_or_compute(
        &self,
        key: RrcKey,
        compute: impl FnOnce() -> crate::Result<RrcValue>,
    ) -> crate::Result<RrcValue> {
        if let Ok(s) = self.slots.try_lock()
            && let Some((_, v)) = s.entries.iter().find(|(k, _)| k.same(&key))
        {
            return Ok(v.clone());
        }
        let v = compute()?;
        if let Ok(mut s) = self.slots.try_lock() {
            if s.entries.len() < SLOTS {
                s.entries.push((key, v.clone()));
            } else {
                let i = s.next;
                s.entries[i] = (key, v.clone());
                s.next = (i + 1) % SLOTS;
            }
        }
        Ok(v)
    }
}

impl RrcMemo {
    /// Forget every table.
    pub fn clear(&self) {
        if let Ok(mut s) = self.slots.lock() {
            s.entries.clear();
            s.next = 0;
        }
    }
}

impl Clone for RrcMemo {
    /// A clone starts empty (the memo is a cache, not state).
    fn clone(&self) -> Self {
        RrcMemo::default()
    }
}

impl std::fmt::Debug for RrcMemo {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("RrcMemo")
    }
}
