// Beams: one line-list mesh with a colour per vertex, unlit; fragments beyond the clipping
// plane are discarded.
#import bevy_pbr::{mesh_functions, view_transformations::position_world_to_clip}

struct Settings {
    // plane normal (xyz) and offset (w): a fragment at x is drawn when dot(n, x) <= w
    clip: vec4<f32>,
};

@group(#{MATERIAL_BIND_GROUP}) @binding(0) var<uniform> settings: Settings;

struct Vertex {
    @builtin(instance_index) instance_index: u32,
    @location(0) position: vec3<f32>,
    @location(5) colour: vec4<f32>,
};

struct VertexOutput {
    @builtin(position) clip_position: vec4<f32>,
    @location(0) world_position: vec4<f32>,
    @location(1) colour: vec4<f32>,
};

@vertex
fn vertex(v: Vertex) -> VertexOutput {
    var out: VertexOutput;
    let world_from_local = mesh_functions::get_world_from_local(v.instance_index);
    out.world_position = mesh_functions::mesh_position_local_to_world(world_from_local, vec4(v.position, 1.0));
    out.clip_position = position_world_to_clip(out.world_position.xyz);
    out.colour = v.colour;
    return out;
}

@fragment
fn fragment(in: VertexOutput) -> @location(0) vec4<f32> {
    if dot(settings.clip.xyz, in.world_position.xyz) > settings.clip.w {
        discard;
    }
    return in.colour;
}
