//! Training jobs: each runs on its own thread, reports progress through a watch channel,
//! persists its state in `<models>/.jobs/`, and writes its model atomically when it succeeds.
//! A job cut off by a restart is reported as interrupted.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};
use tokio::sync::watch;
use utoipa::ToSchema;

use super::card::card;
use super::train::{
    CurvePoint, Progress, TrainConfig, TrainError, Trained, panic_message, train, write_model,
};
use crate::model::{ModelCard, ModelRegistry};

use super::disk::dir_bytes;
pub use super::disk::is_temporary_file;
pub use super::priority::TrainingPriority;
use super::priority::lower_priority;

/// Where a job is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
#[schema(example = "running")]
pub enum JobState {
    /// Training.
    Running,
    /// Finished; the model is installed.
    Succeeded,
    /// Stopped by an error.
    Failed,
    /// Stopped by DELETE.
    Cancelled,
    /// Cut off by a server restart.
    Interrupted,
}

impl JobState {
    /// Every state, in the order a job can reach them.
    pub const ALL: [JobState; 5] = [
        JobState::Running,
        JobState::Succeeded,
        JobState::Failed,
        JobState::Cancelled,
        JobState::Interrupted,
    ];

    pub fn is_final(self) -> bool {
        self != JobState::Running
    }

    /// The state's name, as serialised (`running`, …).
    pub fn name(self) -> &'static str {
        match self {
            JobState::Running => "running",
            JobState::Succeeded => "succeeded",
            JobState::Failed => "failed",
            JobState::Cancelled => "cancelled",
            JobState::Interrupted => "interrupted",
        }
    }
}

/// A training job as the API shows it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct JobStatus {
    /// Job id: random, so that it cannot be guessed.
    #[schema(example = "job-5f0c3a9e2b7d41c8a6e1f09b3d2c7a54")]
    pub id: String,
    /// Where the job is.
    pub state: JobState,
    /// The scenario trained.
    #[schema(example = "queue")]
    pub scenario: String,
    /// Seed of the run.
    #[schema(example = 1)]
    pub seed: u64,
    /// Id of the model the job writes; it is installed as a candidate, never as the default.
    #[schema(example = "queue-job-5f0c3a9e2b7d41c8a6e1f09b3d2c7a54")]
    pub model_id: String,
    /// Latest progress.
    pub progress: Progress,
    /// Learning curve so far (up to 200 points).
    #[schema(example = json!([{"step": 5000, "episodes": 80, "mean_return": 3.2, "social_penalty": 0.4}]))]
    pub curve: Vec<CurvePoint>,
    /// Why the job failed, when it did.
    #[schema(example = json!(null))]
    pub error: Option<String>,
    /// Unix time the job started, seconds.
    #[schema(example = 1765590000.0)]
    pub created_at: f64,
    /// Unix time the job ended, seconds.
    #[schema(example = json!(null))]
    pub finished_at: Option<f64>,
}

struct Job {
    status: watch::Sender<JobStatus>,
    cancel: AtomicBool,
}

/// Quotas of the job manager.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JobLimits {
    /// Jobs training at once; a further start is a 409.
    pub max_running: usize,
    /// Job records kept; starting one more prunes the oldest finished ones.
    pub max_kept_jobs: usize,
    /// Models other than the default (installed or being trained); a further start is a 409.
    pub max_candidates: usize,
    /// Bytes the models directory may hold before a start is refused (507).
    pub disk_budget_bytes: u64,
    /// How a job's training thread is scheduled.
    pub priority: TrainingPriority,
}

impl Default for JobLimits {
    fn default() -> Self {
        JobLimits {
            max_running: 1,
            max_kept_jobs: 64,
            // the bundled models/ holds 15 candidates already (the defaults' predecessors and
            // the candidates of docs/results.md): at 16 a user could train one model before the
            // quota refused the next (the page's test of a second job met that 409). Bytes are
            // the disk budget's to bound.
            max_candidates: 64,
            disk_budget_bytes: 1 << 30,
            priority: TrainingPriority::Idle,
        }
    }
}

/// What a job runs: `train`, or in tests a stand-in that fails on purpose.
pub type Trainer =
    fn(&TrainConfig, &AtomicBool, &mut dyn FnMut(&Progress)) -> Result<Trained, TrainError>;

