//! Checkpoints: the GPU state of a run between two frames, so that `render --resume`
//! continues an interrupted run with bit-identical frames. The particle arrays are saved in
//! their cell order, since the next step's stable sort starts from them.

use super::buffers::{read_buffer, Buffers, FrameStats};
use crate::gpu::Gpu;
use std::path::Path;

const MAGIC: &[u8; 8] = b"MPSCKPT5";

#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    /// The frame the resumed run computes first.
    pub next_frame: u32,
    pub steps: u64,
    pub time: f64,
    /// Layers the inflow has emitted.
    pub inflow_layers: u64,
    /// The statistics of frame `next_frame - 1`, which choose the next frame's dt.
    pub stats: FrameStats,
    pub dynamic_count: u32,
    pub wall_count: u32,
    /// position, velocity, id (in the order the next step's stable sort starts from), the
    /// wheel's state, the flow totals, and the wheel's torques (the pressure's act in the
    /// next step). No cell table: each frame's steps build their own (`Stepper`).
    pub(super) buffers: Vec<Vec<u8>>,
}

#[derive(Debug, thiserror::Error)]
pub enum CheckpointError {
    #[error("cannot read the checkpoint {path}: {source}")]
    Read {
        path: String,
        source: std::io::Error,
    },
    #[error("{path} is not a checkpoint of this program (or it is damaged)")]
    Damaged { path: String },
    #[error(
        "the checkpoint holds {saved} particles but the scenario makes {built}: it belongs to \
         another scenario or spacing"
    )]
    Mismatch { saved: String, built: String },
}

/// Reads little-endian fields in order.
struct Reader<'a>(&'a [u8]);

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Option<&[u8]> {
        (self.0.len() >= n).then(|| {
            let (head, rest) = self.0.split_at(n);
            self.0 = rest;
            head
        })
    }
    fn u32(&mut self) -> Option<u32> {
        Some(u32::from_le_bytes(self.take(4)?.try_into().ok()?))
    }
    fn u64(&mut self) -> Option<u64> {
        Some(u64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }
}

impl Checkpoint {
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = MAGIC.to_vec();
        out.extend(self.next_frame.to_le_bytes());
        out.extend(self.steps.to_le_bytes());
        out.extend(self.time.to_bits().to_le_bytes());
        out.extend(self.inflow_layers.to_le_bytes());
        out.extend(self.dynamic_count.to_le_bytes());
        out.extend(self.wall_count.to_le_bytes());
        out.extend(bytemuck::bytes_of(&self.stats));
        out.extend((self.buffers.len() as u32).to_le_bytes());
        for buffer in &self.buffers {
            out.extend((buffer.len() as u64).to_le_bytes());
            out.extend(buffer);
        }
        out
    }

    pub fn from_bytes(bytes: &[u8]) -> Option<Checkpoint> {
        let mut r = Reader(bytes);
        if r.take(MAGIC.len())? != MAGIC {
            return None;
        }
        let next_frame = r.u32()?;
        let steps = r.u64()?;
        let time = f64::from_bits(r.u64()?);
        let inflow_layers = r.u64()?;
        let dynamic_count = r.u32()?;
        let wall_count = r.u32()?;
        let stats = bytemuck::pod_read_unaligned(r.take(std::mem::size_of::<FrameStats>())?);
        let count = r.u32()?;
        let buffers = (0..count)
            .map(|_| {
                let n = r.u64()? as usize;
                Some(r.take(n)?.to_vec())
            })
            .collect::<Option<Vec<_>>>()?;
        r.0.is_empty().then_some(Checkpoint {
            next_frame,
            steps,
            time,
            inflow_layers,
            stats,
            dynamic_count,
            wall_count,
            buffers,
        })
    }

    pub fn read(path: &Path) -> Result<Checkpoint, CheckpointError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| CheckpointError::Read {
            path: name.clone(),
            source,
        })?;
        Checkpoint::from_bytes(&bytes).ok_or(CheckpointError::Damaged { path: name })
    }
}

/// Save the buffers a run continues from, with its progress (blocking).
pub(super) fn save(gpu: &Gpu, b: &Buffers, mut progress: Checkpoint) -> Checkpoint {
    let n = b.dynamic_count as u64;
    let read = |buffer: &wgpu::Buffer, bytes: u64| {
        let mut data = read_buffer(&gpu.device, &gpu.queue, buffer, bytes);
        data.truncate(bytes as usize);
        data
    };
    progress.dynamic_count = b.dynamic_count;
    progress.wall_count = b.wall_count;
    progress.buffers = vec![
        read(&b.position, 16 * n),
        read(&b.velocity, 16 * n),
        read(&b.id, 4 * n),
        read(&b.wheel_state, 32),
        read(&b.flow, 16),
        read(&b.wheel_torque, b.wheel_torque.size()),
    ];
    progress
}

/// Write a checkpoint's buffers back, if it belongs to a scene of the same particles.
pub(super) fn load(gpu: &Gpu, b: &Buffers, checkpoint: &Checkpoint) -> Result<(), CheckpointError> {
    if (checkpoint.dynamic_count, checkpoint.wall_count) != (b.dynamic_count, b.wall_count)
        || checkpoint.buffers.len() != 6
    {
        return Err(CheckpointError::Mismatch {
            saved: format!(
                "{} moving and {} wall",
                checkpoint.dynamic_count, checkpoint.wall_count
            ),
            built: format!("{} and {}", b.dynamic_count, b.wall_count),
        });
    }
    for (buffer, data) in [
        &b.position,
        &b.velocity,
        &b.id,
        &b.wheel_state,
        &b.flow,
        &b.wheel_torque,
    ]
    .into_iter()
    .zip(&checkpoint.buffers)
    {
        if !data.is_empty() {
            gpu.queue.write_buffer(buffer, 0, data);
        }
    }
    gpu.queue.submit([]);
    Ok(())
}
