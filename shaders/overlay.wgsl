// The overlay: a panel in the image's top-left corner and a fixed template of text cells
// (`src/render/overlay.rs`). A cell holds a character, or a digit of one of the values: the
// simulated time and the frame number from the uniforms, the wheel's omega and shaft power
// from the frame's statistics (P = -T_load omega, the load's torque being its impulse over
// the frame).

struct Overlay {
    image: vec2<f32>,
    cell: vec2<f32>,
    origin: vec2<f32>,
    columns: u32,
    lines: u32,
    atlas_columns: u32,
    first_glyph: u32,
    time: f32,
    frame: u32,
    interval: f32,
    has_steps: u32,
    omega_word: u32,
    load_word: u32,
    // Linear light, premultiplied.
    panel: vec4<f32>,
    ink: vec4<f32>,
}

@group(0) @binding(0) var<uniform> overlay: Overlay;
@group(0) @binding(1) var<storage, read> text: array<u32>;
// `FrameStats` (`shaders/frame_stats.wgsl`) as words.
@group(0) @binding(2) var<storage, read> stats: array<f32>;
@group(0) @binding(3) var glyphs: texture_2d<f32>;

// A value's digit: SLOT | value << 8 | decimals << 4 | place (0 the field's rightmost).
const SLOT: u32 = 0x10000u;
const SPACE: u32 = 32u;
const MINUS: u32 = 45u;
const POINT: u32 = 46u;
const ZERO: u32 = 48u;

fn value_of(which: u32) -> f32 {
    switch which {
        case 0u: { return overlay.time; }
        case 1u: { return f32(overlay.frame); }
        case 2u: { return stats[overlay.omega_word]; }
        default: {
            if overlay.has_steps == 0u {
                return 0.0;
            }
            return -stats[overlay.load_word] / overlay.interval * stats[overlay.omega_word];
        }
    }
}

fn power_of_ten(k: u32) -> u32 {
    var p = 1u;
    for (var i = 0u; i < k; i++) {
        p *= 10u;
    }
    return p;
}

// The character at `place` of `v` written right-aligned with `decimals` decimals.
fn digit_of(v: f32, decimals: u32, place: u32) -> u32 {
    let n = u32(min(round(abs(v) * f32(power_of_ten(decimals))), 4.0e9));
    var j = place;
    if decimals > 0u {
        if place == decimals {
            return POINT;
        }
        if place > decimals {
            j = place - 1u;
        }
    }
    // Digits of n, at least one before the point.
    var digits = 1u;
    for (var m = n; m >= 10u; m /= 10u) {
        digits++;
    }
    digits = max(digits, decimals + 1u);
    if j < digits && j < 10u {
        return ZERO + n / power_of_ten(j) % 10u;
    }
    if j == digits && v < 0.0 && n > 0u {
        return MINUS;
    }
    return SPACE;
}

fn glyph_of(code: u32) -> u32 {
    if (code & SLOT) == 0u {
        return code - overlay.first_glyph;
    }
    let place = code & 0xfu;
    let decimals = (code >> 4u) & 0xfu;
    let which = (code >> 8u) & 0xffu;
    return digit_of(value_of(which), decimals, place) - overlay.first_glyph;
}

struct Corner {
    @builtin(position) clip: vec4<f32>,
    // Pixel of the glyph atlas.
    @location(0) atlas: vec2<f32>,
    // 0 the panel, 1 a glyph.
    @location(1) @interpolate(flat) is_glyph: u32,
}

const QUAD = array<vec2<f32>, 6>(
    vec2(0.0, 0.0), vec2(1.0, 0.0), vec2(1.0, 1.0),
    vec2(0.0, 0.0), vec2(1.0, 1.0), vec2(0.0, 1.0),
);

@vertex
fn vs_main(@builtin(vertex_index) vertex: u32, @builtin(instance_index) instance: u32) -> Corner {
    let corner = QUAD[vertex];
    var out: Corner;
    var pixel: vec2<f32>;
    if instance == 0u {
        // The panel: the text and half a cell's height round it.
        let margin = vec2(0.5 * overlay.cell.y);
        let text = vec2(f32(overlay.columns), f32(overlay.lines)) * overlay.cell;
        pixel = overlay.origin - margin + corner * (text + 2.0 * margin);
        out.is_glyph = 0u;
        out.atlas = vec2(0.0);
    } else {
        let cell = instance - 1u;
        let at = vec2(f32(cell % overlay.columns), f32(cell / overlay.columns));
        pixel = overlay.origin + (at + corner) * overlay.cell;
        let glyph = glyph_of(text[cell]);
        let tile = vec2(f32(glyph % overlay.atlas_columns), f32(glyph / overlay.atlas_columns));
        out.atlas = (tile + corner) * overlay.cell;
        out.is_glyph = 1u;
    }
    out.clip = vec4(pixel.x / overlay.image.x * 2.0 - 1.0, 1.0 - pixel.y / overlay.image.y * 2.0, 0.0, 1.0);
    return out;
}

@fragment
fn fs_main(in: Corner) -> @location(0) vec4<f32> {
    if in.is_glyph == 0u {
        return overlay.panel;
    }
    return overlay.ink * textureLoad(glyphs, vec2<i32>(in.atlas), 0).r;
}
