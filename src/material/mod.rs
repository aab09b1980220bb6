//! [`PhongMaterial`]: the surface reflectivities `K_A, K_D, K_S, n` and `I_E`,
//! its pipeline key, and the checks the plugin runs on it.

mod back;
pub(crate) mod checks;
mod key;
mod metallic_roughness;
mod palette_ramp;
mod provoking_vertex;
pub(crate) mod validate;

pub use back::PhongBackMaterial;
pub use key::{PhongMaterialKey, PhongSceneKey};
pub(crate) use key::{
    UnresolvedPhongMaterials, collect_unresolved_phong_materials, extract_phong_scene_key,
    resolve_phong_material_keys, respecialize_on_scene_change,
};
pub use metallic_roughness::PhongMetallicRoughness;
pub use provoking_vertex::{PhongProvokedMesh, with_provoking_vertex_first};
pub(crate) use provoking_vertex::{RotatedMeshes, apply_provoking_vertex};
pub(crate) use validate::{
    drop_failed_textures, drop_oversized_textures, warn_invalid_phong_materials,
};

use bevy::{
    ecs::system::lifetimeless::SRes,
    math::Affine2,
    mesh::{MeshVertexBufferLayoutRef, UvChannel},
    pbr::{Material, MaterialPipeline, MaterialPipelineKey},
    prelude::*,
    render::{
        render_asset::RenderAssets,
        render_resource::{
            AsBindGroup, AsBindGroupError, BindGroupLayout, BindGroupLayoutEntry,
            RenderPipelineDescriptor, SpecializedMeshPipelineError, UnpreparedBindGroup,
        },
        renderer::RenderDevice,
        storage::{GpuShaderBuffer, ShaderBuffer},
        texture::{FallbackImage, GpuImage},
    },
    shader::{ShaderDefVal, ShaderRef},
};

use crate::{
    reference::{
        self, ShadingMode, SpecularModel, VertexColorMode, color_index::ColorIndices,
        sanitize::Sanitizer,
    },
    render::{
        GpuPhongMaterial, PHONG_LIGHT_GRID_BUFFER, PHONG_LIGHTS_BUFFER, PHONG_PALETTE_BUFFER,
    },
    settings::PhongColorSpace,
    shading::PinnedShading,
};
pub use key::PhongBlend;

/// The alpha below which a blended material (`Blend`, `Premultiplied`,
/// `Add`) casts no shadow: Bevy's `StandardMaterial`'s.
pub const BLEND_SHADOW_CUTOFF: f32 = 0.05;

/// Default shininess exponent `n`.
pub const DEFAULT_SHININESS: f32 = 32.0;

/// The asset path of the material's vertex stage (its output, which the
/// fragment stage reads, is the shader library `bevy_phong::io`).
pub const PHONG_VERTEX_SHADER_PATH: &str = "embedded://bevy_phong/render/shaders/phong_vertex.wgsl";

/// The asset path of the material's fragment stage.
pub const PHONG_FRAGMENT_SHADER_PATH: &str =
    "embedded://bevy_phong/render/shaders/phong_fragment.wgsl";

/// The asset path of the material's prepass fragment shader: what a masked
/// material cuts out casts no shadow and writes no depth.
pub const PHONG_PREPASS_SHADER_PATH: &str =
    "embedded://bevy_phong/render/shaders/phong_prepass.wgsl";

