//! Depth maps in OpenEXR files, with the camera they were made from in the
//! header: [`DepthMap::write_exr`] documents the layout.

use crate::error::{Error, ErrorKind};
use crate::limits::MAX_SIZE;
use crate::map::DepthMap;
use exr::prelude::{
    read, AnyChannels, AttributeValue, Encoding, FlatSamples, Image, Layer, LayerAttributes,
    MetaData, ReadChannels, ReadLayers, SampleType, SpecificChannels, Text, WritableImage,
};
use glam::{Mat4, Vec2};
use projector::{Frame, Projection};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// `shadowmap.worldFromFrame`: the frame's `world_from_frame` matrix,
/// `m44f`, 16 floats in glam's column-major order.
pub const ATTR_WORLD_FROM_FRAME: &str = "shadowmap.worldFromFrame";
/// `shadowmap.projection`: `string`, `perspective` or `parallel`.
pub const ATTR_PROJECTION: &str = "shadowmap.projection";
/// `shadowmap.halfSize`: `v2f`, the window half-size (tangents of the
/// half-angles for perspective frames, frame units for parallel ones).
pub const ATTR_HALF_SIZE: &str = "shadowmap.halfSize";
/// `shadowmap.shear`: `v2f`, the shear of the window's centre line.
pub const ATTR_SHEAR: &str = "shadowmap.shear";
/// The name of the depth channel.
pub const CHANNEL: &str = "Z";

/// A temporary file name next to `path`, unique to this process and call.
fn temporary_path(path: &Path) -> PathBuf {
    static CALLS: AtomicU64 = AtomicU64::new(0);
    let call = CALLS.fetch_add(1, Ordering::Relaxed);
    let name = path
        .file_name()
        .map_or_else(|| "depthmap".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.{}-{call}.tmp", std::process::id()))
}

fn camera_error(attribute: &'static str, problem: impl Into<String>) -> ErrorKind {
    ErrorKind::Camera {
        attribute,
        problem: problem.into(),
    }
}

/// The frame stored in a layer's custom attributes.
fn frame_from_attributes(attributes: &LayerAttributes) -> Result<Frame, ErrorKind> {
    let get = |name: &'static str| {
        attributes
            .other
            .get(&Text::from(name))
            .ok_or_else(|| camera_error(name, "missing (not a shadowmap file?)"))
    };
    let vec2 = |name: &'static str| match get(name)? {
        AttributeValue::FloatVec2(v) => Ok(Vec2::new(v.0, v.1)),
        _ => Err(camera_error(name, "must be a v2f")),
    };
    let matrix = match get(ATTR_WORLD_FROM_FRAME)? {
        AttributeValue::Matrix4x4(m) => Mat4::from_cols_array(m),
        _ => return Err(camera_error(ATTR_WORLD_FROM_FRAME, "must be an m44f")),
    };
    let projection = match get(ATTR_PROJECTION)? {
        AttributeValue::Text(t) if t.eq("perspective") => Projection::Perspective,
        AttributeValue::Text(t) if t.eq("parallel") => Projection::Parallel,
        _ => {
            return Err(camera_error(
                ATTR_PROJECTION,
                "must be the string `perspective` or `parallel`",
            ))
        }
    };
    let half_size = vec2(ATTR_HALF_SIZE)?;
    let shear = vec2(ATTR_SHEAR)?;
    let frame = Frame::from_matrix(matrix)
        .map_err(|e| camera_error(ATTR_WORLD_FROM_FRAME, e.to_string()))?
        .with_window(projection, half_size)
        .map_err(|e| camera_error(ATTR_HALF_SIZE, e.to_string()))?;
    if !shear.is_finite() {
        return Err(camera_error(ATTR_SHEAR, "must be finite"));
    }
    Ok(frame.with_shear(shear))
}

impl DepthMap {
    /// Writes the map to an OpenEXR file at `path`. The file is written
    /// under a temporary name in the same folder, then renamed over
    /// `path`, so a reader never sees half a map.
    ///
    /// # Layout
    /// One part, one layer, no layer name, `width × height` pixels (data window
    /// at the origin), lossless ZIP compression, and a single 32-bit float
    /// channel `Z` holding the depths (row 0 at the top, as EXR's y = 0;
    /// `+inf` where nothing is hit). The frame is in four custom header
    /// attributes:
    ///
    /// | attribute                  | EXR type | value                                              |
    /// |----------------------------|----------|----------------------------------------------------|
    /// | `shadowmap.worldFromFrame` | `m44f`   | `world_from_frame`, 16 floats, column-major (glam) |
    /// | `shadowmap.projection`     | `string` | `perspective` or `parallel`                        |
    /// | `shadowmap.halfSize`       | `v2f`    | the window half-size (see `Frame::with_window`)    |
    /// | `shadowmap.shear`          | `v2f`    | the shear of the centre line                       |
    ///
    /// Floats are stored bit for bit, so a map read back equals the map
    /// written, frame included.
    ///
    /// # Errors
    /// [`ErrorKind::Exr`] when encoding or writing fails, [`ErrorKind::Io`]
    /// when the rename fails; either names `path`.
    pub fn write_exr(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        let path = path.as_ref();
        let frame = self.frame();
        let mut attributes = LayerAttributes::default();
        let mut put = |name: &str, value| attributes.other.insert(Text::from(name), value);
        put(
            ATTR_WORLD_FROM_FRAME,
            AttributeValue::Matrix4x4(Mat4::from(frame.world_from_frame()).to_cols_array()),
        );
        let projection = match frame.projection() {
            Projection::Perspective => "perspective",
            Projection::Parallel => "parallel",
        };
        put(
            ATTR_PROJECTION,
            AttributeValue::Text(Text::from(projection)),
        );
        let v2 = |v: Vec2| AttributeValue::FloatVec2(exr::math::Vec2(v.x, v.y));
        put(ATTR_HALF_SIZE, v2(frame.half_size()));
        put(ATTR_SHEAR, v2(frame.shear()));

        let width = self.width() as usize;
        let depths = self.depths();
        let pixels = SpecificChannels::build()
            .with_channel(CHANNEL)
            .with_pixel_fn(|p: exr::math::Vec2<usize>| (depths[p.1 * width + p.0],));
        let layer = Layer::new(
            (width, self.height() as usize),
            attributes,
            Encoding::SMALL_LOSSLESS,
            pixels,
        );

        let temporary = temporary_path(path);
        let written = Image::from_layer(layer)
            .write()
            .to_file(&temporary)
            .map_err(|e| Error::at(path, ErrorKind::Exr(e.to_string())))
            .and_then(|()| {
                std::fs::rename(&temporary, path).map_err(|e| Error::at(path, ErrorKind::Io(e)))
            });
        if written.is_err() {
            let _ = std::fs::remove_file(&temporary);
        }
        written
    }

