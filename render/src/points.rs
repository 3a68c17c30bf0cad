//! Shading points: the surfaces a tile's camera samples see, once each, as
//! an indirect framebuffer (REYES's micropolygon grid and Lightspeed's
//! indirect framebuffer, Ragan-Kelley et al. 2007) between visibility and
//! the lights.
//!
//! A tile is rendered in four passes (see [`crate::render()`]):
//! 1. **visibility** finds each pixel sample's surface (triangle and
//!    distance);
//! 2. **shading points** ([`ShadingPoints::build`]): each sample that hits
//!    a surface becomes a shading point ([`Shading::Sample`]), or the
//!    samples of a pixel that see one surface merge into one
//!    ([`Shading::Pixel`], the rule in [`ShadingPoints::build`], checked
//!    after the lights by two probe samples, [`ShadingPoints::refine`]);
//!    every sample keeps the index of its point;
//! 3. **lights** ([`ShadingPoints::light_one`]): each light over all the points
//!    that its selection lets it light, [`lightrig::LANES`] points at a time
//!    through [`Light::illuminate_lanes_each`] (the light's compiled stages
//!    in SIMD lanes), then the material's response, into each point's share
//!    per light ([`PointLight`]);
//! 4. **resolve**: each pixel's samples take their points' shares through
//!    the pixel filter into the beauty, the light layers and the AOVs.
//!
//! # Layout
//! Structure of arrays, one entry per point, so that the lights read
//! [`lightrig::LANES`] consecutive points as lanes without gathering:
//! positions `x`, `y`, `z` (world units), unit shading normals `nx`, `ny`,
//! `nz` (face-forwarded toward the viewer), unit directions toward the
//! viewer `vx`, `vy`, `vz`, the geometric normal (for the start of
//! ray-traced shadow rays), the object (index in the document) and the
//! material (index into [`crate::Geometry::materials`]). Points are sorted
//! by object, then material, into [`Run`]s, so that a light's selection and
//! a material are the same for every lane of a chunk but the last of a run.
//! Every array is padded with [`lightrig::LANES`] copies of the last point,
//! so a chunk that starts at any point reads whole lanes.

use crate::geometry::Geometry;
use crate::shade::Material;
use crate::shadow::SceneOccluder;
use glam::Vec3;
use lightrig::{Light, PointLanes, LANES};
use rig::Shading;

/// A sample's point index when it sees no surface.
pub const NO_POINT: u32 = u32::MAX;

/// The cosine of the largest angle between the shading normals of two
/// samples that [`Shading::Pixel`] merges (8 degrees).
pub const MERGE_COS: f32 = 0.990_268;

/// The largest distance of a sample's hit from the tangent plane of the
/// first sample of its point, as a fraction of the first sample's distance
/// from the camera, that [`Shading::Pixel`] merges (about two pixel
/// footprints at 1920 pixels across a 50 degree view).
pub const MERGE_PLANE: f32 = 1e-3;

/// What a camera sample sees: the input of [`ShadingPoints::build`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleSurface {
    /// The hit, world units.
    pub p: Vec3,
    /// Unit shading normal, face-forwarded toward the viewer.
    pub n: Vec3,
    /// Unit direction toward the viewer (against the camera ray).
    pub v: Vec3,
    /// The triangle's unit geometric normal (either side).
    pub ng: Vec3,
    /// Distance along the camera ray, world units.
    pub t: f32,
    /// The object's index in the document; [`NO_POINT`] for a miss (then
    /// the other fields are unspecified).
    pub object: u32,
    /// The material's index into [`Geometry::materials`].
    pub material: u32,
}

impl SampleSurface {
    /// A sample that sees no surface.
    pub const MISS: SampleSurface = SampleSurface {
        p: Vec3::ZERO,
        n: Vec3::ZERO,
        v: Vec3::ZERO,
        ng: Vec3::ZERO,
        t: f32::INFINITY,
        object: NO_POINT,
        material: 0,
    };

    /// Whether the sample sees a surface.
    #[inline]
    #[must_use]
    pub fn is_hit(&self) -> bool {
        self.object != NO_POINT
    }
}

/// Consecutive points with one object and one material: `start..end`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Run {
    /// First point.
    pub start: u32,
    /// One past the last point.
    pub end: u32,
    /// The object's index in the document.
    pub object: u32,
    /// The material's index into [`Geometry::materials`].
    pub material: u32,
}

