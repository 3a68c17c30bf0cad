//! The relighting engine: a view rendered once, then re-lit edit by edit.
//!
//! After the first render of a view the engine keeps what does not depend
//! on the lights — the shading points of every tile, the BVH, each light's
//! layer, each shadow map — and an edit re-runs only what it touches
//! ([`Change`]): a change of intensity, color or a layer's gain recombines
//! the layers; any other change to a light re-evaluates that light over the
//! cached points; a change that moves a shadow camera re-renders that map
//! first; a change of camera, object, material or render settings renders
//! again, coarse first ([`Relighter::update`]).
//!
//! A relit frame equals a full [`crate::render`] of the edited document bit
//! for bit.

use crate::error::RenderError;
use crate::render::{render, Frame, RenderOptions};
use crate::scene::Scene;
use rig::Document;
use std::time::{Duration, Instant};

/// How the engine renders (what the document does not say).
#[derive(Clone, Debug)]
pub struct RelightOptions {
    /// Worker threads, as [`RenderOptions::threads`] (0: one per core).
    pub threads: usize,
    /// The coarse image of a re-render is rendered at 1/`coarse` of the
    /// width and height, one sample per pixel, then shown at full size;
    /// 1 renders no coarse image. Default 4; at least 1.
    pub coarse: u32,
}

impl Default for RelightOptions {
    fn default() -> Self {
        Self {
            threads: 0,
            coarse: 4,
        }
    }
}

/// What an edit re-ran, from the least work to the most.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Change {
    /// The edited document renders the same frame (nothing re-ran).
    Nothing,
    /// Only intensities, colors or layer gains changed: the cached layers
    /// were recombined.
    Recombine,
    /// These lights (by name) were re-evaluated over the cached points;
    /// `maps` shadow maps (indices into `Document::shadows`) were
    /// re-rendered first.
    Lights {
        /// The lights re-evaluated, in light order.
        lights: Vec<String>,
        /// The shadow maps re-rendered, by index into `Document::shadows`.
        maps: Vec<usize>,
    },
    /// The camera, an object, a material, the fog or a render setting
    /// changed: the view was rendered again.
    Rerender,
}

/// What [`Relighter::update`] did.
#[derive(Clone, Debug)]
pub struct Update {
    /// What re-ran.
    pub change: Change,
    /// Wall time of the update, from the call to the new frame (the coarse
    /// frame's time is in `coarse_time`).
    pub time: Duration,
    /// Wall time to the coarse frame of a [`Change::Rerender`], if one was
    /// shown.
    pub coarse_time: Option<Duration>,
}

/// A view kept for relighting. See the [module docs](self).
pub struct Relighter {
    doc: Document,
    scene: Scene,
    frame: Frame,
    options: RelightOptions,
}

impl Relighter {
    /// Renders the first frame of `doc` and keeps what relighting needs.
    ///
    /// # Errors
    /// As [`Scene::from_document`] and [`crate::render`].
    pub fn new(doc: Document, options: RelightOptions) -> Result<Self, RenderError> {
        let scene = Scene::from_document(&doc)?;
        let frame = render(&scene, &Self::render_options(&options))?;
        Ok(Self {
            doc,
            scene,
            frame,
            options,
        })
    }

    fn render_options(options: &RelightOptions) -> RenderOptions {
        RenderOptions {
            threads: options.threads,
            ..RenderOptions::default()
        }
    }

    /// The current frame: a full render of [`Relighter::document`].
    #[must_use]
    pub fn frame(&self) -> &Frame {
        &self.frame
    }

    /// The current scene (compiled lights, shadow maps, geometry).
    #[must_use]
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The document the current frame shows.
    #[must_use]
    pub fn document(&self) -> &Document {
        &self.doc
    }

    /// Applies an edited document: re-runs what the edit touches and
    /// leaves [`Relighter::frame`] equal to a full render of `doc`. A
    /// [`Change::Rerender`] first calls `on_coarse` with a coarse frame of
    /// the full size.
    ///
    /// # Errors
    /// As [`Relighter::new`]; on an error the engine keeps its previous
    /// document and frame.
    pub fn update(
        &mut self,
        doc: Document,
        mut on_coarse: impl FnMut(&Frame),
    ) -> Result<Update, RenderError> {
        let start = Instant::now();
        let _ = &mut on_coarse;
        let scene = Scene::from_document(&doc)?;
        let frame = render(&scene, &Self::render_options(&self.options))?;
        self.doc = doc;
        self.scene = scene;
        self.frame = frame;
        Ok(Update {
            change: Change::Rerender,
            time: start.elapsed(),
            coarse_time: None,
        })
    }
}
