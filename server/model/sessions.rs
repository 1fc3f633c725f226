//! A pool of ONNX Runtime sessions per model: single-threaded sessions, one per plan inferring
//! at once (`Session::run` takes `&mut self`, so one session serialised every plan's inference),
//! and a session with a thread per core for a plan that runs alone — kept only where the model
//! measures it faster than one thread when it loads, since two vCPUs of one core gain nothing
//! (docs/benchmarks.md, "Why plans run on their own threads"). Under load the single-threaded
//! sessions are used and nothing spins.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Condvar, Mutex};

use ort::environment::Environment;
use ort::session::Session;
use ort::session::builder::GraphOptimizationLevel;
use ort::value::{TensorElementType, TensorRef, ValueType};

use super::{ModelCard, ModelError};
use crate::nn::{INPUT_NAME, OUTPUT_NAME};

/// Rows per ONNX call: large enough to amortise the call, small enough to bound memory.
const BATCH_ROWS: usize = 16_384;

/// One model's sessions.
pub(super) struct Sessions {
    /// The ONNX bytes and the environment, to open more sessions when plans wait.
    bytes: Vec<u8>,
    env: Environment,
    /// Single-threaded sessions not in use.
    idle: Mutex<Vec<Session>>,
    returned: Condvar,
    /// Single-threaded sessions opened so far, and the most there may be.
    opened: AtomicUsize,
    max: usize,
    /// A session with one thread per core, for a plan that runs alone; none on one core or
    /// where it was not measured faster than one thread.
    solo: Option<Mutex<Session>>,
}

impl Sessions {
    /// Opens the first session (checking the contract) and the solo one. The pool grows to one
    /// session per core as plans infer at once.
    pub(super) fn open(
        card: &ModelCard,
        bytes: &[u8],
        env: &Environment,
    ) -> Result<Sessions, ModelError> {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let mut first = open_session(card, bytes, env, 1)?;
        let solo = if cores > 1 {
            let mut solo = open_session(card, bytes, env, cores)?;
            // kept only where it is measured faster: on two vCPUs that are one core's SMT
            // siblings the threads share the vector units, and a 128-row batch then ran 10 %
            // slower on two threads than on one (measured on this CI machine kind)
            let one = time_batch(&mut first, card)?;
            let all = time_batch(&mut solo, card)?;
            tracing::debug!(model = %card.id, one_thread_us = one * 1e6, all_cores_us = all * 1e6, "solo session");
            (all < 0.9 * one).then(|| Mutex::new(solo))
        } else {
            None
        };
        Ok(Sessions {
            bytes: bytes.to_vec(),
            env: env.clone(),
            idle: Mutex::new(vec![first]),
            returned: Condvar::new(),
            opened: AtomicUsize::new(1),
            max: cores,
            solo,
        })
    }

    /// Single-threaded sessions opened so far.
    pub(super) fn opened(&self) -> usize {
        self.opened.load(Ordering::Relaxed)
    }

    /// Q_s of `rows` rows. `solo`: the caller runs alone, so the session with a thread per core
    /// may be used (when no other caller holds it).
    pub(super) fn q_values(
        &self,
        card: &ModelCard,
        obs: &[f32],
        rows: usize,
        solo: bool,
    ) -> Result<Vec<f32>, ModelError> {
        if solo
            && let Some(m) = &self.solo
            && let Ok(mut s) = m.try_lock()
        {
            return run_all(&mut s, card, obs, rows);
        }
        let mut s = self.take(card)?;
        let out = run_all(&mut s, card, obs, rows);
        // a poisoned lock only means another inference panicked; the sessions are intact
        self.idle.lock().unwrap_or_else(|p| p.into_inner()).push(s);
        self.returned.notify_one();
        out
    }

