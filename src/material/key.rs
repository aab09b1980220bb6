//! What a [`PhongMaterial`]'s pipeline is specialized on: the material's own
//! fields, and the scene-wide settings ([`PhongShading`], two-sided
//! lighting), which are resolved in the render world and never written into
//! a material asset.
//!
//! Bevy 0.19's `Material::specialize` sees only the key that
//! `AsBindGroup::bind_group_data` made from the material asset, and no world
//! (bevy_pbr `material.rs`: `user_specialize` and `prepare_asset`). So:
//! - the main world, when the scene-wide settings change, marks every mesh
//!   drawn with a [`PhongMaterial`] for re-specialization, through Bevy's own
//!   `EntitiesNeedingSpecialization` ([`respecialize_on_scene_change`]); it
//!   touches no material, so no bind group is prepared again;
//! - the render world keeps the settings in a [`PhongSceneKey`] resource and
//!   writes them into the key of each prepared material, after Bevy prepares
//!   materials and before it specializes meshes: into the materials
//!   prepared since the last frame, and into all of them when the settings
//!   changed ([`resolve_phong_material_keys`]).
//!
//! No process-wide state: two apps in one process each keep their own
//! [`PhongShading`].

use core::any::TypeId;
use std::sync::Arc;

use bevy::{
    material::{MaterialProperties, key::ErasedMaterialKey, labels::ShaderLabel},
    pbr::PrepassFragmentShader,
    pbr::{EntitiesNeedingSpecialization, MeshMaterial3d, PreparedMaterial},
    prelude::*,
    render::{
        Extract,
        erased_render_asset::{ErasedRenderAssets, ExtractedAssets},
    },
    shader::ShaderDefVal,
};

use super::PhongMaterial;
use crate::{
    reference::{
        ColorControl, PhongInterpolation, ShadingMode, SpecularModel, VertexColorMode, ViewerModel,
        debug::DebugView,
    },
    render::gather::PhongGatheredLights,
    settings::{PhongColorSpace, PhongGlobalLighting},
    shading::{ColorMode, PhongShading, PinnedShading},
};

/// The scene-wide settings that choose shader variants: [`PhongShading`],
/// two-sided lighting ([`PhongGlobalLighting::two_sided`]), the colour space
/// the equation works in ([`PhongGlobalLighting::color_space`]) and whether
/// any light casts shadows. The render world holds the current ones as a
/// resource and resolves them into every prepared [`PhongMaterial`]'s key; a
/// key made in the main world ([`PhongMaterial::key`]) has the default ("no
/// override, screen-linear, RGBA, the picture, one-sided, linear, no
/// shadows").
#[derive(Resource, Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect)]
#[reflect(Resource, Debug, Clone, PartialEq, Hash, Default)]
pub struct PhongSceneKey {
    shading: PhongShading,
    two_sided: bool,
    display_space: bool,
    shadows: bool,
    color_control: ColorControl,
}

impl PhongSceneKey {
    /// The settings of a scene with `shading` and two-sided lighting
    /// `two_sided`, no light casting shadows.
    pub fn new(shading: PhongShading, two_sided: bool) -> Self {
        Self {
            shading,
            two_sided,
            display_space: false,
            shadows: false,
            color_control: ColorControl::AmbientDiffuse,
        }
    }

    /// The same with some light casting shadows (`PHONG_SHADOWS`) or none.
    pub fn with_shadows(self, shadows: bool) -> Self {
        Self { shadows, ..self }
    }

    /// The same with the equation in display space (`PHONG_DISPLAY_SPACE`)
    /// or linear.
    pub fn with_color_space(self, space: PhongColorSpace) -> Self {
        Self {
            display_space: space == PhongColorSpace::Display,
            ..self
        }
    }

    /// The same with the colour control `control` (what a diffuse texture
    /// multiplies).
    pub fn with_color_control(self, control: ColorControl) -> Self {
        Self {
            color_control: control,
            ..self
        }
    }

