//! Sizes that the Rust side and the shaders share; `kernel::prelude` writes them into every
//! shader, so each has one definition.

/// Threads per workgroup of the per-particle passes.
pub const PARTICLE_WORKGROUP: u32 = 128;
/// Threads of the passes that reduce or scan inside one workgroup.
pub const REDUCTION_WORKGROUP: u32 = 256;
/// Cells per block of the prefix sum: each thread scans a pair.
pub const SCAN_BLOCK: u32 = 2 * REDUCTION_WORKGROUP;
/// Slots per fluid particle in the neighbour list of steps 5-6: a count, then indices.
pub const NEIGHBOUR_SLOTS: u32 = 48;
/// The most neighbours a list holds. Step 5 writes the neighbours past a full list to the
/// last slot, which is never read; a longer count means the list overflowed, and the pass
/// reading it searches the grid instead.
pub const LISTED_MOST: u32 = NEIGHBOUR_SLOTS - 2;
/// Fluid neighbours within re_gradient that step 5 lists for each wheel particle under the
/// pressure coupling (after a count): its water lies on one side, about 16 of them; a wheel
/// particle with more searches the grid itself.
/// They lie in the wheel particle's own `NEIGHBOUR_SLOTS` (pressure.wgsl).
pub const WHEEL_SLOTS: u32 = 24;
const _: () = assert!(WHEEL_SLOTS <= NEIGHBOUR_SLOTS);
/// Emissions of the inflow that one submission may hold (scenario validation keeps the
/// layers per frame well below it).
pub const EMISSION_SLOTS: u32 = 256;
/// Inactive particles (the inflow's pool, escaped and drained water) go to tail cells of
/// this many by index, after the real cells, so that the per-cell sort stays short.
pub const TAIL_BLOCK: u32 = 64;