    /// An idle session, a new one while under the limit, or the next one returned.
    fn take(&self, card: &ModelCard) -> Result<Session, ModelError> {
        let mut idle = self.idle.lock().unwrap_or_else(|p| p.into_inner());
        loop {
            if let Some(s) = idle.pop() {
                return Ok(s);
            }
            if self.opened.load(Ordering::Relaxed) < self.max {
                self.opened.fetch_add(1, Ordering::Relaxed);
                drop(idle);
                return open_session(card, &self.bytes, &self.env, 1).inspect_err(|_| {
                    self.opened.fetch_sub(1, Ordering::Relaxed);
                });
            }
            idle = self.returned.wait(idle).unwrap_or_else(|p| p.into_inner());
        }
    }
}

/// The fastest of ten runs of a tile-sized batch (a 4×4 tile: 128 state rows or 16 cell rows),
/// after three to warm up, seconds.
fn time_batch(session: &mut Session, card: &ModelCard) -> Result<f64, ModelError> {
    let rows = 128 * 4 / outputs(card);
    let obs = vec![0.0f32; rows * card.features.dim];
    let mut best = f64::INFINITY;
    for k in 0..13 {
        let t = std::time::Instant::now();
        run_batch(session, card, &obs, rows)?;
        if k >= 3 {
            best = best.min(t.elapsed().as_secs_f64());
        }
    }
    Ok(best)
}

/// Runs `rows` rows through `session` in batches of at most [`BATCH_ROWS`].
fn run_all(
    session: &mut Session,
    card: &ModelCard,
    obs: &[f32],
    rows: usize,
) -> Result<Vec<f32>, ModelError> {
    let dim = card.features.dim;
    let mut out = Vec::with_capacity(rows * outputs(card));
    for start in (0..rows).step_by(BATCH_ROWS) {
        let n = BATCH_ROWS.min(rows - start);
        out.extend(run_batch(
            session,
            card,
            &obs[start * dim..(start + n) * dim],
            n,
        )?);
    }
    Ok(out)
}

fn ort_err(id: &str, e: impl std::fmt::Display) -> ModelError {
    ModelError::Ort {
        id: id.to_string(),
        message: e.to_string(),
    }
}

fn tensor_dims(vt: &ValueType) -> Option<(TensorElementType, Vec<i64>)> {
    match vt {
        ValueType::Tensor { ty, shape, .. } => Some((*ty, shape.to_vec())),
        _ => None,
    }
}

fn open_session(
    card: &ModelCard,
    bytes: &[u8],
    env: &Environment,
    threads: usize,
) -> Result<Session, ModelError> {
    let id = card.id.as_str();
    let mut builder = Session::builder(env)
        .map_err(|e| ort_err(id, e))?
        .with_optimization_level(GraphOptimizationLevel::Level3)
        .map_err(|e| ort_err(id, e))?
        .with_intra_threads(threads)
        .map_err(|e| ort_err(id, e))?
        // a multi-threaded session's threads sleep once its run ends instead of spinning for
        // the next: spinning, they took a core from the threads that computed a lone plan's
        // layer right after, whose summed inference time rose 1.7× (docs/results.md)
        .with_intra_op_spinning(threads <= 1)
        .map_err(|e| ort_err(id, e))?;
    let mut session = builder
        .commit_from_memory(bytes)
        .map_err(|e| ort_err(id, e))?;
    let contract = |message: String| ModelError::Contract {
        id: id.to_string(),
        message,
    };
    let d = card.features.dim as i64;
    let [input] = session.inputs() else {
        return Err(contract(format!(
            "expected exactly one input `{INPUT_NAME}`, found {}",
            session.inputs().len()
        )));
    };
    let [output] = session.outputs() else {
        return Err(contract(format!(
            "expected exactly one output `{OUTPUT_NAME}`, found {}",
            session.outputs().len()
        )));
    };
    if input.name() != INPUT_NAME || output.name() != OUTPUT_NAME {
        return Err(contract(format!(
            "tensors are `{}` → `{}`, expected `{INPUT_NAME}` → `{OUTPUT_NAME}`",
            input.name(),
            output.name()
        )));
    }
    for (what, vt, width) in [
        ("input", input.dtype(), d),
        ("output", output.dtype(), outputs(card) as i64),
    ] {
        match tensor_dims(vt) {
            Some((TensorElementType::Float32, dims))
                if dims.len() == 2 && (dims[1] == width || dims[1] < 0) => {}
            other => {
                return Err(contract(format!(
                    "{what} must be f32 [N, {width}], found {other:?}"
                )));
            }
        }
    }
    // the declared shapes may be symbolic: check what a real run gives
    let probe = vec![0.0f32; 2 * card.features.dim];
    let out = run_batch(&mut session, card, &probe, 2);
    match out {
        Ok(v) if v.len() == 2 * outputs(card) => Ok(session),
        Ok(v) => Err(contract(format!(
            "a 2-row batch gave {} values, expected {}",
            v.len(),
            2 * outputs(card)
        ))),
        Err(ModelError::Ort { message, .. }) => {
            Err(contract(format!("a 2-row probe batch failed: {message}")))
        }
        Err(e) => Err(e),
    }
}