/// The shading points of a part of a tile (see the module doc for the
/// layout). Reused from strip to strip: [`ShadingPoints::build`] clears it.
/// The accessors take a point index `i < len()` and panic otherwise.
#[derive(Clone, Debug, Default)]
pub struct ShadingPoints {
    len: usize,
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
    nx: Vec<f32>,
    ny: Vec<f32>,
    nz: Vec<f32>,
    vx: Vec<f32>,
    vy: Vec<f32>,
    vz: Vec<f32>,
    ng: Vec<Vec3>,
    object: Vec<u32>,
    material: Vec<u32>,
    runs: Vec<Run>,
    /// Scratch: the merged points before sorting ([`Shading::Pixel`]).
    merged: Vec<SampleSurface>,
    /// Scratch: each unsorted point's source (index into the surfaces, or
    /// into `merged`).
    sources: Vec<u32>,
    /// Scratch: each unsorted point's key (index into `keys`).
    key_of: Vec<u32>,
    /// Scratch: the distinct (object, material) keys, their counts, then
    /// their first sorted position.
    keys: Vec<(u64, u32)>,
    /// Scratch: unsorted point -> sorted point.
    rank: Vec<u32>,
    /// [`Shading::Pixel`]: each merged point's probes.
    probes: Vec<Probe>,
    /// [`Shading::Pixel`]: the samples of the merged points, by
    /// [`Probe::members`].
    members: Vec<u32>,
}

/// How many samples of a merged point are lit apart to check it
/// ([`ShadingPoints::refine`]); a point of at most one more sample than
/// this is not merged (each sample is its own point).
pub const PROBES: usize = 2;

/// The absolute part of [`ShadingPoints::refine`]'s tolerance, in the
/// units of a share (a white `Kd = 1` surface facing a unit light: 1).
pub const SPLIT_ABS: f32 = 1.0 / 256.0;

/// The relative part of [`ShadingPoints::refine`]'s tolerance.
pub const SPLIT_REL: f32 = 1.0 / 32.0;

/// A merged point of [`Shading::Pixel`] and the samples that check it.
#[derive(Clone, Copy, Debug)]
struct Probe {
    /// The merged point.
    merged: u32,
    /// Its samples: `members[start..end]`.
    members: (u32, u32),
    /// The probes' points ([`NO_POINT`] where there are fewer).
    probes: [u32; PROBES],
    /// The probes' samples ([`NO_POINT`] where there are fewer).
    samples: [u32; PROBES],
}

/// One point's light from one light, as [`ShadingPoints::light_one`] leaves
/// it: the share of the color leaving the surface (linear RGB) apart from
/// the fluorescent glow, the glow, and the ultraviolet arriving. The
/// renderer lights the points with each light's unit emission (see
/// [`crate::Scene::gains`]), so the share scales with the light's
/// intensity · color and the glow and ultraviolet with its intensity ·
/// ultraviolet.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PointLight {
    /// The light's share of the surface color without the glow, linear
    /// RGB, >= 0 for non-negative inputs.
    pub share: Vec3,
    /// The fluorescent glow the light's ultraviolet causes
    /// ([`Material::glow_lanes`]), linear RGB (0 without fluorescence).
    pub glow: Vec3,
    /// The ultraviolet channel arriving (0 where unlit).
    pub ultraviolet: f32,
}

impl ShadingPoints {
    /// The number of points.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Leaves no points (as a build of no samples would).
    pub fn clear(&mut self) {
        self.len = 0;
        self.runs.clear();
        self.probes.clear();
    }

    /// Whether there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Point `i`'s position, world units.
    #[must_use]
    pub fn position(&self, i: usize) -> Vec3 {
        Vec3::new(self.x[i], self.y[i], self.z[i])
    }

    /// Point `i`'s unit shading normal, face-forwarded toward the viewer.
    #[must_use]
    pub fn normal(&self, i: usize) -> Vec3 {
        Vec3::new(self.nx[i], self.ny[i], self.nz[i])
    }

    /// Point `i`'s unit direction toward the viewer.
    #[must_use]
    pub fn view(&self, i: usize) -> Vec3 {
        Vec3::new(self.vx[i], self.vy[i], self.vz[i])
    }

    /// Point `i`'s object (index in the document).
    #[must_use]
    pub fn object(&self, i: usize) -> u32 {
        self.object[i]
    }

    /// Point `i`'s material (index into [`Geometry::materials`]).
    #[must_use]
    pub fn material(&self, i: usize) -> u32 {
        self.material[i]
    }

