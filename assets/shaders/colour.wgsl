// The colour map lookup both viewer shaders share: a value placed in the range [lo, hi] and
// interpolated linearly between the 64 entries of the palette (linear RGB).
#define_import_path shellcrack::colour

fn colour_of(value: f32, lo: f32, hi: f32, palette: array<vec4<f32>, 64>) -> vec4<f32> {
    var t = 0.0;
    if hi > lo {
        t = clamp((value - lo) / (hi - lo), 0.0, 1.0);
    }
    let x = t * 63.0;
    let k = min(u32(floor(x)), 62u);
    return mix(palette[k], palette[k + 1u], x - f32(k));
}
