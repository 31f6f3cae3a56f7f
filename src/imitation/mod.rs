//! Learning from demonstrations: behavioural cloning (with actions), BCO and ILPO (from
//! observations only). ILPO is the dissertation's method (ch. 7); BC and BCO are its baselines.

pub mod bc;
pub mod bco;
pub mod bco_lockstep;
pub mod ilpo;
mod lockstep_envs;
