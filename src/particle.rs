//! Particle kinds, shared by the scenario builder, the GPU passes and the reference.

/// What a particle is. The numbers are those the shaders and the VTK export use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u32)]
pub enum Kind {
    Fluid = 0,
    Wall = 1,
    Wheel = 2,
    /// Left the domain (or waits in an inflow pool): takes part in nothing.
    Inactive = 3,
}

impl Kind {
    pub fn from_code(code: u32) -> Kind {
        match code {
            0 => Kind::Fluid,
            1 => Kind::Wall,
            2 => Kind::Wheel,
            _ => Kind::Inactive,
        }
    }
}