    /// The runs of one object and material, in order, covering every point.
    #[must_use]
    pub fn runs(&self) -> &[Run] {
        &self.runs
    }

    /// Builds the points of `surfaces` (every sample of a run of pixels,
    /// `spp` per pixel, pixel by pixel) and writes each sample's point
    /// index (or [`NO_POINT`]) to `point_of`.
    ///
    /// [`Shading::Sample`]: each hit is a point, exactly (its position,
    /// normals and view direction unchanged).
    ///
    /// [`Shading::Pixel`]: within a pixel, a sample joins the first group
    /// whose first sample has the same object and material, a shading
    /// normal within [`MERGE_COS`] of its own, and a tangent plane its hit
    /// lies on to within [`MERGE_PLANE`] of that sample's distance (one
    /// smooth surface: the same triangle, or neighbours of one mesh; not
    /// two layers of one object seen one behind the other, nor the two
    /// sides of a crease); else it starts a group. A group of at most
    /// [`PROBES`] + 1 samples gives each sample its own point. A larger one
    /// gives one merged point at its samples' centroid weighted by
    /// `weights` (the pixel filter's, per sample; the plain mean where they
    /// sum to 0), with the weighted mean normal and view direction
    /// renormalized and its first sample's geometric normal, plus a point
    /// for each of its [`PROBES`] probe samples (those nearest opposite
    /// corners of its footprint, by `offsets`, each sample's offset from
    /// its pixel's centre), which [`ShadingPoints::refine`] compares with
    /// the merged point once the lights have run. `offsets` is read only
    /// in this mode.
    ///
    /// # Panics
    /// When `surfaces`, `weights` and `spp` disagree in length.
    pub fn build(
        &mut self,
        shading: Shading,
        spp: usize,
        surfaces: &[SampleSurface],
        weights: &[f32],
        offsets: &[(f32, f32)],
        point_of: &mut Vec<u32>,
    ) {
        assert!(spp > 0 && surfaces.len().is_multiple_of(spp) && weights.len() == surfaces.len());
        self.merged.clear();
        self.sources.clear();
        point_of.clear();
        point_of.resize(surfaces.len(), NO_POINT);
        match shading {
            Shading::Sample => {
                for (s, surface) in surfaces.iter().enumerate() {
                    if surface.is_hit() {
                        point_of[s] = self.sources.len() as u32;
                        self.sources.push(s as u32);
                    }
                }
                self.sort(surfaces, point_of);
            }
            Shading::Pixel => {
                // Per point of the pixel: its first sample, and the sums.
                let mut groups: Vec<Group> = Vec::with_capacity(spp);
                let mut group_of = vec![0u32; spp];
                let mut index: Vec<u32> = Vec::with_capacity(spp);
                self.probes.clear();
                self.members.clear();
                for (pixel, samples) in surfaces.chunks(spp).enumerate() {
                    groups.clear();
                    let first = pixel * spp;
                    for (k, s) in samples.iter().enumerate() {
                        if !s.is_hit() {
                            continue;
                        }
                        let w = weights[first + k];
                        let joined = groups.iter().position(|g| g.accepts(s));
                        let g = match joined {
                            Some(g) => g,
                            None => {
                                groups.push(Group::new(*s));
                                groups.len() - 1
                            }
                        };
                        groups[g].add(s, w, offsets[first + k], k as u32);
                        group_of[k] = g as u32;
                    }
                    // Small groups: each sample its own point. Larger
                    // ones: the merged point, and its probes as points of
                    // their own, to be compared after the lights.
                    index.clear();
                    index.resize(groups.len(), NO_POINT);
                    for (g, group) in groups.iter().enumerate() {
                        if group.count as usize > PROBES + 1 {
                            index[g] = self.merged.len() as u32;
                            self.merged.push(group.point());
                            let start = self.members.len() as u32;
                            self.members.extend(
                                (0..samples.len())
                                    .filter(|&k| samples[k].is_hit() && group_of[k] as usize == g)
                                    .map(|k| (first + k) as u32),
                            );
                            let mut probe = Probe {
                                merged: index[g],
                                members: (start, self.members.len() as u32),
                                probes: [NO_POINT; PROBES],
                                samples: [NO_POINT; PROBES],
                            };
                            for (j, k) in group.probe_samples().enumerate() {
                                let k = k as usize;
                                probe.samples[j] = (first + k) as u32;
                                probe.probes[j] = self.merged.len() as u32;
                                self.merged.push(samples[k]);
                            }
                            self.probes.push(probe);
                        }
                    }
                    for (k, s) in samples.iter().enumerate() {
                        if !s.is_hit() {
                            continue;
                        }
                        let g = group_of[k] as usize;
                        point_of[first + k] = if index[g] == NO_POINT {
                            self.merged.push(*s);
                            self.merged.len() as u32 - 1
                        } else {
                            index[g]
                        };
                    }
                }
                self.sources.extend(0..self.merged.len() as u32);
                let merged = std::mem::take(&mut self.merged);
                self.sort(&merged, point_of);
                self.merged = merged;
                for probe in &mut self.probes {
                    probe.merged = self.rank[probe.merged as usize];
                    for p in &mut probe.probes {
                        if *p != NO_POINT {
                            *p = self.rank[*p as usize];
                        }
                    }
                }
            }
        }
    }