/// A material lit by the classic illumination model:
/// `I = I_E + K_A I_AL + sum [K_D (N.L) I_L + K_S (V.R)^n I_L]`.
///
/// Colours are Bevy [`Color`]s; [`PhongGlobalLighting::color_space`](crate::PhongGlobalLighting::color_space)
/// says whether the equation sees their linear or their display (sRGB-encoded)
/// values. Changing a field re-prepares this material only; lights and
/// toggles never touch material assets.
#[derive(Asset, Reflect, Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[reflect(Default, Debug, Clone, PartialEq)]
// The values of a scene file's material, each default the material's
// (`scene::format`); the maps (handles), the alpha mode and the colour
// indices are the file's own fields.
#[serde(deny_unknown_fields, default)]
pub struct PhongMaterial {
    /// `K_A`, ambient reflectivity. Default `srgb(0.8, 0.8, 0.8)`.
    #[serde(with = "crate::file_values::srgb")]
    pub ambient: Color,
    /// `K_D`, diffuse reflectivity. Default `srgb(0.8, 0.8, 0.8)`.
    #[serde(with = "crate::file_values::srgb")]
    pub diffuse: Color,
    /// `K_S`, specular reflectivity. Default `srgb(0.5, 0.5, 0.5)`.
    #[serde(with = "crate::file_values::srgb")]
    pub specular: Color,
    /// `n`, the shininess exponent, `>= 0`. Default [`DEFAULT_SHININESS`] (32).
    pub shininess: f32,
    /// `I_E`, light the surface emits without any light. Default black.
    #[serde(with = "crate::file_values::srgb")]
    pub emissive: Color,
    /// A texture whose colour multiplies `K_A` and `K_D` (needs UVs on the
    /// mesh). Default `None`. Every map: if its image fails to load, or is
    /// larger than the GPU takes, a warning is logged and the field is reset
    /// to `None` (the mesh is drawn without the map); the image itself is
    /// not removed ([`drop_failed_textures`], [`drop_oversized_textures`]).
    #[serde(skip)]
    pub diffuse_texture: Option<Handle<Image>>,
    /// A tangent-space normal map (mikktspace, as glTF's `normalTexture` and
    /// Bevy's `StandardMaterial::normal_map_texture`), a linear (not sRGB)
    /// image: load it with `ImageLoaderSettings { is_srgb: false, .. }`. It
    /// perturbs the normal in Phong shading only (flat shading uses the face
    /// normal, Gouraud the vertex normals: both are one normal per face or
    /// vertex, which a per-pixel map cannot change). Needs tangents on the
    /// mesh (`Mesh::generate_tangents`; Bevy's glTF loader makes them for
    /// normal-mapped primitives). Default `None`.
    #[serde(skip)]
    pub normal_map: Option<Handle<Image>>,
    /// A texture whose colour multiplies `I_E` (an emissive map, sRGB).
    /// Default `None`.
    #[serde(skip)]
    pub emissive_texture: Option<Handle<Image>>,
    /// A texture whose colour multiplies `K_S` (a specular map, sRGB).
    /// Default `None`.
    #[serde(skip)]
    pub specular_texture: Option<Handle<Image>>,
    /// An ambient-occlusion map (glTF's `occlusionTexture`, three.js's
    /// `aoMap`), a linear (not sRGB) image: its red channel `r` gives the
    /// factor `1 + occlusion_strength (r - 1)`, clamped to `[0, 1]`
    /// ([`reference::occlusion_factor`]), which scales the ambient terms
    /// only (`K_A I_AL` and the lights' ambients), never the direct light;
    /// the factor is the same in either colour space. Phong and flat shading
    /// apply it per pixel; Gouraud sends the ambient part apart from the
    /// diffuse one (each clamped at the vertex) and scales it per pixel.
    /// Colour-index mode and the debug views leave it out. Default `None`.
    #[serde(skip)]
    pub occlusion_texture: Option<Handle<Image>>,
    /// How much the occlusion map darkens: 0 not at all, 1 (the default)
    /// as the map says (glTF's `occlusionTexture.strength`). One that is not
    /// finite is 1, with a warning.
    #[serde(skip_serializing_if = "crate::file_values::is_one")]
    pub occlusion_strength: f32,
    /// The UV set the occlusion map reads: `Uv0` (the default) or `Uv1` (the
    /// mesh's `Mesh::ATTRIBUTE_UV_1`, glTF's `TEXCOORD_1`; a mesh without
    /// one reads `Uv0`, as Bevy's `StandardMaterial` does). The other maps
    /// read `Uv0`. Either set goes through [`uv_transform`](Self::uv_transform),
    /// as every map's UVs do (Bevy's `StandardMaterial` the same).
    #[serde(
        with = "crate::file_values::uv_channel",
        skip_serializing_if = "crate::file_values::is_first_uv_set"
    )]
    pub occlusion_channel: UvChannel,
    /// glTF's metallic-roughness texture with the factors it multiplies:
    /// where set, `K_A`, `K_D`, `K_S` and `n` are worked out per texel from
    /// it ([`PhongMetallicRoughness`]) and the four fields above are not
    /// used in the picture (colour-index mode and the debug views still use
    /// them). Default `None`. In scene files its texture is the material's
    /// `metallic_roughness_texture` path.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub metallic_roughness: Option<PhongMetallicRoughness>,
    /// How the alpha (the `diffuse` colour's alpha times the diffuse
    /// texture's and the vertex colour's) is used, Bevy's [`AlphaMode`] and
    /// its phases: `Opaque` (the default: alpha ignored); `Mask(cutoff)`
    /// (glTF's `MASK`: a pixel of lower alpha is not drawn and casts no
    /// shadow); `Blend` (glTF's `BLEND`: `C = a C_lit + (1 - a) C_behind`),
    /// `Premultiplied` (`C_lit + (1 - a) C_behind`), `Add`
    /// (`a C_lit + C_behind`) and `Multiply` (`C_behind (a C_lit + 1 - a)`),
    /// drawn after the opaque objects, back to front by the centre of their
    /// meshes' bounds, without writing depth; Blend, Premultiplied and Add
    /// cast shadows where the alpha is at least 0.05, Multiply everywhere
    /// (Bevy's `StandardMaterial` the same). `AlphaToCoverage` is a mask at
    /// 0.5. Colour-index mode and the debug views take the alpha as 1.
    #[serde(skip)]
    pub alpha_mode: AlphaMode,
    /// Phong's `(V.R)^n` (default) or Blinn's `(N.H)^n`.
    pub specular_model: SpecularModel,
    /// Draw back faces too (no culling). Default `false`. How back faces are
    /// lit is set by [`PhongGlobalLighting::two_sided`](crate::PhongGlobalLighting::two_sided).
    pub double_sided: bool,
    /// OpenGL's colour indices `a_m`, `d_m`, `s_m` (`GL_COLOR_INDEXES`), used
    /// in colour-index mode ([`PhongShading::color_mode`](crate::PhongShading::color_mode))
    /// only: where the material's ramp in the
    /// [`ColorIndexPalette`](crate::palette::ColorIndexPalette) starts, where
    /// full diffuse light takes it and where it ends. Each must be finite and
    /// `>= 0` (else its default, with a warning). Default `(0, 204, 255)`,
    /// a grey ramp in the default palette.
    #[serde(skip)]
    pub color_indices: ColorIndices,
    /// Where the equation is evaluated: flat, Gouraud or Phong (the default).
    /// [`PhongShading::override_mode`](crate::PhongShading::override_mode)
    /// replaces it for the whole scene.
    pub shading: ShadingMode,
    /// The mesh's vertex normals are its faces' normals: each vertex belongs
    /// to one triangle, whose normal it carries (a non-indexed mesh with flat
    /// normals: [`crate::normals::with_face_normals`], or Bevy's
    /// `Mesh::with_duplicated_vertices` then `compute_flat_normals`). Flat
    /// shading then evaluates the equation once per vertex instead of once
    /// per pixel, and a face shows its first (provoking) vertex's value: the
    /// same picture, at about Gouraud's cost. On any other mesh it would
    /// shade each face with a vertex normal instead of the face's: leave it
    /// `false` (the default) there. With a
    /// [`metallic_roughness`](Self::metallic_roughness) texture, whose texel
    /// changes across a face, flat shading stays per pixel.
    #[serde(skip_serializing_if = "core::ops::Not::not")]
    pub flat_vertex_normals: bool,
    /// Leave the mesh's vertex colours (`Mesh::ATTRIBUTE_COLOR`, glTF's
    /// `COLOR_0`) out. Default `false`: where the mesh has them, a vertex's
    /// colour (linear RGBA) multiplies `K_A` and `K_D` (and the alpha) as
    /// the diffuse texel does, glTF's `baseColor × COLOR_0`
    /// ([`reference::usable_vertex_color`]). Each mode interpolates it as it
    /// interpolates the rest: Gouraud lights each vertex with its colour and
    /// interpolates the lit colour; Phong interpolates the colour and
    /// multiplies per pixel; flat takes the first (provoking) vertex's.
    /// Colour-index mode and the debug views do not use them.
    #[serde(skip_serializing_if = "core::ops::Not::not")]
    pub ignore_vertex_colors: bool,
    /// What the mesh's vertex colours do: multiply `K_A`, `K_D` and the
    /// alpha (`Multiply`, the default: glTF's `COLOR_0`), or replace `I_E`,
    /// `K_A`, `K_D`, `K_S` or `K_A` and `K_D` (OpenGL's `glColorMaterial`;
    /// the diffuse modes take the vertex's alpha for the material's, the
    /// others leave it out). [`ignore_vertex_colors`](Self::ignore_vertex_colors)
    /// leaves the colours out whatever the mode.
    #[serde(skip_serializing_if = "crate::file_values::is_default")]
    pub vertex_color_mode: VertexColorMode,
    /// What every map's UVs go through (`(u, v) -> uv_transform (u, v)`):
    /// glTF's `KHR_texture_transform`, Bevy's
    /// `StandardMaterial::uv_transform`. Default the identity. One that is
    /// not finite is the identity, with a warning.
    #[serde(
        with = "crate::file_values::uv_transform",
        skip_serializing_if = "crate::file_values::is_identity"
    )]
    pub uv_transform: Affine2,
    /// Scene-wide settings this material keeps its own value of (the viewer
    /// model, the interpolation); default: none, the scene's everywhere.
    #[serde(skip_serializing_if = "PinnedShading::is_none")]
    pub pinned: PinnedShading,
    /// OpenGL's back material (`glMaterial(GL_BACK, …)`): the colours of the
    /// back faces of a [`double_sided`](Self::double_sided) material under
    /// two-sided lighting. `None` (the default): both faces are lit with
    /// this material's own, as OpenGL's `GL_FRONT_AND_BACK`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub back: Option<PhongBackMaterial>,
}

