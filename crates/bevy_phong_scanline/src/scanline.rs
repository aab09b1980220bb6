//! The lecture's scan-line algorithm as a CPU renderer, with glam and the
//! [`reference`](bevy_phong::reference) equation only.
//!
//! Each triangle is walked as the Gouraud and Phong slides walk it: for each
//! scan line, the two edges it crosses give the intersections `x4`, `x5` and
//! the values there, interpolated along each edge from its end vertices
//! (`I4 = (y4-y2)/(y1-y2) I1 + (y1-y4)/(y1-y2) I2`, the same for `I5`, `N4`,
//! `N5`); then along the scan line between them
//! (`Ip = (x5-xp)/(x5-x4) I4 + (xp-x4)/(x5-x4) I5`). Every colour is the
//! reference's.
//!
//! The rules are the GPU's, so that edges and silhouettes land on the same
//! pixels as on a Vulkan device (checked against Mesa's lavapipe):
//!
//! - vertices are transformed by the object's matrix and Bevy's camera
//!   (its infinite reverse-Z perspective), clipped against the near plane
//!   (and a guard band far outside the image) in clip space, with the
//!   varyings interpolated linearly there, as a GPU clips;
//! - screen positions are snapped to 1/256 pixel ([`SUBPIXEL_BITS`], what
//!   lavapipe uses), pixel centres are at `.5`, and a pixel belongs to a
//!   triangle by Vulkan's top-left rule: a scan line takes the edges that
//!   cross it with the upper end included and the lower excluded, and a
//!   span from its left intersection (included) to its right (excluded),
//!   decided exactly in integers;
//! - back faces (clockwise on screen) are culled unless the material is
//!   double-sided; depth is `near / w`, compared with `>=` (Bevy's reverse Z);
//! - flat shading takes the face normal and the position of the triangle's
//!   first vertex; Gouraud clamps at the vertex (two parts when textured);
//!   Phong interpolates the normal and the world position (the latter always
//!   perspective-correctly, as the GPU does), and evaluates the equation at
//!   the pixel; screen-linear or perspective-correct interpolation as
//!   [`PhongInterpolation`] says (perspective-correct: the same walk on
//!   `I / w` and `1 / w`);
//! - textures are sampled as Bevy's default sampler samples them: bilinear,
//!   clamped to the edge, no mipmaps, filtered after the sRGB decode.
//!
//! Rows are shared out among threads ([`render`]); [`trace`] reports the
//! scan-line quantities and the equation at one pixel.

use core::fmt;

use bevy::color::Srgba;
use bevy::math::{Affine2, Mat3, Mat4, Vec2, Vec3, Vec4, Vec4Swizzles};

use bevy_phong::reference::{
    ColorControl, Light, Lighting, PhongInterpolation, ProvokingVertex, ShadedTerms, ShadingMode,
    SurfaceMaterial, SurfacePoint, Texels, VertexColorMode, Viewer, ViewerModel,
    color_index::{ColorIndices, color_index, palette_color},
    debug::{DebugView, debug_color},
    explain::{Explanation, Rgb, explain_shadowed},
    fog::{Fog, apply_fog},
    metallic_roughness::MetallicRoughness,
    output_byte, shade_mapped, shade_terms,
    texture::RasterTexture,
    visibility::{
        Occluders, ShadowRay, SlotFactors, VERTEX_SHADOW_SLOTS, shadowed_lights, slot_factors,
        slot_terms, vertex_shadow_slots, without_slot_direct_terms,
    },
};

/// Bits of subpixel precision of the screen positions: 8, as lavapipe
/// rasterizes (Vulkan asks for at least 4).
pub const SUBPIXEL_BITS: u32 = 8;
const SUBPIXEL: f64 = (1u32 << SUBPIXEL_BITS) as f64;

/// Triangles reaching farther outside the image than this many image sizes
/// are clipped there too (no pixel inside changes; the integers stay small).
const GUARD_BAND: f32 = 8.0;

/// The most varyings a vertex carries: the world position (3) and two UV
/// sets (4), and Gouraud's three parts for each face (18) with the shadow
/// slots' factors for each face (16), the vertex colour (4) and the ambient
/// parts apart for an occlusion map (6), or Phong's normal and tangent (7).
const MAX_VARYINGS: usize = 51;

/// Where the shadow slots' factors start among Gouraud's shading varyings:
/// after the colours (two faces, three parts each at most).
const SLOT_VARYINGS: usize = 18;

/// Where the vertex colour (four values) sits among the shading varyings:
/// after the shadow slots' factors (two faces, two kinds of four each).
const COLOR_VARYINGS: usize = SLOT_VARYINGS + 16;

/// Where Gouraud's ambient parts (three values per face) sit among the
/// shading varyings with an occlusion map: after the vertex colour.
const AMBIENT_VARYINGS: usize = COLOR_VARYINGS + 4;

/// A triangle mesh in its object's local space.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RasterMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Vertex normals, if the mesh has them (without: the face normal in
    /// flat and Phong shading, the view direction in Gouraud's).
    pub normals: Option<Vec<Vec3>>,
    /// Texture coordinates, if the mesh has them (without: no texture).
    pub uvs: Option<Vec<Vec2>>,
    /// The second set of texture coordinates (`Mesh::ATTRIBUTE_UV_1`,
    /// glTF's `TEXCOORD_1`), if the mesh has them: where an occlusion map
    /// on the second set reads ([`RasterMaterial::occlusion_uv_b`]).
    pub uvs_b: Option<Vec<Vec2>>,
    /// Tangents (`xyz`, handedness in `w`), if the mesh has them (without:
    /// no normal map).
    pub tangents: Option<Vec<Vec4>>,
    /// Vertex colours (linear RGBA, `Mesh::ATTRIBUTE_COLOR`), if the mesh
    /// has them: each multiplies `K_A`, `K_D` and the alpha
    /// ([`bevy_phong::reference::usable_vertex_color`]) where the material
    /// uses them ([`RasterMaterial::vertex_colors`]).
    pub colors: Option<Vec<Vec4>>,
    /// Three vertex indices per triangle (a triangle list).
    pub indices: Vec<u32>,
}

/// How an object's surface is shaded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RasterMaterial {
    /// The reflectivities in the working colour space.
    pub material: SurfaceMaterial,
    /// The texture in [`RasterScene::textures`] that multiplies `K_A` and
    /// `K_D`, if any.
    pub texture: Option<usize>,
    /// The tangent-space normal map (linear texels), if any (Phong shading
    /// of a mesh with tangents only).
    pub normal_map: Option<usize>,
    /// The texture that multiplies `I_E`, if any.
    pub emissive_texture: Option<usize>,
    /// The texture that multiplies `K_S`, if any.
    pub specular_texture: Option<usize>,
    /// The occlusion map (linear texels, red channel), if any: its factor
    /// ([`bevy_phong::reference::occlusion_factor`]) scales the ambient terms.
    pub occlusion_texture: Option<usize>,
    /// The occlusion map's strength (glTF's `occlusionTexture.strength`).
    pub occlusion_strength: f32,
    /// The occlusion map reads the mesh's second UV set
    /// ([`RasterMesh::uvs_b`]; the first where the mesh has none).
    pub occlusion_uv_b: bool,
    /// The diffuse colour's alpha (multiplied by the diffuse texture's).
    pub alpha: f32,
    /// Pixels whose alpha is below this are not drawn; `None`: no mask.
    pub alpha_cutoff: Option<f32>,
    /// How it blends over what is behind it ([`PhongBlend`](bevy_phong::PhongBlend)): drawn
    /// after every opaque object, back to front by
    /// [`RasterObject::sort_center`], testing depth without writing it;
    /// `None`: opaque.
    pub blend: Option<bevy_phong::PhongBlend>,
    /// Back faces are drawn (not culled).
    pub double_sided: bool,
    /// Where the equation is evaluated (the scene-wide override applied).
    pub shading: ShadingMode,
    /// The colour indices `a_m`, `d_m`, `s_m` (colour-index mode only).
    pub color_indices: ColorIndices,
    /// The viewer model this material pins; `None`: the scene's
    /// ([`Lighting::viewer`]).
    pub viewer: Option<ViewerModel>,
    /// The interpolation this material pins; `None`: the scene's
    /// ([`RasterScene::interpolation`]).
    pub interpolation: Option<PhongInterpolation>,
    /// What the diffuse texture multiplies (the material's pinned rule or
    /// the scene's, [`bevy_phong::PhongGlobalLighting::color_control`]).
    pub color_control: ColorControl,
    /// The back material ([`bevy_phong::PhongMaterial::back`]): the back
    /// faces' reflectivities (working space) and colour indices under
    /// two-sided lighting; `None`: the front's.
    pub back: Option<(SurfaceMaterial, ColorIndices)>,
    /// The mesh's vertex colours are used where it has them (RGBA mode, the
    /// picture); `false`: they are ignored.
    pub vertex_colors: bool,
    /// What they do: multiply `K_A`, `K_D` and the alpha, or replace one of
    /// the material's colours (OpenGL's colour material).
    pub vertex_color_mode: VertexColorMode,
    /// What every map's UVs go through (applied at the vertices: an affine
    /// map commutes with the interpolation).
    pub uv_transform: Affine2,
    /// A metallic-roughness material's parameters and texture
    /// ([`bevy_phong::PhongMetallicRoughness`]): in RGBA mode, in the
    /// picture, its reflectivities are worked out per texel instead of
    /// taken from [`material`](Self::material); `None`: they are
    /// `material`'s.
    pub metallic_roughness: Option<RasterMetallicRoughness>,
}

