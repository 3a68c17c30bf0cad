//! The rasterized shadow pass finds the same surfaces as tracing a ray per
//! texel centre: perspective and parallel frames, a caster mask, depths.

use glam::Vec3;
use lightrig_render::shadow::{render_map, trace_map};
use lightrig_render::Scene;
use projector::{Frame, Projection};
use std::path::Path;

fn scene(name: &str) -> (rig::Document, Scene) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples")
        .join(name);
    let mut doc = rig::load(&path).unwrap_or_else(|e| panic!("{e}"));
    doc.fog = None;
    let scene = Scene::from_document(&doc).unwrap_or_else(|e| panic!("{e}"));
    (doc, scene)
}

/// Compares two maps: texels where exactly one sees something, or both see
/// something at depths differing by more than 1e-4 relative plus `abs`,
/// must be rare (silhouette texels).
fn compare(a: &shadowmap::DepthMap, b: &shadowmap::DepthMap, abs: f32) -> (usize, usize) {
    let (mut hit, mut differ) = (0, 0);
    for (x, y) in a.depths().iter().zip(b.depths()) {
        if x.is_finite() || y.is_finite() {
            hit += 1;
        }
        let same = (x.is_infinite() && y.is_infinite())
            || (x - y).abs() <= 1e-4 * x.abs().max(y.abs()).max(1.0) + abs;
        differ += usize::from(!same);
    }
    (hit, differ)
}

#[test]
fn perspective_maps_agree_with_traced_ones() {
    let (doc, scene) = scene("fig11.rig");
    let key = doc.lights.iter().find(|l| l.name == "key").unwrap();
    let frame = lightrig::window_frame(key).unwrap();
    let all = vec![true; doc.objects.len()];
    let size = 256;
    let traced = trace_map(scene.geometry(), frame, size, &all).unwrap();
    let raster = render_map(scene.geometry(), frame, size, &all).unwrap();
    let (hit, differ) = compare(&traced, &raster, 0.0);
    assert!(
        hit > (size * size / 2) as usize,
        "the key's map sees the set: {hit}"
    );
    assert!(differ * 200 < hit, "{differ} of {hit} texels differ");
    // Without the cube its shadow's texels see the floor instead.
    let cube = doc.objects.iter().position(|o| o.name == "cube").unwrap();
    let mut no_cube = all.clone();
    no_cube[cube] = false;
    let traced = trace_map(scene.geometry(), frame, size, &no_cube).unwrap();
    let raster_no_cube = render_map(scene.geometry(), frame, size, &no_cube).unwrap();
    let (hit, differ) = compare(&traced, &raster_no_cube, 0.0);
    assert!(
        differ * 200 < hit,
        "{differ} of {hit} texels differ without the cube"
    );
    let changed = raster
        .depths()
        .iter()
        .zip(raster_no_cube.depths())
        .filter(|(a, b)| a != b)
        .count();
    assert!(changed > 100, "the caster mask matters: {changed}");
}

#[test]
fn parallel_maps_agree_with_traced_ones_and_see_behind_the_origin() {
    let (doc, scene) = scene("fig02.rig");
    // A parallel frame in the middle of the set, looking down: casters
    // behind its origin (the torus, above) must be seen too.
    let frame = Frame::look_at(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.2, 0.0, -0.1), Vec3::Z)
        .unwrap()
        .with_window(Projection::Parallel, glam::Vec2::new(3.0, 2.5))
        .unwrap()
        .with_shear(glam::Vec2::new(0.1, 0.0));
    let all = vec![true; doc.objects.len()];
    let traced = trace_map(scene.geometry(), frame, 200, &all).unwrap();
    let raster = render_map(scene.geometry(), frame, 200, &all).unwrap();
    // The traced rays start 1e4 units back, where f32 keeps about 1e-3 of
    // a unit: the reference itself is only that precise.
    let (hit, differ) = compare(&traced, &raster, 4e-3);
    assert!(hit > 30_000, "{hit}");
    assert!(differ * 200 < hit, "{differ} of {hit} texels differ");
    assert!(
        raster.depths().iter().any(|&d| d < 0.0),
        "the torus above the origin is seen"
    );
}

/// Plates' door: walls and floor pass beside and behind the light's apex,
/// so their triangles must be clipped to the frustum before projecting
/// (projected from just in front of the apex they would be enormous and
/// imprecise).
#[test]
fn geometry_around_the_apex_is_clipped_before_projection() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/plates/door.rig");
    let mut doc = rig::load_frame(&path, 24.0).unwrap();
    doc.fog = None;
    let scene = Scene::from_document(&doc).unwrap();
    let hall = doc.lights.iter().find(|l| l.name == "hall").unwrap();
    let frame = lightrig::window_frame(hall).unwrap();
    let all = vec![true; doc.objects.len()];
    let traced = trace_map(scene.geometry(), frame, 256, &all).unwrap();
    let raster = render_map(scene.geometry(), frame, 256, &all).unwrap();
    let (hit, differ) = compare(&traced, &raster, 0.0);
    assert!(hit > 30_000, "{hit}");
    assert!(differ * 200 < hit, "{differ} of {hit} texels differ");
}