impl Default for PhongMaterial {
    fn default() -> Self {
        Self {
            ambient: Color::srgb(0.8, 0.8, 0.8),
            diffuse: Color::srgb(0.8, 0.8, 0.8),
            specular: Color::srgb(0.5, 0.5, 0.5),
            shininess: DEFAULT_SHININESS,
            emissive: Color::srgb(0.0, 0.0, 0.0),
            diffuse_texture: None,
            normal_map: None,
            emissive_texture: None,
            specular_texture: None,
            occlusion_texture: None,
            occlusion_strength: 1.0,
            occlusion_channel: UvChannel::Uv0,
            metallic_roughness: None,
            alpha_mode: AlphaMode::Opaque,
            specular_model: SpecularModel::Phong,
            double_sided: false,
            color_indices: ColorIndices::default(),
            shading: ShadingMode::Phong,
            flat_vertex_normals: false,
            ignore_vertex_colors: false,
            vertex_color_mode: VertexColorMode::Multiply,
            uv_transform: Affine2::IDENTITY,
            pinned: PinnedShading::default(),
            back: None,
        }
    }
}

impl From<Color> for PhongMaterial {
    /// A material with `K_A = K_D = color`, the other fields at their defaults.
    fn from(color: Color) -> Self {
        Self {
            ambient: color,
            diffuse: color,
            ..default()
        }
    }
}

