//! What a [`PhongMaterial`]'s pipeline is specialized on, and the scene-wide
//! shading resolved into each material so that the key is the material's
//! own data (as bevy_mod_outline resolves its global settings into computed
//! components): no process-wide state, so two apps in one process each keep
//! their own [`PhongShading`].

use bevy::{prelude::*, shader::ShaderDefVal};

use super::PhongMaterial;
use crate::{
    PhongGlobalLighting,
    reference::{SpecularModel, ViewerModel},
    shading::{ColorMode, DebugView, PhongInterpolation, PhongShading, ShadingMode},
};

/// The scene-wide [`PhongShading`] and two-sided lighting
/// ([`PhongGlobalLighting::two_sided`]) as the plugin resolved them into one
/// material ([`PhongMaterial::computed`]). Only the plugin writes it
/// ([`resolve_phong_shading`]); its default is "no override, screen-linear,
/// one-sided".
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect)]
#[reflect(Debug, Clone, PartialEq, Hash, Default)]
pub struct ComputedPhongShading {
    shading: PhongShading,
    two_sided: bool,
}

impl ComputedPhongShading {
    /// The mode a material whose own mode is `own` is shaded in.
    pub fn effective_mode(&self, own: ShadingMode) -> ShadingMode {
        self.shading.effective_mode(own)
    }

    /// The interpolation of Gouraud colours and Phong normals.
    pub fn interpolation(&self) -> PhongInterpolation {
        self.shading.interpolation
    }

    /// The scene-wide shading this was resolved from.
    pub fn shading(&self) -> PhongShading {
        self.shading
    }

    /// Whether back faces are lit with the normal reversed (a pipeline key:
    /// Gouraud shading then sends a colour per face side).
    pub fn two_sided(&self) -> bool {
        self.two_sided
    }

    /// The resolved settings of a scene with `shading` and two-sided
    /// lighting `two_sided`.
    pub fn new(shading: PhongShading, two_sided: bool) -> Self {
        Self { shading, two_sided }
    }
}

impl From<PhongShading> for ComputedPhongShading {
    /// `shading`, one-sided.
    fn from(shading: PhongShading) -> Self {
        Self::new(shading, false)
    }
}

/// Writes the current [`PhongShading`] and [`PhongGlobalLighting::two_sided`]
/// into every [`PhongMaterial`] whose
/// [`computed`](PhongMaterial::computed) shading differs: new materials on
/// the frame they are added, every material once when the resource changes.
/// Each material it writes is re-specialized; the others are not touched
/// (reading them does not mark them modified).
///
/// Runs in `PostUpdate`, in [`PhongSystems::ValidateMaterials`](crate::PhongSystems::ValidateMaterials),
/// before Bevy sends the frame's asset events, so that a material is drawn
/// with the right key from its first frame on.
pub fn resolve_phong_shading(
    shading: Res<PhongShading>,
    lighting: Option<Res<PhongGlobalLighting>>,
    mut materials: ResMut<Assets<PhongMaterial>>,
    mut stale: Local<Vec<AssetId<PhongMaterial>>>,
) {
    // Without the lighting resource (no `PhongLightingPlugin`): one-sided.
    let two_sided = lighting.is_some_and(|l| l.two_sided);
    let wanted = ComputedPhongShading::new(*shading, two_sided);
    stale.clear();
    stale.extend(
        materials
            .iter()
            .filter(|(_, material)| material.computed != wanted)
            .map(|(id, _)| id),
    );
    for &id in stale.iter() {
        if let Some(mut material) = materials.get_mut(id) {
            material.computed = wanted;
        }
    }
}

/// What [`PhongMaterial`] specializes its pipeline on (one shader variant per
/// distinct key).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PhongMaterialKey {
    /// Phong or Blinn specular (`PHONG_SPECULAR_BLINN` shader def).
    pub specular_model: SpecularModel,
    /// No back-face culling.
    pub double_sided: bool,
    /// Two-sided lighting, the scene's (`PHONG_TWO_SIDED`): Gouraud shading
    /// evaluates and sends a back-face colour only with it.
    pub two_sided: bool,
    /// A diffuse texture is bound (`PHONG_DIFFUSE_TEXTURE` shader def).
    pub textured: bool,
    /// A normal map is bound (`PHONG_NORMAL_MAP`; used with mesh tangents).
    pub normal_mapped: bool,
    /// An emissive map is bound (`PHONG_EMISSIVE_TEXTURE`).
    pub emissive_textured: bool,
    /// A specular map is bound (`PHONG_SPECULAR_TEXTURE`).
    pub specular_textured: bool,
    /// Alpha masking (`PHONG_ALPHA_MASK`).
    pub alpha_mask: bool,
    /// Flat (`PHONG_SHADING_FLAT`), Gouraud (`PHONG_SHADING_GOURAUD`) or Phong.
    pub shading: ShadingMode,
    /// The mesh's vertex normals are its faces' ([`PhongMaterial::flat_vertex_normals`]):
    /// flat shading evaluates the equation per vertex (`PHONG_FLAT_PER_VERTEX`).
    pub flat_vertex_normals: bool,
    /// Screen-linear or perspective-correct (`PHONG_INTERPOLATE_PERSPECTIVE`),
    /// the material's pinned one or the scene's.
    pub interpolation: PhongInterpolation,
    /// The viewer model the material pins (`PHONG_VIEWER_LOCAL`,
    /// `PHONG_VIEWER_INFINITE`); `None`: the scene's, a flag of the light
    /// buffer.
    pub viewer: Option<ViewerModel>,
    /// RGBA or colour-index lighting (`PHONG_COLOR_INDEX`; the texture maps
    /// are then not applied).
    pub color_mode: ColorMode,
    /// The picture or a debug view (`PHONG_DEBUG_VIEW`, the view's
    /// [`debug_view_id`](crate::render::debug_view_id); maps are then not
    /// applied, but for the normal map in the normals view).
    pub debug_view: DebugView,
}