    /// The settings of an app's resources (one-sided without
    /// [`PhongGlobalLighting`]; shadows where a gathered light casts them).
    pub fn of(
        shading: &PhongShading,
        lighting: Option<&PhongGlobalLighting>,
        gathered: Option<&PhongGatheredLights>,
    ) -> Self {
        Self::new(*shading, lighting.is_some_and(|l| l.two_sided))
            .with_color_space(lighting.map_or(PhongColorSpace::default(), |l| l.color_space))
            .with_shadows(gathered.is_some_and(PhongGatheredLights::casts_shadows))
            .with_color_control(lighting.map_or(ColorControl::default(), |l| l.color_control))
    }

    /// The scene-wide shading.
    pub fn shading(&self) -> PhongShading {
        self.shading
    }

    /// Whether back faces are lit with the normal reversed.
    pub fn two_sided(&self) -> bool {
        self.two_sided
    }

    /// Whether some light casts shadows.
    pub fn shadows(&self) -> bool {
        self.shadows
    }

    /// Whether the equation works on display (sRGB-encoded) values.
    pub fn display_space(&self) -> bool {
        self.display_space
    }

    /// What a diffuse texture multiplies, the scene's.
    pub fn color_control(&self) -> ColorControl {
        self.color_control
    }
}

impl From<PhongShading> for PhongSceneKey {
    /// `shading`, one-sided.
    fn from(shading: PhongShading) -> Self {
        Self::new(shading, false)
    }
}

/// How a blended [`PhongMaterial`] writes its colour over what is behind it
/// (Bevy sets the blend state by the material's `AlphaMode`; the shader
/// writes the alpha and colour that state expects).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PhongBlend {
    /// `AlphaMode::Blend` (`PHONG_BLEND_ALPHA`): `(C, a)`.
    Alpha,
    /// `AlphaMode::Premultiplied` (`PHONG_BLEND_PREMULTIPLIED`): `(C, a)`
    /// over `One, OneMinusSrcAlpha`.
    Premultiplied,
    /// `AlphaMode::Add` (`PHONG_BLEND_ADD`): `(a C, 0)`.
    Add,
    /// `AlphaMode::Multiply` (`PHONG_BLEND_MULTIPLY`): `(a C, a)` over
    /// `Dst, OneMinusSrcAlpha`.
    Multiply,
}

impl PhongBlend {
    /// The blending of an alpha mode (`None`: opaque or masked).
    pub fn of(mode: AlphaMode) -> Option<Self> {
        match mode {
            AlphaMode::Blend => Some(Self::Alpha),
            AlphaMode::Premultiplied => Some(Self::Premultiplied),
            AlphaMode::Add => Some(Self::Add),
            AlphaMode::Multiply => Some(Self::Multiply),
            _ => None,
        }
    }

    /// Its shader def.
    pub fn shader_def(self) -> &'static str {
        match self {
            Self::Alpha => "PHONG_BLEND_ALPHA",
            Self::Premultiplied => "PHONG_BLEND_PREMULTIPLIED",
            Self::Add => "PHONG_BLEND_ADD",
            Self::Multiply => "PHONG_BLEND_MULTIPLY",
        }
    }

    /// Whether its shadows are cut out where the alpha is below
    /// [`BLEND_SHADOW_CUTOFF`](super::BLEND_SHADOW_CUTOFF) (all but
    /// `Multiply`, which casts everywhere, as Bevy's prepass keys it).
    pub fn cuts_out_shadows(self) -> bool {
        self != Self::Multiply
    }
}

