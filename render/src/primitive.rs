//! Tessellation of the built-in primitives into triangles.
//!
//! Everything is in the object's own space (Y up, as
//! [`rig::Primitive`] documents), wound counter-clockwise seen from
//! outside, so `(v1 - v0) × (v2 - v0)` points out of the solid. The renderer
//! shades with these flat facet normals (face-forwarded to the viewer), so
//! the densities below are chosen to make curved silhouettes and shading
//! smooth at film resolution while keeping the BVH small:
//!
//! | primitive | triangles |
//! |---|---|
//! | plane | 2 (one quad) |
//! | box | 12 |
//! | disk | [`SEGMENTS`] (a fan) |
//! | cylinder | 4 · [`SEGMENTS`] (side quads plus two capping fans) |
//! | cone | 2 · [`SEGMENTS`] (side plus base fan) |
//! | sphere | 2 · [`SEGMENTS`] · ([`SEGMENTS`] / 2 − 1) (latitude-longitude, fans at the poles) |
//! | torus | 2 · [`TORUS_MAJOR`] · [`TORUS_MINOR`] |

use glam::Vec3;
use rig::Primitive;
use std::f32::consts::TAU;

/// Segments around every circle (disk, cylinder, cone, sphere's longitude):
/// at 96 (as the peers' tessellation of the same scene), a facet spans
/// 3.75 degrees, so a flat-shaded cylinder 200 pixels across shows no
/// facets in its shading or on its silhouette.
pub const SEGMENTS: u32 = 96;

/// Segments around the torus's main ring.
pub const TORUS_MAJOR: u32 = 96;

/// Segments around the torus's tube.
pub const TORUS_MINOR: u32 = 48;

/// A triangle mesh in object space.
#[derive(Clone, Debug, Default)]
pub struct Tessellation {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Triangles as indices into `positions`, counter-clockwise from outside.
    pub triangles: Vec<[u32; 3]>,
}

impl Tessellation {
    fn vertex(&mut self, p: Vec3) -> u32 {
        self.positions.push(p);
        (self.positions.len() - 1) as u32
    }

    fn tri(&mut self, a: u32, b: u32, c: u32) {
        self.triangles.push([a, b, c]);
    }

    /// A quad a-b-c-d, counter-clockwise from the side it faces.
    fn quad(&mut self, a: u32, b: u32, c: u32, d: u32) {
        self.tri(a, b, c);
        self.tri(a, c, d);
    }
}

/// Tessellates a primitive (see the module doc for the densities).
#[must_use]
pub fn tessellate(primitive: &Primitive) -> Tessellation {
    let mut t = Tessellation::default();
    match *primitive {
        Primitive::Plane { size } => {
            let h = 0.5 * size;
            // Facing +Y: seen from above, counter-clockwise is (-x,+z) -> (+x,+z) -> (+x,-z).
            let a = t.vertex(Vec3::new(-h, 0.0, h));
            let b = t.vertex(Vec3::new(h, 0.0, h));
            let c = t.vertex(Vec3::new(h, 0.0, -h));
            let d = t.vertex(Vec3::new(-h, 0.0, -h));
            t.quad(a, b, c, d);
        }
        Primitive::Box { size } => {
            let h = 0.5 * size;
            // Six faces, each (normal axis, sign); corners counter-clockwise from outside.
            for axis in 0..3 {
                for sign in [1.0f32, -1.0] {
                    let n = Vec3::AXES[axis] * sign;
                    let u = Vec3::AXES[(axis + 1) % 3];
                    let v = n.cross(u);
                    let centre = n * h;
                    let corner = |su: f32, sv: f32| centre + u * (su * h) + v * (sv * h);
                    let a = t.vertex(corner(-1.0, -1.0));
                    let b = t.vertex(corner(1.0, -1.0));
                    let c = t.vertex(corner(1.0, 1.0));
                    let d = t.vertex(corner(-1.0, 1.0));
                    t.quad(a, b, c, d);
                }
            }
        }
        Primitive::Disk { radius } => {
            let centre = t.vertex(Vec3::ZERO);
            let ring = circle(&mut t, radius, 0.0);
            fan(&mut t, centre, &ring, true);
        }
        Primitive::Cylinder { radius, height } => {
            let bottom = circle(&mut t, radius, 0.0);
            let top = circle(&mut t, radius, height);
            for i in 0..SEGMENTS as usize {
                let j = (i + 1) % SEGMENTS as usize;
                t.quad(bottom[i], bottom[j], top[j], top[i]);
            }
            let bc = t.vertex(Vec3::ZERO);
            let tc = t.vertex(Vec3::new(0.0, height, 0.0));
            fan(&mut t, tc, &top, true);
            fan(&mut t, bc, &bottom, false);
        }
        Primitive::Cone { radius, height } => {
            let base = circle(&mut t, radius, 0.0);
            let apex = t.vertex(Vec3::new(0.0, height, 0.0));
            fan(&mut t, apex, &base, true);
            let bc = t.vertex(Vec3::ZERO);
            fan(&mut t, bc, &base, false);
        }
        Primitive::Sphere { radius } => {
            let rings = SEGMENTS / 2;
            let north = t.vertex(Vec3::new(0.0, radius, 0.0));
            let mut latitudes = Vec::new();
            for k in 1..rings {
                let theta = std::f32::consts::PI * k as f32 / rings as f32;
                let (s, c) = theta.sin_cos();
                latitudes.push(circle(&mut t, radius * s, radius * c));
            }
            let south = t.vertex(Vec3::new(0.0, -radius, 0.0));
            fan(&mut t, north, &latitudes[0], true);
            for w in latitudes.windows(2) {
                let (upper, lower) = (&w[0], &w[1]);
                for i in 0..SEGMENTS as usize {
                    let j = (i + 1) % SEGMENTS as usize;
                    t.quad(lower[i], lower[j], upper[j], upper[i]);
                }
            }
            fan(&mut t, south, &latitudes[latitudes.len() - 1], false);
        }
        Primitive::Torus {
            major_radius,
            minor_radius,
        } => {
            let (nu, nv) = (TORUS_MAJOR as usize, TORUS_MINOR as usize);
            let mut index = vec![0u32; nu * nv];
            for i in 0..nu {
                let u = TAU * i as f32 / nu as f32;
                let (su, cu) = u.sin_cos();
                for j in 0..nv {
                    let v = TAU * j as f32 / nv as f32;
                    let (sv, cv) = v.sin_cos();
                    let rho = major_radius + minor_radius * cv;
                    index[i * nv + j] = t.vertex(Vec3::new(rho * cu, minor_radius * sv, -rho * su));
                }
            }
            for i in 0..nu {
                let i1 = (i + 1) % nu;
                for j in 0..nv {
                    let j1 = (j + 1) % nv;
                    // u runs counter-clockwise seen from +Y, v outward-then-up: this order faces out.
                    t.quad(
                        index[i * nv + j],
                        index[i1 * nv + j],
                        index[i1 * nv + j1],
                        index[i * nv + j1],
                    );
                }
            }
        }
    }
    t
}

