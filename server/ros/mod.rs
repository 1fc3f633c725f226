//! hplsv as a ROS 2 node (`hplsv ros`): Nav2's planner-server action over DDS, with the
//! planning core in-process. `msgs` are the wire types, `tf` the transform tree, `params` the
//! Nav2-style parameters, `goal` the conversions, `node` the node itself, `client` a one-goal action client.

mod action;
pub mod client;
pub mod goal;
pub mod msgs;
pub mod node;
pub mod params;
pub mod tf;
