//! How far the NDBGs being built have got: piece pairs whose blocking relation is
//! known, of those asked, and cell sites evaluated, of those sampled. Counted over
//! the whole process, and only ever read for a progress display.

use std::sync::atomic::{AtomicU64, Ordering::Relaxed};

static PAIRS_ASKED: AtomicU64 = AtomicU64::new(0);
static PAIRS_DONE: AtomicU64 = AtomicU64::new(0);
static SITES_ASKED: AtomicU64 = AtomicU64::new(0);
static SITES_DONE: AtomicU64 = AtomicU64::new(0);

/// The counts so far.
#[derive(Clone, Copy, Debug, Default)]
pub struct Progress {
    pub pairs_asked: u64,
    pub pairs_done: u64,
    pub sites_asked: u64,
    pub sites_done: u64,
}

/// The counts so far, in this process.
pub fn progress() -> Progress {
    Progress {
        pairs_asked: PAIRS_ASKED.load(Relaxed),
        pairs_done: PAIRS_DONE.load(Relaxed),
        sites_asked: SITES_ASKED.load(Relaxed),
        sites_done: SITES_DONE.load(Relaxed),
    }
}

pub(super) fn pairs_asked(n: usize) {
    PAIRS_ASKED.fetch_add(n as u64, Relaxed);
}

pub(super) fn pair_done() {
    PAIRS_DONE.fetch_add(1, Relaxed);
}

pub(super) fn sites_asked(n: usize) {
    SITES_ASKED.fetch_add(n as u64, Relaxed);
}

pub(super) fn site_done() {
    SITES_DONE.fetch_add(1, Relaxed);
}
