//! The CPU scan-line renderer ([`scanline`](super::scanline)) on a Bevy world: what
//! a camera sees drawn with [`PhongMaterial`], lit by the gathered lights, as
//! a [`RasterScene`] to render on the CPU and compare with the GPU.
//!
//! What is taken from the world: every visible entity with a `Mesh3d` and a
//! `MeshMaterial3d<PhongMaterial>` on a render layer the camera sees (triangle lists; skinned meshes are
//! skinned on the CPU as Bevy's shader skins them), the material as the
//! shader sees it (sanitized, in the working colour space, with the
//! scene-wide shading resolved), its texture and sampler, the lights of
//! [`PhongGatheredLights`], the interpolation and colour mode of
//! [`PhongShading`] (and in colour-index mode the [`ColorIndexPalette`]), the
//! camera's transform, perspective projection and clear colour. Call it
//! after an update, when the lights are gathered and the materials resolved.

use bevy::{
    camera::primitives::MeshAabb,
    camera::{ClearColorConfig, Projection, visibility::RenderLayers},
    image::{ImageAddressMode, ImageFilterMode, ImageSampler},
    light::{NotShadowCaster, NotShadowReceiver},
    mesh::{
        Indices, PrimitiveTopology, UvChannel, VertexAttributeValues,
        morph::{MeshMorphWeights, MorphWeights},
        skinning::{SkinnedMesh, SkinnedMeshInverseBindposes},
    },
    pbr::DistanceFog,
    platform::collections::HashMap,
    prelude::*,
};

use bevy_phong::{
    ColorControl, ColorIndexPalette, ColorMode, PhongColorSpace, PhongGatheredLights,
    PhongGlobalLighting, PhongMaterial, PhongProvokedMesh, PhongShading,
    reference::{
        self,
        fog::Fog,
        sanitize::Sanitizer,
        texture::{RasterTexture, TextureAddress},
        visibility::{Cutout, OccluderId, Occluders},
    },
};

use crate::scanline::{
    RasterCamera, RasterMaterial, RasterMesh, RasterMetallicRoughness, RasterObject, RasterScene,
};

/// Why a world could not be turned into a [`RasterScene`].
#[derive(Debug, Clone, PartialEq)]
pub enum RasterError {
    /// The camera entity has no `GlobalTransform` or no perspective
    /// projection.
    Camera(String),
    /// A mesh the renderer cannot draw (not a triangle list, positions not
    /// 3 floats): the entity and why.
    Mesh(Entity, String),
}

impl core::fmt::Display for RasterError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Camera(why) => write!(f, "the camera: {why}"),
            Self::Mesh(entity, why) => write!(f, "the mesh of {entity}: {why}"),
        }
    }
}

impl std::error::Error for RasterError {}

