//! The threads plans run on: one long-lived OS thread per planning slot, fed by a queue, so a
//! plan always runs on one of the same few threads (ONNX Runtime's per-thread buffers and
//! caches stay warm; docs/benchmarks.md, "Why plans run on their own threads", has the
//! figures).

use std::sync::mpsc::{Receiver, Sender, channel};
use std::sync::{Arc, Mutex};

type Job = Box<dyn FnOnce() + Send>;

/// A fixed set of worker threads that run jobs in the order they come.
pub struct Workers {
    queue: Mutex<Sender<Job>>,
}

impl Workers {
    /// `n` threads named `hplsv-plan-K`.
    pub fn new(n: usize) -> Workers {
        let (tx, rx) = channel::<Job>();
        let rx = Arc::new(Mutex::new(rx));
        for k in 0..n.max(1) {
            let rx: Arc<Mutex<Receiver<Job>>> = rx.clone();
            std::thread::Builder::new()
                .name(format!("hplsv-plan-{k}"))
                .spawn(move || {
                    loop {
                        // a poisoned lock only means a job panicked while another thread waited
                        let job = rx.lock().unwrap_or_else(|p| p.into_inner()).recv();
                        match job {
                            // a panicking job must not take its worker with it
                            Ok(job) => {
                                let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(job));
                            }
                            Err(_) => break,
                        }
                    }
                })
                .expect("spawn a plan worker");
        }
        Workers {
            queue: Mutex::new(tx),
        }
    }

    /// Runs `f` on a worker; the result arrives when it is done. `None` if the job panicked.
    pub async fn run<T: Send + 'static>(
        &self,
        f: impl FnOnce() -> T + Send + 'static,
    ) -> Option<T> {
        let (tx, rx) = tokio::sync::oneshot::channel();
        let job: Job = Box::new(move || {
            let _ = tx.send(f());
        });
        self.queue
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .send(job)
            .ok()?;
        rx.await.ok()
    }
}
