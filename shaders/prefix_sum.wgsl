// Neighbour grid, part 2: exclusive prefix sum of the cell counts into the cell starts, in
// blocks of SCAN_BLOCK (scan_blocks), then the block totals (scan_block_sums, one
// workgroup), then adding each block's offset (add_block_offsets). A short table is scanned
// by one workgroup alone (scan_whole): one dispatch instead of three. The counts are left as
// they are: the scatter counts them down to zero.

struct ScanParams {
    length: u32,
    block_count: u32,
}


@group(1) @binding(0) var<uniform> scan_params: ScanParams;
@group(1) @binding(1) var<storage, read> cell_counts: array<u32>;
@group(1) @binding(2) var<storage, read_write> cell_start: array<u32>;
@group(1) @binding(3) var<storage, read_write> block_sums: array<u32>;

var<workgroup> sums: array<u32, REDUCTION_WORKGROUP>;

// Scan across the workgroup of each lane's pair sum a + b: (sum of the pairs before this
// lane, total of all pairs).
fn scan_pairs(lane: u32, a: u32, b: u32) -> vec2<u32> {
    sums[lane] = a + b;
    workgroupBarrier();
    for (var step = 1u; step < REDUCTION_WORKGROUP; step *= 2u) {
        var add = 0u;
        if lane >= step {
            add = sums[lane - step];
        }
        workgroupBarrier();
        sums[lane] += add;
        workgroupBarrier();
    }
    let before = sums[lane] - (a + b);
    let total = sums[REDUCTION_WORKGROUP - 1u];
    workgroupBarrier();
    return vec2<u32>(before, total);
}

@compute @workgroup_size(REDUCTION_WORKGROUP)
fn scan_blocks(@builtin(local_invocation_id) lid: vec3<u32>, @builtin(workgroup_id) wid: vec3<u32>) {
    let first = wid.x * SCAN_BLOCK + 2u * lid.x;
    var a = 0u;
    var b = 0u;
    if first < scan_params.length {
        a = cell_counts[first];
    }
    if first + 1u < scan_params.length {
        b = cell_counts[first + 1u];
    }
    let scanned = scan_pairs(lid.x, a, b);
    if first < scan_params.length {
        cell_start[first] = scanned.x;
    }
    if first + 1u < scan_params.length {
        cell_start[first + 1u] = scanned.x + a;
    }
    if lid.x == 0u {
        block_sums[wid.x] = scanned.y;
    }
}

@compute @workgroup_size(REDUCTION_WORKGROUP)
fn scan_block_sums(@builtin(local_invocation_id) lid: vec3<u32>) {
    var carry = 0u;
    for (var chunk = 0u; chunk < scan_params.block_count; chunk += SCAN_BLOCK) {
        let first = chunk + 2u * lid.x;
        var a = 0u;
        var b = 0u;
        if first < scan_params.block_count {
            a = block_sums[first];
        }
        if first + 1u < scan_params.block_count {
            b = block_sums[first + 1u];
        }
        let scanned = scan_pairs(lid.x, a, b);
        if first < scan_params.block_count {
            block_sums[first] = carry + scanned.x;
        }
        if first + 1u < scan_params.block_count {
            block_sums[first + 1u] = carry + scanned.x + a;
        }
        carry += scanned.y;
    }
}

@compute @workgroup_size(REDUCTION_WORKGROUP)
fn add_block_offsets(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i < scan_params.length {
        cell_start[i] += block_sums[i / SCAN_BLOCK];
    }
}

// The whole scan in one workgroup: each lane sums a run of consecutive counts, the lanes'
// sums are scanned across the workgroup, and each lane writes its run's starts.
@compute @workgroup_size(REDUCTION_WORKGROUP)
fn scan_whole(@builtin(local_invocation_id) lid: vec3<u32>) {
    let run = (scan_params.length + REDUCTION_WORKGROUP - 1u) / REDUCTION_WORKGROUP;
    let first = min(lid.x * run, scan_params.length);
    let last = min(first + run, scan_params.length);
    var total = 0u;
    for (var i = first; i < last; i++) {
        total += cell_counts[i];
    }
    var start = scan_pairs(lid.x, total, 0u).x;
    for (var i = first; i < last; i++) {
        cell_start[i] = start;
        start += cell_counts[i];
    }
}