/// The scene `camera` sees, rendering a `width` × `height` image.
pub fn scene_from_world(
    world: &mut World,
    camera: Entity,
    width: u32,
    height: u32,
) -> Result<RasterScene, RasterError> {
    let camera_entity = camera;
    let (clear, camera) = raster_camera(world, camera, width, height)?;
    let gathered = world.resource::<PhongGatheredLights>().clone();
    let space = gathered.color_space();
    let shading = *world.resource::<PhongShading>();
    let interpolation = shading.interpolation;
    let scene_color_control = world
        .get_resource::<PhongGlobalLighting>()
        .map_or(ColorControl::default(), |l| l.color_control);
    // Colour-index mode: the palette as the shader sees it.
    let palette = (shading.color_mode == ColorMode::Index).then(|| {
        world
            .resource::<ColorIndexPalette>()
            .working_colors(space, &mut Sanitizer::new())
    });

    // What the camera's render layers see (the default layer 0 for both
    // without any).
    let camera_layers = world
        .get::<RenderLayers>(camera_entity)
        .cloned()
        .unwrap_or_default();
    let mut drawn = world.query::<(
        Entity,
        &Mesh3d,
        &MeshMaterial3d<PhongMaterial>,
        &GlobalTransform,
        Option<&InheritedVisibility>,
        Option<&SkinnedMesh>,
        Option<&RenderLayers>,
        Has<NotShadowReceiver>,
        Option<&MeshMorphWeights>,
        Option<&PhongProvokedMesh>,
    )>();
    let occluders = if gathered.casts_shadows() {
        occluders(world, &camera_layers)?
    } else {
        (Occluders::default(), Vec::new())
    };
    let mut scene = RasterScene {
        meshes: Vec::new(),
        textures: Vec::new(),
        objects: Vec::new(),
        lights: gathered.lights().to_vec(),
        lighting: *gathered.lighting(),
        interpolation,
        provoking_vertex: shading.provoking_vertex,
        display_space: space == PhongColorSpace::Display,
        clear,
        fog: raster_fog(world, camera_entity, space),
        palette,
        debug_view: shading.debug_view,
        camera,
        occluders: occluders.0,
        occluder_names: occluders.1,
    };
    let mut mesh_index: HashMap<AssetId<Mesh>, usize> = HashMap::default();
    let mut texture_index: HashMap<AssetId<Image>, usize> = HashMap::default();
    let meshes = world.resource::<Assets<Mesh>>();
    let images = world.resource::<Assets<Image>>();
    let materials = world.resource::<Assets<PhongMaterial>>();
    let bindposes = world.resource::<Assets<SkinnedMeshInverseBindposes>>();
    for (
        entity,
        mesh,
        material,
        transform,
        visibility,
        skin,
        layers,
        not_receiver,
        morph,
        provoked,
    ) in drawn.iter(world)
    {
        // The entity's own mesh, not the rotated copy the GPU draws under
        // OpenGL's last provoking vertex: the renderer takes the last
        // vertex itself (`RasterScene::provoking_vertex`).
        let mesh = provoked.map_or(&mesh.0, |p| &p.original);
        if visibility.is_some_and(|v| !v.get())
            || !camera_layers.intersects(layers.unwrap_or(&RenderLayers::default()))
        {
            continue;
        }
        let (Some(data), Some(material)) = (meshes.get(mesh), materials.get(&material.0)) else {
            continue;
        };
        let mut texture = |handle: &Option<Handle<Image>>| {
            let handle = handle.as_ref()?;
            if let Some(&i) = texture_index.get(&handle.id()) {
                return Some(i);
            }
            let texture = raster_texture(images.get(handle)?)?;
            scene.textures.push(texture);
            texture_index.insert(handle.id(), scene.textures.len() - 1);
            Some(scene.textures.len() - 1)
        };
        let raster_material = RasterMaterial {
            material: material.to_reference(space, &mut Sanitizer::new()),
            texture: texture(&material.diffuse_texture),
            normal_map: texture(&material.normal_map),
            emissive_texture: texture(&material.emissive_texture),
            specular_texture: texture(&material.specular_texture),
            occlusion_texture: texture(&material.occlusion_texture),
            occlusion_strength: material.sanitized_occlusion_strength(&mut Sanitizer::new()),
            occlusion_uv_b: material.occlusion_channel == UvChannel::Uv1,
            alpha: material.alpha(),
            alpha_cutoff: matches!(
                material.alpha_mode,
                AlphaMode::Mask(_) | AlphaMode::AlphaToCoverage
            )
            .then(|| material.sanitized_cutoff()),
            blend: bevy_phong::PhongBlend::of(material.alpha_mode),
            double_sided: material.double_sided,
            shading: shading.effective_mode(material.shading),
            color_indices: material.sanitized_color_indices(&mut Sanitizer::new()),
            viewer: material.pinned.viewer,
            interpolation: material.pinned.interpolation,
            color_control: material.pinned.color_control_or(scene_color_control),
            back: material.back.as_ref().map(|back| {
                let mut s = Sanitizer::new();
                let indices = material.sanitized_color_indices(&mut s);
                (
                    back.to_reference(space, material.specular_model, &mut s),
                    back.sanitized_color_indices(indices, &mut s),
                )
            }),
            vertex_colors: !material.ignore_vertex_colors,
            vertex_color_mode: material.vertex_color_mode,
            uv_transform: material.sanitized_uv_transform(&mut Sanitizer::new()),
            metallic_roughness: material.metallic_roughness.as_ref().map(|mr| {
                RasterMetallicRoughness {
                    parameters: mr.to_reference(&mut Sanitizer::new()),
                    texture: texture(&Some(mr.texture.clone())),
                }
            }),
        };
        let morphed = morph.is_some() && data.get_morph_targets().is_some();
        let (mesh, world_from_local) = match (skin, morphed) {
            // Skinned or morphed: a mesh of its own, as it is drawn.
            (Some(_), _) | (None, true) => {
                let (posed, world_from_local) =
                    posed_mesh(world, entity, data, transform, skin, morph, bindposes)?;
                scene.meshes.push(posed);
                (scene.meshes.len() - 1, world_from_local)
            }
            (None, false) => {
                let index = match mesh_index.get(&mesh.id()) {
                    Some(&i) => i,
                    None => {
                        let raster =
                            raster_mesh(data).map_err(|why| RasterError::Mesh(entity, why))?;
                        scene.meshes.push(raster);
                        mesh_index.insert(mesh.id(), scene.meshes.len() - 1);
                        scene.meshes.len() - 1
                    }
                };
                (index, transform.to_matrix())
            }
        };
        scene.objects.push(RasterObject {
            mesh,
            world_from_local,
            material: raster_material,
            receive_shadows: !not_receiver,
            // Where Bevy sorts a transparent mesh from: its bounds' centre
            // (before morphing and skinning) through its transform.
            sort_center: transform.transform_point(aabb_center(data)),
        });
    }
    Ok(scene)
}

