//! Learning Q_s (paper §3.3): the gridmap environment on the shared lattice, the episode
//! sampler over the norms' scene generators (`crate::scenes`), a DQN that learns Q_T and, as a side effect, Q_s, training runs, and evaluation.

pub mod card;
pub mod cli;
pub mod closed_loop;
pub mod config;
mod disk;
pub mod distill;
pub mod dqn;
pub mod env;
pub mod eval;
pub mod figures;
pub mod jobs;
pub mod people;
mod priority;
pub mod sampler;
pub mod train;