/// What [`PhongMaterial`] specializes its pipeline on (one shader variant per
/// distinct key): the material's own fields and the scene's settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PhongMaterialKey {
    /// Phong or Blinn specular (`PHONG_SPECULAR_BLINN` shader def).
    pub specular_model: SpecularModel,
    /// No back-face culling.
    pub double_sided: bool,
    /// A diffuse texture is bound (`PHONG_DIFFUSE_TEXTURE` shader def).
    pub textured: bool,
    /// A normal map is bound (`PHONG_NORMAL_MAP`; used with mesh tangents).
    pub normal_mapped: bool,
    /// An emissive map is bound (`PHONG_EMISSIVE_TEXTURE`).
    pub emissive_textured: bool,
    /// A specular map is bound (`PHONG_SPECULAR_TEXTURE`).
    pub specular_textured: bool,
    /// An occlusion map is bound (`PHONG_OCCLUSION_TEXTURE`).
    pub occlusion_textured: bool,
    /// The occlusion map reads the second UV set
    /// ([`PhongMaterial::occlusion_channel`]; `PHONG_OCCLUSION_UV_B` on a
    /// mesh that has one, see [`mesh_shader_defs`](Self::mesh_shader_defs)).
    pub occlusion_uv_b: bool,
    /// A metallic-roughness texture is bound, its factors in the uniform
    /// ([`PhongMaterial::metallic_roughness`]; `PHONG_METALLIC_ROUGHNESS`).
    pub metallic_roughness_textured: bool,
    /// Alpha masking in the picture (`PHONG_ALPHA_MASK`): `Mask` and
    /// `AlphaToCoverage`.
    pub alpha_mask: bool,
    /// How the picture blends (`PHONG_BLEND_*`), or `None`: opaque.
    pub blend: Option<PhongBlend>,
    /// The material's own mode ([`PhongMaterial::shading`]); the scene's
    /// override replaces it ([`shading`](Self::shading)).
    pub own_shading: ShadingMode,
    /// The mesh's vertex normals are its faces' ([`PhongMaterial::flat_vertex_normals`]):
    /// flat shading evaluates the equation per vertex (`PHONG_FLAT_PER_VERTEX`).
    pub flat_vertex_normals: bool,
    /// The mesh's vertex colours are used where it has them
    /// (`PHONG_VERTEX_COLORS`, see [`mesh_shader_defs`](Self::mesh_shader_defs));
    /// `false` with [`PhongMaterial::ignore_vertex_colors`].
    pub vertex_colors: bool,
    /// What the vertex colours do ([`PhongMaterial::vertex_color_mode`]):
    /// multiply, or replace a colour (`PHONG_VERTEX_COLOR_REPLACES` and
    /// `PHONG_VERTEX_COLOR_EMISSION`, `_AMBIENT`, `_DIFFUSE`, `_SPECULAR`,
    /// with `PHONG_VERTEX_COLORS`).
    pub vertex_color_mode: VertexColorMode,
    /// The scene-wide settings the material keeps its own value of.
    pub pinned: PinnedShading,
    /// The material has a back material ([`PhongMaterial::back`]): under
    /// two-sided lighting its back faces are lit with it
    /// (`PHONG_BACK_MATERIAL`, see [`back_material`](Self::back_material)).
    pub back_material: bool,
    /// The scene's settings, as the render world resolved them.
    pub scene: PhongSceneKey,
}

impl PhongMaterialKey {
    /// The same material's key in a scene with the settings `scene`.
    pub fn in_scene(self, scene: PhongSceneKey) -> Self {
        Self { scene, ..self }
    }

    /// Flat (`PHONG_SHADING_FLAT`), Gouraud (`PHONG_SHADING_GOURAUD`) or
    /// Phong: the scene's override, else the material's own mode.
    pub fn shading(&self) -> ShadingMode {
        self.scene.shading.effective_mode(self.own_shading)
    }

    /// Two-sided lighting (`PHONG_TWO_SIDED`), the scene's, on a
    /// double-sided material (culled back faces need no colour of their
    /// own): Gouraud shading evaluates and sends a back-face colour only
    /// with it.
    pub fn two_sided(&self) -> bool {
        self.double_sided && self.scene.two_sided
    }

    /// Whether back faces are lit with the back material
    /// (`PHONG_BACK_MATERIAL`): two-sided lighting on a material that has
    /// one.
    pub fn back_material(&self) -> bool {
        self.two_sided() && self.back_material
    }

    /// Screen-linear or perspective-correct (`PHONG_INTERPOLATE_PERSPECTIVE`),
    /// the material's pinned one or the scene's.
    pub fn interpolation(&self) -> PhongInterpolation {
        self.pinned
            .interpolation_or(self.scene.shading.interpolation)
    }

    /// The viewer model the material pins (`PHONG_VIEWER_LOCAL`,
    /// `PHONG_VIEWER_INFINITE`); `None`: the scene's, a flag of the light
    /// buffer.
    pub fn viewer(&self) -> Option<ViewerModel> {
        self.pinned.viewer
    }

    /// What the diffuse texture multiplies, the material's pinned rule or
    /// the scene's ([`ColorControl`]).
    pub fn color_control(&self) -> ColorControl {
        self.pinned.color_control_or(self.scene.color_control)
    }