impl PhongMaterial {
    /// Sets `K_S` and `n`.
    pub fn with_specular(mut self, specular: Color, shininess: f32) -> Self {
        self.specular = specular;
        self.shininess = shininess;
        self
    }

    /// Sets `I_E`.
    pub fn with_emissive(mut self, emissive: Color) -> Self {
        self.emissive = emissive;
        self
    }

    /// Sets the shading mode.
    pub fn with_shading(mut self, shading: ShadingMode) -> Self {
        self.shading = shading;
        self
    }

    /// The sanitized reflectivities in `space`, as the CPU reference takes them.
    pub fn to_reference(
        &self,
        space: PhongColorSpace,
        s: &mut Sanitizer,
    ) -> reference::SurfaceMaterial {
        reference::SurfaceMaterial {
            ambient: s.color("ambient", space.rgb(self.ambient)),
            diffuse: s.color("diffuse", space.rgb(self.diffuse)),
            specular: s.color("specular", space.rgb(self.specular)),
            emissive: s.color("emissive", space.rgb(self.emissive)),
            shininess: s.non_negative("shininess", self.shininess, DEFAULT_SHININESS),
            specular_model: self.specular_model,
        }
    }

    /// The UV transform as the shader uses it: the identity where it is not
    /// finite (the problem goes to `s`).
    pub fn sanitized_uv_transform(&self, s: &mut Sanitizer) -> Affine2 {
        if self.uv_transform.is_finite() {
            self.uv_transform
        } else {
            s.report(format!(
                "`uv_transform` is {:?}, not finite; using the identity",
                self.uv_transform
            ));
            Affine2::IDENTITY
        }
    }

