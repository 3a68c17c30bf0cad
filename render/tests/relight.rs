//! The relighting engine against full renders: for each kind of edit, the
//! relit frame equals a full render of the edited document bit for bit,
//! and the engine says it re-ran only what the edit touches.

use glam::Vec3;
use lightrig_render::{render, Change, Frame, RelightOptions, Relighter, RenderOptions, Scene};
use rig::Document;
use std::path::Path;

fn load(name: &str) -> Document {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples")
        .join(name);
    let mut doc = rig::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
    doc.render.width = 64;
    doc.render.height = 48;
    doc
}

fn full(doc: &Document) -> Frame {
    let scene = Scene::from_document(doc).expect("scene");
    render(&scene, &RenderOptions::default()).expect("render")
}

fn bits3(v: &[Vec3]) -> Vec<[u32; 3]> {
    v.iter()
        .map(|c| [c.x.to_bits(), c.y.to_bits(), c.z.to_bits()])
        .collect()
}

/// Every buffer of `a` and `b`, bit for bit.
fn assert_same(a: &Frame, b: &Frame, what: &str) {
    assert_eq!(
        (a.width, a.height, a.window),
        (b.width, b.height, b.window),
        "{what}"
    );
    let beauty =
        |f: &Frame| -> Vec<[u32; 4]> { f.beauty.iter().map(|p| p.map(f32::to_bits)).collect() };
    assert!(beauty(a) == beauty(b), "{what}: beauty differs");
    let names = |f: &Frame| -> Vec<String> { f.lights.iter().map(|l| l.name.clone()).collect() };
    assert_eq!(names(a), names(b), "{what}: layers");
    for (la, lb) in a.lights.iter().zip(&b.lights) {
        assert!(
            bits3(&la.pixels) == bits3(&lb.pixels),
            "{what}: layer {} differs",
            la.name
        );
    }
    let bits = |v: &[f32]| -> Vec<u32> { v.iter().map(|x| x.to_bits()).collect() };
    assert!(bits(&a.depth) == bits(&b.depth), "{what}: depth");
    assert!(bits3(&a.normal) == bits3(&b.normal), "{what}: normal");
    assert!(bits(&a.id) == bits(&b.id), "{what}: id");
    assert!(
        bits(&a.ultraviolet) == bits(&b.ultraviolet),
        "{what}: ultraviolet"
    );
    assert!(bits3(&a.fog) == bits3(&b.fog), "{what}: fog");
}

fn light<'a>(doc: &'a mut Document, name: &str) -> &'a mut lightrig::LightDesc {
    doc.lights
        .iter_mut()
        .find(|l| l.name == name)
        .unwrap_or_else(|| panic!("no light {name}"))
}

/// Applies `edit` to the engine's document; checks the change it reports
/// and the frame against a full render of the edited document; and that
/// the frame did change (the edit is not a no-op).
fn check(
    engine: &mut Relighter,
    what: &str,
    expect: fn(&Change) -> bool,
    edit: impl FnOnce(&mut Document),
) {
    let before = engine.frame().beauty.clone();
    let mut doc = engine.document().clone();
    edit(&mut doc);
    let mut coarse = 0;
    let update = engine
        .update(doc.clone(), |f| {
            coarse += 1;
            assert_eq!((f.width, f.height), (doc.render.width, doc.render.height));
        })
        .unwrap_or_else(|e| panic!("{what}: {e}"));
    assert!(expect(&update.change), "{what}: {:?}", update.change);
    assert_eq!(
        coarse,
        usize::from(update.change == Change::Rerender),
        "{what}: coarse frames"
    );
    assert_same(engine.frame(), &full(&doc), what);
    assert!(
        engine.frame().beauty != before,
        "{what}: the image did not change"
    );
}

fn is_recombine(c: &Change) -> bool {
    *c == Change::Recombine
}

fn relit_key(c: &Change) -> bool {
    matches!(c, Change::Lights { lights, maps } if lights == &["key".to_string()] && maps.is_empty())
}

fn relit_key_and_map(c: &Change) -> bool {
    matches!(c, Change::Lights { lights, maps } if lights == &["key".to_string()] && !maps.is_empty())
}