    /// The colour control's shader defs: the rule (`PHONG_COLOR_SINGLE`,
    /// `PHONG_COLOR_SEPARATE_SPECULAR`) where a diffuse texture multiplies
    /// more than `K_A` and `K_D` (RGBA mode, the picture: the other views
    /// apply no map), and in the vertex-lighting modes the parts the vertex
    /// adds to the ambient and diffuse one before its clamp
    /// (`PHONG_FOLD_EMISSIVE`, `PHONG_FOLD_SPECULAR`: those the texture
    /// multiplies that have no map of their own,
    /// [`ShadedTerms::folded`](crate::reference::ShadedTerms::folded)).
    fn color_control_defs(&self) -> Vec<&'static str> {
        let control = self.color_control();
        if !self.textured
            || control == ColorControl::AmbientDiffuse
            || self.color_index()
            || self.debug_view() != DebugView::Off
        {
            return Vec::new();
        }
        let mut defs = vec![match control {
            ColorControl::SingleColor => "PHONG_COLOR_SINGLE",
            _ => "PHONG_COLOR_SEPARATE_SPECULAR",
        }];
        if self.vertex_lighting() {
            if control.textures_emission() && !self.emissive_textured {
                defs.push("PHONG_FOLD_EMISSIVE");
            }
            if control.textures_specular() && !self.specular_textured {
                defs.push("PHONG_FOLD_SPECULAR");
            }
        }
        defs
    }

    /// RGBA or colour-index lighting (`PHONG_COLOR_INDEX`; the texture maps
    /// are then not applied).
    pub fn color_mode(&self) -> ColorMode {
        self.scene.shading.color_mode
    }

    /// The picture or a debug view (`PHONG_DEBUG_VIEW`, the view's
    /// [`debug_view_id`](crate::tools::gpu::debug_view_id); maps are then not
    /// applied, but for the normal map in the normals view).
    pub fn debug_view(&self) -> DebugView {
        self.scene.shading.debug_view
    }

    /// Whether any texture map is bound (then Gouraud shading sends the
    /// equation's three parts to the fragment stage, see
    /// [`ShadingMode::Gouraud`]).
    pub fn any_map(&self) -> bool {
        self.textured || self.emissive_textured || self.specular_textured || self.occlusion_textured
    }

    /// Whether the vertex stage evaluates the equation: Gouraud shading, and
    /// flat shading of a mesh whose normals are its faces'.
    pub fn vertex_lighting(&self) -> bool {
        match self.shading() {
            ShadingMode::Gouraud => true,
            ShadingMode::Flat => self.flat_per_vertex(),
            ShadingMode::Phong => false,
        }
    }

    /// Whether flat shading evaluates the equation per vertex
    /// (`PHONG_FLAT_PER_VERTEX`): on a mesh whose normals are its faces',
    /// unless a metallic-roughness texture changes the reflectivities
    /// across the face (then per pixel, the same picture as on any mesh).
    pub fn flat_per_vertex(&self) -> bool {
        self.shading() == ShadingMode::Flat
            && self.flat_vertex_normals
            && !self.metallic_roughness_textured
    }

    /// Whether the lighting computes colour indices.
    pub fn color_index(&self) -> bool {
        self.color_mode() == ColorMode::Index
    }

    /// Whether the prepass fragment shader cuts out (`PHONG_SHADOW_CUTOUT`):
    /// masks, and the blend modes but `Multiply`
    /// ([`PhongMaterial::casts_cut_out_shadows`]).
    pub fn shadow_cutout(&self) -> bool {
        self.alpha_mask || self.blend.is_some_and(PhongBlend::cuts_out_shadows)
    }

    /// Whether some light casts shadows (`PHONG_SHADOWS`): the fragment
    /// stage looks up their visibility.
    pub fn shadows(&self) -> bool {
        self.scene.shadows
    }

    /// Whether the vertex stage sends the shadow slots' factors apart
    /// (`PHONG_SHADOW_SLOTS`): shadows in a vertex-lighting mode, RGBA, the
    /// picture.
    pub fn shadow_slots(&self) -> bool {
        self.shadows()
            && self.vertex_lighting()
            && !self.color_index()
            && self.debug_view() == DebugView::Off
    }

    /// The shader defs this key sets, for both stages.
    pub fn shader_defs(&self) -> Vec<ShaderDefVal> {
        let mut defs = Vec::new();
        if self.specular_model == SpecularModel::Blinn {
            defs.push("PHONG_SPECULAR_BLINN".into());
        }
        for (on, def) in [
            (self.two_sided(), "PHONG_TWO_SIDED"),
            (self.back_material(), "PHONG_BACK_MATERIAL"),
            (self.scene.display_space, "PHONG_DISPLAY_SPACE"),
            (self.textured, "PHONG_DIFFUSE_TEXTURE"),
            (self.normal_mapped, "PHONG_NORMAL_MAP"),
            (self.emissive_textured, "PHONG_EMISSIVE_TEXTURE"),
            (self.specular_textured, "PHONG_SPECULAR_TEXTURE"),
            (self.occlusion_textured, "PHONG_OCCLUSION_TEXTURE"),
            (self.metallic_roughness_textured, "PHONG_METALLIC_ROUGHNESS"),
            (self.alpha_mask, "PHONG_ALPHA_MASK"),
            (self.shadow_cutout(), "PHONG_SHADOW_CUTOUT"),
        ] {
            if on {
                defs.push(def.into());
            }
        }
        if let Some(blend) = self.blend {
            defs.push(blend.shader_def().into());
        }
        let shading = self.shading();
        // What the fragment stage reads of the vertex stage's world position
        // and normal (the position also for fog; both for shadow lookups):
        // only what it reads is sent.
        let vertex_lighting = self.vertex_lighting();
        if !vertex_lighting || self.shadows() {
            defs.push("PHONG_FRAGMENT_POSITION".into());
        }
        if shading == ShadingMode::Phong || (vertex_lighting && self.shadows()) {
            defs.push("PHONG_FRAGMENT_NORMAL".into());
        }
        if self.shadows() {
            defs.push("PHONG_SHADOWS".into());
        }
        if self.shadow_slots() {
            defs.push("PHONG_SHADOW_SLOTS".into());
        }
        match shading {
            ShadingMode::Flat => {
                defs.push("PHONG_SHADING_FLAT".into());
                if self.flat_per_vertex() {
                    defs.push("PHONG_FLAT_PER_VERTEX".into());
                }
            }
            ShadingMode::Gouraud => defs.push("PHONG_SHADING_GOURAUD".into()),
            ShadingMode::Phong => {}
        }
        let debug_view = self.debug_view();
        if self.vertex_lighting() {
            defs.push("PHONG_VERTEX_LIGHTING".into());
            if self.any_map() && !self.color_index() && debug_view == DebugView::Off {
                defs.push("PHONG_VERTEX_PARTS".into());
                // An occlusion map scales the ambient part per pixel: it
                // is sent apart.
                if self.occlusion_textured {
                    defs.push("PHONG_VERTEX_AMBIENT".into());
                }
            }
        }
        if self.interpolation() == PhongInterpolation::Perspective {
            defs.push("PHONG_INTERPOLATE_PERSPECTIVE".into());
        }
        match self.viewer() {
            Some(ViewerModel::Local) => defs.push("PHONG_VIEWER_LOCAL".into()),
            Some(ViewerModel::Infinite) => defs.push("PHONG_VIEWER_INFINITE".into()),
            None => {}
        }
        if self.color_index() {
            defs.push("PHONG_COLOR_INDEX".into());
        }
        defs.extend(
            self.color_control_defs()
                .into_iter()
                .map(ShaderDefVal::from),
        );
        if debug_view != DebugView::Off {
            defs.push(ShaderDefVal::UInt(
                "PHONG_DEBUG_VIEW".into(),
                crate::render::debug_view_id(debug_view),
            ));
        }
        defs
    }

    /// The shader defs that depend on the mesh as well: a normal map is
    /// applied (`PHONG_APPLY_NORMAL_MAP`) in Phong shading of a mesh that has
    /// tangents; the vertex colours multiply `K_A` and `K_D`
    /// (`PHONG_VERTEX_COLORS`) on a mesh that has them, in RGBA mode, in the
    /// picture (not a debug view), unless the material ignores them; the
    /// occlusion map reads the second UV set (`PHONG_OCCLUSION_UV_B`) where
    /// the material says so and the mesh has both sets.
    pub fn mesh_shader_defs(
        &self,
        mesh_has_tangents: bool,
        mesh_has_colors: bool,
        mesh_has_both_uv_sets: bool,
    ) -> Vec<ShaderDefVal> {
        let mut defs = Vec::new();
        if self.normal_mapped
            && self.shading() == ShadingMode::Phong
            && !self.color_index()
            && mesh_has_tangents
        {
            defs.push("PHONG_APPLY_NORMAL_MAP".into());
        }
        if self.vertex_colors
            && mesh_has_colors
            && !self.color_index()
            && self.debug_view() == DebugView::Off
        {
            defs.push("PHONG_VERTEX_COLORS".into());
            let mode = self.vertex_color_mode;
            if mode.replaces() {
                defs.push("PHONG_VERTEX_COLOR_REPLACES".into());
            }
            for (on, def) in [
                (
                    mode == VertexColorMode::Emission,
                    "PHONG_VERTEX_COLOR_EMISSION",
                ),
                (
                    matches!(
                        mode,
                        VertexColorMode::Ambient | VertexColorMode::AmbientAndDiffuse
                    ),
                    "PHONG_VERTEX_COLOR_AMBIENT",
                ),
                (
                    matches!(
                        mode,
                        VertexColorMode::Diffuse | VertexColorMode::AmbientAndDiffuse
                    ),
                    "PHONG_VERTEX_COLOR_DIFFUSE",
                ),
                (
                    mode == VertexColorMode::Specular,
                    "PHONG_VERTEX_COLOR_SPECULAR",
                ),
            ] {
                if on {
                    defs.push(def.into());
                }
            }
        }
        if self.occlusion_textured && self.occlusion_uv_b && mesh_has_both_uv_sets {
            defs.push("PHONG_OCCLUSION_UV_B".into());
        }
        defs
    }
}

