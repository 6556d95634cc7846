//! What is drawn, brought up to the world each frame: the elements' rows (amplified
//! positions in view units and colour values), the beams' rows (values and release factors),
//! written in place into [`FrameData`] in one pass each on the main thread (extraction copies
//! them to the GPU), and the materials' settings (clipping plane, colour range and map) when
//! they change. The meshes are static and built again only when another scene is loaded. One
//! entity draws all elements, one all beams.

use super::timing::SyncTimer;
use crate::app::command::VIEW_SCALE;
use crate::app::options::{ColourBy, ViewOptions, colour_field, element_value};
use crate::app::render::{
    BeamLineMaterial, BeamSettings, ElementMaterial, ElementSettings, FrameData, NO_CLIP, beam_lines, element_quads,
    frame_buffer, palette,
};
use crate::app::scene::ViewerScene;
use crate::app::sim::Simulation;
use crate::dem::{BeamSet, ElementSet};
use bevy::camera::visibility::NoFrustumCulling;
use bevy::prelude::*;
use bevy::render::storage::ShaderBuffer;

/// The handles of what is drawn.
#[derive(Resource)]
pub struct Shapes {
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

/// Fills `rows` with each element's amplified centre [view units] and colour value, and
/// `values` with the colour values [SI]: `given`'s (the beam stresses), else the element's own
/// (|u|, |v|). One pass on the calling thread, written in place: 16 bytes an element cost less
/// than handing the work to the rayon pool while the DEM and the software renderer share the
/// cores.
fn element_rows(
    e: &ElementSet,
    amplification: f64,
    by: ColourBy,
    given: Option<&[f64]>,
    rows: &mut Vec<[f32; 4]>,
    values: &mut Vec<f64>,
) {
    rows.resize(e.len(), [0.0; 4]);
    values.resize(e.len(), 0.0);
    let points = e.position.iter().zip(&e.reference);
    for (k, ((row, value), (x, x0))) in rows.iter_mut().zip(values.iter_mut()).zip(points).enumerate() {
        let d = *x - *x0;
        let v = match given {
            Some(g) => g.get(k).copied().unwrap_or(0.0),
            None => element_value(e, by, k, d).unwrap_or(0.0),
        };
        let p = (*x0 + d * amplification).as_vec3() * VIEW_SCALE;
        *row = [p.x, p.y, p.z, v as f32];
        *value = v;
    }
}

/// Fills `rows` with each beam's colour value [SI] (0 without one) and release factor.
fn beam_rows(b: &BeamSet, values: Option<&[f64]>, rows: &mut Vec<[f32; 2]>) {
    rows.clear();
    rows.extend((0..b.len()).map(|k| {
        let v = values.and_then(|v| v.get(k)).copied().unwrap_or(0.0);
        [v as f32, b.factor[k] as f32]
    }));
}

/// The first rows of a world: its reference positions, every value 0.
fn initial_rows(sim: &Simulation) -> (Vec<[f32; 4]>, Vec<[f32; 2]>) {
    let (mut elements, mut beams, mut values) = (Vec::new(), Vec::new(), Vec::new());
    element_rows(
        &sim.world.elements,
        0.0,
        ColourBy::Displacement,
        Some(&[]),
        &mut elements,
        &mut values,
    );
    beam_rows(&sim.world.beams, None, &mut beams);
    (elements, beams)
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
    let (element_rows, beam_rows) = initial_rows(&sim);
    let element_buffer = buffers.add(frame_buffer(&element_rows));
    let beam_buffer = buffers.add(frame_buffer(&beam_rows));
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
    commands.insert_resource(FrameData {
        element_buffer,
        beam_buffer,
        elements: element_rows,
        beams: beam_rows,
        beams_fresh: false,
    });
    commands.insert_resource(Shapes {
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
    frame: Res<FrameData>,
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
    let (elements, beams) = initial_rows(&sim);
    if let Some(mut b) = buffers.get_mut(&frame.element_buffer) {
        *b = frame_buffer(&elements);
    }
    if let Some(mut b) = buffers.get_mut(&frame.beam_buffer) {
        *b = frame_buffer(&beams);
    }
}

/// Each frame: the colour values and range, the elements' buffer (and the beams' when they
/// are shown), visibility, and the materials' settings when they changed.
#[allow(clippy::too_many_arguments)] // a bevy system: one parameter per resource it touches
pub fn fill(
    sim: Res<Simulation>,
    opts: Res<ViewOptions>,
    shapes: Res<Shapes>,
    mut frame: ResMut<FrameData>,
    mut shown: ResMut<Shown>,
    mut element_materials: ResMut<Assets<ElementMaterial>>,
    mut beam_materials: ResMut<Assets<BeamLineMaterial>>,
    mut vis: Query<&mut Visibility>,
    mut timer: ResMut<SyncTimer>,
    mut last: Local<Option<MaterialState>>,
    mut values: Local<Vec<f64>>,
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
    // The beam stresses need every beam; the elements' own values are taken in the pass below.
    let field = (!by.of_elements()).then(|| colour_field(&sim.world, by));
    let frame = &mut *frame;
    element_rows(
        &sim.world.elements,
        opts.amplification as f64,
        by,
        field.as_ref().map(|f| f.element.as_slice()),
        &mut frame.elements,
        &mut values,
    );
    let range = opts.range.of(&values, by);
    shown.range = range;
    let beam_values = field.as_ref().and_then(|f| f.beam.as_deref());
    frame.beams_fresh = opts.show_beams;
    if opts.show_beams {
        beam_rows(&sim.world.beams, beam_values, &mut frame.beams);
    }
    let clip = clip_plane(&opts, shapes.bounds);
    let r = [range[0] as f32, range[1] as f32];
    let now = MaterialState {
        clip,
        range: r,
        signed: by.signed(),
        per_beam: beam_values.is_some(),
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
                if beam_values.is_some() { 1.0 } else { 0.0 },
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
    use bevy::math::DVec3;

    #[test]
    fn rows_hold_amplified_centres_in_view_units_and_colour_values() {
        // Two elements at (0.01, 0, 0) m and (0, 0.02, 0) m; the first moved by (3, 4, 0) µm
        // (|u| = 5 µm) at 2 m/s along z. Amplified 100 times, its centre is at
        // (0.01 + 3e-4, 4e-4, 0) m = (10.3, 0.4, 0) view units (1 000 per metre).
        let mut e = ElementSet::default();
        e.push(DVec3::new(0.01, 0.0, 0.0), 1e-3, 1e-6);
        e.push(DVec3::new(0.0, 0.02, 0.0), 1e-3, 1e-6);
        e.position[0] += DVec3::new(3e-6, 4e-6, 0.0);
        e.velocity[0] = DVec3::new(0.0, 0.0, 2.0);
        let (mut rows, mut values) = (vec![[9.0; 4]; 5], Vec::new());
        element_rows(&e, 100.0, ColourBy::Displacement, None, &mut rows, &mut values);
        assert_eq!(rows.len(), 2);
        for (got, want) in rows[0].iter().zip([10.3, 0.4, 0.0, 5e-6]) {
            assert!((got - want).abs() <= 1e-6 * want.max(1.0), "{:?}", rows[0]);
        }
        assert!((values[0] - 5e-6).abs() < 1e-18);
        assert_eq!(rows[1], [0.0, 20.0, 0.0, 0.0]);
        element_rows(&e, 1.0, ColourBy::Velocity, None, &mut rows, &mut values);
        assert_eq!(values, [2.0, 0.0]);
        assert_eq!(rows[0][3], 2.0);
        // Values given (the beam stresses) are taken as they are, missing ones as 0.
        element_rows(&e, 1.0, ColourBy::BeamStress, Some(&[7.0]), &mut rows, &mut values);
        assert_eq!(values, [7.0, 0.0]);
    }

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