/// Why a job cannot be started or changed.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    #[error("{0} training job(s) already running; the limit is {1}")]
    Busy(usize, usize),
    #[error(
        "{0} candidate models are stored or training, the limit is {1}: delete one (DELETE /v1/models/{{id}}) first"
    )]
    TooManyCandidates(usize, usize),
    #[error("the models directory holds {0} bytes, over its budget of {1}: delete a model first")]
    DiskBudget(u64, u64),
    #[error("the models directory {0} is missing or not a directory")]
    NoDirectory(String),
    #[error("a model with id {0:?} already exists")]
    ModelExists(String),
    #[error("no training job {0:?}")]
    NotFound(String),
    #[error(
        "training is off on this server (--max-training-jobs 0): train on the training server, or with `hplsv train` against the shared models directory"
    )]
    Disabled,
    #[error("job {0:?} has already finished")]
    Finished(String),
    #[error("cannot record the job: {0}")]
    Io(#[from] std::io::Error),
}

fn now() -> f64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

/// The training jobs of one server.
pub struct JobManager {
    registry: Arc<ModelRegistry>,
    models_dir: PathBuf,
    jobs_dir: PathBuf,
    limits: JobLimits,
    jobs: Mutex<BTreeMap<String, Arc<Job>>>,
    trainer: Trainer,
}

/// A random job id: 128 bits, so ids cannot be guessed (or cancelled by anyone who guesses).
fn new_job_id() -> String {
    format!("job-{:032x}", rand::random::<u128>())
}

impl JobManager {
    /// Loads the jobs recorded in `<models>/.jobs/`; those still marked running were cut off by
    /// a restart and become interrupted.
    pub fn open(registry: Arc<ModelRegistry>, models_dir: PathBuf, limits: JobLimits) -> Self {
        let jobs_dir = models_dir.join(".jobs");
        Self::open_in(registry, models_dir, jobs_dir, limits)
    }

    /// Like `open`, with the job records in `jobs_dir`: each server that trains needs its own,
    /// since a server marks the running jobs it finds at start as interrupted.
    pub fn open_in(
        registry: Arc<ModelRegistry>,
        models_dir: PathBuf,
        jobs_dir: PathBuf,
        limits: JobLimits,
    ) -> Self {
        let m = JobManager {
            registry,
            models_dir,
            jobs_dir,
            limits: JobLimits {
                // 0: a plan-only replica, which refuses training
                max_running: limits.max_running,
                max_kept_jobs: limits.max_kept_jobs.max(1),
                ..limits
            },
            jobs: Mutex::default(),
            trainer: train,
        };
        // a server that does not train leaves the records alone: they may be another's, and it
        // would mark that server's running jobs as interrupted
        let records = if m.limits.max_running == 0 {
            None
        } else {
            std::fs::read_dir(&m.jobs_dir).ok()
        };
        if let Some(rd) = records {
            for e in rd.flatten() {
                // a record's write cut off before its rename (this server's own directory)
                if is_temporary_file(&e.file_name().to_string_lossy()) {
                    let _ = std::fs::remove_file(e.path());
                    continue;
                }
                let Ok(text) = std::fs::read_to_string(e.path()) else {
                    continue;
                };
                let Ok(mut st) = serde_json::from_str::<JobStatus>(&text) else {
                    continue;
                };
                if st.state == JobState::Running && m.installed(&st.model_id) {
                    // cut off after its model was installed (the install is the job's commit
                    // point) and before its final record was saved: it succeeded
                    st.state = JobState::Succeeded;
                    st.error = None;
                    st.finished_at = Some(now());
                    let _ = m.persist(&st);
                } else if st.state == JobState::Running {
                    // what a cut-off install left of this job's model: its temporary files and
                    // an ONNX its card never joined (the card is renamed in last)
                    m.collect_partial(&st.model_id);
                    st.state = JobState::Interrupted;
                    st.error = Some(format!(
                        "the server stopped while this job was running; its progress is as of the last save, at step {}",
                        st.progress.step
                    ));
                    st.finished_at = Some(now());
                    let _ = m.persist(&st);
                }
                let (tx, _) = watch::channel(st.clone());
                m.jobs.lock().unwrap_or_else(|p| p.into_inner()).insert(
                    st.id.clone(),
                    Arc::new(Job {
                        status: tx,
                        cancel: AtomicBool::new(false),
                    }),
                );
            }
        }
        m
    }

    /// Whether a model of this id is installed: its card in the models directory, naming an
    /// ONNX file that is there too (the card is written after the ONNX, so a card means a
    /// whole model).
    fn installed(&self, model_id: &str) -> bool {
        let card = self.models_dir.join(format!("{model_id}.json"));
        std::fs::read(&card)
            .ok()
            .and_then(|b| serde_json::from_slice::<ModelCard>(&b).ok())
            .is_some_and(|c| c.id == model_id && self.models_dir.join(&c.onnx).is_file())
    }

