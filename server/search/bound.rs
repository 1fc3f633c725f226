//! The bounded-suboptimal search's weighting of h_n and the lower bound it reports on the
//! optimum: what `params.suboptimality` promises, and why.

/// The bounded-suboptimal search's weighting and its lower bound on the optimum.
///
/// **The bound.** The search orders open states by f = g + (1 + ε)·h_n (+ w·h_s) and expands
/// each state once (weighted A* without re-expansions). When h_n is consistent, and the
/// objective has no social heuristic h_s (plain A*, and the oracle and proxemic planners,
/// whose social cost h_n's field already bounds from below), every state s is expanded with
/// g(s) ≤ (1 + ε)·g*(s) (Likhachev, Gordon & Thrun, ARA*, NIPS 2003, Theorem 1): take an
/// optimal path to s and on it the first state s' not yet expanded with g = g*; it is open
/// with g(s') ≤ (1 + ε)·g*(s') (its predecessor on the path was expanded with that bound and
/// relaxed it), and since s is expanded before s',
/// g(s) ≤ f(s) ≤ f(s') = g(s') + (1 + ε)·h(s') ≤ (1 + ε)·(g*(s') + h(s')) ≤ (1 + ε)·g*(s),
/// using h(s') ≤ c*(s' → s) + h(s) ... ≤ g*(s) − g*(s') by consistency (h = 0 at s for the
/// goal, and for any s by induction along the path). So the returned cost is at most
/// (1 + ε) × the optimal cost. hplsv's learned h_s is not a lower bound (as in the paper) and
/// its search is not optimal at ε = 0 either; for it the bound is not promised, but the
/// reported lower bound still holds.
///
/// **The lower bound.** Whatever h_s is, the optimum is at least the least g + h_n over the
/// states still open and those whose g improved after they were expanded (ARA*'s INCONS set,
/// here the least g + h_n of every such improvement), and at most the returned cost: on an
/// optimal path, the first state that was not expanded with its optimal g either is open with
/// it, or was improved to it after its expansion. [`Bound::lower_bound`] reports that, so
/// `cost / lower_bound` is the achieved suboptimality of each plan (1 at ε = 0 for the
/// planners above).
#[derive(Debug, Clone, Copy)]
pub struct Bound {
    /// 1 + ε: the weight of h_n in f.
    pub weight: f64,
    /// The least g + h_n of a state improved after its expansion.
    incons: f64,
}

impl Bound {
    pub fn new(suboptimality: f64) -> Self {
        Bound {
            weight: 1.0 + suboptimality.max(0.0),
            incons: f64::INFINITY,
        }
    }

    /// The search's f of a state: g + (1 + ε)·h_n + w·h_s.
    #[inline]
    pub fn f(&self, g: f64, h_n: f64, w_h_s: f64) -> f64 {
        g + self.weight * h_n + w_h_s
    }

    /// An expanded state's g improved to `g` (it is not expanded again).
    #[inline]
    pub fn improved_closed(&mut self, g: f64, h_n: f64) {
        self.incons = self.incons.min(g + h_n);
    }

    /// The lower bound on the optimal cost, given the returned cost, whether the search had
    /// a social heuristic, and the g + h_n of each state still open (read only when needed).
    pub fn lower_bound<I: Iterator<Item = f64>>(
        &self,
        cost: f64,
        social_heuristic: bool,
        open: impl FnOnce() -> I,
    ) -> f64 {
        if self.weight <= 1.0 && !social_heuristic && self.incons == f64::INFINITY {
            // ε = 0, a consistent heuristic, every state expanded once with its best g: A*
            // returned the optimum
            return cost;
        }
        let seen = open().fold(cost.min(self.incons), f64::min).max(0.0);
        if social_heuristic {
            seen
        } else {
            // the bound itself: cost ≤ (1 + ε)·optimum
            seen.max(cost / self.weight)
        }
    }
}