/// A ring of [`SEGMENTS`] vertices of radius `r` at height `y`, running
/// counter-clockwise seen from +Y (angle from +X toward −Z).
fn circle(t: &mut Tessellation, r: f32, y: f32) -> Vec<u32> {
    (0..SEGMENTS)
        .map(|i| {
            let a = TAU * i as f32 / SEGMENTS as f32;
            let (s, c) = a.sin_cos();
            t.vertex(Vec3::new(r * c, y, -r * s))
        })
        .collect()
}

/// Triangles from `centre` to each edge of `ring`; facing +Y when `up`,
/// −Y otherwise.
fn fan(t: &mut Tessellation, centre: u32, ring: &[u32], up: bool) {
    for i in 0..ring.len() {
        let j = (i + 1) % ring.len();
        if up {
            t.tri(centre, ring[i], ring[j]);
        } else {
            t.tri(centre, ring[j], ring[i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Signed volume by the divergence theorem: positive when every facet
    /// faces out of a closed mesh.
    fn volume(t: &Tessellation) -> f32 {
        t.triangles
            .iter()
            .map(|&[a, b, c]| {
                let (a, b, c) = (
                    t.positions[a as usize],
                    t.positions[b as usize],
                    t.positions[c as usize],
                );
                a.dot(b.cross(c)) / 6.0
            })
            .sum()
    }

    #[test]
    fn closed_primitives_face_out_and_have_the_right_volume() {
        let pi = std::f32::consts::PI;
        let cases = [
            (
                Primitive::Box {
                    size: Vec3::new(1.0, 2.0, 3.0),
                },
                6.0,
                12,
            ),
            (
                Primitive::Sphere { radius: 1.0 },
                4.0 / 3.0 * pi,
                2 * SEGMENTS as usize * (SEGMENTS as usize / 2 - 1),
            ),
            (
                Primitive::Cylinder {
                    radius: 1.0,
                    height: 2.0,
                },
                2.0 * pi,
                4 * SEGMENTS as usize,
            ),
            (
                Primitive::Cone {
                    radius: 1.0,
                    height: 3.0,
                },
                pi,
                2 * SEGMENTS as usize,
            ),
            (
                Primitive::Torus {
                    major_radius: 2.0,
                    minor_radius: 0.5,
                },
                2.0 * pi * pi * 2.0 * 0.25,
                2 * 96 * 48,
            ),
        ];
        for (p, exact, count) in cases {
            let t = tessellate(&p);
            assert_eq!(t.triangles.len(), count, "{p:?}");
            let v = volume(&t);
            // Inscribed polygons lose a little volume: within 1 %.
            assert!(
                v > 0.0 && (v - exact).abs() < 0.01 * exact,
                "{p:?}: {v} vs {exact}"
            );
        }
    }

    #[test]
    fn flat_primitives_face_up() {
        for p in [
            Primitive::Plane { size: 2.0 },
            Primitive::Disk { radius: 1.0 },
        ] {
            let t = tessellate(&p);
            for &[a, b, c] in &t.triangles {
                let (a, b, c) = (
                    t.positions[a as usize],
                    t.positions[b as usize],
                    t.positions[c as usize],
                );
                let n = (b - a).cross(c - a);
                assert!(n.y > 0.0 && n.x.abs() < 1e-6 && n.z.abs() < 1e-6, "{p:?}");
            }
        }
    }
}