fn rerender(c: &Change) -> bool {
    *c == Change::Rerender
}

#[test]
fn the_first_frame_is_a_full_render() {
    for name in ["fig02.rig", "fig11.rig", "fig17.rig"] {
        let doc = load(name);
        let engine = Relighter::new(doc.clone(), RelightOptions::default()).unwrap();
        assert_same(engine.frame(), &full(&doc), name);
    }
}

#[test]
fn gains_recombine() {
    let mut e = Relighter::new(load("fig02.rig"), RelightOptions::default()).unwrap();
    check(&mut e, "intensity", is_recombine, |d| {
        light(d, "key").params.intensity *= 0.5
    });
    check(&mut e, "color", is_recombine, |d| {
        light(d, "key").params.color = Vec3::new(1.0, 0.6, 0.3);
    });
    check(&mut e, "fill intensity", is_recombine, |d| {
        light(d, "fill1").params.intensity *= 2.0;
    });
}

#[test]
fn one_light_is_lit_again() {
    let mut e = Relighter::new(load("fig02.rig"), RelightOptions::default()).unwrap();
    check(&mut e, "width_edge", relit_key, |d| {
        let shape = light(d, "key").params.shape.as_mut().unwrap();
        shape.edges.left *= 0.3;
        shape.edges.right *= 0.3;
    });
    check(&mut e, "roundness", relit_key, |d| {
        light(d, "key").params.shape.as_mut().unwrap().roundness = 0.3;
    });
    check(&mut e, "cutoff", relit_key, |d| {
        let cut = &mut light(d, "key").params.cut;
        cut.cutoff = Some(6.0);
        cut.cutoff_edge = 0.5;
    });
    check(&mut e, "falloff", relit_key, |d| {
        light(d, "key").params.falloff = 1.0
    });
    check(&mut e, "fog_scale", relit_key, |d| {
        light(d, "key").fog_scale = 3.0
    });
}

#[test]
fn blockers_and_cookies_relight_their_light() {
    let mut e = Relighter::new(load("fig15.rig"), RelightOptions::default()).unwrap();
    check(&mut e, "blocker moved", relit_key, |d| {
        d.blockers[0].params.width *= 1.5;
    });
    let mut e = Relighter::new(load("fig17.rig"), RelightOptions::default()).unwrap();
    check(&mut e, "cookie scale", relit_key, |d| {
        let t = &mut d.textures[0];
        t.intensity *= 0.5;
    });
}

#[test]
fn a_moved_key_renders_its_map_again() {
    let mut e = Relighter::new(load("fig11.rig"), RelightOptions::default()).unwrap();
    check(&mut e, "key moved", relit_key_and_map, |d| {
        if let lightrig::Placement::LookAt { from, .. } = &mut light(d, "key").params.placement {
            from.x -= 0.8;
        } else {
            panic!("fig11's key is placed by from/to");
        }
    });
    // Only the key's intensity: the map stays.
    check(&mut e, "key intensity", is_recombine, |d| {
        light(d, "key").params.intensity *= 0.7
    });
}

#[test]
fn lights_on_and_off() {
    let mut e = Relighter::new(load("fig02.rig"), RelightOptions::default()).unwrap();
    check(
        &mut e,
        "fill off",
        |c| *c == Change::Recombine || *c == Change::Nothing,
        |d| {
            light(d, "fill1").enabled = false;
        },
    );
    check(
        &mut e,
        "fill on",
        |c| matches!(c, Change::Lights { lights, .. } if lights == &["fill1".to_string()]),
        |d| {
            light(d, "fill1").enabled = true;
        },
    );
}

#[test]
fn view_and_scene_changes_render_again_coarse_first() {
    let mut e = Relighter::new(load("fig02.rig"), RelightOptions::default()).unwrap();
    check(&mut e, "camera", rerender, |d| d.camera.from.x += 0.5);
    check(&mut e, "material", rerender, |d| {
        d.materials[0].color = Vec3::new(0.2, 0.5, 0.9)
    });
    check(&mut e, "fog", rerender, |d| {
        d.fog.as_mut().unwrap().density *= 2.0
    });
    // And lights relight over the new view.
    check(&mut e, "then a shape", relit_key, |d| {
        light(d, "key").params.shape.as_mut().unwrap().roundness = 0.5;
    });
}

