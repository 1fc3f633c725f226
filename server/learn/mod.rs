//! Learning Q_s (paper §3.3): the gridmap environment on the shared lattice, seeded scene
//! generators, a DQN that learns Q_T and, as a side effect, Q_s, training runs, and evaluation.

pub mod cli;
pub mod dqn;
pub mod env;
pub mod eval;
pub mod figures;
pub mod jobs;
pub mod scenes;
pub mod train;
