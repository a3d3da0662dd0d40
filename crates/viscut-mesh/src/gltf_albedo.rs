//! The per-vertex albedo of a glTF mesh: the base-colour texture sampled at the
//! vertex ([`crate::gltf_texture`]) times `COLOR_0` (linear, as the specification
//! stores it), for every triangle primitive read.
//!
//! When the primitives read use different materials, each vertex's albedo also takes
//! its primitive's `baseColorFactor`, and the object's material (the largest
//! primitive's, see [`crate::gltf_scene::NodeMaterial`]) is given a white base colour
//! by the scene that uses it; when they share one material, the factor stays in the
//! material, where the viewer's panel edits it. A mesh without a texture, vertex
//! colours or differing materials has no per-vertex albedo.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use gltf::mesh::Semantic;

use crate::gltf_check::{Role, check_accessor};
use crate::gltf_texture::{MAX_TOTAL_TEXELS, Texture, image_bytes};
use crate::{MeshErrorKind, MeshLimits};

/// The albedo gathered so far, with the textures decoded for it.
pub(crate) struct Albedo {
    base: Option<PathBuf>,
    /// Whether each primitive's base-colour factor goes into its vertices' albedo.
    fold: bool,
    /// One albedo per vertex read so far.
    values: Vec<[f32; 3]>,
    /// Whether any primitive gave something other than white.
    any: bool,
    /// Decoded images by image index (a texture adds only its sampler's wrap modes).
    images: HashMap<usize, Texture>,
    /// Texels decoded so far, against [`MAX_TOTAL_TEXELS`].
    texels: u64,
}

impl Albedo {
    /// Nothing read yet; `fold` as the module docs say.
    pub(crate) fn new(base: Option<&Path>, fold: bool) -> Self {
        Self {
            base: base.map(Path::to_path_buf),
            fold,
            values: Vec::new(),
            any: false,
            images: HashMap::new(),
            texels: 0,
        }
    }

    /// Adds the albedo of a primitive's vertices (as many as its `POSITION` has).
    pub(crate) fn primitive<'a, 's, F>(
        &mut self,
        prim: &'a gltf::Primitive<'a>,
        reader: &gltf::mesh::Reader<'a, 's, F>,
        buffers: &[Vec<u8>],
        limits: &MeshLimits,
    ) -> Result<(), MeshErrorKind>
    where
        F: Clone + Fn(gltf::Buffer<'a>) -> Option<&'s [u8]>,
    {
        let count = prim.get(&Semantic::Positions).map_or(0, |a| a.count());
        let pbr = prim.material().pbr_metallic_roughness();
        let factor = if self.fold {
            // The file is read without validation: the factor may be anything.
            let f = pbr.base_color_factor();
            let unit = |x: f32| {
                if x.is_finite() {
                    x.clamp(0.0, 1.0)
                } else {
                    1.0
                }
            };
            [unit(f[0]), unit(f[1]), unit(f[2])]
        } else {
            [1.0; 3]
        };
        let mut mine = vec![factor; count];
        self.any |= factor != [1.0; 3];
        let same_count = |a: &gltf::Accessor<'_>, what: &str| {
            if a.count() == count {
                Ok(())
            } else {
                Err(MeshErrorKind::Parse(format!(
                    "accessor {} ({what}) has {} elements for {count} vertices",
                    a.index(),
                    a.count()
                )))
            }
        };
        if let Some(c) = prim.get(&Semantic::Colors(0)) {
            check_accessor(&c, Role::Color, buffers, limits)?;
            same_count(&c, "COLOR_0")?;
            let colours = reader
                .read_colors(0)
                .ok_or_else(|| unreadable("COLOR_0"))?
                .into_rgb_f32();
            for (a, c) in mine.iter_mut().zip(colours) {
                for k in 0..3 {
                    a[k] *= if c[k].is_finite() {
                        c[k].clamp(0.0, 1.0)
                    } else {
                        0.0
                    };
                }
            }
            self.any = true;
        }
        if let Some(info) = pbr.base_color_texture() {
            let set = info.tex_coord();
            let Some(uv) = prim.get(&Semantic::TexCoords(set)) else {
                return Err(MeshErrorKind::Parse(format!(
                    "a primitive's base-colour texture reads TEXCOORD_{set}, which it lacks"
                )));
            };
            check_accessor(&uv, Role::TexCoord, buffers, limits)?;
            same_count(&uv, "TEXCOORD")?;
            let tex = self.texture(&info.texture(), buffers)?;
            let uvs = reader
                .read_tex_coords(set)
                .ok_or_else(|| unreadable("TEXCOORD"))?
                .into_f32();
            for (a, uv) in mine.iter_mut().zip(uvs) {
                let t = tex.sample(uv);
                for k in 0..3 {
                    a[k] *= t[k];
                }
            }
            self.any = true;
        }
        self.values.extend(mine);
        Ok(())
    }

    /// Texture `t`: its image, decoded once, with its sampler's wrap modes.
    fn texture(
        &mut self,
        t: &gltf::Texture<'_>,
        buffers: &[Vec<u8>],
    ) -> Result<Texture, MeshErrorKind> {
        let img = t.source();
        let s = t.sampler();
        let fail = |m: String| {
            MeshErrorKind::Parse(format!(
                "texture {} (image {}): {m}",
                t.index(),
                img.index()
            ))
        };
        if !self.images.contains_key(&img.index()) {
            let budget = MAX_TOTAL_TEXELS - self.texels;
            let decoded = image_bytes(&img, buffers, self.base.as_deref())
                .and_then(|b| Texture::decode(&b, budget))
                .map_err(fail)?;
            self.texels += decoded.texel_count();
            self.images.insert(img.index(), decoded);
        }
        Ok(self.images[&img.index()].with_wrap([s.wrap_s(), s.wrap_t()]))
    }

    /// The albedo of the `count` vertices read, or `None` when it is white throughout.
    pub(crate) fn finish(self, count: usize) -> Option<Vec<[f32; 3]>> {
        (self.any && self.values.len() == count).then_some(self.values)
    }
}

fn unreadable(what: &str) -> MeshErrorKind {
    MeshErrorKind::Parse(format!("cannot read the {what} of a primitive"))
}
