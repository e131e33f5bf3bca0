//! The GPU-resident state: particle arrays, the neighbour grid's tables, the wheel and the
//! per-frame statistics. Moving particles (fluid, wheel, inactive) are re-sorted by cell every
//! step; walls never move, so they are sorted once here, on the CPU.

use super::scene::{tail_cells, Grid, Scene};
use super::sizes::{EMISSION_SLOTS, NEIGHBOUR_SLOTS, SCAN_BLOCK};
use crate::particle::Kind;
use crate::physics::Constants;
use crate::scenario::{Coupling, InitialState};
use bytemuck::{Pod, Zeroable};
use wgpu::util::DeviceExt;
use wgpu::BufferUsages as U;

/// Mirrors `struct WheelState` in `shaders/wheel.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable, PartialEq)]
pub struct WheelState {
    pub angle: f32,
    pub omega: f32,
    /// Angular impulses (N m s) since the last frame statistics: collisions, pressure,
    /// bearing friction, load.
    pub impact_impulse: f32,
    pub turns: i32,
    pub pressure_impulse: f32,
    pub friction_impulse: f32,
    pub load_impulse: f32,
    pub _pad: f32,
}

/// Mirrors `struct FrameStats` in `shaders/frame_stats.wgsl`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable, PartialEq)]
pub struct FrameStats {
    pub max_speed: f32,
    pub density_ratio_sum: f32,
    pub max_density_ratio: f32,
    pub fluid: u32,
    pub inactive: u32,
    pub non_finite: u32,
    pub wheel_angle: f32,
    pub wheel_omega: f32,
    pub wheel_impact_impulse: f32,
    pub wheel_turns: i32,
    pub wheel_pressure_impulse: f32,
    pub wheel_friction_impulse: f32,
    pub wheel_load_impulse: f32,
    /// Totals since the start (`Flow` in `shaders/common.wgsl`).
    pub emitted: u32,
    pub drained: u32,
    pub escaped: u32,
    /// The box of the fluid and the wheel (m): empty (min > max) when there is neither.
    pub active_min: [f32; 3],
    pub active_max: [f32; 3],
}

impl FrameStats {
    /// Mean n/n0 over the fluid particles with finite state.
    pub fn mean_density_ratio(&self) -> f64 {
        self.density_ratio_sum as f64 / self.fluid.saturating_sub(self.non_finite).max(1) as f64
    }

    /// The wheel's full angle (rad), turns included.
    pub fn wheel_total_angle(&self) -> f64 {
        self.wheel_angle as f64 + std::f64::consts::TAU * self.wheel_turns as f64
    }
}

#[repr(C)]
#[derive(Clone, Copy, Pod, Zeroable)]
pub struct ScanParams {
    pub length: u32,
    pub block_count: u32,
}

impl ScanParams {
    /// The prefix sum's parameters for `length` counts.
    pub fn of(length: u32) -> ScanParams {
        ScanParams {
            length,
            block_count: length.div_ceil(SCAN_BLOCK),
        }
    }

    /// Its uniform, written again when the grid changes.
    fn buffer(device: &wgpu::Device, length: u32) -> wgpu::Buffer {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("scan params"),
            contents: bytemuck::bytes_of(&ScanParams::of(length)),
            usage: U::UNIFORM | U::COPY_DST,
        })
    }
}

/// `NAMES` and `named` from one list of fields.
macro_rules! named_buffers {
    ($($field:ident),*) => {
        pub const NAMES: &'static [&'static str] = &[$(stringify!($field)),*];

        /// The buffer a shader variable of this name binds.
        pub fn named(&self, name: &str) -> Option<&wgpu::Buffer> {
            match name {
                $(stringify!($field) => Some(&self.$field),)*
                _ => None,
            }
        }

        /// Bytes of device memory the simulation's buffers hold.
        pub fn bytes(&self) -> u64 {
            [$(&self.$field),*].iter().map(|b| b.size()).sum::<u64>() + self.stats_readback.size()
        }
    };
}

