//! What is drawn, brought up to the world each frame: the elements' buffer (amplified
//! positions in view units and colour values), the beams' buffer (values and release
//! factors), and the materials' settings (clipping plane, colour range and map) when they
//! change. The meshes are static and built again only when another scene is loaded. One
//! entity draws all elements, one all beams.

use super::timing::SyncTimer;
use crate::app::command::{VIEW_SCALE, ViewerScene};
use crate::app::options::{ViewOptions, colour_field};
use crate::app::render::{
    BeamLineMaterial, BeamSettings, ElementMaterial, ElementSettings, NO_CLIP, beam_lines, element_quads, frame_buffer,
    palette,
};
use crate::app::sim::Simulation;
use bevy::camera::visibility::NoFrustumCulling;
use bevy::prelude::*;
use bevy::render::storage::ShaderBuffer;

/// The handles of what is drawn.
#[derive(Resource)]
pub struct Shapes {
    element_buffer: Handle<ShaderBuffer>,
    beam_buffer: Handle<ShaderBuffer>,
    element_material: Handle<ElementMaterial>,
    beam_material: Handle<BeamLineMaterial>,
    elements: Entity,
    beams: Entity,
    /// the scene generation the meshes were built for
    generation: u64,
    /// centre and diagonal of the scene's reference positions [view units]
    bounds: (Vec3, f32),
}

/// What the materials' settings were last set from (they are set again when it changes).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MaterialState {
    clip: Vec4,
    range: [f32; 2],
    signed: bool,
    per_beam: bool,
    show_released: bool,
}

/// The colour range drawn this frame [SI], for the colour bar.
#[derive(Resource, Default, Debug)]
pub struct Shown {
    /// [lo, hi] of the colour map
    pub range: [f64; 2],
}

/// The elements' buffer: per element the amplified centre in view units and the colour
/// value, as `vec4<f32>` bytes.
fn element_bytes(sim: &Simulation, amplification: f64, values: &[f64]) -> Vec<u8> {
    use rayon::prelude::*;
    let e = &sim.world.elements;
    let mut bytes = vec![0u8; 16 * e.len()];
    bytes.par_chunks_mut(16).enumerate().for_each(|(k, out)| {
        let p = (e.reference[k] + e.displacement(k) * amplification).as_vec3() * VIEW_SCALE;
        let v = values.get(k).copied().unwrap_or(0.0) as f32;
        for (slot, x) in out.chunks_exact_mut(4).zip([p.x, p.y, p.z, v]) {
            slot.copy_from_slice(&x.to_ne_bytes());
        }
    });
    bytes
}

/// The beams' buffer: per beam its colour value (0 without one) and release factor, as
/// `vec2<f32>` bytes.
fn beam_bytes(sim: &Simulation, values: Option<&[f64]>) -> Vec<u8> {
    use rayon::prelude::*;
    let b = &sim.world.beams;
    let mut bytes = vec![0u8; 8 * b.len()];
    bytes.par_chunks_mut(8).enumerate().for_each(|(k, out)| {
        let v = values.and_then(|v| v.get(k)).copied().unwrap_or(0.0) as f32;
        for (slot, x) in out.chunks_exact_mut(4).zip([v, b.factor[k] as f32]) {
            slot.copy_from_slice(&x.to_ne_bytes());
        }
    });
    bytes
}

/// The clipping plane in view units: normal along `clip_axis`, at `clip` of the box.
pub fn clip_plane(opts: &ViewOptions, bounds: (Vec3, f32)) -> Vec4 {
    if opts.clip >= 1.0 {
        return NO_CLIP;
    }
    let (centre, size) = bounds;
    let mut n = Vec3::ZERO;
    n[opts.clip_axis.min(2)] = 1.0;
    Vec4::new(n.x, n.y, n.z, n.dot(centre) + (opts.clip - 0.5) * size)
}

/// The two meshes of a world: the element quads and the beam lines.
fn meshes_of(sim: &Simulation) -> (Mesh, Mesh) {
    let (e, b) = (&sim.world.elements, &sim.world.beams);
    let radii: Vec<f32> = e.radius.iter().map(|r| *r as f32 * VIEW_SCALE).collect();
    (
        element_quads(&radii),
        beam_lines((0..b.len()).map(|k| (b.i[k], b.j[k]))),
    )
}

/// Builds the buffers, meshes and materials, and spawns the two entities that draw them.
pub fn setup(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut buffers: ResMut<Assets<ShaderBuffer>>,
    mut element_materials: ResMut<Assets<ElementMaterial>>,
    mut beam_materials: ResMut<Assets<BeamLineMaterial>>,
    sim: Res<Simulation>,
    scene: Res<ViewerScene>,
) {
    let element_buffer = buffers.add(frame_buffer(element_bytes(&sim, 1.0, &[])));
    let beam_buffer = buffers.add(frame_buffer(beam_bytes(&sim, None)));
    let element_material = element_materials.add(ElementMaterial {
        settings: ElementSettings::default(),
        elements: element_buffer.clone(),
    });
    let beam_material = beam_materials.add(BeamLineMaterial {
        settings: BeamSettings::default(),
        elements: element_buffer.clone(),
        beams: beam_buffer.clone(),
    });
    let (quads, lines) = meshes_of(&sim);
    // Nothing to cull: the one entity of each kind is always in view.
    let elements = commands
        .spawn((
            Mesh3d(meshes.add(quads)),
            MeshMaterial3d(element_material.clone()),
            NoFrustumCulling,
            Transform::IDENTITY,
        ))
        .id();
    let beams = commands
        .spawn((
            Mesh3d(meshes.add(lines)),
            MeshMaterial3d(beam_material.clone()),
            NoFrustumCulling,
            Transform::IDENTITY,
            Visibility::Hidden,
        ))
        .id();
    commands.insert_resource(Shapes {
        element_buffer,
        beam_buffer,
        element_material,
        beam_material,
        elements,
        beams,
        generation: scene.generation,
        bounds: crate::app::command::bounds(&sim.world),
    });
    commands.insert_resource(Shown::default());
}