    /// The second half of [`Shading::Pixel`], after the lights pass
    /// (`lit`, [`ShadingPoints::light_one`]'s output for each of `lights` lights, light-major):
    /// every merged point whose light differs from that of one of its
    /// probes (the samples of the point nearest the four corners of the
    /// pixel's footprint) by more than [`SPLIT_ABS`] + [`SPLIT_REL`] of
    /// the larger, in any channel of any light's share or ultraviolet — a
    /// light's hard edge, a shadow's or a texture's, a tight highlight
    /// crosses the pixel — is split: its probes keep their own points, and
    /// its other samples become points of their own in `refined`
    /// (numbered from `self.len()` on in `point_of`), to be lit in turn.
    /// The samples of the other merged points keep the merged point.
    pub fn refine(
        &self,
        lights: usize,
        lit: &[PointLight],
        surfaces: &[SampleSurface],
        point_of: &mut [u32],
        refined: &mut ShadingPoints,
    ) {
        let n = self.len;
        let differs = |a: &PointLight, b: &PointLight| {
            let close =
                |x: f32, y: f32| (x - y).abs() <= SPLIT_ABS + SPLIT_REL * x.abs().max(y.abs());
            !(close(a.share.x, b.share.x)
                && close(a.share.y, b.share.y)
                && close(a.share.z, b.share.z)
                && close(a.glow.x, b.glow.x)
                && close(a.glow.y, b.glow.y)
                && close(a.glow.z, b.glow.z)
                && close(a.ultraviolet, b.ultraviolet))
        };
        let mut split: Vec<SampleSurface> = Vec::new();
        let mut split_samples: Vec<u32> = Vec::new();
        for probe in &self.probes {
            let m = probe.merged as usize;
            let split_it =
                probe.probes.iter().filter(|&&p| p != NO_POINT).any(|&p| {
                    (0..lights).any(|l| differs(&lit[l * n + m], &lit[l * n + p as usize]))
                });
            if !split_it {
                continue;
            }
            let (start, end) = probe.members;
            for &sample in &self.members[start as usize..end as usize] {
                match probe.samples.iter().position(|&s| s == sample) {
                    Some(j) => point_of[sample as usize] = probe.probes[j],
                    None => {
                        split.push(surfaces[sample as usize]);
                        split_samples.push(sample);
                    }
                }
            }
        }
        let ones = vec![1.0; split.len()];
        let mut split_point_of = Vec::new();
        refined.build(Shading::Sample, 1, &split, &ones, &[], &mut split_point_of);
        for (&sample, &p) in split_samples.iter().zip(&split_point_of) {
            point_of[sample as usize] = n as u32 + p;
        }
    }

    /// The arrays that lanes read (positions, normals, view directions),
    /// each padded by [`LANES`].
    fn lanes_mut(&mut self) -> [&mut Vec<f32>; 9] {
        [
            &mut self.x,
            &mut self.y,
            &mut self.z,
            &mut self.nx,
            &mut self.ny,
            &mut self.nz,
            &mut self.vx,
            &mut self.vy,
            &mut self.vz,
        ]
    }

