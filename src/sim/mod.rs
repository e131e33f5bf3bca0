//! The simulation on the GPU: buffers, one type per compute pass, and the stepper that
//! records many steps into one command buffer (docs/METHOD.md, steps 1-6).

mod buffers;
mod checkpoint;
mod collision;
mod frame_stats;
mod grid;
mod health;
mod inflow;
mod kernel;
mod predict;
mod pressure;
mod pressure_gradient;
mod scene;
mod sizes;
mod stepper;
mod velocity_gradient;
mod viscosity;
mod wheel;
mod wheel_pressure;

pub use buffers::{FrameStats, WheelState};
pub use checkpoint::{Checkpoint, CheckpointError};
pub use health::{Bounds, Trouble};
pub use scene::{Grid, Scene, CELL_FRACTION, SEARCH_MARGIN, X_SPLIT};
pub use sizes::LISTED_MOST;
pub use stepper::{EachFrame, Ending, Frame, FramePlan, FrameSink, NoSink, Stepper};

use crate::gpu::Gpu;
use crate::particle::Kind;
use crate::physics::Constants;
use crate::scenario::{Coupling, DensityWeight, GradientForm, InitialState, Physics};
use buffers::{map_blocking, read_buffer, Buffers};
use collision::Collision;
use frame_stats::FrameStatsPass;
use glam::DVec3;
use grid::NeighbourGrid;
use inflow::Inflow;
use kernel::{Context, Shared};
use predict::Predict;
use pressure::Pressure;
use pressure_gradient::PressureGradient;
use velocity_gradient::VelocityGradient;
use viscosity::Viscosity;
use wheel::Wheel;
use wheel_pressure::WheelPressure;

/// Copy the first `bytes` of a buffer to the CPU (blocking; not for every step).
pub fn read_back(gpu: &Gpu, buffer: &wgpu::Buffer, bytes: u64) -> Vec<u8> {
    read_buffer(&gpu.device, &gpu.queue, buffer, bytes)
}

#[derive(Debug, thiserror::Error)]
pub enum SimError {
    #[error(
        "the scene needs {needed} bytes in one GPU buffer ({particles} particles) but the \
         device ({device}) allows {limit}: use a larger particles.spacing or a smaller tank"
    )]
    TooLarge {
        particles: usize,
        needed: u64,
        limit: u64,
        device: String,
    },
}

/// The largest buffer the device binds (bytes).
pub fn largest_buffer(gpu: &Gpu) -> u64 {
    let limits = gpu.device.limits();
    limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size)
}

/// The most moving particles the device's largest buffer can hold (the neighbour list).
pub fn most_particles(gpu: &Gpu) -> u64 {
    largest_buffer(gpu) / buffers::LARGEST_PER_PARTICLE
}

/// Whether the largest buffer of a scene with these counts fits the device.
pub fn check_capacity(gpu: &Gpu, moving: u64, walls: u64, cells: u64) -> Result<(), SimError> {
    let limit = largest_buffer(gpu);
    let largest = (32 * moving)
        .max(buffers::LARGEST_PER_PARTICLE * moving)
        .max(16 * walls)
        .max(8 * (cells + 1));
    if largest > limit || moving > u32::MAX as u64 / 2 {
        return Err(SimError::TooLarge {
            particles: (moving + walls) as usize,
            needed: largest,
            limit,
            device: gpu.describe(),
        });
    }
    Ok(())
}

/// One pass of a step, for tests and profiles that run passes one at a time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Pass {
    Viscosity,
    Predict,
    Grid,
    Collision,
    Wheel,
    Pressure,
    WheelPressure,
    VelocityGradient,
    PressureGradient,
}

impl Pass {
    /// The passes of one step, in order (`encode_step` records the same).
    pub const STEP: [Pass; 9] = [
        Pass::Viscosity,
        Pass::Predict,
        Pass::Grid,
        Pass::Collision,
        Pass::Wheel,
        Pass::Pressure,
        Pass::WheelPressure,
        Pass::VelocityGradient,
        Pass::PressureGradient,
    ];