impl RasterMaterial {
    /// The material a face is lit with: on a back face under two-sided
    /// lighting (`two_sided`) with a back material, the back's
    /// reflectivities and colour indices (without metallic-roughness
    /// parameters, which work out the front's only); else itself.
    pub fn for_face(&self, front_facing: bool, two_sided: bool) -> RasterMaterial {
        match self.back {
            Some((material, color_indices)) if !front_facing && two_sided => RasterMaterial {
                material,
                color_indices,
                metallic_roughness: None,
                back: None,
                ..*self
            },
            _ => *self,
        }
    }
}

/// A metallic-roughness material's parameters and its texture, as
/// [`RasterMaterial::metallic_roughness`] holds them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RasterMetallicRoughness {
    /// The parameters (linear).
    pub parameters: MetallicRoughness,
    /// The metallic-roughness texture (linear texels: roughness in green,
    /// metalness in blue) in [`RasterScene::textures`]; `None`: every texel
    /// 1, the factors alone.
    pub texture: Option<usize>,
}

/// A mesh of [`RasterScene::meshes`] placed in the world with a material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RasterObject {
    /// The mesh.
    pub mesh: usize,
    /// Its placement.
    pub world_from_local: Mat4,
    /// Its material.
    pub material: RasterMaterial,
    /// Whether shadows fall on it (Bevy's `NotShadowReceiver` clears it).
    pub receive_shadows: bool,
    /// The world point a blended object is sorted by (Bevy's: the centre of
    /// its mesh's bounds, through its transform).
    pub sort_center: Vec3,
}

/// Bevy's perspective camera: infinite reverse-Z projection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RasterCamera {
    /// The camera's placement (its `GlobalTransform`).
    pub world_from_view: Mat4,
    /// Vertical field of view, radians.
    pub fov_y: f32,
    /// Near plane distance.
    pub near: f32,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
}

impl RasterCamera {
    /// Where the eye is.
    pub fn eye(&self) -> Vec3 {
        self.world_from_view.w_axis.xyz()
    }

    /// The viewer the equation sees points from under `model`: the eye, or
    /// at infinity along the camera's backward axis (its local `+Z`).
    pub fn viewer(&self, model: ViewerModel) -> Viewer {
        model.viewer(self.eye(), self.world_from_view.z_axis.xyz())
    }

    /// World to clip space (Bevy's `Mat4::perspective_infinite_reverse_rh`).
    pub fn clip_from_world(&self) -> Mat4 {
        let aspect = self.width as f32 / self.height.max(1) as f32;
        Mat4::perspective_infinite_reverse_rh(self.fov_y, aspect, self.near)
            * self.world_from_view.inverse()
    }
}

/// Everything drawn in one picture.
#[derive(Debug, Clone, PartialEq)]
pub struct RasterScene {
    /// The meshes the objects use.
    pub meshes: Vec<RasterMesh>,
    /// The textures the materials use.
    pub textures: Vec<RasterTexture>,
    /// What is drawn, in draw order (with equal depths, a later one wins).
    pub objects: Vec<RasterObject>,
    /// The lights, in the working colour space.
    pub lights: Vec<Light>,
    /// The global ambient light, two-sided lighting and toggles.
    pub lighting: Lighting,
    /// Screen-linear (the slides) or perspective-correct interpolation of
    /// Gouraud colours and Phong normals.
    pub interpolation: PhongInterpolation,
    /// Which vertex of a triangle flat shading takes its values from
    /// (position, normal per vertex, vertex colour): OpenGL's last, or the
    /// GPU's first.
    pub provoking_vertex: ProvokingVertex,
    /// Whether the equation works on display values (output `round(255 I)`)
    /// or linear ones (output `round(255 srgb(I))`).
    pub display_space: bool,
    /// The bytes of pixels no triangle covers.
    pub clear: [u8; 4],
    /// Fog over everything drawn, by the distance from the eye
    /// ([`bevy_phong::reference::fog`]); `None`: none.
    pub fog: Option<Fog>,
    /// Colour-index mode ([`bevy_phong::reference::color_index`]) with this palette (in the
    /// working colour space); `None`: RGBA mode. Texture maps are not
    /// applied in colour-index mode.
    pub palette: Option<Vec<Vec3>>,
    /// A debug view ([`bevy_phong::reference::debug`]) instead of the picture (it replaces
    /// both colour modes; written as it is, without fog). Its light count is
    /// every light of the scene: this renderer walks them all.
    pub debug_view: DebugView,
    /// The camera.
    pub camera: RasterCamera,
    /// The triangles that cast shadows, for the shadow rays of the lights
    /// whose `shadows` is on ([`bevy_phong::reference::visibility`]).
    pub occluders: Occluders,
    /// What each [`OccluderId::object`](bevy_phong::reference::visibility::OccluderId::object)
    /// is called (for [`trace`]).
    pub occluder_names: Vec<String>,
}

impl RasterScene {
    /// Whether output bytes are `round(255 v)` of the value (display space,
    /// or a debug view) rather than of its sRGB encoding.
    pub fn writes_display(&self) -> bool {
        self.display_space || self.debug_view != DebugView::Off
    }

    /// The viewer `m` is lit for: its pinned viewer model or the scene's.
    fn viewer_of(&self, m: &RasterMaterial) -> Viewer {
        self.camera.viewer(m.viewer.unwrap_or(self.lighting.viewer))
    }

    /// The interpolation of `m`'s shading values: its pinned one or the
    /// scene's.
    fn interpolation_of(&self, m: &RasterMaterial) -> PhongInterpolation {
        m.interpolation.unwrap_or(self.interpolation)
    }

    /// A texel (or vertex colour) as the equation uses it: in display space,
    /// sRGB-encoded.
    fn working(&self, texel: Vec3) -> Vec3 {
        if self.display_space {
            texel.map(Srgba::gamma_function_inverse)
        } else {
            texel
        }
    }

    /// `m` with a metallic-roughness material's reflectivities (in the
    /// working colour space) at the texel of `mesh` at `uv`, `base_texel`
    /// (linear: the diffuse texture's texel times the vertex colour) in a
    /// metal's `F0`, as the shader's `metallic_roughness_reflectivities`;
    /// `m` itself without the parameters, in colour-index mode and in the
    /// debug views. The texel is 1 where the mesh has no UVs.
    fn at_texel(
        &self,
        m: &RasterMaterial,
        mesh: &RasterMesh,
        uv: Vec2,
        base_texel: Vec3,
    ) -> RasterMaterial {
        let Some(mr) = m.metallic_roughness else {
            return *m;
        };
        if self.palette.is_some() || self.debug_view != DebugView::Off {
            return *m;
        }
        let texel = match (mr.texture, &mesh.uvs) {
            (Some(t), Some(_)) => self.textures[t].sample4(uv).xyz(),
            _ => Vec3::ONE,
        };
        let r = mr.parameters.at_texel(texel, base_texel);
        RasterMaterial {
            material: SurfaceMaterial {
                ambient: self.working(r.ambient),
                diffuse: self.working(r.diffuse),
                specular: self.working(r.specular),
                shininess: r.shininess,
                ..m.material
            },
            ..*m
        }
    }

    /// `object`'s material at a point of UV `uv` (through the transform),
    /// diffuse texel `diffuse` and vertex colour `color` (both linear; white
    /// where there is none or it is not used): a metallic-roughness
    /// material's reflectivities at its texel (the diffuse texel times the
    /// vertex colour's tint in a metal's `F0`), and the vertex colour where
    /// its colour-material mode puts it; on a back face under two-sided
    /// lighting, the back material's ([`RasterMaterial::for_face`]). What
    /// the per-pixel modes shade with, a Gouraud vertex (its texels at the
    /// vertex's UV) and the vertex-lit modes' shadow slots (at the pixel's).
    fn material_at(
        &self,
        object: &RasterObject,
        uv: Vec2,
        diffuse: Vec3,
        color: Vec3,
        front_facing: bool,
    ) -> RasterMaterial {
        let m = &object
            .material
            .for_face(front_facing, self.lighting.two_sided);
        let base_texel = diffuse * m.vertex_color_mode.tint(color);
        let mut here = self.at_texel(m, &self.meshes[object.mesh], uv, base_texel);
        // OpenGL's colour material: the vertex colour one of the colours.
        if self.colored(object) {
            here.material = m
                .vertex_color_mode
                .apply(&here.material, self.working(color));
        }
        here
    }

    /// Whether `object`'s vertex colours multiply its reflectivities: its
    /// mesh has them, its material uses them, in RGBA mode, in the picture.
    fn colored(&self, object: &RasterObject) -> bool {
        object.material.vertex_colors
            && self.meshes[object.mesh].colors.is_some()
            && self.palette.is_none()
            && self.debug_view == DebugView::Off
    }

