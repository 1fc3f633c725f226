//! The node's transform tree: the newest transform to each child frame from `/tf`, and the
//! static ones from `/tf_static`, composed up the tree to say where the robot's base is in the
//! map frame (the start of a goal with `use_start` false), as tf2's lookupTransform does for
//! the latest time.

use std::collections::HashMap;

use super::msgs::{Point, Quaternion, TfMessage, Time, Transform};

/// Most frames walked up from a child before the tree is called cyclic.
const MAX_DEPTH: usize = 64;

/// A frame's parent and the transform from it (child pose in the parent frame).
#[derive(Debug, Clone)]
struct Edge {
    parent: String,
    transform: Transform,
    stamp: Time,
}

/// The transforms heard so far.
#[derive(Debug, Default)]
pub struct TfTree {
    edges: HashMap<String, Edge>,
}

/// Why a lookup failed (Nav2's TF_ERROR).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TfError {
    #[error("no transform from {child} to {target}: {frame} has no parent on /tf or /tf_static")]
    Unconnected {
        target: String,
        child: String,
        frame: String,
    },
    #[error("the transform tree from {0} loops")]
    Cycle(String),
}

/// `a · b`: the transform from b's child to a's parent.
pub fn compose(a: &Transform, b: &Transform) -> Transform {
    let r = a.rotation.rotate(b.translation);
    Transform {
        translation: Point {
            x: a.translation.x + r.x,
            y: a.translation.y + r.y,
            z: a.translation.z + r.z,
        },
        rotation: a.rotation.mul(&b.rotation),
    }
}

impl TfTree {
    /// Takes in a `/tf` or `/tf_static` message; a transform older than the one held for its
    /// child is ignored (messages may arrive out of order).
    pub fn add(&mut self, msg: &TfMessage) {
        for t in &msg.transforms {
            let child = strip(&t.child_frame_id).to_string();
            if child.is_empty() {
                continue;
            }
            if self
                .edges
                .get(&child)
                .is_some_and(|e| e.stamp > t.header.stamp)
            {
                continue;
            }
            self.edges.insert(
                child,
                Edge {
                    parent: strip(&t.header.frame_id).to_string(),
                    transform: t.transform,
                    stamp: t.header.stamp,
                },
            );
        }
    }

    /// The pose of `source` in `target` (both frame names; a leading `/` is ignored), and the
    /// oldest stamp among the transforms used.
    pub fn lookup(&self, target: &str, source: &str) -> Result<(Transform, Time), TfError> {
        let (target, source) = (strip(target), strip(source));
        // the chain from `source` up to the root, each frame's pose in its parent
        let mut up: Vec<(&str, &Edge)> = Vec::new();
        let mut frame = source;
        let mut pose_in: HashMap<&str, usize> = HashMap::from([(source, 0)]);
        while frame != target {
            let Some(e) = self.edges.get(frame) else {
                break;
            };
            if up.len() >= MAX_DEPTH {
                return Err(TfError::Cycle(source.to_string()));
            }
            up.push((frame, e));
            frame = &e.parent;
            if pose_in.insert(frame, up.len()).is_some() {
                return Err(TfError::Cycle(source.to_string()));
            }
        }
        let chain = |n: usize| {
            let mut t = Transform::default();
            let mut oldest: Option<Time> = None;
            // source in the n-th ancestor = T(n-1 → n) · … · T(0 → 1)
            for (_, e) in up[..n].iter().rev() {
                t = compose(&t, &e.transform);
                oldest = Some(oldest.map_or(e.stamp, |o| o.min(e.stamp)));
            }
            (t, oldest.unwrap_or_default())
        };
        if let Some(&n) = pose_in.get(target) {
            return Ok(chain(n));
        }
        // `target` is not above `source`: find where its own chain meets ours
        let mut down = Transform::default(); // target in `frame`
        let mut frame = target;
        let mut oldest: Option<Time> = None;
        for _ in 0..MAX_DEPTH {
            if let Some(&n) = pose_in.get(frame) {
                let (src_in_common, o) = chain(n);
                let o = oldest.map_or(o, |x| x.min(o));
                return Ok((compose(&invert(&down), &src_in_common), o));
            }
            let Some(e) = self.edges.get(frame) else {
                return Err(TfError::Unconnected {
                    target: target.to_string(),
                    child: source.to_string(),
                    frame: frame.to_string(),
                });
            };
            down = compose(&e.transform, &down);
            oldest = Some(oldest.map_or(e.stamp, |x| x.min(e.stamp)));
            frame = &e.parent;
        }
        Err(TfError::Cycle(target.to_string()))
    }
}

