//! The neighbour grid of the moving particles, rebuilt every step by a stable counting sort:
//! count per cell, prefix sum, scatter, sort inside each cell, gather into cell order.
//! Shaders `cell_count`, `prefix_sum`, `cell_scatter`, `cell_sort`, `reorder`.

use super::buffers::{Buffers, SCAN_BLOCK};
use super::kernel::{groups_for, module, Access::*, Kernel};

pub struct NeighbourGrid {
    count_cells: Kernel,
    scan_blocks: Kernel,
    scan_block_sums: Kernel,
    add_block_offsets: Kernel,
    scatter: Kernel,
    sort_cells: Kernel,
    reorder: Kernel,
    particle_groups: u32,
    cell_groups: u32,
    scan_groups: u32,
    dynamic_count: u32,
}

impl NeighbourGrid {
    pub fn new(device: &wgpu::Device, b: &Buffers) -> NeighbourGrid {
        let (scene, start) = ((&b.scene, Uniform), (&b.cell_start, Read));
        let count = module(
            device,
            "cell_count",
            include_str!("../../shaders/cell_count.wgsl"),
            true,
        );
        let scan = module(
            device,
            "prefix_sum",
            include_str!("../../shaders/prefix_sum.wgsl"),
            false,
        );
        let scatter = module(
            device,
            "cell_scatter",
            include_str!("../../shaders/cell_scatter.wgsl"),
            true,
        );
        let sort = module(
            device,
            "cell_sort",
            include_str!("../../shaders/cell_sort.wgsl"),
            true,
        );
        let reorder = module(
            device,
            "reorder",
            include_str!("../../shaders/reorder.wgsl"),
            true,
        );
        let scan_buffers = [
            (&b.scan_params, Uniform),
            (&b.cell_counts, ReadWrite),
            (&b.cell_start, ReadWrite),
            (&b.block_sums, ReadWrite),
        ];
        let cells = b.cell_count + 1;
        NeighbourGrid {
            count_cells: Kernel::new(
                device,
                &count,
                "count_cells",
                &[
                    scene,
                    start,
                    (&b.position, Read),
                    (&b.cell_counts, ReadWrite),
                    (&b.particle_cell, ReadWrite),
                ],
                &[],
            ),
            scan_blocks: Kernel::new(device, &scan, "scan_blocks", &scan_buffers, &[]),
            scan_block_sums: Kernel::new(device, &scan, "scan_block_sums", &scan_buffers, &[]),
            add_block_offsets: Kernel::new(device, &scan, "add_block_offsets", &scan_buffers, &[]),
            scatter: Kernel::new(
                device,
                &scatter,
                "scatter",
                &[
                    scene,
                    start,
                    (&b.particle_cell, Read),
                    (&b.cell_counts, ReadWrite),
                    (&b.sorted_index, ReadWrite),
                ],
                &[],
            ),
            sort_cells: Kernel::new(
                device,
                &sort,
                "sort_cells",
                &[
                    scene,
                    start,
                    (&b.sorted_index, ReadWrite),
                    (&b.cell_counts, ReadWrite),
                ],
                &[],
            ),
            reorder: Kernel::new(
                device,
                &reorder,
                "reorder",
                &[
                    scene,
                    start,
                    (&b.sorted_index, Read),
                    (&b.position, Read),
                    (&b.velocity, Read),
                    (&b.id, Read),
                    (&b.scratch, ReadWrite),
                    (&b.id_sorted, ReadWrite),
                ],
                &[],
            ),
            particle_groups: groups_for(b.dynamic_count),
            cell_groups: groups_for(cells),
            scan_groups: cells.div_ceil(SCAN_BLOCK),
            dynamic_count: b.dynamic_count,
        }
    }

    /// Everything up to the gather into the scratch buffer; `finish` copies it back.
    pub fn record(&self, pass: &mut wgpu::ComputePass) {
        self.count_cells.dispatch(pass, self.particle_groups);
        self.scan_blocks.dispatch(pass, self.scan_groups);
        self.scan_block_sums.dispatch(pass, 1);
        self.add_block_offsets
            .dispatch(pass, self.scan_groups * (SCAN_BLOCK / 256));
        self.scatter.dispatch(pass, self.particle_groups);
        self.sort_cells.dispatch(pass, self.cell_groups);
        self.reorder.dispatch(pass, self.particle_groups);
    }

    /// Take the gathered arrays as the particle arrays.
    pub fn finish(&self, encoder: &mut wgpu::CommandEncoder, b: &Buffers) {
        super::copy_scratch_back(encoder, b);
        encoder.copy_buffer_to_buffer(&b.id_sorted, 0, &b.id, 0, 4 * self.dynamic_count as u64);
    }
}
