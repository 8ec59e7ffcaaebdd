//! GPU access: adapter choice, shader composition, and the compute kernels. Kernels take a
//! [`Gpu`] (device and queue) and never create their own, so tests and the window share one.

pub mod compose;
pub mod evaluate;
pub mod forms;
pub mod histogram;
pub mod readback;
pub mod sampling;
pub mod sweep;

use thiserror::Error;

#[derive(Debug, Error)]
pub enum GpuError {
    #[error("no GPU adapter found (install a Vulkan driver; on Debian: apt-get install mesa-vulkan-drivers)")]
    NoAdapter,
    #[error("WGPU_ADAPTER_NAME={wanted} matches no adapter; available: {available}")]
    NoMatchingAdapter { wanted: String, available: String },
    #[error("could not open the GPU device: {0}")]
    Device(#[from] wgpu::RequestDeviceError),
    #[error("shader {name}: {message}")]
    Shader { name: String, message: String },
    #[error(transparent)]
    UnknownShader(#[from] crate::shaders::UnknownShader),
    #[error(
        "the typed function `{0}` has not been run on this device yet (Scene::realise tabulates or scans it)"
    )]
    Unrealised(String),
    #[error("GPU validation error: {0}")]
    Validation(String),
    #[error("reading back from the GPU failed: {0}")]
    Readback(String),
    #[error("this needs to wait for the GPU, which a browser cannot do: it must run as the page's steps")]
    WouldBlock,
}

impl GpuError {
    /// A typed function a kernel was given before it ran on a device, named by its source.
    pub fn unrealised(f: &crate::snippet::Snippet) -> GpuError {
        GpuError::Unrealised(crate::snippet::one_line(&f.source, 60))
    }
}

/// Workgroups for `invocations` in groups of `workgroup_size`, as a 2D dispatch once they
/// pass the 65535 a dimension allows: (x, y, invocations per row).
pub fn dispatch_2d(invocations: u32, workgroup_size: u32) -> (u32, u32, u32) {
    let groups = invocations.div_ceil(workgroup_size);
    let (x, y) = if groups <= 65535 { (groups, 1) } else { (65535, groups.div_ceil(65535)) };
    (x, y, x * workgroup_size)
}

/// A compute pipeline with the layout naga derives from the shader.
pub fn compute_pipeline(
    gpu: &Gpu,
    label: &str,
    module: &wgpu::ShaderModule,
    entry: &str,
) -> Result<wgpu::ComputePipeline, GpuError> {
    compute_pipeline_with(gpu, label, module, entry, &[])
}

/// As [`compute_pipeline`], setting the shader's pipeline-overridable constants.
pub fn compute_pipeline_with(
    gpu: &Gpu,
    label: &str,
    module: &wgpu::ShaderModule,
    entry: &str,
    constants: &[(&str, f64)],
) -> Result<wgpu::ComputePipeline, GpuError> {
    gpu.checked(|| {
        gpu.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(label),
            layout: None,
            module,
            entry_point: Some(entry),
            compilation_options: wgpu::PipelineCompilationOptions { constants, ..Default::default() },
            cache: None,
        })
    })
}

/// Binds `buffers`, whole, to bindings 0, 1, ... of `pipeline`'s group 0 and records one
/// dispatch of `groups` workgroups into `encoder`.
pub fn encode_dispatch(
    gpu: &Gpu,
    encoder: &mut wgpu::CommandEncoder,
    label: &str,
    pipeline: &wgpu::ComputePipeline,
    buffers: &[&wgpu::Buffer],
    groups: u32,
) {
    let entries: Vec<wgpu::BindGroupEntry> = buffers
        .iter()
        .enumerate()
        .map(|(i, b)| wgpu::BindGroupEntry { binding: i as u32, resource: b.as_entire_binding() })
        .collect();
    let bind_group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &entries,
    });
    let mut pass = encoder.begin_compute_pass(&Default::default());
    pass.set_pipeline(pipeline);
    pass.set_bind_group(0, &bind_group, &[]);
    pass.dispatch_workgroups(groups, 1, 1);
}

/// Whether a device was lost, and why: set by the device's lost callback (a driver reset, a
/// browser that reclaims its GPU, a destroyed device), read by the app each frame.
#[derive(Clone, Debug, Default)]
pub struct LostDevice(std::sync::Arc<std::sync::Mutex<Option<String>>>);

impl LostDevice {
    /// Watches `device` (its one lost callback: the last watcher set is told).
    pub fn watch(device: &wgpu::Device) -> LostDevice {
        LostDevice::watch_then(device, |_| {})
    }

    /// [`LostDevice::watch`], calling `then` with why as the device is lost (a page says so
    /// at once, whether or not its app draws another frame).
    pub fn watch_then(device: &wgpu::Device, then: impl Fn(&str) + Send + 'static) -> LostDevice {
        let lost = LostDevice::default();
        let sink = lost.0.clone();
        device.set_device_lost_callback(move |reason, message| {
            let reason = match reason {
                wgpu::DeviceLostReason::Destroyed => "destroyed",
                wgpu::DeviceLostReason::Unknown => "lost by the driver or the browser",
            };
            let why = if message.is_empty() { reason.to_string() } else { format!("{reason}: {message}") };
            then(&why);
            if let Ok(mut slot) = sink.lock() {
                slot.get_or_insert(why);
            }
        });
        lost
    }

    /// Why the device was lost, once it has been.
    pub fn why(&self) -> Option<String> {
        self.0.lock().ok()?.clone()
    }
}