pub struct Buffers {
    pub scene: wgpu::Buffer,
    pub scan_params: wgpu::Buffer,
    /// Cell starts: the moving particles' cells, tail cells and end (`moving_table`
    /// entries), then the walls' [0, cell_count].
    pub cell_start: wgpu::Buffer,
    /// The draw of the active particles, for indirect drawing.
    pub active_draw: wgpu::Buffer,
    pub cell_counts: wgpu::Buffer,
    pub block_sums: wgpu::Buffer,
    pub particle_cell: wgpu::Buffer,
    /// The counted slots as the scatter fills each cell, in the order of its atomics.
    pub cell_slots: wgpu::Buffer,
    /// xyz, w = kind code.
    pub position: wgpu::Buffer,
    /// xyz, w = pressure (eq. 8).
    pub velocity: wgpu::Buffer,
    /// Index of each moving particle in the initial state.
    pub id: wgpu::Buffer,
    pub id_sorted: wgpu::Buffer,
    pub number_density: wgpu::Buffer,
    /// Two arrays of `dynamic_count` vec4: positions then velocities written by a pass;
    /// with `physics.viscosity_reconstruction`, then each moving particle's velocity
    /// gradient, three vec4 (its columns), for step 6 (which writes the first two arrays: a
    /// buffer of its own would pass the default limit of 8 storage buffers per shader).
    pub scratch: wgpu::Buffer,
    pub wall_position: wgpu::Buffer,
    /// Zero, for drawing walls with the same vertex layout as moving particles.
    pub wall_velocity: wgpu::Buffer,
    /// Per wall particle: (number density due to the other walls, pressure).
    pub wall_state: wgpu::Buffer,
    /// What the fluid finds near others in step 5, for the passes that follow: per wall
    /// particle a mark (within re, for its pressure; its pass clears it), then, under the
    /// pressure coupling, per moving particle a count (cleared before step 5) of the fluid
    /// within re_gradient of it, which step 5 lists in the wheel particle's own slots of
    /// `neighbours` (for its pressure), in the order the atomics gave.
    pub near_fluid: wgpu::Buffer,
    /// Without wall particles: the walls' sums per sample of the wall field, two vec4 each
    /// (V in 1/m and n_w; H and 0).
    pub wall_field: wgpu::Buffer,
    /// Per moving particle, NEIGHBOUR_SLOTS u32: a count, then neighbours within re_gradient.
    pub neighbours: wgpu::Buffer,
    pub wheel_rest: wgpu::Buffer,
    pub wheel_torque: wgpu::Buffer,
    pub wheel_state: wgpu::Buffer,
    /// `Flow`: emitted, drained, escaped, pad (u32).
    pub flow: wgpu::Buffer,
    /// The inflow's layer offsets (m, along its velocity), one vec4 per emission, written
    /// per step into a ring of `EMISSION_SLOTS` and copied into `emission` before it.
    pub emission_schedule: wgpu::Buffer,
    pub emission: wgpu::Buffer,
    pub stats: wgpu::Buffer,
    pub stats_readback: wgpu::Buffer,
    pub dynamic_count: u32,
    pub wall_count: u32,
    pub cell_count: u32,
    /// Entries of the moving particles' part of `cell_start`: cells, tail cells, the end.
    pub moving_table: u32,
    /// Index in the initial state of each wall particle, in wall-buffer order.
    pub wall_ids: Vec<usize>,
}

fn storage(device: &wgpu::Device, label: &str, contents: &[u8], extra: U) -> wgpu::Buffer {
    device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents,
        usage: U::STORAGE | U::COPY_SRC | U::COPY_DST | extra,
    })
}

fn zeroed(device: &wgpu::Device, label: &str, bytes: u64, extra: U) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: bytes.max(16),
        usage: U::STORAGE | U::COPY_SRC | U::COPY_DST | extra,
        mapped_at_creation: false,
    })
}

