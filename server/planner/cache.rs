//! The social cost-map cache: tables (with the tiles filled so far) by a byte key (provider, model, goal, people, map
//! geometry and the parameters the provider reads), least recently used first out, bounded in
//! bytes.

use std::num::NonZeroUsize;

use lru::LruCache;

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

pub(super) fn put_f64(key: &mut Vec<u8>, v: f64) {
    key.extend_from_slice(&v.to_bits().to_le_bytes());
}
