//! Which RRC model a run uses for tyres that do not choose one, and the surrogate it shares.

use super::rrc::RrcChoice;
use super::rrc_surrogate::{OutsidePolicy, RrcSurrogate};
use crate::error::{Error, Result};
use std::sync::{Arc, OnceLock};

/// The run-wide RRC settings a [`super::Tyre`] is validated with: the default model, the policy
/// outside the surrogate's validity region, and the fitted surrogate (`None`: the shipped one).
/// The surrogate is fitted once per sample set by the loading layer and shared (`Arc`) by every
/// tyre, compile, sweep point and thread.
#[derive(Debug, Clone, Default)]
pub struct RrcSetup {
    /// Model for tyres that do not choose one.
    pub model: RrcChoice,
    /// What the surrogate does outside its (extended) validity region.
    pub policy: OutsidePolicy,
    /// The fitted surrogate; `None`: the shipped reference set (fitted once per process).
    pub surrogate: Option<Arc<RrcSurrogate>>,
}

impl RrcSetup {
    /// The surrogate tyres of this setup use.
    pub fn surrogate(&self) -> Result<Arc<RrcSurrogate>> {
        match &self.surrogate {
            Some(s) => Ok(s.clone()),
            None => embedded_surrogate(),
        }
    }
}

/// The shipped surrogate, fitted once per process.
pub fn embedded_surrogate() -> Result<Arc<RrcSurrogate>> {
    static S: OnceLock<std::result::Result<Arc<RrcSurrogate>, String>> = OnceLock::new();
    if let Some(s) = S.get() {
        return s.clone().map_err(Error::Numerical);
    }
    // Fit outside the lock: the fit uses rayon, and rayon workers waiting on a held OnceLock
    // would leave no thread to run the fit's jobs (a deadlock).
    let s = RrcSurrogate::embedded()
        .map(Arc::new)
        .map_err(|e| e.to_string());
    S.get_or_init(|| s).clone().map_err(Error::Numerical)
}
