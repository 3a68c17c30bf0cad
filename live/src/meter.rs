//! The light meter: what each light delivers at a point and every factor
//! of Fig. 24 there, as JSON. One implementation for `lightrig probe`
//! (points in space) and the live page (the surface under a pixel).

use glam::Vec3;
use lightrig::{Light, LightDesc, Occluder};
use render::{Frame, Scene};
use rig::{select, Document};
use serde_json::{json, Value};

/// The lights of `scene` to meter, each with its `[[light]]` table in
/// `doc` (`None` for a light a mesh file brings): every compiled light, or
/// only the one named `only`. Empty when `only` names no light.
#[must_use]
pub fn lights<'a>(
    doc: &'a Document,
    scene: &'a Scene,
    only: Option<&str>,
) -> Vec<(Option<&'a LightDesc>, &'a Light)> {
    scene
        .lights()
        .iter()
        .filter(|l| only.is_none_or(|n| n == l.name))
        .map(|l| (doc.lights.iter().find(|d| d.name == l.name), l))
        .collect()
}

fn arr(v: Vec3) -> Value {
    json!([v.x, v.y, v.z])
}

/// The meter's answer for world point `p` (world units), as JSON:
/// `{"point": [x, y, z], "lights": [...]}`, one entry per light with its
/// `name`, `enabled`, what arrives (`color`, linear RGB, and
/// `ultraviolet`), the unit `direction` toward it, the `distance` to its
/// apex (world units; `null` for parallel rays), the point in
/// `light_space`, and `factors`: `cuton`, `cutoff`, `shape`, `cookies`,
/// `falloff` (I(d)/K, up to M/K), `beam` (numbers in [0, 1] unless said),
/// `blockers`, `slides`, `noise`, `shadow` (`[r, g, b]`). With `object`
/// (an object's name and its `ignore_lights`), each light also says
/// whether it is `selected` for that object. Ray-traced shadows are
/// answered by `occ`.
#[must_use]
pub fn report<O: Occluder + ?Sized>(
    p: Vec3,
    lights: &[(Option<&LightDesc>, &Light)],
    occ: &O,
    object: Option<(&str, &[String])>,
) -> Value {
    let lights: Vec<Value> = lights
        .iter()
        .map(|(desc, light)| {
            let probe = light.probe_with(p, occ);
            let f = probe.factors;
            let mut v = json!({
                "name": light.name,
                "enabled": light.enabled,
                "color": arr(probe.color),
                "ultraviolet": probe.ultraviolet,
                "direction": arr(probe.to_light),
                "distance": if probe.distance.is_finite() { json!(probe.distance) } else { Value::Null },
                "light_space": arr(probe.light_space),
                "factors": {
                    "cuton": f.cuton,
                    "cutoff": f.cutoff,
                    "shape": f.shape,
                    "blockers": arr(f.blockers),
                    "cookies": f.cookies,
                    "slides": arr(f.slides),
                    "noise": arr(f.noise),
                    "shadow": arr(f.shadow),
                    "falloff": f.falloff,
                    "beam": f.beam,
                },
            });
            if let Some((name, ignores)) = object {
                let selected = match desc {
                    Some(d) => {
                        select::is_lit_by_names(&d.name, &d.include, &d.exclude, name, ignores)
                    }
                    None => !select::any_matches(ignores, &light.name),
                };
                v["selected"] = json!(selected && light.enabled);
            }
            v
        })
        .collect();
    json!({ "point": arr(p), "lights": lights })
}

/// The surface point under pixel `(x, y)` of `frame` (0-based, from the
/// top left): along the camera ray through the pixel's centre, at the
/// frame's depth there. `None` off the image or where the pixel sees no
/// surface.
#[must_use]
pub fn surface_point(scene: &Scene, frame: &Frame, x: u32, y: u32) -> Option<Vec3> {
    let i = pixel_index(frame, x, y)?;
    let depth = *frame.depth.get(i)?;
    if !depth.is_finite() {
        return None;
    }
    let camera = render::Camera::new(scene.camera(), frame.width, frame.height).ok()?;
    let ray = camera.ray(x as f32 + 0.5, y as f32 + 0.5);
    Some(ray.origin + ray.direction * depth)
}

/// The index of pixel `(x, y)` in the frame's buffers, if the frame's
/// window holds it.
#[must_use]
pub fn pixel_index(frame: &Frame, x: u32, y: u32) -> Option<usize> {
    let w = &frame.window;
    if x < w.x0 || y < w.y0 || x >= w.x0 + w.width() || y >= w.y0 + w.height() {
        return None;
    }
    Some(((y - w.y0) * w.width() + (x - w.x0)) as usize)
}

/// The meter at pixel `(x, y)`: the [`report`] at its surface point (with
/// the object there, so each light says whether it is selected, and the
/// shadow rays leaving along the surface's normal), plus the pixel itself:
/// `pixel` `[x, y]`, `object` (its name, or `null`), `depth` (world units
/// along the camera ray), `normal`, `beauty` (linear RGB) and, per light,
/// `layer`: its share of the pixel (linear RGB, from its EXR layer; 0 for a
/// disabled light). Where the pixel sees no surface, `point` is `null`
/// and `lights` is empty.
#[must_use]
pub fn pixel_report(doc: &Document, scene: &Scene, frame: &Frame, x: u32, y: u32) -> Value {
    let Some(i) = pixel_index(frame, x, y) else {
        return json!({ "pixel": [x, y], "point": Value::Null, "lights": [] });
    };
    let beauty = frame.beauty[i];
    let mut base = json!({
        "pixel": [x, y],
        "beauty": [beauty[0], beauty[1], beauty[2]],
        "object": Value::Null,
        "depth": Value::Null,
        "point": Value::Null,
        "lights": [],
    });
    let Some(p) = surface_point(scene, frame, x, y) else {
        return base;
    };
    let object = usize::try_from(frame.id[i] as i64)
        .ok()
        .and_then(|k| doc.objects.get(k));
    let occ = scene.occluder().with_normal(frame.normal[i]);
    let lights = lights(doc, scene, None);
    let mut v = report(
        p,
        &lights,
        &occ,
        object.map(|o| (o.name.as_str(), o.ignore_lights.as_slice())),
    );
    if let Some(entries) = v["lights"].as_array_mut() {
        for entry in entries {
            let layer = frame
                .lights
                .iter()
                .find(|l| Some(l.name.as_str()) == entry["name"].as_str())
                .map_or(Vec3::ZERO, |l| l.pixels[i]);
            entry["layer"] = arr(layer);
        }
    }
    base["object"] = object.map_or(Value::Null, |o| json!(o.name));
    base["depth"] = json!(frame.depth[i]);
    base["normal"] = arr(frame.normal[i]);
    base["point"] = v["point"].take();
    base["lights"] = v["lights"].take();
    base
}
