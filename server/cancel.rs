//! Cancellation of CPU-bound work: a flag the waiting side sets (its request timed out or went
//! away) plus a deadline, checked by the search every few thousand expansions and by cost-map
//! building once per inference batch, so abandoned work ends promptly instead of running on.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// A cancellation token: cancelled once its flag is set or its deadline has passed.
#[derive(Debug, Clone, Default)]
pub struct Cancel {
    flag: Arc<AtomicBool>,
    deadline: Option<Instant>,
}

impl Cancel {
    /// Never cancelled unless [`Cancel::cancel`] is called.
    pub fn new() -> Self {
        Self::default()
    }

    /// Cancelled at `deadline` at the latest.
    pub fn until(deadline: Instant) -> Self {
        Cancel {
            flag: Arc::default(),
            deadline: Some(deadline),
        }
    }

    /// The same token, also cancelled at `deadline`: the work of one stage that must end by a
    /// deadline of its own (a plan's `timeout_ms`) as well as whenever its caller gives up.
    pub fn within(&self, deadline: Instant) -> Self {
        Cancel {
            flag: self.flag.clone(),
            deadline: Some(self.deadline.map_or(deadline, |d| d.min(deadline))),
        }
    }

    pub fn cancel(&self) {
        self.flag.store(true, Ordering::Relaxed);
    }

    /// Whether the work should stop now. Cheap enough for a hot loop every thousand steps.
    pub fn is_cancelled(&self) -> bool {
        self.flag.load(Ordering::Relaxed) || self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// A guard that cancels this token when dropped, e.g. with the future of a request that
    /// timed out, unless it was disarmed because the work finished.
    pub fn on_drop(&self) -> CancelOnDrop {
        CancelOnDrop {
            token: Some(self.clone()),
        }
    }
}

/// Cancels its token when dropped; see [`Cancel::on_drop`].
#[derive(Debug)]
pub struct CancelOnDrop {
    token: Option<Cancel>,
}

impl CancelOnDrop {
    /// The work finished: dropping the guard no longer cancels.
    pub fn disarm(mut self) {
        self.token = None;
    }
}

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        if let Some(t) = &self.token {
            t.cancel();
        }
    }
}