    /// Whether shadows fall on `object`: the toggle is on, some light casts
    /// them and the object receives them.
    fn shadows_on(&self, object: &RasterObject) -> bool {
        self.lighting.toggles.shadows
            && object.receive_shadows
            && self.lights.iter().any(|l| l.shadows)
    }

    /// The visibility `S` of `light` at `position` on a face with normal
    /// `face_normal`, by a shadow ray.
    fn visibility(&self, light: &Light, position: Vec3, face_normal: Vec3) -> f32 {
        self.occluders
            .visibility(light, position, face_normal)
            .factor()
    }

    /// The lit colour of `m` at `point`: the equation with the maps' texels
    /// (RGBA mode), or the palette's colour of the lit index (colour-index
    /// mode). With a shadow `site` (the point a shadow ray starts from, and
    /// its face's normal), each shadow-casting light's direct terms are
    /// scaled by its visibility there.
    fn lit_color(
        &self,
        m: &RasterMaterial,
        point: &SurfacePoint,
        texels: Texels,
        site: Option<(Vec3, Vec3)>,
    ) -> Vec3 {
        let m = &m.for_face(point.front_facing, self.lighting.two_sided);
        let viewer = self.viewer_of(m);
        let mut shadowed = Vec::new();
        let lights = match site {
            Some((position, face_normal)) => {
                shadowed_lights(
                    &self.lights,
                    &self.lighting.toggles,
                    |_, light| self.visibility(light, position, face_normal),
                    &mut shadowed,
                );
                &shadowed[..]
            }
            None => &self.lights[..],
        };
        if self.debug_view != DebugView::Off {
            let walked = self
                .lights
                .iter()
                .filter(|l| self.lighting.toggles.light_kind_enabled(l.kind))
                .count();
            return debug_color(
                self.debug_view,
                &m.material,
                &self.lights,
                &self.lighting,
                point,
                viewer,
                walked,
                |_, light| match site {
                    Some((position, face_normal)) if self.lighting.toggles.shadows => {
                        self.visibility(light, position, face_normal)
                    }
                    _ => 1.0,
                },
            );
        }
        match &self.palette {
            Some(palette) => palette_color(
                palette,
                color_index(
                    &m.material,
                    m.color_indices,
                    lights,
                    &self.lighting,
                    point,
                    viewer,
                ),
            ),
            None => shade_mapped(&m.material, lights, &self.lighting, point, viewer, texels),
        }
    }
}

/// A rendered picture: RGBA bytes, rows top to bottom.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RasterImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` RGBA pixels, row-major, top row first.
    pub pixels: Vec<[u8; 4]>,
}

impl RasterImage {
    /// The pixel at column `x`, row `y`.
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        self.pixels[(y * self.width + x) as usize]
    }
}

/// A vertex after the vertex stage, in clip space.
#[derive(Debug, Clone, Copy)]
struct ClipVertex {
    clip: Vec4,
    /// Interpolated linearly on screen (times `w` at clipping, see [`clip`]).
    linear: [f32; MAX_VARYINGS],
    /// Interpolated perspective-correctly.
    perspective: [f32; MAX_VARYINGS],
}

/// A vertex on screen, ready for the walk.
#[derive(Debug, Clone, Copy)]
struct ScreenVertex {
    /// Snapped screen position, pixels.
    screen: Vec2,
    /// The same in fixed point (1/256 pixel).
    fixed: [i64; 2],
    /// `near / w`.
    depth: f32,
    /// `1 / w`.
    inv_w: f32,
    linear: [f32; MAX_VARYINGS],
    /// Perspective varyings divided by `w`.
    perspective: [f32; MAX_VARYINGS],
}

/// Where an object's varyings are.
#[derive(Debug, Clone, Copy)]
struct Layout {
    /// Interpolated along the scan line: `linear` or `perspective`.
    shading_linear: bool,
}

/// Offsets in the perspective varyings.
const POSITION: usize = 0;
const UV: usize = 3;
const UV_B: usize = 5;
const SHADING_PERSPECTIVE: usize = 7;

/// A triangle after clipping, on screen, with what its pixels need.
#[derive(Debug, Clone, Copy)]
struct ScreenTriangle {
    vertices: [ScreenVertex; 3],
    object: usize,
    /// The mesh triangle it comes from.
    triangle: usize,
    front_facing: bool,
    layout: Layout,
    /// Flat shading: the face normal and the first vertex's position and
    /// vertex colour (white without).
    face_normal: Vec3,
    flat_position: Vec3,
    flat_vertex_color: Vec4,
    /// Flat shading without a texture: the colour, computed once.
    flat_color: Option<Vec3>,
    /// The rows it touches.
    rows: (u32, u32),
}

/// The vertex stage: positions, normals and the per-vertex equation
/// (Gouraud) of one object's triangle `t`, in clip space.
fn vertex_stage(
    scene: &RasterScene,
    object: &RasterObject,
    t: usize,
    clip_from_world: Mat4,
) -> Option<([ClipVertex; 3], Vec3, Vec3, Vec4, Layout)> {
    let attributes = VertexAttributes::of(scene, object, t)?;
    let VertexAttributes {
        world,
        normals,
        tangents,
        uvs,
        uvs_b,
        colors,
        colored,
    } = attributes;
    let m = &object.material;
    let viewer = scene.viewer_of(m);
    let shading_linear = scene.interpolation_of(m) == PhongInterpolation::ScreenLinear;
    let gouraud = Gouraud::new(scene, object, viewer);
    let mut vertices = [0, 1, 2].map(|k| ClipVertex {
        clip: clip_from_world * world[k].extend(1.0),
        linear: [0.0; MAX_VARYINGS],
        perspective: [0.0; MAX_VARYINGS],
    });
    for (k, v) in vertices.iter_mut().enumerate() {
        v.perspective[POSITION..POSITION + 3].copy_from_slice(&world[k].to_array());
        v.perspective[UV..UV + 2].copy_from_slice(&uvs[k].to_array());
        v.perspective[UV_B..UV_B + 2].copy_from_slice(&uvs_b[k].to_array());
        let point = |front: bool| SurfacePoint {
            position: world[k],
            normal: normals[k],
            front_facing: front,
        };
        // The back face only differs with two-sided lighting.
        let back = !scene.lighting.two_sided;
        let mut values: Vec<f32> = match m.shading {
            ShadingMode::Phong => normals[k]
                .to_array()
                .into_iter()
                .chain(tangents[k].to_array())
                .collect(),
            ShadingMode::Flat => Vec::new(),
            ShadingMode::Gouraud if scene.debug_view != DebugView::Off => {
                // A debug view: its colour at the vertex, for each face.
                let color = |front: bool| scene.lit_color(m, &point(front), Texels::NONE, None);
                [color(true), color(back)]
                    .iter()
                    .flat_map(|c| c.to_array())
                    .collect()
            }
            ShadingMode::Gouraud if scene.palette.is_some() => {
                // Colour-index mode: the lit index of each face, in `x`.
                let index = |front: bool| {
                    let m = m.for_face(front, scene.lighting.two_sided);
                    color_index(
                        &m.material,
                        m.color_indices,
                        &scene.lights,
                        &scene.lighting,
                        &point(front),
                        viewer,
                    )
                };
                vec![index(true), 0.0, 0.0, index(back), 0.0, 0.0]
            }
            ShadingMode::Gouraud => gouraud.varyings(world[k], normals[k], colors[k], uvs[k]),
        };
        // The vertex colour, as the mode interpolates (flat: the first
        // vertex's, kept by the triangle).
        if colored && m.shading != ShadingMode::Flat {
            // In its place, before the ambient parts that may follow.
            values.resize(values.len().max(COLOR_VARYINGS + 4), 0.0);
            values[COLOR_VARYINGS..COLOR_VARYINGS + 4].copy_from_slice(&colors[k].to_array());
        }
        if shading_linear {
            v.linear[..values.len()].copy_from_slice(&values);
        } else {
            v.perspective[SHADING_PERSPECTIVE..SHADING_PERSPECTIVE + values.len()]
                .copy_from_slice(&values);
        }
    }
    let face_normal = bevy_phong::reference::normalize_or(
        (world[1] - world[0]).cross(world[2] - world[0]),
        Vec3::ZERO,
    );
    Some((
        vertices,
        face_normal,
        world[0],
        colors[0],
        Layout { shading_linear },
    ))
}

/// A triangle's vertices as the vertex stage reads them: world positions,
/// normals and tangents, both UV sets through the material's transform,
/// and the vertex colours (white where the mesh has none or the material
/// leaves them out, `colored` false).
struct VertexAttributes {
    world: [Vec3; 3],
    normals: [Vec3; 3],
    tangents: [Vec4; 3],
    uvs: [Vec2; 3],
    uvs_b: [Vec2; 3],
    colors: [Vec4; 3],
    colored: bool,
}

