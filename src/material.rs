//! [`PhongMaterial`]: the surface reflectivities `K_A, K_D, K_S, n` and `I_E`.

use bevy::{
    asset::{AssetLoadFailedEvent, uuid_handle},
    mesh::MeshVertexBufferLayoutRef,
    pbr::{Material, MaterialPipeline, MaterialPipelineKey},
    prelude::*,
    render::{
        render_resource::{
            AsBindGroup, AsBindGroupError, BindGroupLayout, BindGroupLayoutEntry,
            RenderPipelineDescriptor, ShaderType, SpecializedMeshPipelineError,
            UnpreparedBindGroup,
        },
        renderer::RenderDevice,
        storage::ShaderBuffer,
    },
    shader::{ShaderDefVal, ShaderRef},
};

use crate::{
    reference,
    sanitize::Sanitizer,
    shading::{PhongInterpolation, ShadingMode},
};

pub use crate::reference::SpecularModel;

/// Default shininess exponent `n`.
pub const DEFAULT_SHININESS: f32 = 32.0;

/// The asset path of the material's WGSL (vertex and fragment stages).
pub const PHONG_MATERIAL_SHADER_PATH: &str =
    "embedded://bevy_phong/render/shaders/phong_material.wgsl";

/// The one light buffer every [`PhongMaterial`] binds; the plugin rewrites it
/// when the lights change (see [`crate::render`]).
pub const PHONG_LIGHTS_BUFFER: Handle<ShaderBuffer> =
    uuid_handle!("3f6b1f8e-5a0c-4d55-9a43-7f2e2b9c6d10");

/// The one light-grid buffer every [`PhongMaterial`] binds (a
/// [`LightGrid`](crate::render::LightGrid) as 32-bit words), rewritten with
/// [`PHONG_LIGHTS_BUFFER`].
pub const PHONG_LIGHT_GRID_BUFFER: Handle<ShaderBuffer> =
    uuid_handle!("8d2c4a71-0e6b-4f39-b5d8-1a9c3e7f5b24");

/// A material lit by the classic illumination model:
/// `I = I_E + K_A I_AL + sum [K_D (N.L) I_L + K_S (V.R)^n I_L]`.
///
/// Colours are Bevy [`Color`]s; [`PhongGlobalLighting::color_space`](crate::PhongGlobalLighting::color_space)
/// says whether the equation sees their linear or their display (sRGB-encoded)
/// values. Changing a field re-prepares this material only; lights and
/// toggles never touch material assets.
#[derive(Asset, TypePath, Debug, Clone, PartialEq)]
pub struct PhongMaterial {
    /// `K_A`, ambient reflectivity. Default `srgb(0.8, 0.8, 0.8)`.
    pub ambient: Color,
    /// `K_D`, diffuse reflectivity. Default `srgb(0.8, 0.8, 0.8)`.
    pub diffuse: Color,
    /// `K_S`, specular reflectivity. Default `srgb(0.5, 0.5, 0.5)`.
    pub specular: Color,
    /// `n`, the shininess exponent, `>= 0`. Default [`DEFAULT_SHININESS`] (32).
    pub shininess: f32,
    /// `I_E`, light the surface emits without any light. Default black.
    pub emissive: Color,
    /// A texture whose colour multiplies `K_A` and `K_D` (needs UVs on the
    /// mesh). Default `None`. If it fails to load, a warning is logged and the
    /// field is reset to `None`.
    pub diffuse_texture: Option<Handle<Image>>,
    /// Phong's `(V.R)^n` (default) or Blinn's `(N.H)^n`.
    pub specular_model: SpecularModel,
    /// Draw back faces too (no culling). Default `false`. How back faces are
    /// lit is set by [`PhongGlobalLighting::two_sided`](crate::PhongGlobalLighting::two_sided).
    pub double_sided: bool,
    /// Where the equation is evaluated: flat, Gouraud or Phong (the default).
    /// [`PhongShading::override_mode`](crate::PhongShading::override_mode)
    /// replaces it for the whole scene.
    pub shading: ShadingMode,
}