/// Each joint's world matrix times its inverse bind pose, as Bevy's
/// `skin_model` blends them.
fn joint_matrices(
    world: &World,
    skin: &SkinnedMesh,
    bindposes: &Assets<SkinnedMeshInverseBindposes>,
) -> Vec<Mat4> {
    skin.joints
        .iter()
        .zip(
            bindposes
                .get(&skin.inverse_bindposes)
                .map_or(&[][..], |b| &b[..]),
        )
        .map(|(&joint, inverse)| {
            let global = world
                .get::<GlobalTransform>(joint)
                .map_or(Mat4::IDENTITY, GlobalTransform::to_matrix);
            global * *inverse
        })
        .collect()
}

/// Every triangle that casts shadows, in world space: of each visible mesh
/// (whatever its material) on a layer `camera_layers` sees, without
/// `NotShadowCaster`; and each casting object's name (its `Name`, else its
/// entity), numbered as the [`OccluderId`]s number them.
fn occluders(
    world: &mut World,
    camera_layers: &RenderLayers,
) -> Result<(Occluders, Vec<String>), RasterError> {
    let mut casters = world.query_filtered::<(
        Entity,
        &Mesh3d,
        &GlobalTransform,
        Option<&InheritedVisibility>,
        Option<&SkinnedMesh>,
        Option<&RenderLayers>,
        Option<&Name>,
        Option<&MeshMaterial3d<PhongMaterial>>,
        Option<&MeshMorphWeights>,
    ), Without<NotShadowCaster>>();
    let meshes = world.resource::<Assets<Mesh>>();
    let bindposes = world.resource::<Assets<SkinnedMeshInverseBindposes>>();
    let materials = world.resource::<Assets<PhongMaterial>>();
    let images = world.resource::<Assets<Image>>();
    let (mut triangles, mut names) = (Vec::new(), Vec::new());
    for (entity, mesh, transform, visibility, skin, layers, name, material, morph) in
        casters.iter(world)
    {
        if visibility.is_some_and(|v| !v.get())
            || !camera_layers.intersects(layers.unwrap_or(&RenderLayers::default()))
        {
            continue;
        }
        let Some(data) = meshes.get(&mesh.0) else {
            continue;
        };
        let (raster, world_from_local) =
            posed_mesh(world, entity, data, transform, skin, morph, bindposes)?;
        let object = names.len() as u32;
        names.push(name.map_or_else(|| format!("{entity}"), |n| format!("{n} ({entity})")));
        // An alpha-masked or blended PhongMaterial lets light through where
        // it is cut out, as its prepass discards.
        let masked = material
            .and_then(|m| materials.get(&m.0))
            .filter(|m| m.casts_cut_out_shadows());
        let texture = masked
            .and_then(|m| m.diffuse_texture.as_ref())
            .and_then(|h| images.get(h))
            .and_then(raster_texture)
            .map(std::sync::Arc::new);
        let cutout = |tri: &[u32]| {
            let m = masked?;
            let transform = m.sanitized_uv_transform(&mut Sanitizer::new());
            let uv = |i: u32| {
                transform.transform_point2(
                    raster
                        .uvs
                        .as_ref()
                        .and_then(|uvs| uvs.get(i as usize).copied())
                        .unwrap_or(Vec2::ZERO),
                )
            };
            // The vertex colours' alpha multiplies the material's, as in the
            // prepass.
            // (The alpha of a colour that replaces the diffuse colour replaces
            // the material's; that of one that replaces another is unused.)
            let mode = m.vertex_color_mode;
            let colored = raster.colors.is_some() && !m.ignore_vertex_colors;
            let corner_alpha = |i: u32| match (&raster.colors, colored) {
                (Some(colors), true) => colors.get(i as usize).map_or(1.0, |&c| {
                    mode.alpha(1.0, bevy_phong::reference::usable_vertex_color(c).w)
                }),
                _ => 1.0,
            };
            let material_alpha = if colored {
                mode.alpha(m.alpha(), 1.0)
            } else {
                m.alpha()
            };
            Some(std::sync::Arc::new(Cutout {
                uv: [uv(tri[0]), uv(tri[1]), uv(tri[2])],
                corner_alpha: [
                    corner_alpha(tri[0]),
                    corner_alpha(tri[1]),
                    corner_alpha(tri[2]),
                ],
                alpha: material_alpha,
                cutoff: m.sanitized_cutoff(),
                texture: texture.clone().filter(|_| raster.uvs.is_some()),
            }))
        };
        let corner = |i: u32| {
            raster
                .positions
                .get(i as usize)
                .map(|&p| world_from_local.transform_point3(p))
        };
        for (t, tri) in raster.indices.chunks_exact(3).enumerate() {
            if let (Some(a), Some(b), Some(c)) = (corner(tri[0]), corner(tri[1]), corner(tri[2])) {
                triangles.push((
                    [a, b, c],
                    OccluderId {
                        object,
                        triangle: t as u32,
                    },
                    cutout(tri),
                ));
            }
        }
    }
    Ok((Occluders::with_cutouts(triangles), names))
}