/// The inverse transform.
pub fn invert(t: &Transform) -> Transform {
    let q = t.rotation;
    let conj = Quaternion {
        x: -q.x,
        y: -q.y,
        z: -q.z,
        w: q.w,
    };
    let r = conj.rotate(t.translation);
    Transform {
        translation: Point {
            x: -r.x,
            y: -r.y,
            z: -r.z,
        },
        rotation: conj,
    }
}

fn strip(frame: &str) -> &str {
    frame.strip_prefix('/').unwrap_or(frame)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros::msgs::{Header, TransformStamped};

    fn tf(parent: &str, child: &str, x: f64, y: f64, yaw: f64, sec: i32) -> TransformStamped {
        TransformStamped {
            header: Header {
                stamp: Time { sec, nanosec: 0 },
                frame_id: parent.into(),
            },
            child_frame_id: child.into(),
            transform: Transform {
                translation: Point { x, y, z: 0.0 },
                rotation: Quaternion::from_yaw(yaw),
            },
        }
    }

    #[test]
    fn a_chain_of_two_transforms_composes_like_poses_in_the_plane() {
        let mut t = TfTree::default();
        t.add(&TfMessage {
            transforms: vec![
                tf("map", "odom", 1.0, 2.0, std::f64::consts::FRAC_PI_2, 5),
                tf("odom", "base_link", 3.0, 0.0, 0.5, 7),
            ],
        });
        let (p, oldest) = t.lookup("map", "/base_link").unwrap();
        // odom is turned a quarter: base_link's (3, 0) in odom is (0, 3) in map, plus (1, 2)
        assert!((p.translation.x - 1.0).abs() < 1e-12, "{p:?}");
        assert!((p.translation.y - 5.0).abs() < 1e-12, "{p:?}");
        assert!((p.rotation.yaw() - (std::f64::consts::FRAC_PI_2 + 0.5)).abs() < 1e-12);
        assert_eq!(oldest.sec, 5);
        // and the other way round is its inverse
        let (q, _) = t.lookup("base_link", "map").unwrap();
        let id = compose(&p, &q);
        assert!(id.translation.x.abs() < 1e-12 && id.translation.y.abs() < 1e-12);
        assert!(id.rotation.yaw().abs() < 1e-12);
    }

    #[test]
    fn a_missing_link_and_an_older_transform_are_handled() {
        let mut t = TfTree::default();
        t.add(&TfMessage {
            transforms: vec![tf("odom", "base_link", 3.0, 0.0, 0.0, 7)],
        });
        assert!(matches!(
            t.lookup("map", "base_link"),
            Err(TfError::Unconnected { .. })
        ));
        // an older transform of the same child arriving late does not replace the newer one
        t.add(&TfMessage {
            transforms: vec![tf("odom", "base_link", 9.0, 0.0, 0.0, 6)],
        });
        let (p, _) = t.lookup("odom", "base_link").unwrap();
        assert_eq!(p.translation.x, 3.0);
        // two frames below a common parent
        t.add(&TfMessage {
            transforms: vec![tf("odom", "camera", 0.0, 1.0, 0.0, 7)],
        });
        let (c, _) = t.lookup("camera", "base_link").unwrap();
        assert!((c.translation.x - 3.0).abs() < 1e-12 && (c.translation.y + 1.0).abs() < 1e-12);
    }
}