    /// Removes what a cut-off install of `model_id` left: its temporary files, and its ONNX
    /// file when no card joined it. Only this server's own interrupted job's files: other
    /// servers sharing the directory write under other ids.
    fn collect_partial(&self, model_id: &str) {
        if model_id.is_empty() || model_id.contains(['/', '\\']) || model_id.starts_with('.') {
            return;
        }
        if !self.models_dir.join(format!("{model_id}.json")).exists() {
            let onnx = self.models_dir.join(format!("{model_id}.onnx"));
            if std::fs::remove_file(&onnx).is_ok() {
                tracing::info!(file = %onnx.display(), "removed an interrupted job's ONNX that no card joined");
            }
        }
        let prefixes = [
            format!(".{model_id}.onnx.tmp-"),
            format!(".{model_id}.json.tmp-"),
        ];
        if let Ok(rd) = std::fs::read_dir(&self.models_dir) {
            for e in rd.flatten() {
                let name = e.file_name();
                let name = name.to_string_lossy();
                if prefixes.iter().any(|p| name.starts_with(p.as_str())) {
                    let _ = std::fs::remove_file(e.path());
                }
            }
        }
    }

    /// Runs jobs with `trainer` instead of `train` (for tests of failing runs).
    #[doc(hidden)]
    pub fn with_trainer(mut self, trainer: Trainer) -> Self {
        self.trainer = trainer;
        self
    }

    fn persist(&self, st: &JobStatus) -> std::io::Result<()> {
        // the jobs directory, never the models directory: one that vanished stays vanished
        // (and reported) rather than silently recreated empty
        if !self.jobs_dir.is_dir() {
            std::fs::create_dir(&self.jobs_dir)?;
        }
        let tmp = self.jobs_dir.join(format!(".{}.tmp", st.id));
        std::fs::write(
            &tmp,
            serde_json::to_vec_pretty(st).expect("a status serialises"),
        )?;
        std::fs::rename(&tmp, self.jobs_dir.join(format!("{}.json", st.id)))
    }

    pub fn get(&self, id: &str) -> Option<watch::Receiver<JobStatus>> {
        self.jobs
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .get(id)
            .map(|j| j.status.subscribe())
    }

    pub fn list(&self) -> Vec<JobStatus> {
        self.jobs
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .values()
            .map(|j| j.status.borrow().clone())
            .collect()
    }

    /// Starts a job for a validated config. Its model id defaults to `<scenarios>-<16 random hex digits>` (not the job's id, which is a secret of its owner). The
    /// checks and the insertion happen under one lock, so concurrent starts cannot overrun the
    /// limits.
    pub fn start(
        self: &Arc<Self>,
        mut cfg: TrainConfig,
        id_given: bool,
    ) -> Result<JobStatus, JobError> {
        let mut jobs = self.jobs.lock().unwrap_or_else(|p| p.into_inner());
        let running = jobs
            .values()
            .filter(|j| j.status.borrow().state == JobState::Running)
            .count();
        if self.limits.max_running == 0 {
            return Err(JobError::Disabled);
        }
        if running >= self.limits.max_running {
            return Err(JobError::Busy(running, self.limits.max_running));
        }
        if !self.models_dir.is_dir() {
            return Err(JobError::NoDirectory(self.models_dir.display().to_string()));
        }
        // every default (the overall one and each scenario's) is not a candidate
        let mut defaults: Vec<String> =
            self.registry.defaults_by_scenario().into_values().collect();
        defaults.extend(self.registry.default_id());
        let candidates = self
            .registry
            .list()
            .iter()
            .filter(|m| !defaults.contains(&m.card.id))
            .count()
            + running;
        if candidates >= self.limits.max_candidates {
            return Err(JobError::TooManyCandidates(
                candidates,
                self.limits.max_candidates,
            ));
        }
        let used = dir_bytes(&self.models_dir);
        if used >= self.limits.disk_budget_bytes {
            return Err(JobError::DiskBudget(used, self.limits.disk_budget_bytes));
        }
        let id = new_job_id();
        if !id_given {
            // random bits of its own, not the job's id: model ids are public (`GET /v1/models`)
            // while a job's id is what lets its owner read and cancel it
            cfg.id = format!("{}-{:016x}", cfg.scenarios.join("-"), rand::random::<u64>());
        }
        if self.registry.get(&cfg.id).is_some()
            || self.models_dir.join(format!("{}.json", cfg.id)).exists()
            || jobs.values().any(|j| {
                j.status.borrow().model_id == cfg.id && !j.status.borrow().state.is_final()
            })
        {
            return Err(JobError::ModelExists(cfg.id));
        }
        self.prune(&mut jobs);
        let st = JobStatus {
            id: id.clone(),
            state: JobState::Running,
            scenario: cfg.scenarios.join("+"),
            seed: cfg.seed,
            model_id: cfg.id.clone(),
            progress: Progress {
                total_steps: cfg.steps,
                ..Progress::default()
            },
            curve: Vec::new(),
            error: None,
            created_at: now(),
            finished_at: None,
        };
        self.persist(&st)?;
        let (tx, _) = watch::channel(st.clone());
        let job = Arc::new(Job {
            status: tx,
            cancel: AtomicBool::new(false),
        });
        jobs.insert(id.clone(), job.clone());
        drop(jobs);
        let me = self.clone();
        std::thread::Builder::new()
            .name(format!("train-{id}"))
            .spawn(move || me.run(job, cfg))
            .map_err(JobError::Io)?;
        Ok(st)
    }