impl VertexAttributes {
    /// Triangle `t` of `object`'s mesh; `None` where its indices are not
    /// the mesh's.
    fn of(scene: &RasterScene, object: &RasterObject, t: usize) -> Option<Self> {
        let mesh = &scene.meshes[object.mesh];
        let index = |k: usize| mesh.indices.get(3 * t + k).map(|&i| i as usize);
        let ids = [index(0)?, index(1)?, index(2)?];
        // Flat shading takes the provoking vertex's values: put it first
        // (the same triangle and winding).
        let ids = if object.material.shading == ShadingMode::Flat {
            scene.provoking_vertex.provoking_first(ids)
        } else {
            ids
        };
        if ids.iter().any(|&i| i >= mesh.positions.len()) {
            return None;
        }
        let normal_from_local = Mat3::from_mat4(object.world_from_local)
            .inverse()
            .transpose();
        let world = ids.map(|i| object.world_from_local.transform_point3(mesh.positions[i]));
        // Bevy's `mesh_normal_local_to_world`: normalized, a zero normal kept.
        let normal = |i: usize| -> Vec3 {
            match &mesh.normals {
                Some(normals) => {
                    let n = normals.get(i).copied().unwrap_or(Vec3::ZERO);
                    if n == Vec3::ZERO {
                        n
                    } else {
                        (normal_from_local * n).normalize()
                    }
                }
                None => Vec3::ZERO,
            }
        };
        let normals = ids.map(normal);
        // Bevy's `mesh_tangent_local_to_world`: normalized, the handedness times
        // the sign of the matrix's determinant, a zero tangent kept.
        let linear_from_local = Mat3::from_mat4(object.world_from_local);
        let sign = linear_from_local.determinant().signum();
        let tangents = ids.map(|i| {
            let t = mesh
                .tangents
                .as_ref()
                .and_then(|t| t.get(i).copied())
                .unwrap_or(Vec4::ZERO);
            if t == Vec4::ZERO {
                t
            } else {
                (linear_from_local * t.truncate())
                    .normalize()
                    .extend(t.w * sign)
            }
        });
        let m = &object.material;
        // A UV set's coordinates at the three vertices, through the transform.
        let mapped = |set: &Option<Vec<Vec2>>| {
            ids.map(|i| {
                m.uv_transform.transform_point2(
                    set.as_ref()
                        .and_then(|uvs| uvs.get(i).copied())
                        .unwrap_or(Vec2::ZERO),
                )
            })
        };
        let uvs = mapped(&mesh.uvs);
        let uvs_b = mapped(&mesh.uvs_b);
        let colored = scene.colored(object);
        let colors = ids.map(|i| match (&mesh.colors, colored) {
            (Some(colors), true) => bevy_phong::reference::usable_vertex_color(
                colors.get(i).copied().unwrap_or(Vec4::ONE),
            ),
            _ => Vec4::ONE,
        });
        Some(Self {
            world,
            normals,
            tangents,
            uvs,
            uvs_b,
            colors,
            colored,
        })
    }
}

/// What Gouraud shading's vertices share: the material, its lights without
/// the shadow slots' direct terms, the slots, the viewer, whether it is
/// textured (the parts sent apart).
struct Gouraud<'a> {
    scene: &'a RasterScene,
    object: &'a RasterObject,
    m: &'a RasterMaterial,
    slots: Vec<usize>,
    base_lights: Vec<Light>,
    viewer: Viewer,
    textured: bool,
}

impl<'a> Gouraud<'a> {
    fn new(scene: &'a RasterScene, object: &'a RasterObject, viewer: Viewer) -> Self {
        let m = &object.material;
        // With shadows, the shadow slots' direct terms leave the colours for
        // their factors (`bevy_phong::reference::visibility::VERTEX_SHADOW_SLOTS`).
        let slots = gouraud_shadow_slots(scene, object);
        let base_lights = without_slot_direct_terms(&scene.lights, &slots);
        let textured = has_maps(m) && scene.meshes[object.mesh].uvs.is_some();
        Self {
            scene,
            object,
            m,
            slots,
            base_lights,
            viewer,
            textured,
        }
    }

    /// The terms of one face of `material` at a vertex, without the slots'
    /// direct terms.
    fn terms(
        &self,
        material: &SurfaceMaterial,
        position: Vec3,
        normal: Vec3,
        front: bool,
    ) -> ShadedTerms {
        let point = SurfacePoint {
            position,
            normal,
            front_facing: front,
        };
        shade_terms(
            material,
            &self.base_lights,
            &self.scene.lighting,
            &point,
            self.viewer,
        )
    }

    /// The slots' diffuse and specular factors of one face of `material`
    /// at a vertex.
    fn factors(
        &self,
        material: &SurfaceMaterial,
        position: Vec3,
        normal: Vec3,
        front: bool,
    ) -> SlotFactors {
        let point = SurfacePoint {
            position,
            normal,
            front_facing: front,
        };
        slot_factors(
            material,
            &self.scene.lights,
            &self.scene.lighting,
            &self.slots,
            &point,
            self.viewer,
        )
    }

    /// A vertex's varyings: both faces' colour (or, textured, their parts),
    /// then with shadow slots the slots' factors, then with an occlusion map
    /// the ambient parts. The vertex colour multiplies K_A and K_D: the lit
    /// vertex colour is interpolated. A metallic-roughness material is lit
    /// with its reflectivities at the vertex's texel (`uv`), the diffuse
    /// texture's there and the vertex colour in a metal's `F0`.
    fn varyings(&self, position: Vec3, normal: Vec3, color: Vec4, uv: Vec2) -> Vec<f32> {
        // The diffuse texel at the vertex only reaches a metal's F0 (it
        // multiplies K_A and K_D per pixel), so only a metallic-roughness
        // material reads it here, as the vertex stage does.
        let diffuse = match (self.m.texture, &self.scene.meshes[self.object.mesh].uvs) {
            (Some(t), Some(_)) if self.m.metallic_roughness.is_some() => {
                self.scene.textures[t].sample4(uv).xyz()
            }
            _ => Vec3::ONE,
        };
        let material_of = |front: bool| {
            self.scene
                .material_at(self.object, uv, diffuse, color.xyz(), front)
                .material
        };
        let material = &material_of(true);
        let back_material = &material_of(false);
        // The back face only differs with two-sided lighting.
        let tint = self
            .scene
            .working(self.m.vertex_color_mode.tint(color.xyz()));
        let tinted = |mut t: ShadedTerms| {
            t.ambient_diffuse *= tint;
            t.ambient *= tint;
            t
        };
        let front = tinted(self.terms(material, position, normal, true));
        let back = if self.scene.lighting.two_sided {
            tinted(self.terms(back_material, position, normal, false))
        } else {
            front
        };
        // With an occlusion map the ambient part is clamped apart
        // and sent apart (the map scales it per pixel).
        let occluded = self.textured && self.m.occlusion_texture.is_some();
        // The colour control's terms the texture multiplies (and no map of
        // their own) are clamped with the ambient and diffuse part.
        let folded = |t: ShadedTerms| match self.m.texture {
            Some(_) => t.folded(
                self.m.color_control,
                self.m.emissive_texture.is_some(),
                self.m.specular_texture.is_some(),
            ),
            None => t,
        };
        let clamped = |t: ShadedTerms| {
            let t = folded(t);
            if occluded {
                t.clamped_apart()
            } else {
                t.clamped()
            }
        };
        let mut values: Vec<f32> = if self.textured {
            let (f, b) = (clamped(front), clamped(back));
            [
                f.ambient_diffuse,
                f.emissive,
                f.specular,
                b.ambient_diffuse,
                b.emissive,
                b.specular,
            ]
            .iter()
            .flat_map(|c| c.to_array())
            .collect()
        } else {
            let lit = |t: ShadedTerms| t.combine(Texels::NONE).clamp(Vec3::ZERO, Vec3::ONE);
            [lit(front), lit(back)]
                .iter()
                .flat_map(|c| c.to_array())
                .collect()
        };
        if !self.slots.is_empty() {
            let front = self.factors(material, position, normal, true);
            let back = if self.scene.lighting.two_sided {
                self.factors(back_material, position, normal, false)
            } else {
                front
            };
            values.resize(SLOT_VARYINGS, 0.0);
            for f in [front, back] {
                values.extend(f.diffuse);
                values.extend(f.specular);
            }
        }
        if occluded {
            values.resize(AMBIENT_VARYINGS, 0.0);
            let (f, b) = (clamped(front), clamped(back));
            values.extend(f.ambient.to_array());
            values.extend(b.ambient.to_array());
        }
        values
    }
}

/// The point between `a` and `b` at `t` in clip space, with its varyings as
/// a GPU clips them: linearly in clip space. The screen-linear varyings are
/// sent as `value * w` (as the shader does), so their value at the new
/// vertex is `lerp(value * w) / lerp(w)`.
fn lerp_vertex(a: &ClipVertex, b: &ClipVertex, t: f32) -> ClipVertex {
    let clip = a.clip.lerp(b.clip, t);
    let mut out = ClipVertex {
        clip,
        linear: [0.0; MAX_VARYINGS],
        perspective: [0.0; MAX_VARYINGS],
    };
    for i in 0..MAX_VARYINGS {
        let weighted =
            a.linear[i] * a.clip.w + (b.linear[i] * b.clip.w - a.linear[i] * a.clip.w) * t;
        out.linear[i] = weighted / clip.w;
        out.perspective[i] = a.perspective[i] + (b.perspective[i] - a.perspective[i]) * t;
    }
    out
}

