//! Fair admission: the plan slots handed out round-robin over peers (and over each peer's
//! connections, so one HTTP/2 connection's many streams queue behind each other, not in front
//! of everyone), a bounded queue beyond which a plan is refused at once, and request bodies
//! charged by the bytes they have sent, with a share per peer.

use std::collections::{HashMap, VecDeque};
use std::net::{IpAddr, Ipv4Addr};
use std::sync::{Arc, Mutex, MutexGuard};

use axum::extract::ConnectInfo;
use tokio::sync::{Notify, oneshot};

/// Who sent a request: its peer's address and its connection, as the accept loop saw them. A
/// request without one (a router test's) is one anonymous client.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Client {
    pub ip: IpAddr,
    pub conn: u64,
}

impl Client {
    /// The client of a request: the accept loop's record, else its peer address alone.
    pub fn of<B>(req: &axum::http::Request<B>) -> Client {
        if let Some(c) = req.extensions().get::<Client>() {
            return *c;
        }
        let ip = req
            .extensions()
            .get::<ConnectInfo<std::net::SocketAddr>>()
            .map_or(IpAddr::V4(Ipv4Addr::UNSPECIFIED), |c| {
                c.0.ip().to_canonical()
            });
        Client { ip, conn: 0 }
    }
}

/// Why a plan was refused a place in the queue.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refused {
    /// Every slot busy and the queue as long as it may be.
    QueueFull { max: usize },
    /// This peer has as many plans waiting as one peer may.
    PeerQueueFull { max: usize },
}

/// The planning slots, shared fairly: a plan takes a free slot at once; otherwise it waits in
/// its peer's queue (within it, its connection's), and a slot that comes free goes to the next
/// peer in turn, so a peer with 200 plans queued and one with 1 each get every other slot.
pub struct FairSlots {
    state: Mutex<SlotState>,
    max_queued: usize,
    max_queued_per_peer: usize,
}

#[derive(Default)]
struct SlotState {
    free: usize,
    next_id: u64,
    /// Peers with plans waiting, in turn: the front one is served next, then goes to the back.
    turn: VecDeque<IpAddr>,
    peers: HashMap<IpAddr, PeerQueue>,
    queued: usize,
}

#[derive(Default)]
struct PeerQueue {
    /// The peer's connections with plans waiting, in turn.
    turn: VecDeque<u64>,
    conns: HashMap<u64, VecDeque<(u64, oneshot::Sender<SlotPermit>)>>,
    queued: usize,
}

/// A planning slot, given back when dropped (to the next waiting plan in turn).
pub struct SlotPermit {
    slots: Option<Arc<FairSlots>>,
}

impl Drop for SlotPermit {
    fn drop(&mut self) {
        if let Some(s) = self.slots.take() {
            FairSlots::release(&s);
        }
    }
}

impl FairSlots {
    /// `slots` slots; at most `max_queued` plans waiting in all and `max_queued_per_peer` from
    /// one peer address.
    pub fn new(slots: usize, max_queued: usize, max_queued_per_peer: usize) -> Arc<FairSlots> {
        Arc::new(FairSlots {
            state: Mutex::new(SlotState {
                free: slots.max(1),
                ..SlotState::default()
            }),
            max_queued,
            max_queued_per_peer: max_queued_per_peer.max(1),
        })
    }

    fn lock(&self) -> MutexGuard<'_, SlotState> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Plans waiting now, in all.
    pub fn queued(&self) -> usize {
        self.lock().queued
    }

    /// Whether `n` more plans of `client` would find room (free slots or queue places): a
    /// batch is refused whole rather than in part.
    pub fn has_room(&self, client: Client, n: usize) -> bool {
        let st = self.lock();
        let waiting = n.saturating_sub(st.free);
        let peer = st.peers.get(&client.ip).map_or(0, |p| p.queued);
        waiting == 0
            || (st.queued + waiting <= self.max_queued
                && peer + waiting <= self.max_queued_per_peer)
    }

    /// A slot for one plan of `client`, when its turn comes; refused at once when the queue
    /// (or the peer's part of it) is full. Dropping the future gives up the place in the queue.
    pub async fn acquire(self: &Arc<Self>, client: Client) -> Result<SlotPermit, Refused> {
        let (id, rx) = {
            let mut st = self.lock();
            if st.free > 0 {
                st.free -= 1;
                return Ok(SlotPermit {
                    slots: Some(self.clone()),
                });
            }
            if st.queued >= self.max_queued {
                return Err(Refused::QueueFull {
                    max: self.max_queued,
                });
            }
            if st.peers.get(&client.ip).map_or(0, |p| p.queued) >= self.max_queued_per_peer {
                return Err(Refused::PeerQueueFull {
                    max: self.max_queued_per_peer,
                });
            }
            st.next_id += 1;
            let id = st.next_id;
            let (tx, rx) = oneshot::channel();
            let fresh_peer = !st.peers.contains_key(&client.ip);
            let peer = st.peers.entry(client.ip).or_default();
            let conn = peer.conns.entry(client.conn).or_default();
            let fresh_conn = conn.is_empty();
            conn.push_back((id, tx));
            if fresh_conn {
                peer.turn.push_back(client.conn);
            }
            peer.queued += 1;
            if fresh_peer {
                st.turn.push_back(client.ip);
            }
            st.queued += 1;
            (id, rx)
        };
        let waiting = Waiting {
            slots: self,
            client,
            id,
        };
        let permit = rx.await;
        drop(waiting);
        // the sender is dropped unsent only by `Waiting`'s removal, which has not run yet
        permit.map_err(|_| Refused::QueueFull {
            max: self.max_queued,
        })
    }