impl Default for PhongMaterial {
    fn default() -> Self {
        Self {
            ambient: Color::srgb(0.8, 0.8, 0.8),
            diffuse: Color::srgb(0.8, 0.8, 0.8),
            specular: Color::srgb(0.5, 0.5, 0.5),
            shininess: DEFAULT_SHININESS,
            emissive: Color::BLACK,
            diffuse_texture: None,
            specular_model: SpecularModel::Phong,
            double_sided: false,
            shading: ShadingMode::Phong,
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

    /// The sanitized reflectivities in `space`, as the CPU reference takes them.
    pub fn to_reference(
        &self,
        space: crate::PhongColorSpace,
        s: &mut Sanitizer,
    ) -> reference::Material {
        reference::Material {
            ambient: s.color("ambient", space.rgb(self.ambient)),
            diffuse: s.color("diffuse", space.rgb(self.diffuse)),
            specular: s.color("specular", space.rgb(self.specular)),
            emissive: s.color("emissive", space.rgb(self.emissive)),
            shininess: s.non_negative("shininess", self.shininess, DEFAULT_SHININESS),
            specular_model: self.specular_model,
        }
    }

    /// Sets the shading mode.
    pub fn with_shading(mut self, shading: ShadingMode) -> Self {
        self.shading = shading;
        self
    }

    /// The pipeline key: what is chosen by shader specialization, with the
    /// scene-wide [`PhongShading`](crate::PhongShading) applied.
    pub fn key(&self) -> PhongMaterialKey {
        let scene = crate::shading::current_shading();
        PhongMaterialKey {
            specular_model: self.specular_model,
            double_sided: self.double_sided,
            textured: self.diffuse_texture.is_some(),
            shading: scene.effective_mode(self.shading),
            interpolation: scene.interpolation,
        }
    }

    fn bindings(&self) -> PhongMaterialBindings {
        // Warnings for bad values are logged once per asset change in the
        // main world (`warn_invalid_phong_materials`); here they are silent.
        let mut s = Sanitizer::new();
        let linear = self.to_reference(crate::PhongColorSpace::Linear, &mut s);
        let display = self.to_reference(crate::PhongColorSpace::Display, &mut s);
        PhongMaterialBindings {
            uniform: PhongMaterialUniform {
                linear_ambient: linear.ambient,
                shininess: linear.shininess,
                linear_diffuse: linear.diffuse,
                linear_specular: linear.specular,
                linear_emissive: linear.emissive,
                display_ambient: display.ambient,
                display_diffuse: display.diffuse,
                display_specular: display.specular,
                display_emissive: display.emissive,
            },
            diffuse_texture: self.diffuse_texture.clone(),
            lights: PHONG_LIGHTS_BUFFER,
            light_grid: PHONG_LIGHT_GRID_BUFFER,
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
    /// A diffuse texture is bound (`PHONG_DIFFUSE_TEXTURE` shader def).
    pub textured: bool,
    /// Flat (`PHONG_SHADING_FLAT`), Gouraud (`PHONG_SHADING_GOURAUD`) or Phong.
    pub shading: ShadingMode,
    /// Screen-linear or perspective-correct (`PHONG_INTERPOLATE_PERSPECTIVE`).
    pub interpolation: PhongInterpolation,
}

impl PhongMaterialKey {
    /// The shader defs this key sets, for both stages.
    pub fn shader_defs(&self) -> Vec<ShaderDefVal> {
        let mut defs = Vec::new();
        if self.specular_model == SpecularModel::Blinn {
            defs.push("PHONG_SPECULAR_BLINN".into());
        }
        if self.textured {
            defs.push("PHONG_DIFFUSE_TEXTURE".into());
        }
        match self.shading {
            ShadingMode::Flat => defs.push("PHONG_SHADING_FLAT".into()),
            ShadingMode::Gouraud => defs.push("PHONG_SHADING_GOURAUD".into()),
            ShadingMode::Phong => {}
        }
        if self.interpolation == PhongInterpolation::Perspective {
            defs.push("PHONG_INTERPOLATE_PERSPECTIVE".into());
        }
        defs
    }
}

/// The material uniform: colours in both colour spaces, so switching spaces
/// touches no material. Mirrors `PhongMaterial` in `phong_types.wgsl`.
#[derive(ShaderType, Debug, Clone, Copy, PartialEq)]
struct PhongMaterialUniform {
    linear_ambient: Vec3,
    shininess: f32,
    linear_diffuse: Vec3,
    linear_specular: Vec3,
    linear_emissive: Vec3,
    display_ambient: Vec3,
    display_diffuse: Vec3,
    display_specular: Vec3,
    display_emissive: Vec3,
}

/// The bind group of a [`PhongMaterial`], derived (an implementation detail,
/// public only because it names `PhongMaterial`'s `AsBindGroup::Param`); the material
/// delegates to it so that users never see the shared light buffer.
#[derive(AsBindGroup)]
pub struct PhongMaterialBindings {
    #[uniform(0, visibility(vertex, fragment))]
    uniform: PhongMaterialUniform,
    #[texture(1)]
    #[sampler(2)]
    diffuse_texture: Option<Handle<Image>>,
    #[storage(3, read_only, visibility(vertex, fragment))]
    lights: Handle<ShaderBuffer>,
    #[storage(4, read_only, visibility(vertex, fragment))]
    light_grid: Handle<ShaderBuffer>,
}

impl AsBindGroup for PhongMaterial {
    type Data = PhongMaterialKey;
    type Param = <PhongMaterialBindings as AsBindGroup>::Param;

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
        PhongMaterialBindings::bind_group_layout_entries(render_device, force_no_bindless)
    }
}

impl Material for PhongMaterial {
    fn vertex_shader() -> ShaderRef {
        PHONG_MATERIAL_SHADER_PATH.into()
    }

    fn fragment_shader() -> ShaderRef {
        PHONG_MATERIAL_SHADER_PATH.into()
    }

    fn specialize(
        _pipeline: &MaterialPipeline,
        descriptor: &mut RenderPipelineDescriptor,
        _layout: &MeshVertexBufferLayoutRef,
        key: MaterialPipelineKey<Self>,
    ) -> Result<(), SpecializedMeshPipelineError> {
        let key = key.bind_group_data;
        if key.double_sided {
            descriptor.primitive.cull_mode = None;
        }
        let defs = key.shader_defs();
        descriptor.vertex.shader_defs.extend(defs.iter().cloned());
        if let Some(fragment) = descriptor.fragment.as_mut() {
            fragment.shader_defs.extend(defs);
        }
        Ok(())
    }
}

/// Logs one warning per added or modified [`PhongMaterial`] whose values are
/// invalid (NaN, infinite or negative colours, bad shininess). The values are
/// sanitized where the material is prepared for the GPU; see [`crate::sanitize`].
///
/// Runs in `PostUpdate`, in [`PhongSystems::ValidateMaterials`](crate::PhongSystems::ValidateMaterials).
pub fn warn_invalid_phong_materials(
    mut events: MessageReader<AssetEvent<PhongMaterial>>,
    materials: Res<Assets<PhongMaterial>>,
) {
    for event in events.read() {
        let (AssetEvent::Added { id } | AssetEvent::Modified { id }) = event else {
            continue;
        };
        if let Some(material) = materials.get(*id) {
            let mut s = Sanitizer::new();
            material.to_reference(crate::PhongColorSpace::Linear, &mut s);
            s.warn(&format!("PhongMaterial {id}"));
        }
    }
}

/// Resets `diffuse_texture` to `None` (with a warning) on every material whose
/// texture failed to load, so the mesh is drawn untextured instead of not at all.
///
/// Runs in `PostUpdate`, in [`PhongSystems::ValidateMaterials`](crate::PhongSystems::ValidateMaterials).
pub fn drop_failed_textures(
    mut failures: MessageReader<AssetLoadFailedEvent<Image>>,
    mut materials: ResMut<Assets<PhongMaterial>>,
) {
    for failure in failures.read() {
        let affected: Vec<_> = materials
            .iter()
            .filter(|(_, m)| m.diffuse_texture.as_ref().map(Handle::id) == Some(failure.id))
            .map(|(id, _)| id)
            .collect();
        for id in affected {
            warn!(
                "bevy_phong: PhongMaterial {id}: diffuse texture `{}` failed to load ({}); drawing without it",
                failure.path, failure.error
            );
            if let Some(mut material) = materials.get_mut(id) {
                material.diffuse_texture = None;
            }
        }
    }
}