/// Clips a polygon against the plane `distance(v) >= 0` (Sutherland–Hodgman).
fn clip_against(polygon: Vec<ClipVertex>, distance: impl Fn(Vec4) -> f32) -> Vec<ClipVertex> {
    let mut out = Vec::with_capacity(polygon.len() + 1);
    for i in 0..polygon.len() {
        let (a, b) = (&polygon[i], &polygon[(i + 1) % polygon.len()]);
        let (da, db) = (distance(a.clip), distance(b.clip));
        if da >= 0.0 {
            out.push(*a);
        }
        if (da >= 0.0) != (db >= 0.0) {
            out.push(lerp_vertex(a, b, da / (da - db)));
        }
    }
    out
}

/// Clips a triangle against the near plane (`w >= near`, Bevy's reverse-Z
/// clip volume) and the guard band.
fn clip(vertices: [ClipVertex; 3], near: f32) -> Vec<ClipVertex> {
    let mut polygon = vertices.to_vec();
    polygon = clip_against(polygon, |c| c.w - near);
    for (axis, sign) in [(0, 1.0), (0, -1.0), (1, 1.0), (1, -1.0)] {
        if polygon.is_empty() {
            break;
        }
        polygon = clip_against(polygon, |c| GUARD_BAND * c.w - sign * c[axis]);
    }
    polygon
}

/// A clipped vertex on screen: the viewport transform, snapped.
fn to_screen(v: &ClipVertex, width: u32, height: u32) -> ScreenVertex {
    let inv_w = 1.0 / v.clip.w;
    let ndc = v.clip.xyz() * inv_w;
    let x = (ndc.x as f64 + 1.0) * 0.5 * width as f64;
    let y = (1.0 - ndc.y as f64) * 0.5 * height as f64;
    let fixed = [(x * SUBPIXEL).round() as i64, (y * SUBPIXEL).round() as i64];
    let mut perspective = v.perspective;
    for value in &mut perspective {
        *value *= inv_w;
    }
    ScreenVertex {
        screen: Vec2::new(
            (fixed[0] as f64 / SUBPIXEL) as f32,
            (fixed[1] as f64 / SUBPIXEL) as f32,
        ),
        fixed,
        depth: ndc.z,
        inv_w,
        linear: v.linear,
        perspective,
    }
}

/// Every triangle of the scene, through the vertex stage, clipping and the
/// viewport, culled as Bevy's pipeline culls.
fn setup(scene: &RasterScene) -> Vec<ScreenTriangle> {
    let clip_from_world = scene.camera.clip_from_world();
    let (width, height) = (scene.camera.width, scene.camera.height);
    let mut triangles = Vec::new();
    for (o, object) in scene.objects.iter().enumerate() {
        let mesh = &scene.meshes[object.mesh];
        for t in 0..mesh.indices.len() / 3 {
            let Some((vertices, face_normal, flat_position, flat_vertex_color, layout)) =
                vertex_stage(scene, object, t, clip_from_world)
            else {
                continue;
            };
            let polygon = clip(vertices, scene.camera.near);
            if polygon.len() < 3 {
                continue;
            }
            let on_screen: Vec<ScreenVertex> = polygon
                .iter()
                .map(|v| to_screen(v, width, height))
                .collect();
            // A fan; every piece has the winding of the whole (y down on
            // screen: counter-clockwise in NDC is a negative area here).
            for k in 1..on_screen.len() - 1 {
                let tri = [on_screen[0], on_screen[k], on_screen[k + 1]];
                let area = cross_fixed(tri[0].fixed, tri[1].fixed, tri[2].fixed);
                if area == 0 {
                    continue;
                }
                let front_facing = area < 0;
                if !front_facing && !object.material.double_sided {
                    continue;
                }
                let m = &object
                    .material
                    .for_face(front_facing, scene.lighting.two_sided);
                let constant = m.shading == ShadingMode::Flat
                    && m.metallic_roughness.is_none()
                    && !(has_maps(m) || m.alpha_cutoff.is_some() || scene.shadows_on(object));
                let flat_color = constant.then(|| {
                    let point = SurfacePoint {
                        position: flat_position,
                        normal: face_normal,
                        front_facing,
                    };
                    let color = flat_vertex_color.xyz();
                    let tint = scene.working(m.vertex_color_mode.tint(color));
                    let lit = RasterMaterial {
                        material: if scene.colored(object) {
                            m.vertex_color_mode.apply(&m.material, scene.working(color))
                        } else {
                            m.material
                        },
                        ..*m
                    };
                    scene.lit_color(&lit, &point, Texels::diffuse(tint), None)
                });
                let top = tri.iter().map(|v| v.screen.y).fold(f32::MAX, f32::min);
                let bottom = tri.iter().map(|v| v.screen.y).fold(f32::MIN, f32::max);
                let rows = (
                    (top - 0.5).ceil().max(0.0) as u32,
                    ((bottom - 0.5).ceil().max(0.0) as u32).min(height),
                );
                triangles.push(ScreenTriangle {
                    vertices: tri,
                    object: o,
                    triangle: t,
                    front_facing,
                    layout,
                    face_normal,
                    flat_position,
                    flat_vertex_color,
                    flat_color,
                    rows,
                });
            }
        }
    }
    // The blended objects after every opaque one (whose order stays), back
    // to front by their sort centres' view-space z (Bevy's Transparent3d
    // phase: ascending, stable); a mesh's triangles in their order.
    let view_from_world = scene.camera.world_from_view.inverse();
    let view_z = |t: &ScreenTriangle| {
        let object = &scene.objects[t.object];
        object
            .material
            .blend
            .map(|_| view_from_world.transform_point3(object.sort_center).z)
    };
    triangles.sort_by(|a, b| match (view_z(a), view_z(b)) {
        (None, None) => core::cmp::Ordering::Equal,
        (None, Some(_)) => core::cmp::Ordering::Less,
        (Some(_), None) => core::cmp::Ordering::Greater,
        (Some(za), Some(zb)) => za.total_cmp(&zb),
    });
    triangles
}

/// `(b - a) x (c - a)` in fixed point.
fn cross_fixed(a: [i64; 2], b: [i64; 2], c: [i64; 2]) -> i64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// Where an edge crosses a scan line, and the values there.
#[derive(Debug, Clone, Copy)]
struct Crossing {
    /// The edge's end vertices (indices into the triangle), upper first.
    edge: (usize, usize),
    /// `x4` (or `x5`): the intersection, pixels.
    x: f64,
    /// The weight of the upper vertex: `(y - y_lower) / (y_upper - y_lower)`.
    weight: f64,
    /// The values interpolated along the edge.
    depth: f32,
    inv_w: f32,
    linear: [f32; MAX_VARYINGS],
    perspective: [f32; MAX_VARYINGS],
}

/// The edge `i -> j` of `tri` if it crosses the scan line through pixel
/// centres `yc` (in 1/256 pixel): the upper end included, the lower
/// excluded. Horizontal edges never cross.
fn crossing(tri: &ScreenTriangle, i: usize, j: usize, yc: i64) -> Option<Crossing> {
    let (a, b) = (&tri.vertices[i], &tri.vertices[j]);
    let (upper, lower, ui, li) = if a.fixed[1] < b.fixed[1] {
        (a, b, i, j)
    } else {
        (b, a, j, i)
    };
    if !(upper.fixed[1] <= yc && yc < lower.fixed[1]) {
        return None;
    }
    // The slides' edge interpolation: I4 = (y4 - y2)/(y1 - y2) I1 + (y1 - y4)/(y1 - y2) I2,
    // with 1 the upper vertex and 2 the lower.
    let weight = (yc - lower.fixed[1]) as f64 / (upper.fixed[1] - lower.fixed[1]) as f64;
    let lerp = |u: f32, l: f32| (weight * u as f64 + (1.0 - weight) * l as f64) as f32;
    let x = weight * upper.fixed[0] as f64 + (1.0 - weight) * lower.fixed[0] as f64;
    let mut linear = [0.0; MAX_VARYINGS];
    let mut perspective = [0.0; MAX_VARYINGS];
    for k in 0..MAX_VARYINGS {
        linear[k] = lerp(upper.linear[k], lower.linear[k]);
        perspective[k] = lerp(upper.perspective[k], lower.perspective[k]);
    }
    Some(Crossing {
        edge: (ui, li),
        x: x / SUBPIXEL,
        weight,
        depth: lerp(upper.depth, lower.depth),
        inv_w: lerp(upper.inv_w, lower.inv_w),
        linear,
        perspective,
    })
}

/// Whether the pixel centre `xc` (1/256 pixel) lies right of the edge
/// `i -> j` at the scan line `yc`, or on it (`inclusive`), decided exactly.
fn right_of(tri: &ScreenTriangle, edge: (usize, usize), xc: i64, yc: i64, inclusive: bool) -> bool {
    let (a, b) = (tri.vertices[edge.0].fixed, tri.vertices[edge.1].fixed);
    // The edge's x at yc is a.x + (yc - a.y)(b.x - a.x)/(b.y - a.y); compare
    // (xc - a.x)(b.y - a.y) with (yc - a.y)(b.x - a.x), minding the sign.
    let dy = b[1] - a[1];
    let lhs = (xc - a[0]) as i128 * dy as i128;
    let rhs = (yc - a[1]) as i128 * (b[0] - a[0]) as i128;
    let (lhs, rhs) = if dy > 0 { (lhs, rhs) } else { (-lhs, -rhs) };
    if inclusive { lhs >= rhs } else { lhs > rhs }
}