    /// Whether the pass's results are copied back from the scratch buffer after it, so that
    /// the next pass must wait for the copy.
    pub fn copies_back(self) -> bool {
        matches!(self, Pass::Grid | Pass::Collision | Pass::PressureGradient)
    }
}

/// The particles' state read back, in the initial state's order.
#[derive(Debug, Clone)]
pub struct Snapshot {
    pub position: Vec<[f32; 3]>,
    pub velocity: Vec<[f32; 3]>,
    pub kind: Vec<Kind>,
    pub pressure: Vec<f32>,
    pub number_density: Vec<f32>,
    pub wheel: WheelState,
}

pub struct Simulation {
    pub buffers: Buffers,
    pub scene: Scene,
    /// The cell grid of the steps being recorded: over the fluid and the wheel, within
    /// `domain_grid` (with wall particles, always the domain's).
    pub grid: Grid,
    /// The grid over the whole domain, which the cell tables are sized for.
    pub domain_grid: Grid,
    pub constants: Constants,
    viscosity: Option<Viscosity>,
    predict: Predict,
    neighbour_grid: NeighbourGrid,
    collision: Collision,
    wheel: Option<Wheel>,
    wheel_pressure: Option<WheelPressure>,
    inflow: Option<Inflow>,
    pressure: Pressure,
    velocity_gradient: Option<VelocityGradient>,
    pressure_gradient: PressureGradient,
    frame_stats: FrameStatsPass,
    /// Simulated time and steps so far.
    pub time: f64,
    pub steps: u64,
    dt: f64,
    /// The wheel's largest distance from its axle (0 without a wheel).
    wheel_reach: f64,
    /// At least the active particles of the steps recorded next (`bound_active`). The sort
    /// keeps them first, and every pass of a step dispatches this many threads, so inactive
    /// ones cost nothing; a dispatch sized on the device (indirect) would cost lavapipe a
    /// validating dispatch more each time.
    active_bound: u32,
}