/// The scratch buffer: positions and velocities, with the viscosity's reconstruction the
/// velocity gradients (three vec4 each; `Buffers::scratch`).
fn scratch_bytes(moving: u64, constants: &Constants) -> u64 {
    let gradients = if constants.viscosity_reconstruction {
        3
    } else {
        0
    };
    16 * (2 + gradients) * moving
}

/// Bytes per moving particle in the largest buffer (the neighbour list of steps 5-6), which
/// sets how many particles a device's largest buffer binding can hold.
pub const LARGEST_PER_PARTICLE: u64 = 4 * NEIGHBOUR_SLOTS as u64;

impl Buffers {
    // The names the shaders bind these buffers by (`kernel.rs`): a WGSL variable of one of
    // these names is bound to the field of the same name.
    named_buffers!(
        scene,
        scan_params,
        cell_start,
        active_draw,
        cell_counts,
        block_sums,
        particle_cell,
        cell_slots,
        position,
        velocity,
        id,
        id_sorted,
        number_density,
        scratch,
        wall_position,
        wall_velocity,
        wall_state,
        near_fluid,
        wall_field,
        neighbours,
        wheel_rest,
        wheel_torque,
        wheel_state,
        flow,
        emission_schedule,
        emission,
        stats
    );

    pub fn new(
        device: &wgpu::Device,
        initial: &InitialState,
        scene: &Scene,
        grid: &Grid,
        constants: &Constants,
    ) -> Buffers {
        let moving = MovingArrays::new(initial);
        let cells = grid.most_cells(initial.wall_field.is_some()) as u64;
        let n = moving.id.len() as u64;
        let moving_table = cells as u32 + tail_cells(n as u32) + 1;
        let walls = WallTable::new(initial, grid, moving_table);
        let w = walls.position.len() as u64;
        let block_count = moving_table.div_ceil(SCAN_BLOCK);
        let coupled = initial.wheel.as_ref().map(|w| w.coupling);
        let wheel_lists = u64::from(coupled == Some(Coupling::ImpulsePressure));
        // With a wheel: collision torques, one per moving particle in the step's order, then
        // pressure torques, one per wheel particle.
        let wheel = moving.rest.len() as u64;
        let torques = if wheel == 0 { 0 } else { 4 * (n + wheel) };
        // The flow's totals, and the first sort covers every slot.
        let first_sort = [0, 0, 0, n as u32];
        let init =
            |label: &str, bytes: &[u8], extra: U| storage(device, label, &padded(bytes), extra);
        let zero = |label: &str, bytes: u64| zeroed(device, label, bytes, U::empty());
        let vertices =
            |label: &str, data: &[[f32; 4]]| init(label, bytemuck::cast_slice(data), U::VERTEX);
        Buffers {
            scene: device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("scene"),
                contents: bytemuck::bytes_of(scene),
                usage: U::UNIFORM | U::COPY_DST,
            }),
            scan_params: ScanParams::buffer(device, moving_table),
            cell_start: init(
                "cell start",
                bytemuck::cast_slice(&walls.cell_start),
                U::empty(),
            ),
            active_draw: indirect(device, [4, n as u32, 0, 0]),
            cell_counts: zero("cell counts", 4 * moving_table as u64),
            block_sums: zero("block sums", 4 * block_count as u64),
            particle_cell: zero("particle cell", 4 * n),
            cell_slots: zero("cell slots", 4 * n),
            position: vertices("position", &moving.position),
            velocity: vertices("velocity", &moving.velocity),
            id: init("id", bytemuck::cast_slice(&moving.id), U::empty()),
            id_sorted: zero("id sorted", 4 * n),
            number_density: zero("number density", 4 * n),
            scratch: zero("scratch", scratch_bytes(n, constants)),
            wall_position: vertices("wall position", &walls.position),
            wall_velocity: zeroed(device, "wall velocity", 16 * w, U::VERTEX),
            wall_state: zero("wall state", 8 * w),
            near_fluid: zero("near fluid", 4 * (w + wheel_lists * n)),
            wall_field: init(
                "wall field",
                bytemuck::cast_slice(&wall_field_samples(initial, constants)),
                U::empty(),
            ),
            neighbours: zero("neighbours", 4 * NEIGHBOUR_SLOTS as u64 * n),
            wheel_rest: init("wheel rest", bytemuck::cast_slice(&moving.rest), U::empty()),
            wheel_torque: zero("wheel torque", torques),
            wheel_state: init("wheel state", bytemuck::bytes_of(&moving.wheel), U::empty()),
            flow: init("flow", bytemuck::cast_slice(&first_sort), U::empty()),
            emission_schedule: zero("emission schedule", 16 * EMISSION_SLOTS as u64),
            emission: zero("emission", 16),
            stats: zero("frame stats", std::mem::size_of::<FrameStats>() as u64),
            stats_readback: readback(device, std::mem::size_of::<FrameStats>() as u64),
            dynamic_count: n as u32,
            wall_count: w as u32,
            cell_count: cells as u32,
            moving_table,
            wall_ids: walls.ids,
        }
    }

    /// Empty the wheel particles' lists of fluid (`near_fluid`), before step 5 fills them.
    pub fn clear_wheel_lists(&self, encoder: &mut wgpu::CommandEncoder) {
        let walls = 4 * self.wall_count as u64;
        encoder.clear_buffer(&self.near_fluid, walls, Some(4 * self.dynamic_count as u64));
    }

    /// Take the positions and velocities of the first `count` particles, which a pass wrote
    /// into the scratch buffer.
    pub fn copy_scratch_back(&self, encoder: &mut wgpu::CommandEncoder, count: u32) {
        let (bytes, half) = (16 * count as u64, 16 * self.dynamic_count as u64);
        encoder.copy_buffer_to_buffer(&self.scratch, 0, &self.position, 0, bytes);
        encoder.copy_buffer_to_buffer(&self.scratch, half, &self.velocity, 0, bytes);
    }
}