    /// A slot came free: to the next waiting plan in turn, or back to the free ones.
    fn release(self: &Arc<Self>) {
        loop {
            let tx = {
                let mut st = self.lock();
                match st.next_waiter() {
                    Some(tx) => tx,
                    None => {
                        st.free += 1;
                        return;
                    }
                }
            };
            let permit = SlotPermit {
                slots: Some(self.clone()),
            };
            match tx.send(permit) {
                Ok(()) => return,
                // its plan gave up meanwhile: the slot goes to the next one (the permit it
                // returns must not release it a second time)
                Err(mut p) => {
                    p.slots = None;
                }
            }
        }
    }
}

impl SlotState {
    /// Pops the next waiter in turn: the front peer's front connection's oldest plan; both
    /// go to the back of their turns if they have more waiting.
    fn next_waiter(&mut self) -> Option<oneshot::Sender<SlotPermit>> {
        let ip = self.turn.pop_front()?;
        let peer = self.peers.get_mut(&ip)?;
        let conn_id = peer.turn.pop_front()?;
        let conn = peer.conns.get_mut(&conn_id)?;
        let (_, tx) = conn.pop_front()?;
        if conn.is_empty() {
            peer.conns.remove(&conn_id);
        } else {
            peer.turn.push_back(conn_id);
        }
        peer.queued -= 1;
        self.queued -= 1;
        if peer.queued == 0 {
            self.peers.remove(&ip);
        } else {
            self.turn.push_back(ip);
        }
        Some(tx)
    }

    /// Removes a waiter that gave up (if it is still queued).
    fn remove(&mut self, client: Client, id: u64) {
        let Some(peer) = self.peers.get_mut(&client.ip) else {
            return;
        };
        let Some(conn) = peer.conns.get_mut(&client.conn) else {
            return;
        };
        let Some(at) = conn.iter().position(|(w, _)| *w == id) else {
            return;
        };
        conn.remove(at);
        if conn.is_empty() {
            peer.conns.remove(&client.conn);
            peer.turn.retain(|c| *c != client.conn);
        }
        peer.queued -= 1;
        self.queued -= 1;
        if peer.queued == 0 {
            self.peers.remove(&client.ip);
            self.turn.retain(|ip| *ip != client.ip);
        }
    }
}

/// A plan's place in the queue, removed when its future is dropped before its turn.
struct Waiting<'a> {
    slots: &'a FairSlots,
    client: Client,
    id: u64,
}

impl Drop for Waiting<'_> {
    fn drop(&mut self) {
        self.slots.lock().remove(self.client, self.id);
    }
}

/// Bytes of request bodies held at once, charged as they arrive (not as declared), with a cap
/// per peer address: a body that stalls holds only what it sent, and no peer holds more than
/// its share whatever its bodies declare.
pub struct BodyBudget {
    state: Mutex<BudgetState>,
    freed: Notify,
    cap: usize,
    per_peer: usize,
}

#[derive(Default)]
struct BudgetState {
    used: usize,
    peers: HashMap<IpAddr, usize>,
}

/// The bytes one body holds of a budget, given back when dropped.
pub struct BodyHold {
    budget: Arc<BodyBudget>,
    ip: IpAddr,
    bytes: usize,
}

impl BodyBudget {
    pub fn new(cap: usize, per_peer: usize) -> Arc<BodyBudget> {
        Arc::new(BodyBudget {
            state: Mutex::default(),
            freed: Notify::new(),
            cap: cap.max(1),
            per_peer: per_peer.clamp(1, cap.max(1)),
        })
    }

    fn lock(&self) -> MutexGuard<'_, BudgetState> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Bytes held now, in all.
    pub fn used(&self) -> usize {
        self.lock().used
    }

    /// An empty hold for a body of `ip`.
    pub fn hold(self: &Arc<Self>, ip: IpAddr) -> BodyHold {
        BodyHold {
            budget: self.clone(),
            ip,
            bytes: 0,
        }
    }

    /// Takes `n` more bytes for `hold` now, if they fit the budget and the peer's share.
    fn try_grow(&self, hold: &mut BodyHold, n: usize) -> bool {
        let mut st = self.lock();
        let peer = st.peers.get(&hold.ip).copied().unwrap_or(0);
        // a body larger than the share is still admitted alone, so any body within the size
        // limit can be read
        let fits_peer = peer + n <= self.per_peer || peer == 0;
        let fits_all = st.used + n <= self.cap || st.used == 0;
        if !(fits_peer && fits_all) {
            return false;
        }
        st.used += n;
        *st.peers.entry(hold.ip).or_default() += n;
        hold.bytes += n;
        true
    }

