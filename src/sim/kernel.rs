//! Compute kernels. Every binding is declared once, in the WGSL: group 0 holds what every
//! pass reads and none writes (`common.wgsl`: the scene, the cell table, ...), group 1 each
//! pass's own. The Rust side reads the declarations back from the shader (naga reflection)
//! and binds each variable to the buffer of the same name in `Buffers`, so a name the Rust
//! cannot resolve is an error when the pass is built, never a silent mismatch of positions.
//! Workgroup sizes and the other constants both sides need are generated from Rust into a
//! prelude in front of every shader.

use super::buffers::Buffers;
use super::sizes::{
    LISTED_MOST, NEIGHBOUR_SLOTS, PARTICLE_WORKGROUP, REDUCTION_WORKGROUP, SCAN_BLOCK, TAIL_BLOCK,
    WHEEL_SLOTS,
};
use crate::particle::Kind;
use crate::physics::{WALL_SHARE_GUARD, WALL_SQUEEZE_MOST};

/// The scene constants and the neighbour search every simulation pass starts with.
pub const COMMON: &str = include_str!("../../shaders/common.wgsl");

/// The group of the shared bindings, and of each pass's own.
pub const SHARED_GROUP: u32 = 0;
pub const PASS_GROUP: u32 = 1;

/// The constants generated into every shader, from the Rust ones.
pub fn prelude() -> String {
    let kinds = [Kind::Fluid, Kind::Wall, Kind::Wheel, Kind::Inactive]
        .map(|k| {
            format!(
                "const {}: u32 = {}u;\n",
                format!("{k:?}").to_uppercase(),
                k as u32
            )
        })
        .concat();
    format!(
        "// Generated from src/sim/kernel.rs.\n\
         const PARTICLE_WORKGROUP: u32 = {PARTICLE_WORKGROUP}u;\n\
         const REDUCTION_WORKGROUP: u32 = {REDUCTION_WORKGROUP}u;\n\
         const SCAN_BLOCK: u32 = {SCAN_BLOCK}u;\n\
         const NEIGHBOUR_SLOTS: u32 = {NEIGHBOUR_SLOTS}u;\n\
         const LISTED_MOST: u32 = {LISTED_MOST}u;\n\
         const TAIL_BLOCK: u32 = {TAIL_BLOCK}u;\n\
         const WHEEL_SLOTS: u32 = {WHEEL_SLOTS}u;\n\
         const WALL_SHARE_GUARD: f32 = {WALL_SHARE_GUARD:?};\n\
         const WALL_SQUEEZE_MOST: f32 = {WALL_SQUEEZE_MOST:?};\n{kinds}\n"
    )
}

/// A pass's WGSL with the prelude (and `common.wgsl` when `shared`) in front.
pub fn source(pass: &str, shared: bool) -> String {
    let common = if shared { COMMON } else { "" };
    format!("{}{common}\n{pass}", prelude())
}

/// One resource binding a shader declares.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Binding {
    pub group: u32,
    pub binding: u32,
    pub name: String,
    pub ty: wgpu::BufferBindingType,
}

/// The resource bindings and the compute entry points' workgroup sizes of a WGSL text.
pub struct Reflection {
    pub bindings: Vec<Binding>,
    pub entry_points: Vec<(String, [u32; 3])>,
}

impl Reflection {
    /// Panics with naga's message if the WGSL does not parse (a shader bug).
    pub fn of(label: &str, wgsl: &str) -> Reflection {
        let module = naga::front::wgsl::parse_str(wgsl)
            .unwrap_or_else(|e| panic!("{label}: {}", e.emit_to_string(wgsl)));
        let mut bindings: Vec<Binding> = module
            .global_variables
            .iter()
            .filter_map(|(_, g)| {
                let at = g.binding.as_ref()?;
                let ty = match g.space {
                    naga::AddressSpace::Uniform => wgpu::BufferBindingType::Uniform,
                    naga::AddressSpace::Storage { access } => wgpu::BufferBindingType::Storage {
                        read_only: !access.contains(naga::StorageAccess::STORE),
                    },
                    other => panic!("{label}: binding of address space {other:?}"),
                };
                Some(Binding {
                    group: at.group,
                    binding: at.binding,
                    name: g.name.clone().unwrap_or_default(),
                    ty,
                })
            })
            .collect();
        bindings.sort_by_key(|b| (b.group, b.binding));
        let entry_points = module
            .entry_points
            .iter()
            .filter(|e| e.stage == naga::ShaderStage::Compute)
            .map(|e| (e.name.clone(), e.workgroup_size))
            .collect();
        Reflection {
            bindings,
            entry_points,
        }
    }

    pub fn in_group(&self, group: u32) -> impl Iterator<Item = &Binding> {
        self.bindings.iter().filter(move |b| b.group == group)
    }
}