/// The wall field for these constants as the shaders read it (`wall_sums` in
/// `shaders/common.wgsl`).
fn wall_field_samples(initial: &InitialState, constants: &Constants) -> Vec<[f32; 4]> {
    let Some(field) = initial.wall_field_for(constants) else {
        return Vec::new();
    };
    let l0 = initial.spacing;
    field
        .samples
        .iter()
        .flat_map(|s| {
            let (v, h) = (s.gradient / l0, s.hydrostatic);
            [
                [v.x as f32, v.y as f32, v.z as f32, s.density as f32],
                [h.x as f32, h.y as f32, h.z as f32, s.side_moment as f32],
            ]
        })
        .collect()
}

/// Arguments of an indirect dispatch or draw, which a shader rewrites.
fn indirect(device: &wgpu::Device, arguments: [u32; 4]) -> wgpu::Buffer {
    storage(
        device,
        "indirect",
        bytemuck::cast_slice(&arguments),
        U::INDIRECT,
    )
}

/// A buffer the CPU maps to read `bytes` copied into it.
fn readback(device: &wgpu::Device, bytes: u64) -> wgpu::Buffer {
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: bytes,
        usage: U::MAP_READ | U::COPY_DST,
        mapped_at_creation: false,
    })
}

/// At least 16 bytes, so that no buffer of an empty array is zero-sized.
fn padded(bytes: &[u8]) -> Vec<u8> {
    let mut bytes = bytes.to_vec();
    bytes.resize(bytes.len().max(16), 0);
    bytes
}

fn vec4(v: glam::DVec3, w: f32) -> [f32; 4] {
    [v.x as f32, v.y as f32, v.z as f32, w]
}