/// Marks every mesh drawn with a [`PhongMaterial`] for re-specialization
/// (Bevy's `EntitiesNeedingSpecialization`) on the frames where the
/// scene-wide settings ([`PhongSceneKey::of`] the app's resources) change.
/// No material asset is read or written.
///
/// Runs in `PostUpdate`, after the lights are gathered and after Bevy's own
/// `check_entities_needing_specialization::<PhongMaterial>` (which clears the
/// list every frame).
pub(crate) fn respecialize_on_scene_change(
    shading: Res<PhongShading>,
    lighting: Option<Res<PhongGlobalLighting>>,
    gathered: Option<Res<PhongGatheredLights>>,
    meshes: Query<Entity, With<MeshMaterial3d<PhongMaterial>>>,
    mut needing: ResMut<EntitiesNeedingSpecialization<PhongMaterial>>,
    mut last: Local<PhongSceneKey>,
) {
    let scene = PhongSceneKey::of(&shading, lighting.as_deref(), gathered.as_deref());
    if scene == *last {
        return;
    }
    *last = scene;
    needing.changed.extend(&meshes);
}

/// Copies the scene-wide settings into the render world's [`PhongSceneKey`]
/// (marking it changed only when they differ).
pub(crate) fn extract_phong_scene_key(
    shading: Extract<Res<PhongShading>>,
    lighting: Extract<Option<Res<PhongGlobalLighting>>>,
    gathered: Extract<Option<Res<PhongGatheredLights>>>,
    mut key: ResMut<PhongSceneKey>,
) {
    key.set_if_neq(PhongSceneKey::of(
        &shading,
        lighting.as_deref(),
        gathered.as_deref(),
    ));
}