impl Simulation {
    pub fn new(
        gpu: &Gpu,
        initial: &InitialState,
        physics: &Physics,
    ) -> Result<Simulation, SimError> {
        let constants = Constants::new(physics, initial.spacing);
        let grid = Grid::new(initial, &constants);
        let walls = initial.count(Kind::Wall);
        let moving = initial.position.len() - walls;
        let cells = grid.most_cells(initial.wall_field.is_some());
        check_capacity(gpu, moving as u64, walls as u64, cells as u64)?;
        let scene = Scene::new(initial, &constants, &grid, moving as u32, walls as u32);
        let device = &gpu.device;
        let buffers = Buffers::new(device, initial, &scene, &grid, &constants);
        let shared = Shared::new(device, &buffers);
        let smooth = physics.density_weight == DensityWeight::Smooth;
        let wall_particles = initial.wall_field.is_none();
        let overrides = [
            ("SMOOTH_WEIGHT", smooth as u8 as f64),
            ("WALL_PARTICLES", wall_particles as u8 as f64),
            (
                "LATTICE_SITES",
                initial.tank.packing.sites_per_cube() as f64,
            ),
            (
                "COMPRESSIBLE",
                f64::from(u8::from(constants.gradient == GradientForm::Compressible)),
            ),
        ];
        let context = Context {
            device,
            buffers: &buffers,
            shared: &shared,
            overrides: &overrides,
        };
        let viscous = physics.viscosity > 0.0;
        let wheel = initial.wheel.as_ref();
        let coupled = wheel.is_some_and(|w| w.coupling == Coupling::ImpulsePressure);
        let simulation = Simulation {
            viscosity: viscous.then(|| Viscosity::new(&context)),
            predict: Predict::new(&context, viscous),
            neighbour_grid: NeighbourGrid::new(&context),
            collision: Collision::new(&context),
            wheel: wheel.map(|_| Wheel::new(&context)),
            wheel_pressure: coupled.then(|| WheelPressure::new(&context)),
            inflow: initial.inflow.map(|body| Inflow::new(&context, body)),
            pressure: Pressure::new(&context, !coupled, constants.floor_holds_weight()),
            velocity_gradient: constants
                .viscosity_reconstruction
                .then(|| VelocityGradient::new(&context)),
            pressure_gradient: PressureGradient::new(&context, &constants),
            frame_stats: FrameStatsPass::new(&context),
            buffers,
            scene,
            grid,
            domain_grid: grid,
            constants,
            time: 0.0,
            steps: 0,
            dt: 0.0,
            wheel_reach: wheel.map_or(0.0, |w| w.reach()),
            active_bound: moving as u32,
        };
        // The viscosity pass of the first step searches the grid of the initial positions.
        let mut encoder = device.create_command_encoder(&Default::default());
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            simulation.pressure.record_wall_base(&mut pass);
        }
        simulation.encode_pass(&mut encoder, Pass::Grid);
        // Pressure at time zero, so that the first frame's statistics are complete.
        simulation.encode_pass(&mut encoder, Pass::Pressure);
        gpu.queue.submit([encoder.finish()]);
        Ok(simulation)
    }

    /// Fit the cell grid to the fluid and the wheel of the last frame's `stats` (with the
    /// inflow's outlet), grown by `travel`, how far a particle may move in the next frame;
    /// particles beyond it sit in its boundary cells and are still found. Only where the
    /// walls are fields (wall particles are sorted into the domain's grid once). Written
    /// with the next `set_dt`.
    pub fn fit_grid(&mut self, queue: &wgpu::Queue, stats: &FrameStats, travel: f64) {
        if self.buffers.wall_count > 0 {
            return;
        }
        let (mut lo, mut hi) = (
            DVec3::from(stats.active_min.map(f64::from)),
            DVec3::from(stats.active_max.map(f64::from)),
        );
        if let Some(outlet) = self.inflow.as_ref().map(|f| f.outlet()) {
            (lo, hi) = (lo.min(outlet.0), hi.max(outlet.1));
        }
        let active = self.buffers.dynamic_count - stats.inactive;
        let grid = self
            .domain_grid
            .fitted(lo, hi, travel + self.grid.cell_size, active);
        if grid == self.grid {
            return;
        }
        self.grid = grid;
        self.scene.set_grid(&grid);
        let params = buffers::ScanParams::of(self.scene.cell_count + self.scene.tail_cells + 1);
        queue.write_buffer(&self.buffers.scan_params, 0, bytemuck::bytes_of(&params));
    }

    /// Bound the particles the next steps process by those active after the last frame
    /// (`stats`); each layer the inflow emits adds its own. Written with the next steps.
    pub fn bound_active(&mut self, stats: &FrameStats) {
        self.active_bound = self.buffers.dynamic_count - stats.inactive;
    }

    /// The time step of the steps recorded next (written before their submission). Frames
    /// take theirs from `Stepper`; tests of single passes set one directly.
    pub fn set_dt(&mut self, queue: &wgpu::Queue, dt: f64) {
        self.dt = dt;
        self.scene.dt = dt as f32;
        queue.write_buffer(&self.buffers.scene, 0, bytemuck::bytes_of(&self.scene));
    }

    /// Record one pass (with the copies that complete it).
    pub fn encode_pass(&self, encoder: &mut wgpu::CommandEncoder, which: Pass) {
        self.encode_passes(encoder, &[which], None);
    }

    /// The same, with timestamps written at the pass's beginning and end (profiling).
    pub fn encode_pass_timed(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        which: Pass,
        timestamp_writes: Option<wgpu::ComputePassTimestampWrites>,
    ) {
        self.encode_passes(encoder, &[which], timestamp_writes);
    }

    /// Record `passes` in one compute pass, then the copies that complete the last of them;
    /// only the last may have copies (`Pass::copies_back`).
    fn encode_passes(
        &self,
        encoder: &mut wgpu::CommandEncoder,
        passes: &[Pass],
        timestamp_writes: Option<wgpu::ComputePassTimestampWrites>,
    ) {
        if self.buffers.dynamic_count == 0 || passes.is_empty() {
            return;
        }
        if passes.contains(&Pass::Pressure) && self.wheel_pressure.is_some() {
            self.buffers.clear_wheel_lists(encoder);
        }
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("step"),
                timestamp_writes,
            });
            for &which in passes {
                self.record(&mut pass, which);
            }
        }
        let active = self.active_bound;
        match passes[passes.len() - 1] {
            Pass::Grid => self.neighbour_grid.finish(encoder, &self.buffers, active),
            Pass::Collision | Pass::PressureGradient => {
                self.buffers.copy_scratch_back(encoder, active)
            }
            _ => {}
        }
    }

    fn record(&self, pass: &mut wgpu::ComputePass, which: Pass) {
        let active = self.active_bound;
        match which {
            Pass::Viscosity => {
                if let Some(v) = &self.viscosity {
                    v.record(pass, active)
                }
            }
            Pass::Predict => self.predict.record(pass, active),
            Pass::Grid => self
                .neighbour_grid
                .record(pass, self.grid.cell_count(), active),
            Pass::Collision => self.collision.record(pass, active),
            Pass::Wheel => {
                if let Some(w) = &self.wheel {
                    w.record(pass, active)
                }
            }
            Pass::Pressure => self.pressure.record(pass, active),
            Pass::WheelPressure => {
                if let Some(w) = &self.wheel_pressure {
                    w.record(pass, active)
                }
            }
            Pass::VelocityGradient => {
                if let Some(v) = &self.velocity_gradient {
                    v.record(pass, active)
                }
            }
            Pass::PressureGradient => self.pressure_gradient.record(pass, active),
        }
    }

    /// Record one whole step of length `dt` as set by `set_dt`, the inflow's emission first.
    /// Its passes go into as few compute passes as their copies allow: three (each costs
    /// lavapipe about 15 us more than a dispatch within one, docs/PERFORMANCE.md).
    pub fn encode_step(&mut self, queue: &wgpu::Queue, encoder: &mut wgpu::CommandEncoder) {
        if let Some(inflow) = &mut self.inflow {
            let emitted = inflow.record(queue, encoder, &self.buffers, self.time);
            self.active_bound = (self.active_bound + emitted).min(self.buffers.dynamic_count);
        }
        // A pass the scene lacks records nothing (`record`).
        for group in Pass::STEP.split_inclusive(|pass| pass.copies_back()) {
            self.encode_passes(encoder, group, None);
        }
        self.time += self.dt;
        self.steps += 1;
    }

    /// Whether the scene has this pass (viscosity only when nu > 0, the wheel's with a wheel,
    /// the velocity gradient with the viscosity's reconstruction).
    pub fn has(&self, pass: Pass) -> bool {
        match pass {
            Pass::Viscosity => self.viscosity.is_some(),
            Pass::Wheel => self.wheel.is_some(),
            Pass::WheelPressure => self.wheel_pressure.is_some(),
            Pass::VelocityGradient => self.velocity_gradient.is_some(),
            _ => true,
        }
    }

    /// Record the frame statistics and their copy to the readback buffer.
    pub fn encode_frame_stats(&self, encoder: &mut wgpu::CommandEncoder) {
        {
            let mut pass = encoder.begin_compute_pass(&Default::default());
            self.frame_stats.record(&mut pass);
        }
        let b = &self.buffers;
        encoder.copy_buffer_to_buffer(
            &b.stats,
            0,
            &b.stats_readback,
            0,
            b.stats.size().min(b.stats_readback.size()),
        );
    }

    /// Once `submission`, the one holding `encode_frame_stats`, completed (waits for it;
    /// for all work submitted when `None`).
    pub fn read_frame_stats(
        &self,
        device: &wgpu::Device,
        submission: Option<wgpu::SubmissionIndex>,
    ) -> FrameStats {
        let bytes = map_blocking(device, &self.buffers.stats_readback, submission);
        bytemuck::pod_read_unaligned(&bytes[..std::mem::size_of::<FrameStats>()])
    }

    /// The speed the next frame's dt must respect: the fluid's |u|max, or the wheel's tip
    /// speed if that is larger (a spinning blade must not skip through the water either).
    fn planning_speed(&self, stats: &FrameStats) -> f64 {
        let inflow = self.inflow.as_ref().map_or(0.0, |f| f.speed());
        (stats.max_speed as f64)
            .max((stats.wheel_omega as f64 * self.wheel_reach).abs())
            .max(inflow)
    }

    /// The statistics of the current state (blocking).
    pub fn current_stats(&self, gpu: &Gpu) -> FrameStats {
        let mut encoder = gpu.device.create_command_encoder(&Default::default());
        self.encode_frame_stats(&mut encoder);
        let submission = gpu.queue.submit([encoder.finish()]);
        self.read_frame_stats(&gpu.device, Some(submission))
    }

    /// Every particle's state, in the order of the initial state (blocking; not per step).
    pub fn snapshot(&self, gpu: &Gpu) -> Snapshot {
        let b = &self.buffers;
        let n = b.dynamic_count as usize;
        let read = |buffer: &wgpu::Buffer, bytes: usize| {
            read_buffer(&gpu.device, &gpu.queue, buffer, bytes as u64)
        };
        let position: Vec<[f32; 4]> =
            bytemuck::pod_collect_to_vec(&read(&b.position, 16 * n)[..16 * n]);
        let velocity: Vec<[f32; 4]> =
            bytemuck::pod_collect_to_vec(&read(&b.velocity, 16 * n)[..16 * n]);
        let id: Vec<u32> = bytemuck::pod_collect_to_vec(&read(&b.id, 4 * n)[..4 * n]);
        let density: Vec<f32> =
            bytemuck::pod_collect_to_vec(&read(&b.number_density, 4 * n)[..4 * n]);
        let w = b.wall_count as usize;
        let walls: Vec<[f32; 4]> =
            bytemuck::pod_collect_to_vec(&read(&b.wall_position, 16 * w)[..16 * w]);
        let wall_state: Vec<[f32; 2]> =
            bytemuck::pod_collect_to_vec(&read(&b.wall_state, 8 * w)[..8 * w]);
        let wheel: WheelState = bytemuck::pod_read_unaligned(&read(&b.wheel_state, 32)[..32]);
        let total = n + w;
        let mut snapshot = Snapshot {
            position: vec![[0.0; 3]; total],
            velocity: vec![[0.0; 3]; total],
            kind: vec![Kind::Inactive; total],
            pressure: vec![0.0; total],
            number_density: vec![0.0; total],
            wheel,
        };
        for k in 0..n {
            let i = id[k] as usize;
            snapshot.position[i] = [position[k][0], position[k][1], position[k][2]];
            snapshot.velocity[i] = [velocity[k][0], velocity[k][1], velocity[k][2]];
            snapshot.kind[i] = Kind::from_code(position[k][3] as u32);
            snapshot.pressure[i] = velocity[k][3];
            snapshot.number_density[i] = density[k];
        }
        for (k, &i) in b.wall_ids.iter().enumerate() {
            snapshot.position[i] = [walls[k][0], walls[k][1], walls[k][2]];
            snapshot.kind[i] = Kind::Wall;
            snapshot.pressure[i] = wall_state[k][1];
        }
        snapshot
    }

    /// The state after `frame`, to resume from (blocking).
    pub fn checkpoint(&self, gpu: &Gpu, frame: &Frame) -> Checkpoint {
        let progress = Checkpoint {
            next_frame: frame.index + 1,
            steps: self.steps,
            time: self.time,
            inflow_layers: self.inflow.as_ref().map_or(0, |f| f.layers),
            stats: frame.stats,
            dynamic_count: 0,
            wall_count: 0,
            buffers: Vec::new(),
        };
        checkpoint::save(gpu, &self.buffers, progress)
    }

    /// Continue from a checkpoint of the same scene.
    fn restore(&mut self, gpu: &Gpu, checkpoint: &Checkpoint) -> Result<(), CheckpointError> {
        checkpoint::load(gpu, &self.buffers, checkpoint)?;
        self.steps = checkpoint.steps;
        self.time = checkpoint.time;
        if let Some(inflow) = &mut self.inflow {
            inflow.layers = checkpoint.inflow_layers;
        }
        Ok(())
    }
}
