// Elements as sphere impostors: one static quad per element (corner u, v and radius in the
// position, the element's index in UV 0), placed at the element's centre from the `elements`
// storage buffer that the viewer rewrites each frame (centre in view units, colour value),
// facing the camera. The fragment shader keeps the disc, shades it as a sphere (Lambert with
// an ambient floor, light fixed to the camera) and writes the sphere's depth, so that
// neighbours intersect as spheres do. An element whose centre lies beyond the clipping plane
// is not drawn.
#import bevy_pbr::mesh_view_bindings::view
#import shellcrack::colour::colour_of

struct Settings {
    // plane normal (xyz) and offset (w): an element at x is drawn when dot(n, x) <= w
    clip: vec4<f32>,
    // direction towards the light in view space (xyz) and the ambient share (w)
    light: vec4<f32>,
    // colour range: value at the palette's start (x) and end (y)
    range: vec4<f32>,
    // the colour map, linear RGB, evenly spaced over the range
    palette: array<vec4<f32>, 64>,
};

@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> settings: Settings;
@group(#{MATERIAL_BIND_GROUP}) @binding(1) var<storage, read> elements: array<vec4<f32>>;

struct Vertex {
    @location(0) position: vec3<f32>,
    @location(2) index: vec2<f32>,
};

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) corner: vec2<f32>,
    @location(1) centre: vec3<f32>,
    @location(2) radius: f32,
    @location(3) colour: vec3<f32>,
};


@vertex
fn vertex(v: Vertex) -> VertexOutput {
    var out: VertexOutput;
    let e = elements[u32(v.index.x)];
    if dot(settings.clip.xyz, e.xyz) > settings.clip.w {
        // outside the clip volume: the quad is dropped
        out.clip_position = vec4(2.0, 2.0, 2.0, 1.0);
        return out;
    }
    let r = v.position.z;
    let c = (view.view_from_world * vec4(e.xyz, 1.0)).xyz;
    out.clip_position = view.clip_from_view * vec4(c + vec3(v.position.xy * r, 0.0), 1.0);
    out.corner = v.position.xy;
    out.centre = c;
    out.radius = r;
    out.colour = colour_of(e.w, settings.range.x, settings.range.y, settings.palette).rgb;
    return out;
}

struct FragmentOutput {
    @location(0) colour: vec4<f32>,
    @builtin(frag_depth) depth: f32,
};

@fragment
fn fragment(in: VertexOutput) -> FragmentOutput {
    let d2 = dot(in.corner, in.corner);
    if d2 > 1.0 {
        discard;
    }
    // The visible hemisphere faces the camera (+z in view space).
    let n = vec3(in.corner, sqrt(1.0 - d2));
    let surface = view.clip_from_view * vec4(in.centre + in.radius * n, 1.0);
    let diffuse = max(dot(n, normalize(settings.light.xyz)), 0.0);
    let shade = settings.light.w + (1.0 - settings.light.w) * diffuse;
    var out: FragmentOutput;
    out.colour = vec4(in.colour * shade, 1.0);
    out.depth = surface.z / surface.w;
    return out;
}