/// A device and queue with the adapter that made them (a clone shares them).
#[derive(Clone)]
pub struct Gpu {
    pub device: wgpu::Device,
    pub queue: wgpu::Queue,
    pub info: wgpu::AdapterInfo,
    pub limits: wgpu::Limits,
}

impl Gpu {
    /// Opens the best adapter: `WGPU_ADAPTER_NAME` (substring) and `WGPU_BACKEND` are obeyed,
    /// otherwise discrete before integrated before software.
    pub fn new() -> Result<Gpu, GpuError> {
        pollster::block_on(Self::new_async())
    }

    async fn new_async() -> Result<Gpu, GpuError> {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        if std::env::var_os("WGPU_BACKEND").is_none() {
            desc.backends = wgpu::Backends::PRIMARY;
        }
        let instance = wgpu::Instance::new(desc);
        let adapters = instance.enumerate_adapters(wgpu::Backends::all()).await;
        let adapter = match std::env::var("WGPU_ADAPTER_NAME") {
            Ok(wanted) => {
                let names: Vec<String> = adapters.iter().map(|a| a.get_info().name).collect();
                let lower = wanted.to_lowercase();
                adapters
                    .into_iter()
                    .find(|a| a.get_info().name.to_lowercase().contains(&lower))
                    .ok_or(GpuError::NoMatchingAdapter { wanted, available: names.join(", ") })?
            }
            Err(_) => {
                let rank = |a: &wgpu::Adapter| match a.get_info().device_type {
                    wgpu::DeviceType::DiscreteGpu => 0,
                    wgpu::DeviceType::IntegratedGpu => 1,
                    wgpu::DeviceType::VirtualGpu => 2,
                    wgpu::DeviceType::Cpu => 3,
                    wgpu::DeviceType::Other => 4,
                };
                adapters.into_iter().min_by_key(rank).ok_or(GpuError::NoAdapter)?
            }
        };
        Self::from_adapter(adapter).await
    }

    /// A device of `adapter` with warpscope's limits (its storage and workgroup limits).
    pub async fn from_adapter(adapter: wgpu::Adapter) -> Result<Gpu, GpuError> {
        let info = adapter.get_info();
        let adapter_limits = adapter.limits();
        let limits = wgpu::Limits {
            max_storage_buffer_binding_size: adapter_limits.max_storage_buffer_binding_size,
            max_buffer_size: adapter_limits.max_buffer_size,
            max_compute_workgroups_per_dimension: adapter_limits.max_compute_workgroups_per_dimension,
            ..wgpu::Limits::default()
        };
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("warpscope"),
                required_features: wgpu::Features::empty(),
                required_limits: limits.clone(),
                ..Default::default()
            })
            .await?;
        Ok(Gpu { device, queue, info, limits })
    }

    /// A short adapter description such as `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)`.
    pub fn describe(&self) -> String {
        format!("{} ({:?}, {:?})", self.info.name, self.info.backend, self.info.device_type)
    }

    /// Runs `f`, turning any wgpu validation error it raised into a [`GpuError`].
    #[cfg(not(target_arch = "wasm32"))]
    pub fn checked<T>(&self, f: impl FnOnce() -> T) -> Result<T, GpuError> {
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let value = f();
        match pollster::block_on(scope.pop()) {
            Some(err) => Err(GpuError::Validation(err.to_string())),
            None => Ok(value),
        }
    }

    /// Runs `f`. In a browser an error scope resolves only once the page's event loop has
    /// run, so a validation error reaches the device's uncaptured-error handler instead
    /// (the page reports it) rather than this call.
    #[cfg(target_arch = "wasm32")]
    pub fn checked<T>(&self, f: impl FnOnce() -> T) -> Result<T, GpuError> {
        Ok(f())
    }

    /// Runs `future` to its end, polling the device until the reads it awaits arrive. A
    /// browser cannot wait (its event loop drives GPU futures): there a future that is not
    /// ready at once is [`GpuError::WouldBlock`], never a hang.
    pub fn block_on<T, E: From<GpuError>>(&self, future: impl Future<Output = Result<T, E>>) -> Result<T, E> {
        let mut future = std::pin::pin!(future);
        let mut cx = std::task::Context::from_waker(std::task::Waker::noop());
        #[cfg(target_arch = "wasm32")]
        return match future.as_mut().poll(&mut cx) {
            std::task::Poll::Ready(value) => value,
            std::task::Poll::Pending => Err(GpuError::WouldBlock.into()),
        };
        #[cfg(not(target_arch = "wasm32"))]
        loop {
            if let std::task::Poll::Ready(value) = future.as_mut().poll(&mut cx) {
                return value;
            }
            self.poll();
            std::thread::sleep(std::time::Duration::from_micros(50));
        }
    }

    /// A buffer holding `contents`, written by the queue rather than mapped at creation: a
    /// browser refuses new buffers mapped at creation once enough are alive (wgpu's
    /// WebGPU backend leaves a dropped buffer to the garbage collector).
    pub fn buffer_with(&self, label: &str, contents: &[u8], usage: wgpu::BufferUsages) -> wgpu::Buffer {
        let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(label),
            size: (contents.len() as u64).div_ceil(wgpu::COPY_BUFFER_ALIGNMENT).max(1)
                * wgpu::COPY_BUFFER_ALIGNMENT,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        self.queue.write_buffer(&buffer, 0, contents);
        buffer
    }

    /// Runs the callbacks of reads that have arrived (natively; in a browser the event
    /// loop runs them).
    pub fn poll(&self) {
        #[cfg(not(target_arch = "wasm32"))]
        let _ = self.device.poll(wgpu::PollType::Poll);
    }
}
