//! Training jobs: each runs on its own thread, reports progress through a watch channel,
//! persists its state in `<models>/.jobs/`, and writes its model atomically when it succeeds.
//! A job cut off by a restart is reported as interrupted.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{SystemTime, UNIX_EPOCH};

use serde::{Deserialize, Serialize};
use tokio::sync::watch;
use utoipa::ToSchema;

use super::train::{CurvePoint, Progress, TrainConfig, TrainError, card, train, write_model};
use crate::model::ModelRegistry;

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
    pub fn is_final(self) -> bool {
        self != JobState::Running
    }
}

/// A training job as the API shows it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct JobStatus {
    /// Job id.
    #[schema(example = "job-1765590000-1")]
    pub id: String,
    /// Where the job is.
    pub state: JobState,
    /// The scenario trained.
    #[schema(example = "queue")]
    pub scenario: String,
    /// Seed of the run.
    #[schema(example = 1)]
    pub seed: u64,
    /// Id of the model the job writes.
    #[schema(example = "queue-job-1765590000-1")]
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

/// Why a job cannot be started or changed.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    #[error("{0} training job(s) already running; the limit is {1}")]
    Busy(usize, usize),
    #[error("a model with id {0:?} already exists")]
    ModelExists(String),
    #[error("no training job {0:?}")]
    NotFound(String),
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
    max_running: usize,
    jobs: Mutex<BTreeMap<String, Arc<Job>>>,
    counter: AtomicU64,
}

impl JobManager {
    /// Loads the jobs recorded in `<models>/.jobs/`; those still marked running were cut off by
    /// a restart and become interrupted.
    pub fn open(registry: Arc<ModelRegistry>, models_dir: PathBuf, max_running: usize) -> Self {
        let jobs_dir = models_dir.join(".jobs");
        let m = JobManager {
            registry,
            models_dir,
            jobs_dir,
            max_running: max_running.max(1),
            jobs: Mutex::default(),
            counter: AtomicU64::new(0),
        };
        if let Ok(rd) = std::fs::read_dir(&m.jobs_dir) {
            for e in rd.flatten() {
                let Ok(text) = std::fs::read_to_string(e.path()) else {
                    continue;
                };
                let Ok(mut st) = serde_json::from_str::<JobStatus>(&text) else {
                    continue;
                };
                if st.state == JobState::Running {
                    st.state = JobState::Interrupted;
                    st.error = Some("the server stopped while this job was running".into());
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

    fn persist(&self, st: &JobStatus) -> std::io::Result<()> {
        std::fs::create_dir_all(&self.jobs_dir)?;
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

    /// Starts a job for a validated config. Its model id defaults to `queue-<job id>`.
    pub fn start(
        self: &Arc<Self>,
        mut cfg: TrainConfig,
        id_given: bool,
    ) -> Result<JobStatus, JobError> {
        let jobs = self.jobs.lock().unwrap_or_else(|p| p.into_inner());
        let running = jobs
            .values()
            .filter(|j| j.status.borrow().state == JobState::Running)
            .count();
        if running >= self.max_running {
            return Err(JobError::Busy(running, self.max_running));
        }
        let n = self.counter.fetch_add(1, Ordering::Relaxed) + 1;
        let id = format!("job-{}-{n}", now() as u64);
        if !id_given {
            cfg.id = format!("queue-{id}");
        }
        if self.registry.get(&cfg.id).is_some()
            || self.models_dir.join(format!("{}.json", cfg.id)).exists()
        {
            return Err(JobError::ModelExists(cfg.id));
        }
        let st = JobStatus {
            id: id.clone(),
            state: JobState::Running,
            scenario: crate::scenario::queue::NAME.into(),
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
        drop(jobs);
        self.jobs
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .insert(id.clone(), job.clone());
        let me = self.clone();
        std::thread::Builder::new()
            .name(format!("train-{id}"))
            .spawn(move || me.run(job, cfg))
            .map_err(JobError::Io)?;
        Ok(st)
    }

    fn run(&self, job: Arc<Job>, cfg: TrainConfig) {
        let mut last_persist = std::time::Instant::now();
        let result = train(&cfg, &job.cancel, &mut |p| {
            job.status.send_modify(|s| {
                s.progress = p.clone();
                s.curve.push(CurvePoint {
                    step: p.step,
                    episodes: p.episodes,
                    mean_return: p.mean_return,
                    social_penalty: p.social_penalty,
                });
            });
            if last_persist.elapsed().as_secs() >= 5 {
                let _ = self.persist(&job.status.borrow());
                last_persist = std::time::Instant::now();
            }
        });
        let outcome = match result {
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
        job.status.send_modify(|s| {
            s.finished_at = Some(now());
            match &outcome {
                Ok(()) => s.state = JobState::Succeeded,
                Err(e) if e.is_empty() => s.state = JobState::Cancelled,
                Err(e) => {
                    s.state = JobState::Failed;
                    s.error = Some(e.clone());
                }
            }
        });
        let _ = self.persist(&job.status.borrow());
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