fn run_batch(
    session: &mut Session,
    card: &ModelCard,
    obs: &[f32],
    rows: usize,
) -> Result<Vec<f32>, ModelError> {
    let (id, dim, width) = (&card.id, card.features.dim, outputs(card));
    let input = TensorRef::from_array_view(([rows, dim], obs)).map_err(|e| ort_err(id, e))?;
    let outputs = session
        .run(ort::inputs![INPUT_NAME => input])
        .map_err(|e| ort_err(id, e))?;
    let (shape, data) = outputs[OUTPUT_NAME]
        .try_extract_tensor::<f32>()
        .map_err(|e| ort_err(id, e))?;
    if shape.len() != 2 || shape[0] != rows as i64 || shape[1] != width as i64 {
        return Err(ModelError::Contract {
            id: id.to_string(),
            message: format!("output shape {:?}, expected [{rows}, {width}]", &shape[..]),
        });
    }
    Ok(data.to_vec())
}

/// Q-values per row of a card's layout: 4 actions, or a cell row's 8 headings × 4.
fn outputs(card: &ModelCard) -> usize {
    card.layout().spec().outputs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::runtime::{self, Runtime};

    /// A seeded network on the `people-ego` v1 contract and its card.
    fn model() -> (ModelCard, Vec<u8>) {
        let l = crate::features::LAYOUT;
        let mlp = crate::nn::Mlp::seeded(&[l.dim, 16, 4], 3);
        let card: ModelCard = serde_json::from_value(serde_json::json!({
            "id": "pool-test", "scenario": "queue", "description": "seeded weights for a test",
            "onnx": "pool-test.onnx",
            "features": {"layout": l.name, "version": l.version, "dim": l.dim, "slots": l.slots},
            "actions": ["forward", "backward", "turn_left", "turn_right"],
            "k_s": 1.0, "w": 10.0, "k_thresh": 0.5, "gamma": 0.97, "horizon_m": 3.0,
            "training": {"kind": "none"}, "evaluation": {}
        }))
        .expect("a valid card");
        (card, mlp.to_onnx("hplsv-tests"))
    }

    #[test]
    fn a_caller_that_finds_every_session_busy_opens_its_own_up_to_one_per_core() {
        let Runtime::Ready(env) = runtime::init(&runtime::resolve_dylib(None)) else {
            panic!("ONNX Runtime is needed by this test; run scripts/setup-ort.sh first");
        };
        let (card, bytes) = model();
        let pool = Sessions::open(&card, &bytes, &env).expect("the sessions open");
        assert_eq!(pool.opened(), 1);
        // the first caller holds the one session; the second, arriving while it does, opens
        // another rather than waiting (when there is a second core to run it on)
        let first = pool.take(&card).expect("the idle session");
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        if cores > 1 {
            let second = pool.take(&card).expect("a new session");
            assert_eq!(pool.opened(), 2);
            pool.idle.lock().unwrap().push(second);
        }
        pool.idle.lock().unwrap().push(first);
        // with sessions idle again, callers take those and open none
        let again = pool.take(&card).expect("an idle session");
        assert_eq!(pool.opened(), cores.min(2));
        pool.idle.lock().unwrap().push(again);
    }
}