impl PhongMaterialKey {
    /// Whether any texture map is bound (then Gouraud shading sends the
    /// equation's three parts to the fragment stage, see
    /// [`ShadingMode::Gouraud`]).
    pub fn any_map(&self) -> bool {
        self.textured || self.emissive_textured || self.specular_textured
    }

    /// Whether the vertex stage evaluates the equation: Gouraud shading, and
    /// flat shading of a mesh whose normals are its faces'.
    pub fn vertex_lighting(&self) -> bool {
        match self.shading {
            ShadingMode::Gouraud => true,
            ShadingMode::Flat => self.flat_vertex_normals,
            ShadingMode::Phong => false,
        }
    }

    /// Whether the lighting computes colour indices.
    pub fn color_index(&self) -> bool {
        self.color_mode == ColorMode::Index
    }

    /// The shader defs this key sets, for both stages.
    pub fn shader_defs(&self) -> Vec<ShaderDefVal> {
        let mut defs = Vec::new();
        if self.specular_model == SpecularModel::Blinn {
            defs.push("PHONG_SPECULAR_BLINN".into());
        }
        for (on, def) in [
            (self.two_sided, "PHONG_TWO_SIDED"),
            (self.textured, "PHONG_DIFFUSE_TEXTURE"),
            (self.normal_mapped, "PHONG_NORMAL_MAP"),
            (self.emissive_textured, "PHONG_EMISSIVE_TEXTURE"),
            (self.specular_textured, "PHONG_SPECULAR_TEXTURE"),
            (self.alpha_mask, "PHONG_ALPHA_MASK"),
        ] {
            if on {
                defs.push(def.into());
            }
        }
        // What the fragment stage reads of the vertex stage's world position
        // and normal (the position also for fog): only what it reads is sent.
        if !self.vertex_lighting() {
            defs.push("PHONG_FRAGMENT_POSITION".into());
        }
        if self.shading == ShadingMode::Phong {
            defs.push("PHONG_FRAGMENT_NORMAL".into());
        }
        match self.shading {
            ShadingMode::Flat => {
                defs.push("PHONG_SHADING_FLAT".into());
                if self.flat_vertex_normals {
                    defs.push("PHONG_FLAT_PER_VERTEX".into());
                }
            }
            ShadingMode::Gouraud => defs.push("PHONG_SHADING_GOURAUD".into()),
            ShadingMode::Phong => {}
        }
        if self.vertex_lighting() {
            defs.push("PHONG_VERTEX_LIGHTING".into());
            if self.any_map() && !self.color_index() && self.debug_view == DebugView::Off {
                defs.push("PHONG_VERTEX_PARTS".into());
            }
        }
        if self.interpolation == PhongInterpolation::Perspective {
            defs.push("PHONG_INTERPOLATE_PERSPECTIVE".into());
        }
        match self.viewer {
            Some(ViewerModel::Local) => defs.push("PHONG_VIEWER_LOCAL".into()),
            Some(ViewerModel::Infinite) => defs.push("PHONG_VIEWER_INFINITE".into()),
            None => {}
        }
        if self.color_index() {
            defs.push("PHONG_COLOR_INDEX".into());
        }
        if self.debug_view != DebugView::Off {
            defs.push(ShaderDefVal::UInt(
                "PHONG_DEBUG_VIEW".into(),
                crate::render::debug_view_id(self.debug_view),
            ));
        }
        defs
    }
}

impl PhongMaterialKey {
    /// The shader defs that depend on the mesh as well: a normal map is
    /// applied (`PHONG_APPLY_NORMAL_MAP`) in Phong shading of a mesh that has
    /// tangents.
    pub fn mesh_shader_defs(&self, mesh_has_tangents: bool) -> Vec<ShaderDefVal> {
        if self.normal_mapped
            && self.shading == ShadingMode::Phong
            && !self.color_index()
            && mesh_has_tangents
        {
            vec!["PHONG_APPLY_NORMAL_MAP".into()]
        } else {
            Vec::new()
        }
    }
}