    /// The occlusion strength as the shader uses it: 1 where it is not
    /// finite (the problem goes to `s`).
    pub fn sanitized_occlusion_strength(&self, s: &mut Sanitizer) -> f32 {
        if self.occlusion_strength.is_finite() {
            self.occlusion_strength
        } else {
            s.report(format!(
                "`occlusion_strength` is {}, not finite; using 1",
                self.occlusion_strength
            ));
            1.0
        }
    }

    /// The colour indices as the shader uses them: each finite and `>= 0`,
    /// else its default (problems go to `s`).
    pub fn sanitized_color_indices(&self, s: &mut Sanitizer) -> ColorIndices {
        let d = ColorIndices::default();
        let c = self.color_indices;
        ColorIndices::new(
            s.non_negative("color_indices.ambient", c.ambient, d.ambient),
            s.non_negative("color_indices.diffuse", c.diffuse, d.diffuse),
            s.non_negative("color_indices.specular", c.specular, d.specular),
        )
    }

    /// The pipeline key: what is chosen by shader specialization, in a scene
    /// with the default settings ([`PhongMaterialKey::in_scene`] gives it in
    /// another; the render world resolves the app's own).
    pub fn key(&self) -> PhongMaterialKey {
        PhongMaterialKey {
            specular_model: self.specular_model,
            double_sided: self.double_sided,
            textured: self.diffuse_texture.is_some(),
            normal_mapped: self.normal_map.is_some(),
            emissive_textured: self.emissive_texture.is_some(),
            specular_textured: self.specular_texture.is_some(),
            occlusion_textured: self.occlusion_texture.is_some(),
            occlusion_uv_b: self.occlusion_channel == UvChannel::Uv1,
            metallic_roughness_textured: self.metallic_roughness.is_some(),
            alpha_mask: matches!(
                self.alpha_mode,
                AlphaMode::Mask(_) | AlphaMode::AlphaToCoverage
            ),
            blend: PhongBlend::of(self.alpha_mode),
            own_shading: self.shading,
            flat_vertex_normals: self.flat_vertex_normals,
            vertex_colors: !self.ignore_vertex_colors,
            vertex_color_mode: self.vertex_color_mode,
            pinned: self.pinned,
            back_material: self.back.is_some(),
            scene: PhongSceneKey::default(),
        }
    }