/// Builds the meshes and buffers again when another scene has been loaded.
pub fn rebuild(
    mut shapes: ResMut<Shapes>,
    scene: Res<ViewerScene>,
    sim: Res<Simulation>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut buffers: ResMut<Assets<ShaderBuffer>>,
    mut q: Query<&mut Mesh3d>,
) {
    if shapes.generation == scene.generation {
        return;
    }
    shapes.generation = scene.generation;
    shapes.bounds = crate::app::command::bounds(&sim.world);
    let (quads, lines) = meshes_of(&sim);
    for (entity, mesh) in [(shapes.elements, quads), (shapes.beams, lines)] {
        if let Ok(mut m) = q.get_mut(entity) {
            m.0 = meshes.add(mesh);
        }
    }
    // New sizes: the buffers are created anew on the GPU (the materials keep their handles).
    if let Some(mut b) = buffers.get_mut(&shapes.element_buffer) {
        *b = frame_buffer(element_bytes(&sim, 1.0, &[]));
    }
    if let Some(mut b) = buffers.get_mut(&shapes.beam_buffer) {
        *b = frame_buffer(beam_bytes(&sim, None));
    }
}

/// Each frame: the colour values and range, the elements' buffer (and the beams' when they
/// are shown), visibility, and the materials' settings when they changed.
#[allow(clippy::too_many_arguments)] // a bevy system: one parameter per resource it touches
pub fn fill(
    sim: Res<Simulation>,
    opts: Res<ViewOptions>,
    shapes: Res<Shapes>,
    mut shown: ResMut<Shown>,
    mut buffers: ResMut<Assets<ShaderBuffer>>,
    mut element_materials: ResMut<Assets<ElementMaterial>>,
    mut beam_materials: ResMut<Assets<BeamLineMaterial>>,
    mut vis: Query<&mut Visibility>,
    mut timer: ResMut<SyncTimer>,
    mut last: Local<Option<MaterialState>>,
) {
    let start = std::time::Instant::now();
    timer.frames += 1;
    for (entity, show) in [(shapes.elements, opts.show_elements), (shapes.beams, opts.show_beams)] {
        if let Ok(mut v) = vis.get_mut(entity) {
            let want = if show {
                Visibility::Inherited
            } else {
                Visibility::Hidden
            };
            if *v != want {
                *v = want;
            }
        }
    }
    let by = opts.colour_by;
    let field = colour_field(&sim.world, by);
    let range = opts.range.of(&field.element, by);
    shown.range = range;
    if let Some(mut b) = buffers.get_mut(&shapes.element_buffer) {
        b.data = Some(element_bytes(&sim, opts.amplification as f64, &field.element));
    }
    if opts.show_beams
        && let Some(mut b) = buffers.get_mut(&shapes.beam_buffer)
    {
        b.data = Some(beam_bytes(&sim, field.beam.as_deref()));
    }
    let clip = clip_plane(&opts, shapes.bounds);
    let r = [range[0] as f32, range[1] as f32];
    let now = MaterialState {
        clip,
        range: r,
        signed: by.signed(),
        per_beam: field.beam.is_some(),
        show_released: opts.show_released,
    };
    if *last != Some(now) {
        *last = Some(now);
        let map = palette(by.signed());
        if let Some(mut m) = element_materials.get_mut(&shapes.element_material) {
            m.settings.clip = clip;
            m.settings.range = Vec4::new(r[0], r[1], 0.0, 0.0);
            m.settings.palette = map;
        }
        if let Some(mut m) = beam_materials.get_mut(&shapes.beam_material) {
            m.settings.clip = clip;
            m.settings.range = Vec4::new(
                r[0],
                r[1],
                if field.beam.is_some() { 1.0 } else { 0.0 },
                if opts.show_released { 1.0 } else { 0.0 },
            );
            m.settings.palette = map;
        }
    }
    timer.seconds += start.elapsed().as_secs_f64();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_plane_sits_at_the_fraction_of_the_box() {
        // Box centred at (1, 2, 3), diagonal 10: a plane normal to y at 0.75 lies at
        // y = 2 + 0.25 × 10 = 4.5.
        let o = ViewOptions {
            clip: 0.75,
            clip_axis: 1,
            ..ViewOptions::default()
        };
        assert_eq!(
            clip_plane(&o, (Vec3::new(1.0, 2.0, 3.0), 10.0)),
            Vec4::new(0.0, 1.0, 0.0, 4.5)
        );
        assert_eq!(clip_plane(&ViewOptions::default(), (Vec3::ZERO, 1.0)), NO_CLIP);
    }
}