/// A bind group of `bindings`, each bound to the buffer of its name; panics naming the
/// shader and the variable when `Buffers` has none of that name.
fn bind_group(
    device: &wgpu::Device,
    label: &str,
    bindings: &[&Binding],
    b: &Buffers,
) -> (wgpu::BindGroupLayout, wgpu::BindGroup) {
    let layout_entries: Vec<wgpu::BindGroupLayoutEntry> = bindings
        .iter()
        .map(|binding| wgpu::BindGroupLayoutEntry {
            binding: binding.binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty: binding.ty,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        })
        .collect();
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &layout_entries,
    });
    let entries: Vec<wgpu::BindGroupEntry> = bindings
        .iter()
        .map(|binding| wgpu::BindGroupEntry {
            binding: binding.binding,
            resource: b
                .named(&binding.name)
                .unwrap_or_else(|| {
                    panic!(
                        "{label}: @group({}) @binding({}) `{}` names no buffer in sim::Buffers",
                        binding.group, binding.binding, binding.name
                    )
                })
                .as_entire_binding(),
        })
        .collect();
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout: &layout,
        entries: &entries,
    });
    (layout, group)
}

/// Group 0: the bindings `common.wgsl` declares, made once for every pass.
pub struct Shared {
    layout: wgpu::BindGroupLayout,
    group: wgpu::BindGroup,
}

/// What building a pass needs: the device, the buffers, group 0 and the scene's settings of
/// the override constants `common.wgsl` declares (the weight, the walls' kind).
#[derive(Clone, Copy)]
pub struct Context<'a> {
    pub device: &'a wgpu::Device,
    pub buffers: &'a Buffers,
    pub shared: &'a Shared,
    pub overrides: &'a [(&'static str, f64)],
}

impl Shared {
    pub fn new(device: &wgpu::Device, b: &Buffers) -> Shared {
        let reflection = Reflection::of("common", &source("", true));
        let bindings: Vec<&Binding> = reflection.bindings.iter().collect();
        assert!(
            bindings.iter().all(|b| b.group == SHARED_GROUP),
            "common.wgsl declares only group {SHARED_GROUP}"
        );
        let (layout, group) = bind_group(device, "shared", &bindings, b);
        Shared { layout, group }
    }
}

/// One pass's shader module: its WGSL and what it declares.
pub struct Shader {
    label: &'static str,
    module: wgpu::ShaderModule,
    reflection: Reflection,
    /// Includes `common.wgsl` and binds group 0.
    shared: bool,
}

impl Shader {
    /// A pass's WGSL file, after the prelude and `common.wgsl`.
    pub fn new(context: &Context, label: &'static str, wgsl: &str) -> Shader {
        Shader::build(context.device, label, wgsl, true)
    }

    /// A pass that reads nothing of the scene (the prefix sum), after the prelude only.
    pub fn standalone(context: &Context, label: &'static str, wgsl: &str) -> Shader {
        Shader::build(context.device, label, wgsl, false)
    }

    fn build(device: &wgpu::Device, label: &'static str, wgsl: &str, shared: bool) -> Shader {
        let text = source(wgsl, shared);
        let reflection = Reflection::of(label, &text);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Wgsl(text.into()),
        });
        Shader {
            label,
            module,
            reflection,
            shared,
        }
    }

    /// The entry point `entry` as a pipeline with group 0 (when shared) and the shader's
    /// group 1 bound by name; `constants` set its override constants.
    pub fn kernel(
        &self,
        context: &Context,
        entry: &'static str,
        constants: &[(&str, f64)],
    ) -> Kernel {
        let Context {
            device,
            buffers: b,
            shared,
            overrides,
        } = *context;
        let scene_wide = if self.shared { overrides } else { &[] };
        let constants: Vec<(&str, f64)> = scene_wide.iter().chain(constants).copied().collect();
        let own: Vec<&Binding> = self.reflection.in_group(PASS_GROUP).collect();
        assert!(
            self.reflection
                .bindings
                .iter()
                .all(|x| x.group == PASS_GROUP || (self.shared && x.group == SHARED_GROUP)),
            "{}: a pass declares its own bindings in group {PASS_GROUP} only",
            self.label
        );
        let (layout, bind_group) = bind_group(device, self.label, &own, b);
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some(entry),
            bind_group_layouts: &[self.shared.then_some(&shared.layout), Some(&layout)],
            immediate_size: 0,
        });
        let workgroup = self
            .reflection
            .entry_points
            .iter()
            .find(|(name, _)| name == entry)
            .unwrap_or_else(|| panic!("{}: no compute entry point {entry}", self.label))
            .1;
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(entry),
            layout: Some(&pipeline_layout),
            module: &self.module,
            entry_point: Some(entry),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: &constants,
                zero_initialize_workgroup_memory: false,
            },
            cache: None,
        });
        Kernel {
            pipeline,
            shared: self.shared.then(|| shared.group.clone()),
            bind_group,
            workgroup_size: workgroup[0],
        }
    }
}

