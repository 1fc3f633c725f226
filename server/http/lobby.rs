//! The accept lobby: connections taken off the kernel's listen backlog as fast as they come and
//! admitted fairly when the server's sockets are all taken.
//!
//! Left in the backlog, a new client waits behind every connection a reconnecting crowd made
//! before it (the backlog is first come, first served) and, once the backlog is full, its SYN
//! is dropped and retried a second later. Here it is accepted at once and waits in a bounded
//! room from which the peer holding the fewest connections is admitted first, so one address
//! with many sockets cannot keep another from its first; when the room is full, the peer
//! waiting with the most entries loses its newest.

use std::collections::VecDeque;
use std::net::{IpAddr, SocketAddr};
use std::time::{Duration, Instant};

/// One accepted connection waiting to be admitted.
pub struct Waiting<S> {
    pub stream: S,
    pub peer: SocketAddr,
    pub ip: IpAddr,
    pub since: Instant,
}

/// The room of accepted, not yet admitted connections.
pub struct Lobby<S> {
    waiting: VecDeque<Waiting<S>>,
    cap: usize,
}

impl<S> Lobby<S> {
    /// A room for `cap` connections (at least 1).
    pub fn new(cap: usize) -> Lobby<S> {
        Lobby {
            waiting: VecDeque::new(),
            cap: cap.max(1),
        }
    }

    pub fn len(&self) -> usize {
        self.waiting.len()
    }

    pub fn is_empty(&self) -> bool {
        self.waiting.is_empty()
    }

    /// Lets `stream` wait; when the room is full, the newest entry of the peer with the most
    /// entries (the new one, if that is its peer) leaves and is returned, to be closed.
    pub fn push(&mut self, stream: S, peer: SocketAddr, now: Instant) -> Option<Waiting<S>> {
        let ip = peer.ip().to_canonical();
        self.waiting.push_back(Waiting {
            stream,
            peer,
            ip,
            since: now,
        });
        if self.waiting.len() <= self.cap {
            return None;
        }
        let mut counts: std::collections::HashMap<IpAddr, usize> = Default::default();
        for w in &self.waiting {
            *counts.entry(w.ip).or_default() += 1;
        }
        // the most entries; of equals, the one whose newest entry is newest (the newcomer's
        // peer when it ties): nobody loses a place to someone who came later with as many
        let most = counts.values().copied().max().unwrap_or(0);
        let at = self
            .waiting
            .iter()
            .rposition(|w| counts[&w.ip] == most)
            .expect("a full room has entries");
        self.waiting.remove(at)
    }

    /// The next to admit: of the peer holding the fewest connections (`held`), the one waiting
    /// longest.
    pub fn take(&mut self, held: impl Fn(IpAddr) -> usize) -> Option<Waiting<S>> {
        let at = self
            .waiting
            .iter()
            .enumerate()
            .min_by_key(|(i, w)| (held(w.ip), *i))
            .map(|(i, _)| i)?;
        self.waiting.remove(at)
    }

    /// Puts back an entry `take` gave that could not be admitted yet, at the front.
    pub fn put_back(&mut self, w: Waiting<S>) {
        self.waiting.push_front(w);
    }

    /// Removes the entries that have waited `max_wait` or longer (their clients have likely
    /// given up; a client still there sees its connection closed), returning how many.
    pub fn expire(&mut self, now: Instant, max_wait: Duration) -> usize {
        let before = self.waiting.len();
        self.waiting.retain(|w| now - w.since < max_wait);
        before - self.waiting.len()
    }

    /// When the longest-waiting entry expires.
    pub fn next_expiry(&self, max_wait: Duration) -> Option<Instant> {
        self.waiting.iter().map(|w| w.since + max_wait).min()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn addr(last: u8, port: u16) -> SocketAddr {
        SocketAddr::from(([127, 0, 0, last], port))
    }

    #[test]
    fn the_peer_holding_fewest_goes_first_then_the_longest_waiting() {
        let t = Instant::now();
        let mut l = Lobby::new(8);
        for port in 1..=3 {
            assert!(l.push(port, addr(11, port), t).is_none());
        }
        assert!(l.push(4, addr(2, 4), t).is_none());
        assert!(l.push(5, addr(12, 5), t).is_none());
        // 127.0.0.11 and .12 hold 200 connections each, .2 none
        let held = |ip: IpAddr| if ip == addr(2, 0).ip() { 0 } else { 200 };
        let order: Vec<u16> = std::iter::from_fn(|| l.take(held).map(|w| w.stream)).collect();
        assert_eq!(order, vec![4, 1, 2, 3, 5]);
        assert!(l.is_empty());
    }

    #[test]
    fn a_full_room_drops_the_newest_of_the_peer_with_most_entries() {
        let t = Instant::now();
        let mut l = Lobby::new(4);
        for port in 1..=3 {
            assert!(l.push(port, addr(11, port), t).is_none());
        }
        assert!(l.push(9, addr(2, 9), t).is_none());
        // a fifth from the crowd's address: its own newest leaves, the other peer stays
        let out = l.push(4, addr(11, 4), t).expect("the room is full");
        assert_eq!(out.stream, 4);
        // a newcomer from elsewhere: the crowd's newest makes room for it
        let out = l.push(10, addr(3, 10), t).expect("the room is full");
        assert_eq!(out.stream, 3);
        let mut left: Vec<u16> = l.waiting.iter().map(|w| w.stream).collect();
        left.sort();
        assert_eq!(left, vec![1, 2, 9, 10]);
    }

    #[test]
    fn put_back_keeps_its_place_and_expire_removes_the_old() {
        let t = Instant::now();
        let mut l = Lobby::new(4);
        l.push(1, addr(11, 1), t);
        l.push(2, addr(11, 2), t + Duration::from_secs(5));
        let w = l.take(|_| 0).unwrap();
        assert_eq!(w.stream, 1);
        l.put_back(w);
        assert_eq!(
            l.next_expiry(Duration::from_secs(10)),
            Some(t + Duration::from_secs(10))
        );
        assert_eq!(
            l.expire(t + Duration::from_secs(10), Duration::from_secs(10)),
            1
        );
        assert_eq!(l.take(|_| 0).map(|w| w.stream), Some(2));
        assert_eq!(l.take(|_| 0).map(|w| w.stream), None);
    }
}
