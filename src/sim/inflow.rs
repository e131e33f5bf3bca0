//! Beyond the seed, only built with an inflow: one layer of fluid emitted at the start of
//! the steps it is due. `shaders/inflow.wgsl`.

use super::buffers::Buffers;
use super::kernel::{Context, Kernel, Shader};
use super::sizes::EMISSION_SLOTS;
use crate::scenario::InflowBody;

pub struct Inflow {
    kernel: Kernel,
    body: InflowBody,
    /// Layers emitted so far; the next leaves at start + layers period.
    pub layers: u64,
}

impl Inflow {
    pub fn new(context: &Context, body: InflowBody) -> Inflow {
        let shader = Shader::new(context, "inflow", include_str!("../../shaders/inflow.wgsl"));
        Inflow {
            kernel: shader.kernel(
                context,
                "emit",
                &[("CHECKERBOARD", f64::from(u8::from(body.checkerboard)))],
            ),
            body,
            layers: 0,
        }
    }

    /// Where the layers appear: the outlet's box.
    pub fn outlet(&self) -> (glam::DVec3, glam::DVec3) {
        self.body.outlet()
    }

    /// The emitted water's speed (m/s).
    pub fn speed(&self) -> f64 {
        self.body.velocity.length()
    }

    /// At the start of a step at `time`: emit the layer that is due, if one is, at the
    /// distance it has travelled since it was due, and the parity of its index (for fcc's
    /// checkerboard). One layer at most: dt keeps the inflow under a layer spacing per step. How many particles it may have activated: the layer, or none.
    pub fn record(
        &mut self,
        queue: &wgpu::Queue,
        encoder: &mut wgpu::CommandEncoder,
        b: &Buffers,
        time: f64,
    ) -> u32 {
        let due = self.body.start + self.layers as f64 * self.body.period;
        if time < due {
            return 0;
        }
        let offset = (self.body.velocity.length() * (time - due)) as f32;
        let parity = (self.layers % 2) as f32;
        let slot = 16 * (self.layers % EMISSION_SLOTS as u64);
        queue.write_buffer(
            &b.emission_schedule,
            slot,
            bytemuck::bytes_of(&[offset, parity, 0.0, 0.0]),
        );
        encoder.copy_buffer_to_buffer(&b.emission_schedule, slot, &b.emission, 0, 16);
        let mut pass = encoder.begin_compute_pass(&Default::default());
        self.kernel.dispatch_groups(&mut pass, 1);
        self.layers += 1;
        self.body.layer
    }
}
