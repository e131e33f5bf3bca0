//! The neighbour grid of the moving particles, rebuilt every step by a stable counting sort:
//! count per cell, prefix sum, scatter, rank inside each cell and gather into cell order.
//! Shaders `cell_count`, `prefix_sum`, `cell_scatter`, `cell_sort`. Only the slots that may
//! hold active particles are sorted (`Flow::sorted`); the inactive ones after them
//! stay where they are.

use super::buffers::Buffers;
use super::kernel::{Context, Kernel, Shader};
use super::sizes::{REDUCTION_WORKGROUP, SCAN_BLOCK};

/// Tables of up to this many scan blocks (16 384 cells) are scanned by one workgroup
/// (`scan_whole`, a run of at most 64 cells per lane): one dispatch instead of three. On
/// lavapipe that halves the grid's time in `cross` and the 8000-particle dam break
/// (docs/PERFORMANCE.md); the serial runs cost less than the two dispatches they save.
const WHOLE_SCAN_BLOCKS: u32 = 32;

pub struct NeighbourGrid {
    count_cells: Kernel,
    scan_blocks: Kernel,
    scan_block_sums: Kernel,
    add_block_offsets: Kernel,
    scan_whole: Kernel,
    scatter: Kernel,
    sort_cells: Kernel,
    /// Tail cells of inactive particles, after the real ones.
    tail_cells: u32,
}

impl NeighbourGrid {
    pub fn new(context: &Context) -> NeighbourGrid {
        let count = Shader::new(
            context,
            "cell_count",
            include_str!("../../shaders/cell_count.wgsl"),
        );
        let scan = Shader::standalone(
            context,
            "prefix_sum",
            include_str!("../../shaders/prefix_sum.wgsl"),
        );
        let scatter = Shader::new(
            context,
            "cell_scatter",
            include_str!("../../shaders/cell_scatter.wgsl"),
        );
        let sort = Shader::new(
            context,
            "cell_sort",
            include_str!("../../shaders/cell_sort.wgsl"),
        );
        let b = context.buffers;
        NeighbourGrid {
            count_cells: count.kernel(context, "count_cells", &[]),
            scan_blocks: scan.kernel(context, "scan_blocks", &[]),
            scan_block_sums: scan.kernel(context, "scan_block_sums", &[]),
            add_block_offsets: scan.kernel(context, "add_block_offsets", &[]),
            scan_whole: scan.kernel(context, "scan_whole", &[]),
            scatter: scatter.kernel(context, "scatter", &[]),
            sort_cells: sort.kernel(context, "sort_cells", &[]),
            tail_cells: b.moving_table - b.cell_count - 1,
        }
    }

    /// Everything up to the gather into the scratch buffer, over `cells` real cells (the
    /// frame's grid) and at least the first `active` slots (`Flow::sorted` of them are
    /// sorted); `finish` copies them back.
    pub fn record(&self, pass: &mut wgpu::ComputePass, cells: u32, active: u32) {
        let cells = cells + self.tail_cells;
        let blocks = (cells + 1).div_ceil(SCAN_BLOCK);
        self.count_cells.dispatch(pass, active);
        if blocks <= WHOLE_SCAN_BLOCKS {
            self.scan_whole.dispatch_groups(pass, 1);
        } else {
            self.scan_blocks.dispatch_groups(pass, blocks);
            // One workgroup scans the block totals.
            self.scan_block_sums.dispatch_groups(pass, 1);
            self.add_block_offsets
                .dispatch_groups(pass, blocks * (SCAN_BLOCK / REDUCTION_WORKGROUP));
        }
        self.scatter.dispatch(pass, active);
        self.sort_cells.dispatch(pass, active);
    }

    /// Take the first `active` slots of the gathered arrays as the particle arrays.
    pub fn finish(&self, encoder: &mut wgpu::CommandEncoder, b: &Buffers, active: u32) {
        b.copy_scratch_back(encoder, active);
        encoder.copy_buffer_to_buffer(&b.id_sorted, 0, &b.id, 0, 4 * active as u64);
    }
}