/// The [`PhongMaterial`]s whose key [`resolve_phong_material_keys`] has
/// yet to resolve: the ones Bevy extracted and has not prepared yet (a
/// material waiting for its textures is prepared on a later frame). An id
/// leaves it once prepared or when its asset is dropped, so it holds at
/// most the live materials (one Bevy drops from its retry queue when the
/// device is recovered stays until its handles are dropped).
#[derive(Resource, Default)]
pub(crate) struct UnresolvedPhongMaterials(
    bevy::platform::collections::HashSet<AssetId<PhongMaterial>>,
);

/// Adds the materials extracted this frame (new or changed, whose key Bevy
/// is about to make from the asset alone) to [`UnresolvedPhongMaterials`]
/// and drops the ones removed. Runs before Bevy prepares materials.
pub(crate) fn collect_unresolved_phong_materials(
    extracted: Res<ExtractedAssets<MeshMaterial3d<PhongMaterial>>>,
    mut unresolved: ResMut<UnresolvedPhongMaterials>,
) {
    for id in &extracted.removed {
        unresolved.0.remove(id);
    }
    unresolved.0.extend(extracted.added.iter().copied());
}

/// Writes the render world's [`PhongSceneKey`] into the key of the
/// prepared [`PhongMaterial`]s that have other settings in it: the ones Bevy
/// prepared since the last frame (their key came from the asset, with the
/// default settings: [`UnresolvedPhongMaterials`]) and, when the settings
/// changed, all of them. A frame where the settings did not change looks
/// only at the materials Bevy extracted and has not prepared yet: one
/// material of ten thousand re-prepared is one looked at.
///
/// It also drops the prepass fragment shader from the materials that do not
/// cut out (masks, and the blend modes but `Multiply`): Bevy 0.19 binds a material's bind group and runs a fragment stage in
/// its depth prepass and shadow passes whenever the material *type* has a
/// prepass shader (bevy_pbr `material.rs`, `prepass_reads_material`), which
/// made every shadow map of opaque `PhongMaterial`s cost 2.5 times a depth-only
/// one on lavapipe. Only cut-out materials discard there.
///
/// Runs in the render world's `PrepareAssets` step, after Bevy prepares the
/// materials, so the meshes are specialized with the resolved keys.
pub(crate) fn resolve_phong_material_keys(
    scene: Res<PhongSceneKey>,
    mut unresolved: ResMut<UnresolvedPhongMaterials>,
    mut prepared: ResMut<ErasedRenderAssets<PreparedMaterial>>,
) {
    let prepared = prepared.bypass_change_detection();
    if scene.is_changed() {
        let phong = TypeId::of::<PhongMaterial>();
        for (id, material) in prepared.iter_mut() {
            if id.type_id() == phong {
                resolve_key(material, *scene);
            }
        }
        unresolved.0.retain(|id| prepared.get(*id).is_none());
        return;
    }
    // The ones still waiting (not prepared yet) stay.
    unresolved.0.retain(|id| match prepared.get_mut(*id) {
        Some(material) => {
            resolve_key(material, *scene);
            false
        }
        None => true,
    });
}

