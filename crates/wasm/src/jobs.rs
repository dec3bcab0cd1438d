//! The cascade's jobs (one hull each) as the worker pool names and runs them.

use crate::Options;
use pitsil_core::reduce::{self as core_reduce, CascadeJob};
use wasm_bindgen::prelude::*;

/// Number of cascade jobs of `options` (pit levels first, then silhouette levels).
#[wasm_bindgen(js_name = jobCount)]
pub fn job_count(options: &Options) -> u32 {
    core_reduce::cascade_jobs(options.core()).len() as u32
}

/// A short name of job `job`: `"pit 1"`, `"silhouette 2"`, ... (for progress messages).
#[wasm_bindgen(js_name = jobName)]
pub fn job_name(options: &Options, job: u32) -> Result<String, JsError> {
    match job_at(options, job).map_err(|m| JsError::new(&m))? {
        CascadeJob::Pit(j) => Ok(format!("pit {}", j + 1)),
        CascadeJob::Sil(j) => Ok(format!("silhouette {}", j + 1)),
    }
}

/// Job `job` of `options`' cascade, or a message naming how many there are.
pub(crate) fn job_at(options: &Options, job: u32) -> Result<CascadeJob, String> {
    let jobs = core_reduce::cascade_jobs(options.core());
    jobs.get(job as usize)
        .copied()
        .ok_or_else(|| format!("job {job} does not exist: these options have {} jobs", jobs.len()))
}