/// What one pixel of one triangle gets: its depth and its varyings, and how
/// they were found (for [`trace`]).
#[derive(Debug, Clone, Copy)]
struct Fragment {
    depth: f32,
    inv_w: f32,
    linear: [f32; MAX_VARYINGS],
    perspective: [f32; MAX_VARYINGS],
    left: Crossing,
    right: Crossing,
    /// `(xp - x4) / (x5 - x4)`.
    along: f64,
}

impl Fragment {
    /// A perspective-correct varying.
    fn perspective(&self, k: usize) -> f32 {
        self.perspective[k] / self.inv_w
    }

    fn vec3_perspective(&self, k: usize) -> Vec3 {
        Vec3::new(
            self.perspective(k),
            self.perspective(k + 1),
            self.perspective(k + 2),
        )
    }

    /// The shading varying number `k` (normal, tangent, colours).
    fn shading_value(&self, layout: Layout, k: usize) -> f32 {
        if layout.shading_linear {
            self.linear[k]
        } else {
            self.perspective(SHADING_PERSPECTIVE + k)
        }
    }

    /// A shading varyings' vector (normal or colour number `n`).
    fn shading(&self, layout: Layout, n: usize) -> Vec3 {
        Vec3::from_array([0, 1, 2].map(|i| self.shading_value(layout, 3 * n + i)))
    }

    /// Phong shading's interpolated tangent.
    fn tangent(&self, layout: Layout) -> Vec4 {
        Vec4::from_array([3, 4, 5, 6].map(|i| self.shading_value(layout, i)))
    }
}

/// The pixels of `tri` on row `y`: for each, its column and fragment.
fn walk_row(tri: &ScreenTriangle, y: u32, mut visit: impl FnMut(u32, Fragment), width: u32) {
    let yc = ((y as f64 + 0.5) * SUBPIXEL) as i64;
    let mut crossings = [(0, 1), (1, 2), (2, 0)]
        .into_iter()
        .filter_map(|(i, j)| crossing(tri, i, j, yc));
    let (Some(a), Some(b)) = (crossings.next(), crossings.next()) else {
        return;
    };
    // Left and right: which edge is left is decided by the third vertex's
    // side; the float x's order is the same except where they meet.
    let (left, right) = if a.x < b.x || (a.x == b.x && a.edge.1 == b.edge.1) {
        (a, b)
    } else {
        (b, a)
    };
    let first = ((left.x - 0.5).floor().max(0.0) as u32).min(width);
    let last = ((right.x + 0.5).ceil().max(0.0) as u32).min(width);
    let span = right.x - left.x;
    for x in first..last {
        let xc = ((x as f64 + 0.5) * SUBPIXEL) as i64;
        // In the span: on or right of the left edge, strictly left of the right.
        if !right_of(tri, left.edge, xc, yc, true) || right_of(tri, right.edge, xc, yc, true) {
            continue;
        }
        // Along the scan line: Ip = (x5 - xp)/(x5 - x4) I4 + (xp - x4)/(x5 - x4) I5.
        let along = if span.abs() < 1e-12 {
            0.0
        } else {
            (x as f64 + 0.5 - left.x) / span
        };
        let lerp = |l: f32, r: f32| ((1.0 - along) * l as f64 + along * r as f64) as f32;
        let mut linear = [0.0; MAX_VARYINGS];
        let mut perspective = [0.0; MAX_VARYINGS];
        for k in 0..MAX_VARYINGS {
            linear[k] = lerp(left.linear[k], right.linear[k]);
            perspective[k] = lerp(left.perspective[k], right.perspective[k]);
        }
        visit(
            x,
            Fragment {
                depth: lerp(left.depth, right.depth),
                inv_w: lerp(left.inv_w, right.inv_w),
                linear,
                perspective,
                left,
                right,
                along,
            },
        );
    }
}

/// The shadow slots a Gouraud vertex of `object` sends factors for: the
/// first [`VERTEX_SHADOW_SLOTS`] shadow-casting lights, where shadows fall
/// on it in RGBA mode without a debug view (none otherwise: every light is
/// in the vertex's colour).
fn gouraud_shadow_slots(scene: &RasterScene, object: &RasterObject) -> Vec<usize> {
    if scene.shadows_on(object) && scene.palette.is_none() && scene.debug_view == DebugView::Off {
        vertex_shadow_slots(&scene.lights)
    } else {
        Vec::new()
    }
}

/// Whether a material has any texture map that multiplies a part of the
/// equation.
fn has_maps(m: &RasterMaterial) -> bool {
    m.texture.is_some()
        || m.emissive_texture.is_some()
        || m.specular_texture.is_some()
        || m.occlusion_texture.is_some()
}

/// The vertex colour at a fragment of `tri`: the first vertex's in flat
/// shading, else interpolated as the shading values are (white where the
/// object's vertex colours are not used).
fn fragment_vertex_color(scene: &RasterScene, tri: &ScreenTriangle, f: &Fragment) -> Vec4 {
    let object = &scene.objects[tri.object];
    if !scene.colored(object) {
        Vec4::ONE
    } else if object.material.shading == ShadingMode::Flat {
        tri.flat_vertex_color
    } else {
        Vec4::from_array([0, 1, 2, 3].map(|i| f.shading_value(tri.layout, COLOR_VARYINGS + i)))
    }
}