/// One entry point as a pipeline, with its bind groups.
pub struct Kernel {
    pipeline: wgpu::ComputePipeline,
    shared: Option<wgpu::BindGroup>,
    bind_group: wgpu::BindGroup,
    workgroup_size: u32,
}

impl Kernel {
    /// Enough workgroups for one thread per item of `count` (at least one workgroup).
    pub fn dispatch(&self, pass: &mut wgpu::ComputePass, count: u32) {
        self.dispatch_groups(pass, count.div_ceil(self.workgroup_size).max(1));
    }

    fn bind(&self, pass: &mut wgpu::ComputePass) {
        pass.set_pipeline(&self.pipeline);
        if let Some(shared) = &self.shared {
            pass.set_bind_group(SHARED_GROUP, shared, &[]);
        }
        pass.set_bind_group(PASS_GROUP, &self.bind_group, &[]);
    }

    /// Exactly `groups` workgroups (a reduction in one workgroup, a scan by blocks).
    pub fn dispatch_groups(&self, pass: &mut wgpu::ComputePass, groups: u32) {
        self.bind(pass);
        pass.dispatch_workgroups(groups, 1, 1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every compute shader of the simulation, as the passes build them.
    const SHADERS: [(&str, &str, bool); 14] = [
        (
            "cell_count",
            include_str!("../../shaders/cell_count.wgsl"),
            true,
        ),
        (
            "prefix_sum",
            include_str!("../../shaders/prefix_sum.wgsl"),
            false,
        ),
        (
            "cell_scatter",
            include_str!("../../shaders/cell_scatter.wgsl"),
            true,
        ),
        (
            "cell_sort",
            include_str!("../../shaders/cell_sort.wgsl"),
            true,
        ),
        ("predict", include_str!("../../shaders/predict.wgsl"), true),
        (
            "viscosity",
            include_str!("../../shaders/viscosity.wgsl"),
            true,
        ),
        (
            "collision",
            include_str!("../../shaders/collision.wgsl"),
            true,
        ),
        ("wheel", include_str!("../../shaders/wheel.wgsl"), true),
        (
            "pressure",
            include_str!("../../shaders/pressure.wgsl"),
            true,
        ),
        (
            "wall_pressure",
            include_str!("../../shaders/wall_pressure.wgsl"),
            true,
        ),
        (
            "wheel_pressure",
            include_str!("../../shaders/wheel_pressure.wgsl"),
            true,
        ),
        (
            "pressure_gradient",
            include_str!("../../shaders/pressure_gradient.wgsl"),
            true,
        ),
        ("inflow", include_str!("../../shaders/inflow.wgsl"), true),
        (
            "frame_stats",
            include_str!("../../shaders/frame_stats.wgsl"),
            true,
        ),
    ];

    #[test]
    fn every_shader_binds_buffers_by_their_rust_names_and_rust_workgroup_sizes() {
        let shared = Reflection::of("common", &source("", true));
        for (label, wgsl, with_common) in SHADERS {
            let r = Reflection::of(label, &source(wgsl, with_common));
            for b in &r.bindings {
                assert!(
                    Buffers::NAMES.contains(&b.name.as_str()),
                    "{label}: `{}` is not a buffer of sim::Buffers",
                    b.name
                );
                let declared_in_common = shared.bindings.contains(b);
                assert_eq!(
                    b.group == SHARED_GROUP && with_common,
                    declared_in_common,
                    "{label}: `{}` at group {}: group 0 is common.wgsl's alone",
                    b.name,
                    b.group
                );
            }
            // One variable per binding slot, and a name bound once.
            for (k, a) in r.bindings.iter().enumerate() {
                for c in &r.bindings[k + 1..] {
                    assert!(
                        (a.group, a.binding) != (c.group, c.binding),
                        "{label}: {a:?} {c:?}"
                    );
                    assert!(a.name != c.name, "{label}: `{}` bound twice", a.name);
                }
            }
            assert!(!r.entry_points.is_empty(), "{label}");
            for (entry, size) in &r.entry_points {
                assert!(
                    *size == [PARTICLE_WORKGROUP, 1, 1] || *size == [REDUCTION_WORKGROUP, 1, 1],
                    "{label}::{entry}: @workgroup_size{size:?} is none of the Rust constants"
                );
            }
        }
    }

    #[test]
    fn no_workgroup_size_is_a_literal() {
        for (label, wgsl, _) in SHADERS {
            for line in wgsl.lines().filter(|l| l.contains("@workgroup_size")) {
                assert!(
                    line.contains("@workgroup_size(PARTICLE_WORKGROUP)")
                        || line.contains("@workgroup_size(REDUCTION_WORKGROUP)"),
                    "{label}: {line}"
                );
            }
        }
    }
}