#[test]
fn pixel_shading_relights_exactly() {
    let mut doc = load("fig11.rig");
    doc.render.shading = rig::Shading::Pixel;
    let mut e = Relighter::new(doc, RelightOptions::default()).unwrap();
    check(&mut e, "pixel: intensity", is_recombine, |d| {
        light(d, "key").params.intensity *= 0.5
    });
    // A merged point splits for a light by what that light does there:
    // the key alone is lit again.
    check(&mut e, "pixel: shape", relit_key, |d| {
        light(d, "key").params.shape.as_mut().unwrap().roundness = 0.4;
    });
    check(
        &mut e,
        "pixel: fill",
        |c| matches!(c, Change::Lights { lights, .. } if lights == &["fill2".to_string()]),
        |d| {
            light(d, "fill2").params.intensity *= 1.0;
            light(d, "fill2").params.falloff = 1.0;
        },
    );
}

#[test]
fn a_failed_edit_keeps_the_last_frame() {
    let mut e = Relighter::new(load("fig02.rig"), RelightOptions::default()).unwrap();
    let before = e.frame().beauty.clone();
    let mut doc = e.document().clone();
    doc.render.width = 0;
    assert!(e.update(doc, |_| {}).is_err());
    assert!(e.frame().beauty == before);
    // And the engine goes on.
    check(&mut e, "after the error", is_recombine, |d| {
        light(d, "key").params.intensity *= 0.5
    });
}

#[test]
fn ultraviolet_and_fog_only_lights() {
    // Plate 4: a blacklight whose ultraviolet makes the shirt glow, a
    // fog-only beam, a cookie, a shadow.
    let mut e = Relighter::new(load("plates/plate4.rig"), RelightOptions::default()).unwrap();
    check(&mut e, "ultraviolet", is_recombine, |d| {
        light(d, "blacklight").params.ultraviolet *= 0.5;
    });
    check(&mut e, "blacklight intensity", is_recombine, |d| {
        light(d, "blacklight").params.intensity *= 2.0;
    });
    check(
        &mut e,
        "beam cone",
        |c| matches!(c, Change::Lights { lights, .. } if lights == &["beam".to_string()]),
        |d| {
            light(d, "beam").params.shape.as_mut().unwrap().roundness = 0.5;
        },
    );
    check(&mut e, "beam color", is_recombine, |d| {
        light(d, "beam").params.color = Vec3::new(0.5, 0.9, 1.0);
    });
    // The beam has a `max_intensity`: appendix B's clamp depends on M / K,
    // so its intensity changes the curve and the light is lit again.
    check(
        &mut e,
        "beam intensity",
        |c| matches!(c, Change::Lights { lights, .. } if lights == &["beam".to_string()]),
        |d| {
            light(d, "beam").params.intensity *= 0.5;
        },
    );
}

#[test]
fn a_clamp_that_never_applies_does_not_stop_a_recombine() {
    // Appendix B's clamp (max_intensity) acts only nearer than the falloff
    // distance: with every surface farther (the peers' lights), an
    // intensity change only scales the layer; with surfaces nearer, the
    // light is lit again. Either way the frame is a full render's.
    let mut doc = load("fig02.rig");
    {
        let key = light(&mut doc, "key");
        key.params.max_intensity = Some(1000.0);
        key.params.falloff_distance = 1.0;
        key.fog = false;
    }
    let mut e = Relighter::new(doc.clone(), RelightOptions::default()).unwrap();
    check(&mut e, "far clamp", is_recombine, |d| {
        light(d, "key").params.intensity *= 0.5
    });
    light(&mut doc, "key").params.falloff_distance = 20.0;
    let mut e = Relighter::new(doc, RelightOptions::default()).unwrap();
    check(&mut e, "near clamp", relit_key, |d| {
        light(d, "key").params.intensity *= 0.5
    });
}