/// The equation at pixel `(x, y)` of a `width` × `height` image of what
/// `camera` sees, as the CPU scan-line renderer draws it: the triangle, the
/// scan line's interpolation, the equation term by term and the bytes
/// ([`scanline::trace`](crate::scanline::trace)). `None` where no triangle covers the pixel.
/// What the room's probe (key `P`) shows.
pub fn trace_pixel(
    world: &mut World,
    camera: Entity,
    (width, height): (u32, u32),
    (x, y): (u32, u32),
) -> Result<Option<crate::scanline::PixelTrace>, RasterError> {
    let scene = scene_from_world(world, camera, width, height)?;
    Ok(crate::scanline::trace(&scene, x, y))
}

/// The camera and the clear colour's bytes.
fn raster_camera(
    world: &World,
    entity: Entity,
    width: u32,
    height: u32,
) -> Result<([u8; 4], RasterCamera), RasterError> {
    let transform = world
        .get::<GlobalTransform>(entity)
        .ok_or_else(|| RasterError::Camera(format!("{entity} has no GlobalTransform")))?;
    let Some(Projection::Perspective(projection)) = world.get::<Projection>(entity) else {
        return Err(RasterError::Camera(format!(
            "{entity} has no perspective projection"
        )));
    };
    let clear = match world.get::<Camera>(entity).map(|c| &c.clear_color) {
        Some(ClearColorConfig::Custom(color)) => *color,
        _ => world
            .get_resource::<ClearColor>()
            .map_or(ClearColor::default().0, |c| c.0),
    };
    // The sRGB target stores the encoded linear colour.
    let c = clear.to_srgba();
    let byte = |v: f32| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    Ok((
        [byte(c.red), byte(c.green), byte(c.blue), byte(c.alpha)],
        RasterCamera {
            world_from_view: transform.to_matrix(),
            fov_y: projection.fov,
            near: projection.near,
            width,
            height,
        },
    ))
}

/// Two floats per vertex (UVs), if the attribute has them.
fn float2(values: Option<&VertexAttributeValues>) -> Option<Vec<Vec2>> {
    match values? {
        VertexAttributeValues::Float32x2(v) => {
            Some(v.iter().map(|p| Vec2::from_array(*p)).collect())
        }
        _ => None,
    }
}

fn float3(values: Option<&VertexAttributeValues>) -> Option<Vec<Vec3>> {
    match values? {
        VertexAttributeValues::Float32x3(v) => {
            Some(v.iter().map(|p| Vec3::from_array(*p)).collect())
        }
        _ => None,
    }
}