    /// Sorts the points (`src[sources[i]]` for unsorted point `i`) by
    /// (object, material) into the arrays and runs — a counting sort over
    /// the few distinct keys, stable — and renumbers `point_of`.
    fn sort(&mut self, src: &[SampleSurface], point_of: &mut [u32]) {
        let n = self.sources.len();
        let key = |s: &SampleSurface| (u64::from(s.object) << 32) | u64::from(s.material);
        // The distinct keys and their counts (consecutive points mostly
        // share one: the last one found is tried first).
        self.keys.clear();
        self.key_of.clear();
        let mut last = usize::MAX;
        for &i in &self.sources {
            let k = key(&src[i as usize]);
            if last == usize::MAX || self.keys[last].0 != k {
                last = match self.keys.iter().position(|&(x, _)| x == k) {
                    Some(j) => j,
                    None => {
                        self.keys.push((k, 0));
                        self.keys.len() - 1
                    }
                };
            }
            self.keys[last].1 += 1;
            self.key_of.push(last as u32);
        }
        // Runs in key order; each key's count becomes its next position.
        let mut by_key: Vec<u32> = (0..self.keys.len() as u32).collect();
        by_key.sort_unstable_by_key(|&j| self.keys[j as usize].0);
        self.runs.clear();
        let mut start = 0u32;
        for &j in &by_key {
            let (k, count) = self.keys[j as usize];
            self.runs.push(Run {
                start,
                end: start + count,
                object: (k >> 32) as u32,
                material: k as u32,
            });
            self.keys[j as usize].1 = start;
            start += count;
        }
        self.len = n;
        self.rank.clear();
        self.rank.resize(n, 0);
        // Every entry below `n` is written below, and the padding after:
        // only the lengths need setting (no clearing).
        for v in self.lanes_mut() {
            v.resize(n + LANES, 0.0);
        }
        self.ng.resize(n + LANES, Vec3::ZERO);
        self.object.resize(n, 0);
        self.material.resize(n, 0);
        for (old, (&i, &k)) in self.sources.iter().zip(&self.key_of).enumerate() {
            let slot = &mut self.keys[k as usize].1;
            let new = *slot as usize;
            *slot += 1;
            self.rank[old] = new as u32;
            let s = &src[i as usize];
            self.x[new] = s.p.x;
            self.y[new] = s.p.y;
            self.z[new] = s.p.z;
            self.nx[new] = s.n.x;
            self.ny[new] = s.n.y;
            self.nz[new] = s.n.z;
            self.vx[new] = s.v.x;
            self.vy[new] = s.v.y;
            self.vz[new] = s.v.z;
            self.ng[new] = s.ng;
            self.object[new] = s.object;
            self.material[new] = s.material;
        }
        for p in point_of.iter_mut() {
            if *p != NO_POINT {
                *p = self.rank[*p as usize];
            }
        }
        // Pad every array with copies of the last point.
        if n > 0 {
            for v in self.lanes_mut() {
                let last = v[n - 1];
                v[n..].fill(last);
            }
            let last = self.ng[n - 1];
            self.ng[n..].fill(last);
        }
    }