    /// The material uniform: the sanitized colours in both colour spaces.
    pub fn uniform(&self) -> GpuPhongMaterial {
        // Warnings for bad values are logged once per asset change in the
        // main world (`warn_invalid_phong_materials`); here they are silent.
        let mut s = Sanitizer::new();
        let linear = self.to_reference(PhongColorSpace::Linear, &mut s);
        let display = self.to_reference(PhongColorSpace::Display, &mut s);
        let indices = self.sanitized_color_indices(&mut s);
        let mut uniform =
            GpuPhongMaterial::new(&linear, &display, self.alpha(), self.sanitized_cutoff())
                .with_color_indices(indices);
        if let Some(back) = &self.back {
            uniform = uniform.with_back(
                &back.to_reference(PhongColorSpace::Linear, self.specular_model, &mut s),
                &back.to_reference(PhongColorSpace::Display, self.specular_model, &mut s),
                back.sanitized_color_indices(indices, &mut s),
            );
        }
        uniform
            .with_uv_transform(self.sanitized_uv_transform(&mut s))
            .with_occlusion_strength(self.sanitized_occlusion_strength(&mut s))
            .with_metallic_roughness(
                self.metallic_roughness
                    .as_ref()
                    .map(|mr| mr.to_reference(&mut s)),
            )
    }

    /// The diffuse colour's alpha (1 where it is not a finite number in
    /// `[0, 1]`).
    pub fn alpha(&self) -> f32 {
        let a = self.diffuse.alpha();
        if (0.0..=1.0).contains(&a) { a } else { 1.0 }
    }

    /// The alpha below which the shader discards a pixel: in the picture for
    /// `Mask` (its cut-off if finite, clamped to `[0, 1]`; 0, nothing masked,
    /// for NaN) and `AlphaToCoverage` (0.5), and in the shadow passes also
    /// for `Blend`, `Premultiplied` and `Add` (0.05, as Bevy's
    /// `StandardMaterial`); 0 otherwise.
    pub fn sanitized_cutoff(&self) -> f32 {
        match self.alpha_mode {
            AlphaMode::Mask(c) if c.is_finite() => c.clamp(0.0, 1.0),
            AlphaMode::AlphaToCoverage => 0.5,
            AlphaMode::Blend | AlphaMode::Premultiplied | AlphaMode::Add => BLEND_SHADOW_CUTOFF,
            _ => 0.0,
        }
    }

    /// Whether the shadow passes (and the depth prepass) cut out what is
    /// below [`sanitized_cutoff`](Self::sanitized_cutoff): every mode but
    /// `Opaque` and `Multiply`.
    pub fn casts_cut_out_shadows(&self) -> bool {
        !matches!(self.alpha_mode, AlphaMode::Opaque | AlphaMode::Multiply)
    }

    fn bindings(&self) -> PhongMaterialBindings {
        PhongMaterialBindings {
            uniform: self.uniform(),
            diffuse_texture: self.diffuse_texture.clone(),
            normal_map: self.normal_map.clone(),
            emissive_texture: self.emissive_texture.clone(),
            specular_texture: self.specular_texture.clone(),
            occlusion_texture: self.occlusion_texture.clone(),
            metallic_roughness_texture: self
                .metallic_roughness
                .as_ref()
                .map(|mr| mr.texture.clone()),
            lights: PHONG_LIGHTS_BUFFER,
            light_grid: PHONG_LIGHT_GRID_BUFFER,
            palette: PHONG_PALETTE_BUFFER,
        }
    }
}

/// The bind group of a [`PhongMaterial`], derived; the material delegates to
/// it so that users never see the shared buffers.
#[derive(AsBindGroup)]
struct PhongMaterialBindings {
    #[uniform(0, visibility(vertex, fragment))]
    uniform: GpuPhongMaterial,
    // The vertex-lighting modes read it at the vertex too, for a metal's
    // specular colour (`PhongMetallicRoughness`).
    #[texture(1, visibility(vertex, fragment))]
    #[sampler(2, visibility(vertex, fragment))]
    diffuse_texture: Option<Handle<Image>>,
    #[storage(3, read_only, visibility(vertex, fragment))]
    lights: Handle<ShaderBuffer>,
    #[storage(4, read_only, visibility(vertex, fragment))]
    light_grid: Handle<ShaderBuffer>,
    #[texture(5)]
    #[sampler(6)]
    normal_map: Option<Handle<Image>>,
    #[texture(7)]
    #[sampler(8)]
    emissive_texture: Option<Handle<Image>>,
    #[texture(9)]
    #[sampler(10)]
    specular_texture: Option<Handle<Image>>,
    #[storage(11, read_only, visibility(vertex, fragment))]
    palette: Handle<ShaderBuffer>,
    #[texture(12)]
    #[sampler(13)]
    occlusion_texture: Option<Handle<Image>>,
    // The vertex-lighting modes read it at the vertex.
    #[texture(14, visibility(vertex, fragment))]
    #[sampler(15, visibility(vertex, fragment))]
    metallic_roughness_texture: Option<Handle<Image>>,
}