    /// Drops the oldest finished jobs (record and all) so that one more fits the quota.
    fn prune(&self, jobs: &mut BTreeMap<String, Arc<Job>>) {
        let mut finished: Vec<(f64, String)> = jobs
            .iter()
            .filter(|(_, j)| j.status.borrow().state.is_final())
            .map(|(id, j)| (j.status.borrow().created_at, id.clone()))
            .collect();
        finished.sort_by(|a, b| a.0.total_cmp(&b.0));
        let excess = (jobs.len() + 1).saturating_sub(self.limits.max_kept_jobs);
        for (_, id) in finished.into_iter().take(excess) {
            jobs.remove(&id);
            let _ = std::fs::remove_file(self.jobs_dir.join(format!("{id}.json")));
            tracing::info!(job = %id, "pruned an old finished job");
        }
    }

    fn run(&self, job: Arc<Job>, cfg: TrainConfig) {
        if self.limits.priority == TrainingPriority::Idle {
            lower_priority();
        }
        let mut last_persist = std::time::Instant::now();
        let trainer = self.trainer;
        let mut on_progress = |p: &Progress| {
            job.status.send_modify(|s| {
                s.progress = p.clone();
                s.curve.push(CurvePoint {
                    step: p.step,
                    episodes: p.episodes,
                    mean_return: p.mean_return,
                    social_penalty: p.social_penalty,
                });
            });
            if last_persist.elapsed().as_secs() >= 1 {
                let _ = self.persist(&job.status.borrow());
                last_persist = std::time::Instant::now();
            }
        };
        // `train` already turns a member's panic into an error; this catches the rest, so that
        // no failure leaves the job running for ever and every later start a 409
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            trainer(&cfg, &job.cancel, &mut on_progress)
        }))
        .unwrap_or_else(|p| Err(TrainError::Panicked(panic_message(p.as_ref()))));
        let outcome = match result {
            Ok(_) if !self.models_dir.is_dir() => Err(format!(
                "the models directory {} is missing; the model was not written",
                self.models_dir.display()
            )),
            Ok(t) => {
                let onnx = t.onnx("hplsv train");
                // planning only, about a second: the card then carries the same table as a
                // model trained by `hplsv train`
                let evaluation =
                    super::eval::card_evaluation_with(&cfg, &onnx, self.registry.runtime());
                let card = card(&cfg, &t, evaluation);
                match write_model(&self.models_dir, &card, &onnx) {
                    Ok(()) => {
                        self.registry.rescan();
                        if self.registry.get(&card.id).is_some() {
                            Ok(())
                        } else {
                            Err("the model was written but the registry refused it; see the server log".to_string())
                        }
                    }
                    Err(e) => {
                        tracing::error!(error = %e, "cannot write the trained model");
                        Err(
                            "cannot write the model into the models directory; see the server log"
                                .to_string(),
                        )
                    }
                }
            }
            Err(TrainError::Cancelled) => Err(String::new()),
            Err(e) => Err(e.to_string()),
        };
        let mut fin = job.status.borrow().clone();
        fin.finished_at = Some(now());
        match &outcome {
            Ok(()) => fin.state = JobState::Succeeded,
            Err(e) if e.is_empty() => fin.state = JobState::Cancelled,
            Err(e) => {
                fin.state = JobState::Failed;
                fin.error = Some(e.clone());
            }
        }
        // on disk before it is announced: whoever is told the job ended finds it ended after a
        // restart too (announced first, a restart in between read it as interrupted)
        let _ = self.persist(&fin);
        job.status.send_replace(fin);
    }

    /// Asks a running job to stop.
    pub fn cancel(&self, id: &str) -> Result<JobStatus, JobError> {
        let jobs = self.jobs.lock().unwrap_or_else(|p| p.into_inner());
        let job = jobs.get(id).ok_or_else(|| JobError::NotFound(id.into()))?;
        if job.status.borrow().state.is_final() {
            return Err(JobError::Finished(id.into()));
        }
        job.cancel.store(true, Ordering::Relaxed);
        Ok(job.status.borrow().clone())
    }
}

#[cfg(test)]
mod state_tests {
    #[test]
    fn state_names_are_their_serialised_forms() {
        for s in super::JobState::ALL {
            assert_eq!(serde_json::to_value(s).unwrap(), s.name());
        }
    }
}
