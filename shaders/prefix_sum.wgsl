// Neighbour grid, part 2: exclusive prefix sum of the cell counts into cell starts, in blocks
// of 512 (scan_blocks), then the block totals (scan_block_sums, one workgroup), then adding
// each block's offset (add_block_offsets), which also zeroes the counts for the scatter.

struct ScanParams {
    length: u32,
    block_count: u32,
}

const BLOCK: u32 = 512u;

@group(0) @binding(0) var<uniform> params: ScanParams;
@group(0) @binding(1) var<storage, read_write> counts: array<u32>;
@group(0) @binding(2) var<storage, read_write> starts: array<u32>;
@group(0) @binding(3) var<storage, read_write> block_sums: array<u32>;

var<workgroup> sums: array<u32, 256>;

// Scan across the workgroup of each lane's pair sum a + b: (sum of the pairs before this
// lane, total of all pairs).
fn scan_pairs(lane: u32, a: u32, b: u32) -> vec2<u32> {
    sums[lane] = a + b;
    workgroupBarrier();
    for (var step = 1u; step < 256u; step *= 2u) {
        var add = 0u;
        if lane >= step {
            add = sums[lane - step];
        }
        workgroupBarrier();
        sums[lane] += add;
        workgroupBarrier();
    }
    let before = sums[lane] - (a + b);
    let total = sums[255];
    workgroupBarrier();
    return vec2<u32>(before, total);
}

@compute @workgroup_size(256)
fn scan_blocks(@builtin(local_invocation_id) lid: vec3<u32>, @builtin(workgroup_id) wid: vec3<u32>) {
    let first = wid.x * BLOCK + 2u * lid.x;
    var a = 0u;
    var b = 0u;
    if first < params.length {
        a = counts[first];
    }
    if first + 1u < params.length {
        b = counts[first + 1u];
    }
    let scanned = scan_pairs(lid.x, a, b);
    if first < params.length {
        starts[first] = scanned.x;
    }
    if first + 1u < params.length {
        starts[first + 1u] = scanned.x + a;
    }
    if lid.x == 0u {
        block_sums[wid.x] = scanned.y;
    }
}

@compute @workgroup_size(256)
fn scan_block_sums(@builtin(local_invocation_id) lid: vec3<u32>) {
    var carry = 0u;
    for (var chunk = 0u; chunk < params.block_count; chunk += BLOCK) {
        let first = chunk + 2u * lid.x;
        var a = 0u;
        var b = 0u;
        if first < params.block_count {
            a = block_sums[first];
        }
        if first + 1u < params.block_count {
            b = block_sums[first + 1u];
        }
        let scanned = scan_pairs(lid.x, a, b);
        if first < params.block_count {
            block_sums[first] = carry + scanned.x;
        }
        if first + 1u < params.block_count {
            block_sums[first + 1u] = carry + scanned.x + a;
        }
        carry += scanned.y;
    }
}

@compute @workgroup_size(256)
fn add_block_offsets(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i < params.length {
        starts[i] += block_sums[i / BLOCK];
        counts[i] = 0u;
    }
}
