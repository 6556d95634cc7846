// Beams: a static line list whose vertices name their end element and their beam (position
// x, y as exact f32 integers), placed from the elements' storage buffer and coloured from the
// beams' one (value, release factor), both rewritten each frame; unlit. Intact beams take the
// colour map (their own value, or their end elements'), partly released ones red, fully
// released ones dark red or nothing. Fragments beyond the clipping plane are discarded.
#import bevy_pbr::view_transformations::position_world_to_clip
#import shellcrack::colour::colour_of

struct Settings {
    // plane normal (xyz) and offset (w): a fragment at x is drawn when dot(n, x) <= w
    clip: vec4<f32>,
    // colour range start (x), end (y); z = 1: beams' own values; w = 1: show released beams
    range: vec4<f32>,
    // the colour map, linear RGB, evenly spaced over the range
    palette: array<vec4<f32>, 64>,
};

@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> settings: Settings;
@group(#{MATERIAL_BIND_GROUP}) @binding(1) var<storage, read> elements: array<vec4<f32>>;
@group(#{MATERIAL_BIND_GROUP}) @binding(2) var<storage, read> beams: array<vec2<f32>>;

struct Vertex {
    @location(0) position: vec3<f32>,
};

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) world_position: vec3<f32>,
    @location(1) colour: vec4<f32>,
};


@vertex
fn vertex(v: Vertex) -> VertexOutput {
    var out: VertexOutput;
    let e = elements[u32(v.position.x)];
    let b = beams[u32(v.position.y)];
    if b.y <= 0.0 && settings.range.w < 0.5 {
        out.clip_position = vec4(2.0, 2.0, 2.0, 1.0);
        return out;
    }
    out.world_position = e.xyz;
    out.clip_position = position_world_to_clip(e.xyz);
    if b.y <= 0.0 {
        out.colour = vec4(0.19, 0.004, 0.004, 1.0);
    } else if b.y < 1.0 {
        out.colour = vec4(1.0, 0.05, 0.03, 1.0);
    } else if settings.range.z > 0.5 {
        out.colour = colour_of(b.x, settings.range.x, settings.range.y, settings.palette);
    } else {
        out.colour = colour_of(e.w, settings.range.x, settings.range.y, settings.palette);
    }
    return out;
}

@fragment
fn fragment(in: VertexOutput) -> @location(0) vec4<f32> {
    if dot(settings.clip.xyz, in.world_position) > settings.clip.w {
        discard;
    }
    return in.colour;
}