/// A prepared [`PhongMaterial`] with `scene` in its key, and without its
/// prepass fragment shader where it does not cut out (see
/// [`resolve_phong_material_keys`]); untouched if it has both already.
fn resolve_key(material: &mut PreparedMaterial, scene: PhongSceneKey) {
    let key: PhongMaterialKey = material.properties.material_key.to_key();
    let unused_prepass_shader = !key.shadow_cutout()
        && material
            .properties
            .get_shader(PrepassFragmentShader)
            .is_some();
    if key.scene != scene || unused_prepass_shader {
        material.properties = Arc::new(with_material_key(
            &material.properties,
            ErasedMaterialKey::new(key.in_scene(scene)),
            !key.shadow_cutout(),
        ));
    }
}

/// `properties` with another material key, and without the prepass fragment
/// shader if `depth_only` (`MaterialProperties` is shared behind an `Arc`
/// and not `Clone`: every field copied).
fn with_material_key(
    properties: &MaterialProperties,
    material_key: ErasedMaterialKey,
    depth_only: bool,
) -> MaterialProperties {
    MaterialProperties {
        render_method: properties.render_method,
        alpha_mode: properties.alpha_mode,
        mesh_pipeline_key_bits: properties.mesh_pipeline_key_bits,
        depth_bias: properties.depth_bias,
        reads_view_transmission_texture: properties.reads_view_transmission_texture,
        render_phase_type: properties.render_phase_type,
        material_layout: properties.material_layout.clone(),
        draw_functions: properties.draw_functions.clone(),
        shaders: properties
            .shaders
            .iter()
            .filter(|(label, _)| !(depth_only && *label == PrepassFragmentShader.intern()))
            .cloned()
            .collect(),
        bindless: properties.bindless,
        base_specialize: properties.base_specialize,
        prepass_specialize: properties.prepass_specialize,
        user_specialize: properties.user_specialize,
        material_key,
        shadows_enabled: properties.shadows_enabled,
        prepass_enabled: properties.prepass_enabled,
    }
}