/// The colour of a fragment of `tri`, before the output encoding, and its
/// alpha; `None` where alpha masking discards it.
fn fragment_color(scene: &RasterScene, tri: &ScreenTriangle, f: &Fragment) -> Option<(Vec3, f32)> {
    let object = &scene.objects[tri.object];
    let m = &object.material;
    let mesh = &scene.meshes[object.mesh];
    let uv = Vec2::new(f.perspective(UV), f.perspective(UV + 1));
    let sample = |texture: Option<usize>| -> Option<Vec4> {
        mesh.uvs.as_ref()?;
        Some(scene.textures[texture?].sample4(uv))
    };
    // The occlusion map on the second UV set where the material says so and
    // the mesh has one (else the first, as the shader does).
    let occlusion = if m.occlusion_uv_b && mesh.uvs_b.is_some() && mesh.uvs.is_some() {
        let uv_b = Vec2::new(f.perspective(UV_B), f.perspective(UV_B + 1));
        m.occlusion_texture.map(|t| scene.textures[t].sample4(uv_b))
    } else {
        sample(m.occlusion_texture)
    };
    // As the equation uses them: in display space, sRGB-encoded.
    let working = |texel: Vec3| scene.working(texel);
    let vertex_color = fragment_vertex_color(scene, tri, f);
    let diffuse = sample(m.texture);
    let alpha = if scene.colored(object) {
        m.vertex_color_mode.alpha(m.alpha, vertex_color.w)
    } else {
        m.alpha
    } * diffuse.map_or(1.0, |d| d.w);
    if m.alpha_cutoff.is_some_and(|cutoff| alpha < cutoff) {
        return None;
    }
    // Per fragment, the vertex colour times the diffuse texel (Gouraud has
    // it in its vertex colours already).
    let diffuse_tint = if m.shading == ShadingMode::Gouraud {
        Vec3::ONE
    } else {
        m.vertex_color_mode.tint(vertex_color.xyz())
    };
    let texels = Texels {
        diffuse: working(diffuse.map_or(Vec3::ONE, |d| d.xyz()) * diffuse_tint),
        emissive: working(sample(m.emissive_texture).map_or(Vec3::ONE, |t| t.xyz())),
        specular: working(sample(m.specular_texture).map_or(Vec3::ONE, |t| t.xyz())),
        // A factor, not a colour: as sampled in either colour space.
        occlusion: occlusion.map_or(1.0, |t| {
            bevy_phong::reference::occlusion_factor(t.x, m.occlusion_strength)
        }),
    };
    // The colour control: the texture's own texel (without the vertex
    // colour) also multiplies the terms its rule gives it.
    let texels = m
        .color_control
        .texels(texels, working(diffuse.map_or(Vec3::ONE, |d| d.xyz())));
    let here = scene.material_at(
        object,
        uv,
        diffuse.map_or(Vec3::ONE, |d| d.xyz()),
        vertex_color.xyz(),
        tri.front_facing,
    );
    let front = tri.front_facing;
    // Where shadow rays start: this pixel's point, off its face.
    let position = f.vec3_perspective(POSITION);
    let site = scene
        .shadows_on(object)
        .then_some((position, tri.face_normal));
    let lit = match m.shading {
        ShadingMode::Flat => tri.flat_color.unwrap_or_else(|| {
            let point = SurfacePoint {
                position: tri.flat_position,
                normal: tri.face_normal,
                front_facing: front,
            };
            scene.lit_color(&here, &point, texels, site)
        }),
        ShadingMode::Gouraud if scene.debug_view == DebugView::Visibility && site.is_some() => {
            // The visibility view, per pixel (the vertex saw no shadow).
            let point = SurfacePoint {
                position,
                normal: tri.face_normal,
                front_facing: front,
            };
            scene.lit_color(m, &point, Texels::NONE, site)
        }
        ShadingMode::Gouraud if scene.debug_view != DebugView::Off => {
            f.shading(tri.layout, if front { 0 } else { 1 })
        }
        ShadingMode::Gouraud if scene.palette.is_some() => {
            let index = f.shading(tri.layout, if front { 0 } else { 1 }).x;
            palette_color(scene.palette.as_deref().unwrap_or_default(), index)
        }
        ShadingMode::Gouraud => {
            // What the shadow slots' lights bring here, scaled by S.
            let slots = gouraud_shadow_slots(scene, object);
            let slot = (!slots.is_empty()).then(|| {
                let at = SLOT_VARYINGS + if front { 0 } else { 2 * VERTEX_SHADOW_SLOTS };
                let mut factors = SlotFactors::default();
                for k in 0..VERTEX_SHADOW_SLOTS {
                    factors.diffuse[k] = f.shading_value(tri.layout, at + k);
                    factors.specular[k] = f.shading_value(tri.layout, at + VERTEX_SHADOW_SLOTS + k);
                }
                let mut s = [1.0; VERTEX_SHADOW_SLOTS];
                for (k, &i) in slots.iter().enumerate() {
                    s[k] = scene.visibility(&scene.lights[i], position, tri.face_normal);
                }
                let mut terms = slot_terms(
                    &here.material,
                    &scene.lights,
                    &scene.lighting.toggles,
                    &slots,
                    &factors,
                    s,
                );
                terms.ambient_diffuse *= working(m.vertex_color_mode.tint(vertex_color.xyz()));
                terms
            });
            if has_maps(m) && mesh.uvs.is_some() {
                let base = if front { 0 } else { 3 };
                let ambient = if m.occlusion_texture.is_some() {
                    let at = AMBIENT_VARYINGS + if front { 0 } else { 3 };
                    Vec3::from_array([0, 1, 2].map(|i| f.shading_value(tri.layout, at + i)))
                } else {
                    Vec3::ZERO
                };
                let mut terms = ShadedTerms {
                    ambient_diffuse: f.shading(tri.layout, base),
                    ambient,
                    emissive: f.shading(tri.layout, base + 1),
                    specular: f.shading(tri.layout, base + 2),
                };
                if let Some(slot) = slot {
                    terms.ambient_diffuse += slot.ambient_diffuse;
                    terms.specular += slot.specular;
                }
                bevy_phong::reference::gouraud_textured_color(terms, texels)
            } else {
                let color = f.shading(tri.layout, if front { 0 } else { 1 });
                match slot {
                    Some(slot) => {
                        (color + slot.ambient_diffuse + slot.specular).clamp(Vec3::ZERO, Vec3::ONE)
                    }
                    None => color,
                }
            }
        }
        ShadingMode::Phong => {
            let mut normal = if mesh.normals.is_some() {
                f.shading(tri.layout, 0)
            } else {
                tri.face_normal
            };
            if mesh.normals.is_some()
                && mesh.tangents.is_some()
                && scene.palette.is_none()
                && let Some(map) = sample(m.normal_map)
            {
                normal =
                    bevy_phong::reference::mapped_normal(normal, f.tangent(tri.layout), map.xyz());
            }
            let point = SurfacePoint {
                position,
                normal,
                front_facing: front,
            };
            scene.lit_color(&here, &point, texels, site)
        }
    };
    // Colour-index mode and the debug views take the alpha as 1.
    let alpha = if scene.debug_view != DebugView::Off || scene.palette.is_some() {
        1.0
    } else {
        alpha.clamp(0.0, 1.0)
    };
    if scene.debug_view != DebugView::Off {
        return Some((lit, alpha));
    }
    let fogged = match &scene.fog {
        Some(fog) => apply_fog(
            lit,
            fog,
            f.vec3_perspective(POSITION).distance(scene.camera.eye()),
        ),
        None => lit,
    };
    Some((fogged, alpha))
}

/// The bytes a blended fragment leaves over `dst`, as the GPU's blend state
/// for `blend` gives them on an sRGB target: the fragment's colour `c` as
/// written to the target (linear; in display space `Srgba::gamma_function(c)`,
/// which the target encodes back), the stored bytes decoded to linear, the
/// blend computed there and encoded to bytes again (Bevy's blend states:
/// `Alpha` `a s + (1 - a) d`, `Premultiplied` `s + (1 - a) d`, `Add`
/// `a s + d`, `Multiply` `d (a s) + (1 - a) d`).
fn blended(
    dst: [u8; 4],
    c: Vec3,
    alpha: f32,
    blend: bevy_phong::PhongBlend,
    display: bool,
) -> [u8; 4] {
    use bevy_phong::PhongBlend;
    let s = if display {
        c.map(Srgba::gamma_function)
    } else {
        c
    };
    let d = Vec3::new(
        Srgba::gamma_function(f32::from(dst[0]) / 255.0),
        Srgba::gamma_function(f32::from(dst[1]) / 255.0),
        Srgba::gamma_function(f32::from(dst[2]) / 255.0),
    );
    let a = alpha;
    let r = match blend {
        PhongBlend::Alpha => s * a + d * (1.0 - a),
        PhongBlend::Premultiplied => s + d * (1.0 - a),
        PhongBlend::Add => s * a + d,
        PhongBlend::Multiply => d * (s * a) + d * (1.0 - a),
    };
    let byte = |v: f32| (Srgba::gamma_function_inverse(v.clamp(0.0, 1.0)) * 255.0).round() as u8;
    [byte(r.x), byte(r.y), byte(r.z), dst[3]]
}

/// Renders `scene` with `threads` threads (rows shared out in bands).
pub fn render(scene: &RasterScene, threads: usize) -> RasterImage {
    let (width, height) = (scene.camera.width, scene.camera.height);
    let triangles = setup(scene);
    let mut pixels = vec![scene.clear; (width * height) as usize];
    let threads = threads.clamp(1, height.max(1) as usize);
    let band = (height as usize).div_ceil(threads).max(1);
    std::thread::scope(|s| {
        for (b, rows) in pixels.chunks_mut(band * width as usize).enumerate() {
            let triangles = &triangles;
            s.spawn(move || {
                let y0 = (b * band) as u32;
                let y1 = y0 + (rows.len() / width as usize) as u32;
                let mut depth = vec![0.0f32; rows.len()];
                for tri in triangles {
                    let (from, to) = (tri.rows.0.max(y0), tri.rows.1.min(y1));
                    for y in from..to {
                        let row = ((y - y0) * width) as usize;
                        walk_row(
                            tri,
                            y,
                            |x, f| {
                                let at = row + x as usize;
                                // Bevy's reverse Z: nearer is greater; the
                                // depth buffer is cleared to 0.
                                if f.depth >= depth[at]
                                    && f.depth <= 1.0
                                    && let Some((c, alpha)) = fragment_color(scene, tri, &f)
                                {
                                    let blend = scene.objects[tri.object].material.blend;
                                    rows[at] = match blend {
                                        // Opaque: the depth written.
                                        None => {
                                            depth[at] = f.depth;
                                            let byte = |i: usize| {
                                                output_byte(c[i], scene.writes_display())
                                            };
                                            [byte(0), byte(1), byte(2), 255]
                                        }
                                        Some(blend) => blended(
                                            rows[at],
                                            c,
                                            alpha,
                                            blend,
                                            scene.writes_display(),
                                        ),
                                    };
                                }
                            },
                            width,
                        );
                    }
                }
            });
        }
    });
    RasterImage {
        width,
        height,
        pixels,
    }
}

/// One pixel, explained: which triangle covers it, the scan line's walk and
/// the equation.
#[derive(Debug, Clone, PartialEq)]
pub struct PixelTrace {
    /// The pixel.
    pub pixel: (u32, u32),
    /// The object (index into [`RasterScene::objects`]) and its mesh's
    /// triangle.
    pub object: usize,
    /// The triangle of the object's mesh.
    pub triangle: usize,
    /// How it is shaded.
    pub shading: ShadingMode,
    /// Whether its front is seen.
    pub front_facing: bool,
    /// The triangle's vertices on screen (after clipping: a piece of it).
    pub screen: [Vec2; 3],
    /// The scan line, `y` of the pixel centre.
    pub scan_line: f32,
    /// Left and right intersections `x4`, `x5`, each with the edge (vertex
    /// numbers 1 to 3 of [`screen`](Self::screen)) and the weight of its
    /// upper end.
    pub intersections: [(f32, (usize, usize), f32); 2],
    /// What is interpolated (`I` Gouraud colours, `N` Phong normals) at the
    /// three vertices, the two intersections (`I4`, `I5`) and the pixel (`Ip`).
    pub values: Option<([Vec3; 3], Vec3, Vec3, Vec3)>,
    /// `(xp - x4) / (x5 - x4)`.
    pub along: f32,
    /// The equation at the pixel (Phong), at the first vertex (flat), or at
    /// each vertex (Gouraud); in Phong and flat shading with each
    /// shadow-casting light's `S` at the pixel, which scales its direct
    /// terms there, so that the terms add up to the colour (a Gouraud
    /// vertex sees no shadow: `S` is looked up per pixel for the shadow
    /// slots).
    pub equations: Vec<Explanation>,
    /// Each shadow-casting light (its index in [`RasterScene::lights`])
    /// and whether it reaches the pixel's point, by a shadow ray: what
    /// blocks it (the object's name, the triangle) or lit. Empty where no
    /// shadow falls (no caster, the toggle off, the object receives none).
    pub shadows: Vec<(usize, ShadowRay, Option<String>)>,
    /// The colour written.
    pub color: Vec3,
    /// Its bytes.
    pub bytes: [u8; 4],
}

