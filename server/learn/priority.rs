//! How a training job's thread is scheduled: idle (off the first core, SCHED_IDLE) so that
//! plans never wait for training, or like any other thread.

/// How a training job's thread is scheduled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrainingPriority {
    /// Off the first core and in Linux's SCHED_IDLE class: the server's plans never wait for
    /// training, and training waits for any other work on the machine (with every core busy
    /// elsewhere it gets well under 1 % of one).
    Idle,
    /// Scheduled like any other thread: for a trainer that serves no plans, or a machine whose
    /// other work would otherwise starve training.
    Normal,
}

impl TrainingPriority {
    /// Each priority by the name the command line takes: the one list both read.
    const BY_NAME: [(&'static str, TrainingPriority); 2] = [
        ("idle", TrainingPriority::Idle),
        ("normal", TrainingPriority::Normal),
    ];

    /// The names the command line takes.
    pub const NAMES: [&'static str; 2] = [Self::BY_NAME[0].0, Self::BY_NAME[1].0];

    pub fn parse(name: &str) -> Option<Self> {
        Self::BY_NAME
            .iter()
            .find(|(n, _)| *n == name)
            .map(|&(_, p)| p)
    }
}

/// Puts the calling thread (and the member threads it starts, which inherit both) on every core
/// but the first and in Linux's SCHED_IDLE class: it runs only on CPU time nothing else wants,
/// and a waking plan preempts it at once. Nice 19 alone left plan p99 at 6.8× idle; SCHED_IDLE
/// alone at 2.3–3.3×.
pub(super) fn lower_priority() {
    #[cfg(target_os = "linux")]
    // SAFETY: the calls take the calling thread (pid 0 = self, or its tid from gettid) and a
    // valid cpu_set_t / sched_param on the stack; they change only scheduling attributes
    unsafe {
        // every core but the first: training never runs where the accept loop and a plan can
        // always find a CPU without preempting it (measured: the tail of a plan is mostly the
        // wake-ups that must preempt a busy core, whatever the training thread's priority)
        let n = std::thread::available_parallelism().map_or(1, |n| n.get());
        if n > 1 {
            let mut set: libc::cpu_set_t = std::mem::zeroed();
            for c in 1..n {
                libc::CPU_SET(c, &mut set);
            }
            libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set);
        }
        let param = libc::sched_param { sched_priority: 0 };
        if libc::sched_setscheduler(0, libc::SCHED_IDLE, &param) != 0 {
            let tid = libc::syscall(libc::SYS_gettid) as libc::id_t;
            if libc::setpriority(libc::PRIO_PROCESS, tid, 19) != 0 {
                tracing::debug!("cannot lower the training thread's priority");
            }
        }
    }
}