/// A mesh's vertex colours (`Mesh::ATTRIBUTE_COLOR`, four floats as Bevy's
/// mesh pipeline binds them), if it has them.
fn vertex_colors(mesh: &Mesh) -> Option<Vec<Vec4>> {
    match mesh.attribute(Mesh::ATTRIBUTE_COLOR)? {
        VertexAttributeValues::Float32x4(v) => {
            Some(v.iter().map(|c| Vec4::from_array(*c)).collect())
        }
        _ => None,
    }
}

/// A Bevy mesh as the renderer takes it.
fn raster_mesh(mesh: &Mesh) -> Result<RasterMesh, String> {
    if mesh.primitive_topology() != PrimitiveTopology::TriangleList {
        return Err(format!(
            "{:?}, not a triangle list",
            mesh.primitive_topology()
        ));
    }
    let positions =
        float3(mesh.attribute(Mesh::ATTRIBUTE_POSITION)).ok_or("no positions of three floats")?;
    let normals = float3(mesh.attribute(Mesh::ATTRIBUTE_NORMAL));
    let uvs = float2(mesh.attribute(Mesh::ATTRIBUTE_UV_0));
    let uvs_b = float2(mesh.attribute(Mesh::ATTRIBUTE_UV_1));
    let tangents = match mesh.attribute(Mesh::ATTRIBUTE_TANGENT) {
        Some(VertexAttributeValues::Float32x4(v)) => {
            Some(v.iter().map(|p| Vec4::from_array(*p)).collect())
        }
        _ => None,
    };
    let colors = vertex_colors(mesh);
    let indices = match mesh.indices() {
        Some(Indices::U16(i)) => i.iter().map(|&i| u32::from(i)).collect(),
        Some(Indices::U32(i)) => i.clone(),
        None => (0..positions.len() as u32).collect(),
    };
    Ok(RasterMesh {
        positions,
        normals,
        uvs,
        uvs_b,
        tangents,
        colors,
        indices,
    })
}

/// The centre of a mesh's bounds (Bevy's `Mesh::compute_aabb`, the origin
/// for none): what Bevy sorts transparent meshes by.
fn aabb_center(mesh: &Mesh) -> Vec3 {
    mesh.compute_aabb()
        .map_or(Vec3::ZERO, |aabb| Vec3::from(aabb.center))
}

/// `entity`'s mesh `data` as it is drawn, and the matrix that places it:
/// morphed by its weights in its own space, then skinned (the vertices in
/// world space, per vertex as Bevy's `skin_model` blends the joints'
/// matrices, placed by the identity); else placed by its transform.
fn posed_mesh(
    world: &World,
    entity: Entity,
    data: &Mesh,
    transform: &GlobalTransform,
    skin: Option<&SkinnedMesh>,
    morph: Option<&MeshMorphWeights>,
    bindposes: &Assets<SkinnedMeshInverseBindposes>,
) -> Result<(RasterMesh, Mat4), RasterError> {
    let mut raster = raster_mesh(data).map_err(|why| RasterError::Mesh(entity, why))?;
    if let Some(weights) = morph_weights(world, morph) {
        morph_mesh(&mut raster, data, &weights);
    }
    let world_from_local = match skin {
        Some(skin) => {
            let joints = joint_matrices(world, skin, bindposes);
            skin_mesh(&mut raster, data, &joints).map_err(|why| RasterError::Mesh(entity, why))?;
            Mat4::IDENTITY
        }
        None => transform.to_matrix(),
    };
    Ok((raster, world_from_local))
}

/// The weights of an entity's morph targets, as Bevy's `extract_morphs`
/// reads them: its `MeshMorphWeights`, or the `MorphWeights` of the entity
/// it refers to (a glTF mesh's node).
fn morph_weights(world: &World, weights: Option<&MeshMorphWeights>) -> Option<Vec<f32>> {
    match weights? {
        MeshMorphWeights::Value { weights } => Some(weights.clone()),
        MeshMorphWeights::Reference(entity) => world
            .get::<MorphWeights>(*entity)
            .map(|w| w.weights().to_vec()),
    }
}

