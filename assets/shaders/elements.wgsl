// Elements: every element shares one sphere mesh and one material, so they draw in one
// call. Its colour value comes with the instance (MeshTag, 0..=65535 across the colour
// range) and is looked up in the material's palette; fragments beyond the clipping plane are
// discarded; Lambert shading with an ambient floor.
#import bevy_pbr::{mesh_functions, view_transformations::position_world_to_clip}

struct Settings {
    // plane normal (xyz) and offset (w): a fragment at x is drawn when dot(n, x) <= w
    clip: vec4<f32>,
    // direction towards the light (xyz) and the ambient share (w)
    light: vec4<f32>,
    // the colour map, linear RGB, evenly spaced over [0, 1]
    palette: array<vec4<f32>, 64>,
};

@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> settings: Settings;

struct Vertex {
    @builtin(instance_index) instance_index: u32,
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) world_position: vec4<f32>,
    @location(1) world_normal: vec3<f32>,
    @location(2) colour: vec4<f32>,
};

@vertex
fn vertex(v: Vertex) -> VertexOutput {
    var out: VertexOutput;
    let world_from_local = mesh_functions::get_world_from_local(v.instance_index);
    out.world_position = mesh_functions::mesh_position_local_to_world(world_from_local, vec4(v.position, 1.0));
    out.clip_position = position_world_to_clip(out.world_position.xyz);
    out.world_normal = mesh_functions::mesh_normal_local_to_world(v.normal, v.instance_index);
    // Linear interpolation between the palette's 64 entries.
    let t = f32(mesh_functions::get_tag(v.instance_index)) / 65535.0 * 63.0;
    let k = min(u32(floor(t)), 62u);
    out.colour = mix(settings.palette[k], settings.palette[k + 1u], clamp(t - f32(k), 0.0, 1.0));
    return out;
}

@fragment
fn fragment(in: VertexOutput) -> @location(0) vec4<f32> {
    if dot(settings.clip.xyz, in.world_position.xyz) > settings.clip.w {
        discard;
    }
    let diffuse = max(dot(normalize(in.world_normal), normalize(settings.light.xyz)), 0.0);
    let shade = settings.light.w + (1.0 - settings.light.w) * diffuse;
    return vec4(in.colour.rgb * shade, 1.0);
}
