//! The social cost-map cache: tables (with the tiles filled so far) by a byte key (provider, model, goal, people, map
//! geometry and the parameters the provider reads), least recently used first out, bounded in
//! bytes.

use std::num::NonZeroUsize;

use lru::LruCache;

use crate::scene::Person;
use crate::social::lazy::LazyCosts;

/// Cost maps by (provider, model, goal, people, map geometry, parameters), bounded in bytes.
pub(super) struct CostCache {
    entries: LruCache<Vec<u8>, LazyCosts>,
    bytes: usize,
    max_bytes: usize,
}

impl CostCache {
    /// An empty cache of at most 256 tables and `max_bytes` bytes.
    pub(super) fn new(max_bytes: usize) -> Self {
        CostCache {
            entries: LruCache::new(NonZeroUsize::new(256).expect("non-zero")),
            bytes: 0,
            max_bytes,
        }
    }

    /// A new byte budget; tables over it are evicted on the next insertion.
    pub(super) fn set_max_bytes(&mut self, max_bytes: usize) {
        self.max_bytes = max_bytes;
    }

    /// Every table dropped.
    pub(super) fn clear(&mut self) {
        self.entries.clear();
        self.bytes = 0;
    }

    pub(super) fn get(&mut self, key: &[u8]) -> Option<LazyCosts> {
        self.entries.get(key).cloned()
    }

    pub(super) fn put(&mut self, key: Vec<u8>, map: LazyCosts) {
        if map.bytes() > self.max_bytes {
            return;
        }
        self.bytes += map.bytes();
        if let Some((_, old)) = self.entries.push(key, map) {
            self.bytes -= old.bytes();
        }
        while self.bytes > self.max_bytes {
            match self.entries.pop_lru() {
                Some((_, old)) => self.bytes -= old.bytes(),
                None => break,
            }
        }
    }
}

impl CostCache {
    /// The table cached under `prefix` followed by people each within `tol` of `people` (metres
    /// for positions, radians for yaws, m/s for velocities; the same number of people in the same
    /// order), the nearest such; with its key and the farthest any person moved.
    pub(super) fn near(
        &mut self,
        prefix: &[u8],
        people: &[Person],
        tol: f64,
    ) -> Option<(LazyCosts, Vec<u8>, f64)> {
        let len = prefix.len() + people.len() * PERSON_BYTES;
        let mut best: Option<(f64, &Vec<u8>)> = None;
        for (key, _) in self.entries.iter() {
            if key.len() != len || !key.starts_with(prefix) {
                continue;
            }
            let Some(moved) = moved_within(&key[prefix.len()..], people, tol) else {
                continue;
            };
            if best.is_none_or(|(b, _)| moved < b) {
                best = Some((moved, key));
            }
        }
        let (moved, key) = best.map(|(m, k)| (m, k.clone()))?;
        let table = self.entries.get(&key)?.clone();
        Some((table, key, moved))
    }
}

/// Bytes a person takes in a key: x, y, yaw, vx, vy.
const PERSON_BYTES: usize = 5 * 8;

/// How far the people recorded in `bytes` (as `put_f64` wrote them) are from `people`: the
/// largest position move, if every position, yaw and velocity is within `tol`.
fn moved_within(bytes: &[u8], people: &[Person], tol: f64) -> Option<f64> {
    let mut moved = 0.0f64;
    for (b, p) in bytes.chunks_exact(PERSON_BYTES).zip(people) {
        let v: Vec<f64> = b
            .chunks_exact(8)
            .map(|c| f64::from_bits(u64::from_le_bytes(c.try_into().expect("8 bytes"))))
            .collect();
        let d = ((v[0] - p.x).powi(2) + (v[1] - p.y).powi(2)).sqrt();
        let turn = (v[2] - p.yaw + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        let dv = ((v[3] - p.vx).powi(2) + (v[4] - p.vy).powi(2)).sqrt();
        if d > tol || turn.abs() > tol || dv > tol {
            return None;
        }
        moved = moved.max(d);
    }
    Some(moved)
}

pub(super) fn put_f64(key: &mut Vec<u8>, v: f64) {
    key.extend_from_slice(&v.to_bits().to_le_bytes());
}