/// The nearest triangle at pixel `(x, y)`, walked as [`render`] walks it.
/// `None` where no triangle covers it.
pub fn trace(scene: &RasterScene, x: u32, y: u32) -> Option<PixelTrace> {
    let triangles = setup(scene);
    let mut best: Option<(&ScreenTriangle, Fragment)> = None;
    for tri in &triangles {
        if y < tri.rows.0 || y >= tri.rows.1 {
            continue;
        }
        walk_row(
            tri,
            y,
            |px, f| {
                if px == x
                    && f.depth <= 1.0
                    && best.as_ref().is_none_or(|(_, b)| f.depth >= b.depth)
                    && fragment_color(scene, tri, &f).is_some()
                {
                    best = Some((tri, f));
                }
            },
            scene.camera.width,
        );
    }
    let (tri, f) = best?;
    let object = &scene.objects[tri.object];
    let m = &object.material;
    let (color, _) = fragment_color(scene, tri, &f).expect("a fragment that is drawn");
    let viewer = scene.viewer_of(m);
    let layout = tri.layout;
    let vertex = |k: usize| -> Vec3 {
        let v = &tri.vertices[k];
        if layout.shading_linear {
            Vec3::from_slice(&v.linear[0..3])
        } else {
            Vec3::from_slice(&v.perspective[SHADING_PERSPECTIVE..SHADING_PERSPECTIVE + 3]) / v.inv_w
        }
    };
    let at_crossing = |c: &Crossing| -> Vec3 {
        if layout.shading_linear {
            Vec3::from_slice(&c.linear[0..3])
        } else {
            Vec3::from_slice(&c.perspective[SHADING_PERSPECTIVE..SHADING_PERSPECTIVE + 3]) / c.inv_w
        }
    };
    let values = (m.shading != ShadingMode::Flat).then(|| {
        (
            [vertex(0), vertex(1), vertex(2)],
            at_crossing(&f.left),
            at_crossing(&f.right),
            f.shading(layout, 0),
        )
    });
    // The pixel's material (a metallic-roughness one at its texel), and
    // where its shadow rays start (the per-pixel modes look S up there; a
    // Gouraud vertex sees no shadow).
    let uv = Vec2::new(f.perspective(UV), f.perspective(UV + 1));
    let diffuse = match (m.texture, &scene.meshes[object.mesh].uvs) {
        (Some(t), Some(_)) => scene.textures[t].sample4(uv).xyz(),
        _ => Vec3::ONE,
    };
    let here = scene.material_at(
        object,
        uv,
        diffuse,
        fragment_vertex_color(scene, tri, &f).xyz(),
        tri.front_facing,
    );
    let site = scene
        .shadows_on(object)
        .then_some((f.vec3_perspective(POSITION), tri.face_normal));
    let explain_at = |position: Vec3, normal: Vec3, site: Option<(Vec3, Vec3)>| {
        let point = SurfacePoint {
            position,
            normal,
            front_facing: tri.front_facing,
        };
        explain_shadowed(
            &here.material,
            &scene.lights,
            &scene.lighting,
            &point,
            viewer,
            Vec3::ONE,
            |_, light| site.map_or(1.0, |(p, n)| scene.visibility(light, p, n)),
        )
    };
    let equations = match m.shading {
        ShadingMode::Flat => vec![explain_at(tri.flat_position, tri.face_normal, site)],
        ShadingMode::Phong => vec![explain_at(
            f.vec3_perspective(POSITION),
            f.shading(layout, 0),
            site,
        )],
        ShadingMode::Gouraud => (0..3)
            .map(|k| {
                // The vertex's world position and normal, as the vertex stage had them.
                let v = &tri.vertices[k];
                let position = Vec3::from_slice(&v.perspective[POSITION..POSITION + 3]) / v.inv_w;
                let mesh = &scene.meshes[object.mesh];
                let t = tri.triangle;
                let normal = mesh
                    .normals
                    .as_ref()
                    .and_then(|n| n.get(mesh.indices[3 * t + k] as usize).copied())
                    .map_or(Vec3::ZERO, |n| {
                        (Mat3::from_mat4(object.world_from_local)
                            .inverse()
                            .transpose()
                            * n)
                            .normalize_or_zero()
                    });
                explain_at(position, normal, None)
            })
            .collect(),
    };
    let byte = |i: usize| output_byte(color[i], scene.writes_display());
    let position = f.vec3_perspective(POSITION);
    let shadows = if scene.shadows_on(object) {
        scene
            .lights
            .iter()
            .enumerate()
            .filter(|(_, l)| l.shadows)
            .map(|(i, light)| {
                let v = scene.occluders.visibility(light, position, tri.face_normal);
                let name = match v {
                    ShadowRay::Shadowed { occluder, .. } => {
                        scene.occluder_names.get(occluder.object as usize).cloned()
                    }
                    ShadowRay::Lit => None,
                };
                (i, v, name)
            })
            .collect()
    } else {
        Vec::new()
    };
    Some(PixelTrace {
        pixel: (x, y),
        object: tri.object,
        triangle: tri.triangle,
        shading: m.shading,
        front_facing: tri.front_facing,
        screen: tri.vertices.map(|v| v.screen),
        scan_line: y as f32 + 0.5,
        intersections: [
            (
                f.left.x as f32,
                (f.left.edge.0 + 1, f.left.edge.1 + 1),
                f.left.weight as f32,
            ),
            (
                f.right.x as f32,
                (f.right.edge.0 + 1, f.right.edge.1 + 1),
                f.right.weight as f32,
            ),
        ],
        values,
        along: f.along as f32,
        equations,
        shadows,
        color,
        bytes: [byte(0), byte(1), byte(2), 255],
    })
}

impl fmt::Display for PixelTrace {
    /// The lecture's worked example with this pixel's numbers.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (x, y) = self.pixel;
        writeln!(
            f,
            "pixel ({x}, {y}): object {}, triangle {} ({} shading, {} face)",
            self.object,
            self.triangle,
            self.shading.label(),
            if self.front_facing { "front" } else { "back" }
        )?;
        for (k, s) in self.screen.iter().enumerate() {
            writeln!(
                f,
                "  vertex {}: (x{0}, y{0}) = ({:.3}, {:.3})",
                k + 1,
                s.x,
                s.y
            )?;
        }
        let [(x4, e4, w4), (x5, e5, w5)] = self.intersections;
        writeln!(f, "scan line y = {:.1}", self.scan_line)?;
        writeln!(
            f,
            "  x4 = {x4:.3} on edge {}-{} (weight of vertex {}: {w4:.4}),  x5 = {x5:.3} on edge {}-{} (weight of vertex {}: {w5:.4})",
            e4.0, e4.1, e4.0, e5.0, e5.1, e5.0
        )?;
        let name = match self.shading {
            ShadingMode::Gouraud => "I",
            _ => "N",
        };
        if let Some((vertices, at4, at5, at_p)) = &self.values {
            for (k, v) in vertices.iter().enumerate() {
                writeln!(f, "  {name}{} = {}", k + 1, Rgb(*v))?;
            }
            writeln!(f, "  {name}4 = {}  {name}5 = {}", Rgb(*at4), Rgb(*at5))?;
            writeln!(
                f,
                "  {name}p = (x5 - xp)/(x5 - x4) {name}4 + (xp - x4)/(x5 - x4) {name}5 = {:.4} {name}4 + {:.4} {name}5 = {}",
                1.0 - self.along,
                self.along,
                Rgb(*at_p)
            )?;
        }
        match self.shading {
            ShadingMode::Flat => writeln!(
                f,
                "flat: the equation once, at vertex 1 with the face normal:"
            )?,
            ShadingMode::Gouraud => writeln!(
                f,
                "Gouraud: the equation at each vertex (I1, I2, I3 above):"
            )?,
            ShadingMode::Phong => {
                writeln!(f, "Phong: the equation at the pixel with Np renormalized:")?
            }
        }
        for e in &self.equations {
            writeln!(f, "{e}")?;
        }
        for (light, visibility, name) in &self.shadows {
            match visibility {
                ShadowRay::Lit => writeln!(f, "shadow ray to light {light}: lit (S = 1)")?,
                ShadowRay::Shadowed { occluder, distance } => writeln!(
                    f,
                    "shadow ray to light {light}: blocked by {}, triangle {}, {distance:.3} from the point (S = 0)",
                    name.as_deref().unwrap_or("an object"),
                    occluder.triangle
                )?,
            }
        }
        write!(
            f,
            "colour {} -> bytes ({}, {}, {})",
            Rgb(self.color),
            self.bytes[0],
            self.bytes[1],
            self.bytes[2]
        )
    }
}