/// The walls, sorted by cell once (they never move), and the cell table with the moving
/// particles' part (`moving_table` entries) zero, then the walls' [0, cell_count].
struct WallTable {
    /// Index in the initial state of each wall particle, in cell order.
    ids: Vec<usize>,
    position: Vec<[f32; 4]>,
    cell_start: Vec<u32>,
}

impl WallTable {
    fn new(initial: &InitialState, grid: &Grid, moving_table: u32) -> WallTable {
        let mut ids: Vec<usize> = (0..initial.position.len())
            .filter(|&i| initial.kind[i] == Kind::Wall)
            .collect();
        let wall_cell = |i: usize| {
            grid.cell_of(initial.position[i])
                .unwrap_or(grid.cell_count())
        };
        ids.sort_by_key(|&i| wall_cell(i));
        let cells = grid.cell_count() as usize;
        let mut wall_start = vec![0u32; cells + 1];
        for &i in &ids {
            let c = wall_cell(i) as usize;
            if c < cells {
                wall_start[c + 1] += 1;
            }
        }
        for c in 0..cells {
            wall_start[c + 1] += wall_start[c];
        }
        let mut cell_start = vec![0u32; moving_table as usize];
        cell_start.extend_from_slice(&wall_start);
        let position = ids
            .iter()
            .map(|&i| vec4(initial.position[i], Kind::Wall as u32 as f32))
            .collect();
        WallTable {
            ids,
            position,
            cell_start,
        }
    }
}

/// The moving particles' initial arrays (fluid, wheel, inactive), in the initial state's
/// order, and the wheel's rest offsets and state.
struct MovingArrays {
    position: Vec<[f32; 4]>,
    velocity: Vec<[f32; 4]>,
    id: Vec<u32>,
    rest: Vec<[f32; 4]>,
    wheel: WheelState,
}

impl MovingArrays {
    fn new(initial: &InitialState) -> MovingArrays {
        let moving: Vec<usize> = (0..initial.position.len())
            .filter(|&i| initial.kind[i] != Kind::Wall)
            .collect();
        MovingArrays {
            position: moving
                .iter()
                .map(|&i| vec4(initial.position[i], initial.kind[i] as u32 as f32))
                .collect(),
            velocity: moving
                .iter()
                .map(|&i| vec4(initial.velocity[i], 0.0))
                .collect(),
            id: moving.iter().map(|&i| i as u32).collect(),
            rest: initial
                .wheel
                .iter()
                .flat_map(|w| w.rest.iter().map(|&r| vec4(r, 0.0)))
                .collect(),
            wheel: initial
                .wheel
                .as_ref()
                .map_or(WheelState::default(), |w| WheelState {
                    angle: w.angle as f32,
                    omega: w.omega as f32,
                    ..WheelState::default()
                }),
        }
    }
}

/// Copy a buffer's first `bytes` to the CPU (blocking). For snapshots and tests, not per step.
pub fn read_buffer(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    buffer: &wgpu::Buffer,
    bytes: u64,
) -> Vec<u8> {
    let bytes = bytes.max(4).next_multiple_of(4);
    let staging = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: bytes,
        usage: U::MAP_READ | U::COPY_DST,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(buffer, 0, &staging, 0, bytes);
    let submission = queue.submit([encoder.finish()]);
    map_blocking(device, &staging, Some(submission))
}

/// Map a MAP_READ buffer, wait for `submission` (the last that writes it; all work
/// submitted when `None`), copy it out and unmap.
pub fn map_blocking(
    device: &wgpu::Device,
    buffer: &wgpu::Buffer,
    submission: Option<wgpu::SubmissionIndex>,
) -> Vec<u8> {
    buffer.map_async(wgpu::MapMode::Read, .., |result| {
        result.expect("mapping a readback buffer failed");
    });
    device
        .poll(wgpu::PollType::Wait {
            submission_index: submission,
            timeout: None,
        })
        .expect("the GPU stopped answering");
    let data = buffer
        .get_mapped_range(..)
        .expect("a mapped readback buffer")
        .to_vec();
    buffer.unmap();
    data
}
