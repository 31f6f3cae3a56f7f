//! The compute device a run uses, chosen on the command line.

use crate::Error;
use burn::prelude::Device;
use serde::{Deserialize, Serialize};

/// A burn backend to run on. The same models and trainers work on each.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "lowercase")]
pub enum DeviceChoice {
    /// burn's NdArray CPU backend (what the tests use).
    Ndarray,
    /// burn's Flex CPU backend (4-10x faster than NdArray on this code).
    Flex,
    /// The GPU through wgpu (needs the crate feature `wgpu`).
    Wgpu,
}

impl DeviceChoice {
    /// The device, without autodiff (trainers add it where they need gradients).
    pub fn device(self) -> Result<Device, Error> {
        match self {
            #[allow(deprecated)]
            // NdArray is deprecated upstream; the unit tests run on it, as the crate promises
            DeviceChoice::Ndarray => Ok(Device::ndarray()),
            DeviceChoice::Flex => Ok(Device::flex()),
            DeviceChoice::Wgpu => wgpu_device(),
        }
    }
}

#[cfg(feature = "wgpu")]
fn wgpu_device() -> Result<Device, Error> {
    Ok(Device::wgpu(burn::prelude::DeviceKind::DefaultDevice))
}

#[cfg(not(feature = "wgpu"))]
fn wgpu_device() -> Result<Device, Error> {
    Err(Error::Config(
        "this build has no wgpu device: rebuild with `--features wgpu`".into(),
    ))
}

/// The NdArray CPU device, constructed in this one place because it is deprecated upstream.
pub fn ndarray() -> Device {
    #[allow(deprecated)]
    Device::ndarray()
}