    /// Reads a map written by [`DepthMap::write_exr`].
    ///
    /// The header is read and checked before any pixels: one part, a
    /// single 32-bit float `Z` channel, a size within
    /// [`MAX_SIZE`](crate::MAX_SIZE), and the four camera attributes
    /// describing a valid frame. Reading never panics.
    ///
    /// # Errors
    /// All name `path`: [`ErrorKind::Io`] when the file cannot be opened
    /// (missing, unreadable), [`ErrorKind::Exr`] when it is not a readable
    /// EXR file (corrupt, truncated), [`ErrorKind::Channel`] for other
    /// channels, [`ErrorKind::BadSize`] for an absurd size,
    /// [`ErrorKind::Camera`] for a missing or invalid camera attribute,
    /// [`ErrorKind::NanDepth`] for a NaN depth.
    pub fn read_exr(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        Self::read_exr_inner(path).map_err(|kind| Error::at(path, kind))
    }

    /// As [`DepthMap::read_exr`], and the map must be `width × height`
    /// pixels (a `.rig` file's resolution for a map it loads).
    ///
    /// # Errors
    /// As [`DepthMap::read_exr`], and [`ErrorKind::SizeMismatch`] when the
    /// size differs.
    pub fn read_exr_sized(path: impl AsRef<Path>, width: u32, height: u32) -> Result<Self, Error> {
        let path = path.as_ref();
        let map = Self::read_exr(path)?;
        if (map.width(), map.height()) != (width, height) {
            return Err(Error::at(
                path,
                ErrorKind::SizeMismatch {
                    expected: (width, height),
                    found: (map.width(), map.height()),
                },
            ));
        }
        Ok(map)
    }

    fn read_exr_inner(path: &Path) -> Result<Self, ErrorKind> {
        // Fail on a missing file with the OS's words, before exr's.
        std::fs::File::open(path).map_err(ErrorKind::Io)?;
        let exr_error = |e: exr::error::Error| ErrorKind::Exr(e.to_string());

        // The header first, so a hostile size is refused before allocation.
        let meta = MetaData::read_from_file(path, false).map_err(exr_error)?;
        let [header] = meta.headers.as_slice() else {
            return Err(ErrorKind::Channel(format!(
                "expected one part, found {}",
                meta.headers.len()
            )));
        };
        let size = header.layer_size;
        let bad_size = ErrorKind::BadSize {
            width: size.0 as u64,
            height: size.1 as u64,
        };
        let (Ok(width), Ok(height)) = (u32::try_from(size.0), u32::try_from(size.1)) else {
            return Err(bad_size);
        };
        if width == 0 || height == 0 || width > MAX_SIZE || height > MAX_SIZE {
            return Err(bad_size);
        }
        let channels = &header.channels.list;
        let single_z = channels.len() == 1
            && channels[0].name.eq(CHANNEL)
            && channels[0].sample_type == SampleType::F32;
        if !single_z {
            let found: Vec<String> = channels
                .iter()
                .map(|c| format!("{} ({:?})", c.name, c.sample_type))
                .collect();
            return Err(ErrorKind::Channel(format!(
                "expected a single 32-bit float channel `{CHANNEL}`, found [{}]",
                found.join(", ")
            )));
        }
        let frame = frame_from_attributes(&header.own_attributes)?;

        let image = read()
            .no_deep_data()
            .largest_resolution_level()
            .all_channels()
            .first_valid_layer()
            .all_attributes()
            .from_file(path)
            .map_err(exr_error)?;
        let layer = image.layer_data;
        let found_size = layer.size;
        let AnyChannels { list } = layer.channel_data;
        let depths = match list.into_iter().next().map(|c| c.sample_data) {
            Some(FlatSamples::F32(depths)) => depths,
            _ => {
                return Err(ErrorKind::Channel(format!(
                    "expected a single 32-bit float channel `{CHANNEL}`"
                )))
            }
        };
        if found_size != size {
            return Err(ErrorKind::Exr(
                "the header and the pixels disagree on the size".into(),
            ));
        }
        DepthMap::new(frame, width, height, depths).map_err(Error::into_kind)
    }
}