/// `raster` (made from `mesh`) displaced by `mesh`'s morph targets, each
/// by its weight: `p + sum w_i dp_i`, and so the normals and the tangents'
/// `xyz` (Bevy's morph targets: target `i` of vertex `v` at
/// `i * vertex_count + v`; as many targets as there are weights and
/// targets both). The normals are renormalized where they are used.
fn morph_mesh(raster: &mut RasterMesh, mesh: &Mesh, weights: &[f32]) {
    let Some(targets) = mesh.get_morph_targets() else {
        return;
    };
    let n = raster.positions.len();
    if n == 0 {
        return;
    }
    for (i, &weight) in weights.iter().enumerate().take(targets.len() / n) {
        if weight == 0.0 {
            continue;
        }
        for (v, d) in targets[i * n..(i + 1) * n].iter().enumerate() {
            raster.positions[v] += weight * d.position;
            if let Some(normals) = raster.normals.as_mut() {
                normals[v] += weight * d.normal;
            }
            if let Some(tangents) = raster.tangents.as_mut() {
                tangents[v] += (weight * d.tangent).extend(0.0);
            }
        }
    }
}

/// A skinned mesh's vertices (of `raster`, made from `mesh`) in world
/// space: each position by the blend of its joints' matrices, each normal by
/// the blend's inverse transpose.
fn skin_mesh(raster: &mut RasterMesh, mesh: &Mesh, joints: &[Mat4]) -> Result<(), String> {
    let indices: Vec<[u16; 4]> = match mesh.attribute(Mesh::ATTRIBUTE_JOINT_INDEX) {
        Some(VertexAttributeValues::Uint16x4(i)) => i.clone(),
        _ => return Err("skinned, without 16-bit joint indices".into()),
    };
    let weights: Vec<[f32; 4]> = match mesh.attribute(Mesh::ATTRIBUTE_JOINT_WEIGHT) {
        Some(VertexAttributeValues::Float32x4(w)) => w.clone(),
        _ => return Err("skinned, without joint weights".into()),
    };
    let joint = |i: u16| {
        joints
            .get(usize::from(i))
            .copied()
            .unwrap_or(Mat4::IDENTITY)
    };
    for (k, position) in raster.positions.iter_mut().enumerate() {
        let (j, w) = (
            indices.get(k).copied().unwrap_or_default(),
            weights.get(k).copied().unwrap_or_default(),
        );
        let m = joint(j[0]) * w[0] + joint(j[1]) * w[1] + joint(j[2]) * w[2] + joint(j[3]) * w[3];
        *position = m.transform_point3(*position);
        if let Some(normals) = raster.normals.as_mut() {
            let n = normals[k];
            if n != Vec3::ZERO {
                normals[k] = (Mat3::from_mat4(m).inverse().transpose() * n).normalize();
            }
        }
        // The tangent by the blend itself (the renderer's identity object
        // matrix leaves it there), as Bevy's vertex stage does.
        if let Some(tangents) = raster.tangents.as_mut() {
            let t = tangents[k];
            if t != Vec4::ZERO {
                let linear = Mat3::from_mat4(m);
                tangents[k] = (linear * t.truncate())
                    .normalize()
                    .extend(t.w * linear.determinant().signum());
            }
        }
    }
    Ok(())
}

/// An image as linear texels and its sampler (the plugin default: linear
/// filtering, clamped to the edge), or `None` when its pixels cannot be read.
fn raster_texture(image: &Image) -> Option<RasterTexture> {
    let size = image.size();
    let mut texels = Vec::with_capacity((size.x * size.y) as usize);
    for y in 0..size.y {
        for x in 0..size.x {
            let c = image.get_color_at(x, y).ok()?.to_linear();
            texels.push(Vec4::new(c.red, c.green, c.blue, c.alpha));
        }
    }
    let address = |mode: ImageAddressMode| match mode {
        ImageAddressMode::Repeat => TextureAddress::Repeat,
        ImageAddressMode::MirrorRepeat => TextureAddress::MirrorRepeat,
        _ => TextureAddress::ClampToEdge,
    };
    let (address, nearest) = match &image.sampler {
        ImageSampler::Descriptor(d) => (
            [address(d.address_mode_u), address(d.address_mode_v)],
            d.mag_filter == ImageFilterMode::Nearest,
        ),
        ImageSampler::Default => ([TextureAddress::ClampToEdge; 2], false),
    };
    Some(RasterTexture {
        width: size.x,
        height: size.y,
        texels,
        address,
        nearest,
    })
}

/// The camera's `DistanceFog` in the working colour space.
fn raster_fog(world: &World, camera: Entity, space: PhongColorSpace) -> Option<Fog> {
    let fog = world.get::<DistanceFog>(camera)?;
    let falloff = reference::fog::FogFalloff::from(&fog.falloff);
    Some(Fog {
        color: space.rgb(fog.color),
        alpha: fog.color.alpha(),
        falloff,
    })
}