impl AsBindGroup for PhongMaterial {
    type Data = PhongMaterialKey;
    // What the derived `PhongMaterialBindings` asks for.
    type Param = (
        SRes<RenderAssets<GpuImage>>,
        SRes<FallbackImage>,
        SRes<RenderAssets<GpuShaderBuffer>>,
    );

    fn label() -> &'static str {
        "phong_material"
    }

    fn bind_group_data(&self) -> Self::Data {
        self.key()
    }

    fn unprepared_bind_group(
        &self,
        layout: &BindGroupLayout,
        render_device: &RenderDevice,
        param: &mut bevy::ecs::system::SystemParamItem<'_, '_, Self::Param>,
        force_no_bindless: bool,
    ) -> Result<UnpreparedBindGroup, AsBindGroupError> {
        self.bindings()
            .unprepared_bind_group(layout, render_device, param, force_no_bindless)
    }

    fn bind_group_layout_entries(
        render_device: &RenderDevice,
        force_no_bindless: bool,
    ) -> Vec<BindGroupLayoutEntry> {
        let mut entries =
            PhongMaterialBindings::bind_group_layout_entries(render_device, force_no_bindless);
        crate::render::adapt_layout(&mut entries);
        entries
    }
}

impl Material for PhongMaterial {
    fn vertex_shader() -> ShaderRef {
        PHONG_VERTEX_SHADER_PATH.into()
    }

    fn fragment_shader() -> ShaderRef {
        PHONG_FRAGMENT_SHADER_PATH.into()
    }

    fn prepass_fragment_shader() -> ShaderRef {
        PHONG_PREPASS_SHADER_PATH.into()
    }

    /// [`alpha_mode`](Self::alpha_mode), a mask's cut-off sanitized: Bevy
    /// chooses the phase, the blend state and the depth writes by it, and
    /// runs the prepass fragment shader (which cuts out) in its shadow passes
    /// for every mode but `Opaque` and `Multiply`.
    fn alpha_mode(&self) -> AlphaMode {
        match self.alpha_mode {
            AlphaMode::Mask(_) => AlphaMode::Mask(self.sanitized_cutoff()),
            mode => mode,
        }
    }

    fn specialize(
        _pipeline: &MaterialPipeline,
        descriptor: &mut RenderPipelineDescriptor,
        layout: &MeshVertexBufferLayoutRef,
        key: MaterialPipelineKey<Self>,
    ) -> Result<(), SpecializedMeshPipelineError> {
        let key = key.bind_group_data;
        if key.double_sided {
            descriptor.primitive.cull_mode = None;
        }
        let mut defs = key.shader_defs();
        defs.extend(key.mesh_shader_defs(
            layout.0.contains(Mesh::ATTRIBUTE_TANGENT),
            layout.0.contains(Mesh::ATTRIBUTE_COLOR),
            layout.0.contains(Mesh::ATTRIBUTE_UV_0) && layout.0.contains(Mesh::ATTRIBUTE_UV_1),
        ));
        descriptor.vertex.shader_defs.extend(defs.iter().cloned());
        // Which stage a module is composed for (the uniform path's vertex
        // stage walks every light, `phong_shading.wgsl`'s `light_walk`).
        descriptor
            .vertex
            .shader_defs
            .push(ShaderDefVal::Bool("PHONG_VERTEX_STAGE".into(), true));
        if let Some(fragment) = descriptor.fragment.as_mut() {
            fragment.shader_defs.extend(defs);
        }
        Ok(())
    }
}
