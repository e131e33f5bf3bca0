//! The one wgpu device that runs the simulation's compute passes and the render pass.

use thiserror::Error;

#[derive(Debug, Error)]
pub enum GpuError {
    #[error(
        "no GPU adapter found ({0}). Install a Vulkan driver: on Debian/Ubuntu without a GPU, \
         `apt-get install mesa-vulkan-drivers` (lavapipe) and run with \
         VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json"
    )]
    NoAdapter(String),
    #[error("the GPU adapter {adapter} refused a device: {reason}")]
    NoDevice { adapter: String, reason: String },
    #[error(
        "{ADAPTER_VARIABLE}={wanted}: there is no such adapter; the adapters are: {found}. \
         Fix: give the index of one of them, or unset {ADAPTER_VARIABLE}"
    )]
    NoSuchAdapter { wanted: String, found: String },
}

/// The environment variable that picks an adapter by its index among the machine's (one
/// GPU per process on a machine with several: docs/SWEEPS.md).
pub const ADAPTER_VARIABLE: &str = "MPS_WHEEL_ADAPTER";

/// The environment variable that sets how many threads Mesa's CPU drivers (llvmpipe, and
/// lavapipe on it) run each dispatch and draw on; by default one per core.
pub const SOFTWARE_THREADS_VARIABLE: &str = "LP_NUM_THREADS";

/// Give Mesa's CPU driver two threads per core where the user has not set a count. On the
/// 2-core machine that ran the steps of `cross` 7 % faster and those of the dam break 15 %,
/// with the same files to the byte (docs/PERFORMANCE.md, "Stop 32"); a GPU's driver does
/// not read it. Call it first in `main`, before any thread starts.
pub fn spread_software_threads() {
    if std::env::var_os(SOFTWARE_THREADS_VARIABLE).is_none() {
        let threads = 2 * cores();
        std::env::set_var(SOFTWARE_THREADS_VARIABLE, threads.to_string());
    }
}

fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The adapter `ADAPTER_VARIABLE` names, or the highest-performance one.
fn choose_adapter(
    instance: &wgpu::Instance,
    backends: wgpu::Backends,
) -> Result<wgpu::Adapter, GpuError> {
    let Ok(wanted) = std::env::var(ADAPTER_VARIABLE) else {
        return pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            apply_limit_buckets: false,
        }))
        .map_err(|e| GpuError::NoAdapter(e.to_string()));
    };
    let mut adapters = pollster::block_on(instance.enumerate_adapters(backends));
    match wanted.trim().parse::<usize>() {
        Ok(index) if index < adapters.len() => Ok(adapters.swap_remove(index)),
        _ => Err(GpuError::NoSuchAdapter {
            wanted,
            found: adapters
                .iter()
                .enumerate()
                .map(|(k, a)| format!("{k}: {}", a.get_info().name))
                .collect::<Vec<_>>()
                .join(", "),
        }),
    }
}

pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    /// Timestamp queries inside and between passes are available.
    pub timestamps: bool,
    /// The features the device was given.
    pub features: wgpu::Features,
}

impl Gpu {
    /// The highest-performance adapter (or the one `MPS_WHEEL_ADAPTER` names) with wgpu's
    /// default limits (so the code runs anywhere).
    pub fn new() -> Result<Gpu, GpuError> {
        Gpu::with_features(wgpu::Features::empty())
    }

    /// `new`, also asking for the `optional` features the adapter has (a study's).
    pub fn with_features(optional: wgpu::Features) -> Result<Gpu, GpuError> {
        let backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::PRIMARY);
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor {
            backends,
            ..wgpu::InstanceDescriptor::new_without_display_handle_from_env()
        });
        let adapter = choose_adapter(&instance, backends)?;
        let info = adapter.get_info();
        let wanted =
            wgpu::Features::TIMESTAMP_QUERY | wgpu::Features::TIMESTAMP_QUERY_INSIDE_PASSES;
        let features = adapter.features() & (wanted | optional);
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("mps-wheel"),
            required_features: features,
            required_limits: wgpu::Limits {
                max_buffer_size: adapter.limits().max_buffer_size,
                max_storage_buffer_binding_size: adapter.limits().max_storage_buffer_binding_size,
                ..wgpu::Limits::default()
            },
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| GpuError::NoDevice {
            adapter: info.name.clone(),
            reason: e.to_string(),
        })?;
        Ok(Gpu {
            device,
            queue,
            timestamps: features.contains(wanted),
            features,
            info,
        })
    }

    /// "NAME (BACKEND)", for summaries and benchmark records; a CPU driver's with the
    /// threads it runs on, which change its speed (`spread_software_threads`).
    pub fn describe(&self) -> String {
        let name = format!("{} ({:?})", self.info.name, self.info.backend);
        if self.info.device_type != wgpu::DeviceType::Cpu {
            return name;
        }
        let threads = std::env::var(SOFTWARE_THREADS_VARIABLE)
            .ok()
            .and_then(|n| n.trim().parse().ok())
            .unwrap_or_else(cores);
        let plural = if threads == 1 { "" } else { "s" };
        format!("{name} on {threads} thread{plural}")
    }
}