    /// The lights pass for one light: every point whose object
    /// `lit(object)` says the light lights gets the light arriving
    /// ([`Light::illuminate_lanes_each`], with ray-traced shadows answered
    /// by `occluder` for the point's surface), the material's share
    /// ([`Material::shade_lanes`] of the material without its glow, bit for
    /// bit [`Material::shade`] of it) and glow ([`Material::glow_lanes`])
    /// in `out[point]`; every other entry is set to zero. `out` holds
    /// [`ShadingPoints::len`] entries.
    ///
    /// # Panics
    /// If `out` has another length.
    pub fn light_one(
        &self,
        light: &Light,
        geometry: &Geometry,
        occluder: &SceneOccluder<'_>,
        lit: impl Fn(u32) -> bool,
        out: &mut [PointLight],
    ) {
        let n = self.len;
        assert_eq!(out.len(), n, "one entry per point");
        out.fill(PointLight::default());
        if n == 0 || !light.enabled {
            return;
        }
        let materials = geometry.materials();
        for run in &self.runs {
            if !lit(run.object) {
                continue;
            }
            let glowing: &Material = &materials[run.material as usize];
            let material = glowing.without_glow();
            let glows = glowing.fluorescence != Vec3::ZERO;
            for start in (run.start as usize..run.end as usize).step_by(LANES) {
                let count = (run.end as usize - start).min(LANES);
                let lanes = start..start + LANES;
                let p = PointLanes {
                    x: lane(&self.x, start),
                    y: lane(&self.y, start),
                    z: lane(&self.z, start),
                };
                // Each point's occluder knows its surface (shadow rays
                // start off it along its normal).
                let occluders: [SceneOccluder<'_>; LANES] =
                    std::array::from_fn(|i| occluder.with_normal(self.ng[lanes.start + i]));
                let occ: [&SceneOccluder<'_>; LANES] = std::array::from_fn(|i| &occluders[i]);
                let il = light.illuminate_lanes_each(&p, &occ);
                let lit = il.lit & ((1u32 << count) - 1);
                if lit == 0 {
                    continue;
                }
                // The material's response in lanes.
                let n = [
                    lane(&self.nx, start),
                    lane(&self.ny, start),
                    lane(&self.nz, start),
                ];
                let v = [
                    lane(&self.vx, start),
                    lane(&self.vy, start),
                    lane(&self.vz, start),
                ];
                let share = material.shade_lanes(light, &il, lit, &n, &v);
                let glow = if glows {
                    glowing.glow_lanes(light, &il, lit, &n)
                } else {
                    [[0.0; LANES]; 3]
                };
                let mut bits = lit;
                while bits != 0 {
                    let i = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    out[start + i] = PointLight {
                        share: Vec3::new(share[0][i], share[1][i], share[2][i]),
                        glow: Vec3::new(glow[0][i], glow[1][i], glow[2][i]),
                        ultraviolet: il.ultraviolet[i],
                    };
                }
            }
        }
    }
}

/// [`LANES`] consecutive values from `start` (the arrays are padded).
#[inline(always)]
fn lane(v: &[f32], start: usize) -> [f32; LANES] {
    v[start..start + LANES]
        .try_into()
        .expect("the arrays are padded by LANES")
}

/// A point of [`Shading::Pixel`] being gathered.
struct Group {
    first: SampleSurface,
    /// The samples nearest the footprint's corners (lowest and highest
    /// dx + dy, lowest and highest dx − dy, from the pixel's first
    /// sample), with their keys.
    corners: [(f32, u32); PROBES],
    count: u32,
    weight: f32,
    p: Vec3,
    n: Vec3,
    v: Vec3,
    /// The plain sums, for weights that sum to 0.
    plain: (Vec3, Vec3, Vec3),
}

impl Group {
    fn new(first: SampleSurface) -> Self {
        Self {
            first,
            corners: std::array::from_fn(|j| {
                let start = if j % 2 == 0 {
                    f32::INFINITY
                } else {
                    f32::NEG_INFINITY
                };
                (start, NO_POINT)
            }),
            count: 0,
            weight: 0.0,
            p: Vec3::ZERO,
            n: Vec3::ZERO,
            v: Vec3::ZERO,
            plain: (Vec3::ZERO, Vec3::ZERO, Vec3::ZERO),
        }
    }

    /// The distinct samples nearest the corners, in order.
    fn probe_samples(&self) -> impl Iterator<Item = u32> + '_ {
        self.corners
            .iter()
            .enumerate()
            .filter(|&(j, &(_, k))| k != NO_POINT && !self.corners[..j].iter().any(|c| c.1 == k))
            .map(|(_, &(_, k))| k)
    }

    /// [`ShadingPoints::build`]'s rule.
    fn accepts(&self, s: &SampleSurface) -> bool {
        let f = &self.first;
        s.object == f.object
            && s.material == f.material
            && s.n.dot(f.n) >= MERGE_COS
            && f.ng.dot(s.p - f.p).abs() <= MERGE_PLANE * f.t
    }

    fn add(&mut self, s: &SampleSurface, w: f32, (dx, dy): (f32, f32), k: u32) {
        // Corner j: the lowest (even j) or highest (odd j) of dx + dy
        // (j < 2) or dx − dy.
        for (j, c) in self.corners.iter_mut().enumerate() {
            let key = if j < 2 { dx + dy } else { dx - dy };
            if (j % 2 == 0 && key < c.0) || (j % 2 == 1 && key > c.0) {
                *c = (key, k);
            }
        }
        self.count += 1;
        self.weight += w;
        self.p += w * s.p;
        self.n += w * s.n;
        self.v += w * s.v;
        self.plain.0 += s.p;
        self.plain.1 += s.n;
        self.plain.2 += s.v;
    }

    fn point(&self) -> SampleSurface {
        if self.count == 1 {
            return self.first;
        }
        let (p, n, v) = if self.weight > 0.0 {
            (self.p / self.weight, self.n, self.v)
        } else {
            (self.plain.0 / self.count as f32, self.plain.1, self.plain.2)
        };
        SampleSurface {
            p,
            n: n.try_normalize().unwrap_or(self.first.n),
            v: v.try_normalize().unwrap_or(self.first.v),
            ..self.first
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hit on the plane y = 0 (normal +Y) at (x, 0, z), seen from 10
    /// units away.
    fn floor(x: f32, z: f32, object: u32, material: u32) -> SampleSurface {
        SampleSurface {
            p: Vec3::new(x, 0.0, z),
            n: Vec3::Y,
            v: Vec3::new(0.0, 1.0, 1.0).normalize(),
            ng: Vec3::Y,
            t: 10.0,
            object,
            material,
        }
    }

    fn build(
        shading: Shading,
        spp: usize,
        s: &[SampleSurface],
        w: &[f32],
    ) -> (ShadingPoints, Vec<u32>) {
        let mut points = ShadingPoints::default();
        let mut point_of = Vec::new();
        let offsets = vec![(0.0, 0.0); s.len()];
        points.build(shading, spp, s, w, &offsets, &mut point_of);
        (points, point_of)
    }

    #[test]
    fn sample_mode_keeps_every_hit_exactly() {
        let s = [
            floor(0.1, 0.2, 1, 0),
            SampleSurface::MISS,
            floor(0.3, 0.4, 0, 2),
            floor(0.5, 0.6, 1, 0),
        ];
        let (points, point_of) = build(Shading::Sample, 2, &s, &[1.0; 4]);
        assert_eq!(points.len(), 3);
        assert_eq!(point_of[1], NO_POINT);
        for (k, &p) in point_of.iter().enumerate() {
            if p != NO_POINT {
                let p = p as usize;
                assert_eq!(points.position(p), s[k].p);
                assert_eq!(points.normal(p), s[k].n);
                assert_eq!(points.view(p), s[k].v);
                assert_eq!(
                    (points.object(p), points.material(p)),
                    (s[k].object, s[k].material)
                );
            }
        }
        // Sorted by object, then material, in runs covering every point.
        assert_eq!(
            points.runs(),
            &[
                Run {
                    start: 0,
                    end: 1,
                    object: 0,
                    material: 2
                },
                Run {
                    start: 1,
                    end: 3,
                    object: 1,
                    material: 0
                },
            ]
        );
        // Within a run, the samples' order is kept (a stable sort).
        assert_eq!((point_of[0], point_of[3]), (1, 2));
    }

    #[test]
    fn pixel_mode_merges_one_surface_at_the_weighted_centroid() {
        // One pixel of 4 samples on one plane, weights 1, 2, 3, 4, at the
        // corners of its footprint.
        let s = [
            floor(0.0, 0.0, 0, 0),
            floor(1.0, 0.0, 0, 0),
            floor(0.0, 1.0, 0, 0),
            floor(1.0, 1.0, 0, 0),
        ];
        let w = [1.0, 2.0, 3.0, 4.0];
        let offsets = [(-0.25, -0.25), (0.25, -0.25), (-0.25, 0.25), (0.25, 0.25)];
        let mut points = ShadingPoints::default();
        let mut point_of = Vec::new();
        points.build(Shading::Pixel, 4, &s, &w, &offsets, &mut point_of);
        // The merged point, and the two probes: the samples nearest
        // opposite corners (lowest and highest dx + dy: samples 0 and 3).
        assert_eq!(points.len(), 3);
        assert!(point_of.iter().all(|&p| p == point_of[0]));
        let m = point_of[0] as usize;
        // Centroid by hand: x = (2 + 4) / 10, z = (3 + 4) / 10.
        let c = points.position(m);
        assert!((c - Vec3::new(0.6, 0.0, 0.7)).length() < 1e-6, "{c}");
        assert_eq!(points.normal(m), Vec3::Y);
        let probes: Vec<Vec3> = (0..3)
            .filter(|&i| i != m)
            .map(|i| points.position(i))
            .collect();
        assert!(
            probes.contains(&s[0].p) && probes.contains(&s[3].p),
            "{probes:?}"
        );
        // Weights summing to zero (a tent filter's corners): the plain mean.
        let mut point_of = Vec::new();
        points.build(Shading::Pixel, 4, &s, &[0.0; 4], &offsets, &mut point_of);
        let c = points.position(point_of[0] as usize);
        assert!((c - Vec3::new(0.5, 0.0, 0.5)).length() < 1e-6, "{c}");
    }

    #[test]
    fn pixel_mode_splits_where_a_probe_sees_other_light() {
        let s = [
            floor(0.0, 0.0, 0, 0),
            floor(1.0, 0.0, 0, 0),
            floor(0.0, 1.0, 0, 0),
            floor(1.0, 1.0, 0, 0),
        ];
        let offsets = [(-0.25, -0.25), (0.25, -0.25), (-0.25, 0.25), (0.25, 0.25)];
        for (probe_share, split) in [
            (0.5, false),
            // Within 1/256 + 1/32 of the larger: the same light.
            (0.5 + 0.5 / 32.0, false),
            (0.6, true),
            (0.0, true),
        ] {
            let mut points = ShadingPoints::default();
            let mut point_of = Vec::new();
            points.build(Shading::Pixel, 4, &s, &[1.0; 4], &offsets, &mut point_of);
            let merged = point_of[0] as usize;
            // One light: the merged point gets 0.5, the probes `probe_share`.
            let lit: Vec<PointLight> = (0..points.len())
                .map(|i| PointLight {
                    share: Vec3::splat(if i == merged { 0.5 } else { probe_share }),
                    ultraviolet: 0.0,
                    ..PointLight::default()
                })
                .collect();
            let mut refined = ShadingPoints::default();
            points.refine(1, &lit, &s, &mut point_of, &mut refined);
            if split {
                // The probes keep their points, the other two samples get
                // points of their own after the first set's.
                let n = points.len() as u32;
                assert!(point_of.iter().all(|&p| p as usize != merged));
                assert_eq!(refined.len(), 2);
                assert!(point_of[1] >= n && point_of[2] >= n, "{point_of:?}");
                assert!(point_of[0] < n && point_of[3] < n, "{point_of:?}");
                assert_eq!(points.position(point_of[0] as usize), s[0].p);
                assert_eq!(refined.position((point_of[1] - n) as usize), s[1].p);
            } else {
                assert!(
                    point_of.iter().all(|&p| p as usize == merged),
                    "{probe_share}"
                );
                assert!(refined.is_empty());
            }
        }
    }

    #[test]
    fn pixel_mode_keeps_surfaces_apart() {
        let tilted = |deg: f32| SampleSurface {
            n: Vec3::new(deg.to_radians().sin(), deg.to_radians().cos(), 0.0),
            ..floor(0.5, 0.5, 0, 0)
        };
        let above = SampleSurface {
            p: Vec3::new(0.5, 0.05, 0.5),
            ..floor(0.5, 0.5, 0, 0)
        };
        for (other, apart, why) in [
            (floor(0.5, 0.5, 1, 0), true, "another object"),
            (floor(0.5, 0.5, 0, 1), true, "another material"),
            (tilted(12.0), true, "a normal 12 degrees away"),
            (tilted(5.0), false, "a normal 5 degrees away"),
            // 0.05 off the plane at distance 10: 5e-3 > 1e-3 of it.
            (above, true, "a layer above the plane"),
        ] {
            // Four samples on the floor (a merged point), a fifth `other`.
            let mut s: Vec<SampleSurface> =
                (0..4).map(|i| floor(i as f32 * 0.1, 0.0, 0, 0)).collect();
            s.push(other);
            let offsets = vec![(0.0, 0.0); 5];
            let mut points = ShadingPoints::default();
            let mut point_of = Vec::new();
            points.build(Shading::Pixel, 5, &s, &[1.0; 5], &offsets, &mut point_of);
            assert!(point_of[..4].iter().all(|&p| p == point_of[0]), "{why}");
            assert_eq!(point_of[4] != point_of[0], apart, "{why}");
        }
        // Misses have no point; small groups and samples of different
        // pixels are never merged.
        let s = [
            floor(0.0, 0.0, 0, 0),
            SampleSurface::MISS,
            floor(0.0, 0.0, 0, 0),
        ];
        let (points, point_of) = build(Shading::Pixel, 3, &s, &[1.0; 3]);
        assert_eq!((points.len(), point_of[1]), (2, NO_POINT));
        let s = [floor(0.0, 0.0, 0, 0), floor(0.0, 0.0, 0, 0)];
        let (points, _) = build(Shading::Pixel, 1, &s, &[1.0, 1.0]);
        assert_eq!(points.len(), 2);
    }

    #[test]
    fn arrays_are_padded_for_whole_lanes() {
        let s: Vec<SampleSurface> = (0..3).map(|i| floor(i as f32, 0.0, 0, 0)).collect();
        let (points, _) = build(Shading::Sample, 1, &s, &[1.0; 3]);
        // A chunk starting at the last point reads LANES values.
        let x = lane(&points.x, 2);
        assert!(x.iter().all(|&v| v == 2.0), "{x:?}");
    }
}
