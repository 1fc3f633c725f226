//! hplsv: Heuristic Planning with Learned Social Value — socially aware A* on a heading lattice.
//!
//! The planning core (`scene`, `grid`, `lattice`, `features`, `scenario`, `search`, `social`, `model`,
//! `nn`)
//! knows nothing of HTTP; `planner` ties it into one request/response code path used by the
//! CLI and by the `http` modules.

pub mod cancel;
pub mod cli;
pub mod costmap;
pub mod features;
pub mod floorplan;
pub mod geometry;
pub mod grid;
pub mod heuristic;
pub mod http;
pub mod landmarks;
pub mod lattice;
pub mod learn;
pub mod mapio;
pub mod maps;
pub mod model;
pub mod nn;
pub mod planner;
pub mod predict;
pub mod progress;
pub mod range;
pub mod registry;
pub mod ros;
pub mod scenario;
pub mod scene;
pub mod scenes;
pub mod search;
pub mod social;
pub mod spacetime;
pub mod strict;
