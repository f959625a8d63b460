//! A wgpu device of our own for rendering without a window, with errors turned into values: wgpu's
//! default is to panic on them. Clones share the device and its error slot, so that one device
//! can serve several renderers (the tests run every renderer and UI harness on one).

use std::sync::{Arc, Mutex, PoisonError};

use super::RenderError;

/// Which adapter headless rendering runs on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AdapterChoice {
    /// The fastest available, GPU or not.
    Fastest,
    /// Mesa's software Vulkan driver (lavapipe), which renders the same bytes on every machine
    /// with the same Mesa: the reference images are made with it.
    Software,
}

#[derive(Clone, Debug)]
pub struct GpuContext {
    /// The instance the adapter came from, which egui_wgpu wants to be handed the device.
    pub instance: wgpu::Instance,
    pub adapter: wgpu::Adapter,
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    /// The first error wgpu reported since the last [`Self::take_error`].
    error: Arc<Mutex<Option<RenderError>>>,
}

impl GpuContext {
    pub fn new(choice: AdapterChoice) -> Result<Self, RenderError> {
        pollster::block_on(Self::new_async(choice))
    }

    async fn new_async(choice: AdapterChoice) -> Result<Self, RenderError> {
        // Vulkan, Metal or DX12; GL needs a display connection, which headless use has not.
        let backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::PRIMARY);
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends,
            ..wgpu::InstanceDescriptor::new_without_display_handle_from_env()
        });
        let adapter = match choice {
            AdapterChoice::Fastest => instance
                .request_adapter(&wgpu::RequestAdapterOptions {
                    power_preference: wgpu::PowerPreference::HighPerformance,
                    ..Default::default()
                })
                .await
                .map_err(|error| RenderError::NoAdapter {
                    details: error.to_string(),
                })?,
            AdapterChoice::Software => software_adapter(&instance, backends).await?,
        };
        let info = adapter.get_info();
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("cagefree headless"),
                required_features: wgpu::Features::empty(),
                // Whatever the adapter offers, so large images and meshes work where they can.
                required_limits: adapter.limits(),
                ..Default::default()
            })
            .await
            .map_err(|source| RenderError::RequestDevice {
                adapter: format!("{} ({:?})", info.name, info.backend),
                source,
            })?;
        let error = Arc::new(Mutex::new(None));
        let on_error = Arc::clone(&error);
        device.on_uncaptured_error(Arc::new(move |wgpu_error| {
            record(
                &on_error,
                match wgpu_error {
                    wgpu::Error::OutOfMemory { .. } => RenderError::OutOfMemory,
                    other => RenderError::Validation(other.to_string()),
                },
            );
        }));
        let on_lost = Arc::clone(&error);
        device.set_device_lost_callback(move |reason, message| {
            record(
                &on_lost,
                RenderError::DeviceLost {
                    reason: format!("{reason:?}: {message}"),
                },
            );
        });
        Ok(Self {
            instance,
            adapter,
            device,
            queue,
            error,
        })
    }

    /// The first error reported on the device since the last call, by any of its users.
    pub fn take_error(&self) -> Option<RenderError> {
        self.error
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .take()
    }
}

fn record(slot: &Mutex<Option<RenderError>>, error: RenderError) {
    slot.lock()
        .unwrap_or_else(PoisonError::into_inner)
        .get_or_insert(error);
}

async fn software_adapter(
    instance: &wgpu::Instance,
    backends: wgpu::Backends,
) -> Result<wgpu::Adapter, RenderError> {
    let adapters = instance.enumerate_adapters(backends).await;
    let is_lavapipe = |info: &wgpu::AdapterInfo| {
        info.backend == wgpu::Backend::Vulkan && info.device_type == wgpu::DeviceType::Cpu
    };
    let found = adapters
        .iter()
        .map(|a| {
            let info = a.get_info();
            format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type)
        })
        .collect::<Vec<_>>();
    adapters
        .into_iter()
        .find(|a| is_lavapipe(&a.get_info()))
        .ok_or_else(|| {
            if found.is_empty() {
                RenderError::NoAdapter {
                    details: format!("no adapter on backends {backends:?}"),
                }
            } else {
                RenderError::NoSoftwareAdapter {
                    found: found.join(", "),
                }
            }
        })
}