    /// Takes `n` more bytes for `hold`, waiting (the body unread) until they fit.
    pub async fn grow(&self, hold: &mut BodyHold, n: usize) {
        loop {
            // registered before looking, so a release in between wakes us
            let freed = self.freed.notified();
            tokio::pin!(freed);
            freed.as_mut().enable();
            if self.try_grow(hold, n) {
                return;
            }
            freed.await;
        }
    }
}

impl BodyHold {
    /// Bytes this body holds.
    pub fn bytes(&self) -> usize {
        self.bytes
    }
}

impl Drop for BodyHold {
    fn drop(&mut self) {
        if self.bytes == 0 {
            return;
        }
        let b = &self.budget;
        {
            let mut st = b.lock();
            st.used -= self.bytes;
            if let Some(p) = st.peers.get_mut(&self.ip) {
                *p -= self.bytes;
                if *p == 0 {
                    st.peers.remove(&self.ip);
                }
            }
        }
        b.freed.notify_waiters();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn client(ip: u8, conn: u64) -> Client {
        Client {
            ip: IpAddr::V4(Ipv4Addr::new(127, 0, 0, ip)),
            conn,
        }
    }

    #[tokio::test]
    async fn slots_go_round_the_peers_in_turn() {
        let slots = FairSlots::new(1, 100, 50);
        let first = slots.acquire(client(1, 1)).await.unwrap();
        let order = Arc::new(Mutex::new(Vec::new()));
        let mut tasks = Vec::new();
        // peer 1 queues 5 plans, then peer 2 one: peer 2's goes second, not sixth
        for (k, ip) in [1, 1, 1, 1, 1, 2].into_iter().enumerate() {
            let (s, order) = (slots.clone(), order.clone());
            tasks.push(tokio::spawn(async move {
                let p = s.acquire(client(ip, 1)).await.unwrap();
                order.lock().unwrap().push((k, ip));
                drop(p);
            }));
            // each waits in the queue before the next is made
            while slots.queued() < k + 1 {
                tokio::task::yield_now().await;
            }
        }
        drop(first);
        for t in tasks {
            t.await.unwrap();
        }
        let ips: Vec<u8> = order.lock().unwrap().iter().map(|x| x.1).collect();
        assert_eq!(ips, [1, 2, 1, 1, 1, 1]);
    }

    #[tokio::test]
    async fn a_full_queue_refuses_and_a_dropped_waiter_leaves_it() {
        let slots = FairSlots::new(1, 2, 1);
        let held = slots.acquire(client(1, 1)).await.unwrap();
        let a = tokio::spawn({
            let s = slots.clone();
            async move { s.acquire(client(1, 1)).await.map(|_| ()) }
        });
        while slots.queued() < 1 {
            tokio::task::yield_now().await;
        }
        // the peer's share of the queue is 1
        assert_eq!(
            slots.acquire(client(1, 2)).await.err(),
            Some(Refused::PeerQueueFull { max: 1 })
        );
        assert!(!slots.has_room(client(1, 3), 1));
        assert!(slots.has_room(client(2, 3), 1));
        let b = tokio::spawn({
            let s = slots.clone();
            async move { s.acquire(client(2, 1)).await.map(|_| ()) }
        });
        while slots.queued() < 2 {
            tokio::task::yield_now().await;
        }
        assert_eq!(
            slots.acquire(client(3, 1)).await.err(),
            Some(Refused::QueueFull { max: 2 })
        );
        // a waiter that gives up leaves the queue
        a.abort();
        let _ = a.await;
        assert_eq!(slots.queued(), 1);
        drop(held);
        b.await.unwrap().unwrap();
        assert_eq!(slots.queued(), 0);
        // every slot is back
        let _p = slots.acquire(client(4, 1)).await.unwrap();
    }

    #[tokio::test]
    async fn the_body_budget_charges_what_was_sent_within_a_peers_share() {
        let budget = BodyBudget::new(100, 60);
        let ip = |k| IpAddr::V4(Ipv4Addr::new(127, 0, 0, k));
        let mut a = budget.hold(ip(1));
        budget.grow(&mut a, 50).await;
        let mut a2 = budget.hold(ip(1));
        // over the peer's share of 60: waits
        assert!(!budget.try_grow(&mut a2, 20));
        // another peer still fits
        let mut b = budget.hold(ip(2));
        assert!(budget.try_grow(&mut b, 50));
        assert_eq!(budget.used(), 100);
        let waiter = tokio::spawn({
            let budget = budget.clone();
            async move {
                budget.grow(&mut a2, 20).await;
                a2.bytes()
            }
        });
        drop(a);
        assert_eq!(waiter.await.unwrap(), 20);
        drop(b);
        assert_eq!(budget.used(), 0);
    }
}
