//! Every shader path rendered on the GPU against the reference: flat,
//! Gouraud and Phong shading of a small pyramid of triangles, untextured and
//! textured in both colour spaces; back faces of a double-sided material
//! with and without two-sided lighting; a skinned mesh.
//!
//! Each pixel whose centre lies more than 1.5 pixels inside one triangle's
//! projection is compared with the reference evaluated for that triangle, as
//! the shader defines the mode: flat, the face normal at the first vertex;
//! Gouraud, the vertex colours (clamped at the vertex) interpolated along the
//! scan line; Phong, the normals interpolated along the scan line and the
//! world position perspective-correctly, the equation at the pixel. The
//! texture is one colour, so the texel is known exactly whatever the
//! sampler does. Every compared pixel must be within 1/255.

use bevy::{
    asset::RenderAssetUsages,
    camera::visibility::NoFrustumCulling,
    image::Image,
    mesh::{
        PrimitiveTopology,
        skinning::{SkinnedMesh, SkinnedMeshInverseBindposes},
    },
    prelude::*,
    render::render_resource::{Extent3d, TextureDimension, TextureFormat},
};
use bevy_phong::{
    PhongGatheredLights, PhongProvokedMesh,
    prelude::*,
    reference::sanitize::Sanitizer,
    reference::{self, ShadedTerms, Texels, TriangleVertex, color_index::ColorIndices},
    with_provoking_vertex_first,
};
use bevy_phong_scanline::headless::{Frame, HeadlessRenderer};

use crate::parity::{Errors, Eye, HEIGHT, WIDTH, distance_to_segment, project, renderer};

/// What a test spawned, to clear it before the next one.
#[derive(Component)]
struct PathEntity;

/// One triangle in world space: positions (counter-clockwise seen from its
/// front), unit normals.
#[derive(Clone, Copy)]
struct Triangle {
    positions: [Vec3; 3],
    normals: [Vec3; 3],
}

impl Triangle {
    /// The tangent its vertices get: along its first edge, right-handed.
    fn tangent(&self) -> Vec4 {
        (self.positions[1] - self.positions[0])
            .normalize()
            .extend(1.0)
    }
}

/// Four faces of a pyramid whose apex points at the camera, each with its
/// own vertices: the normals at the base bend outwards, the apex normal
/// points at the camera, so Gouraud and Phong differ inside each face.
fn pyramid() -> Vec<Triangle> {
    let apex = Vec3::new(0.1, 0.2, 0.9);
    let base = [
        Vec3::new(-1.2, -1.0, -0.6),
        Vec3::new(1.3, -0.9, -0.5),
        Vec3::new(1.1, 1.2, -0.7),
        Vec3::new(-1.0, 1.1, -0.4),
    ];
    (0..4)
        .map(|i| {
            let (a, b) = (base[i], base[(i + 1) % 4]);
            let bend = |p: Vec3| (p - Vec3::new(0.0, 0.0, -2.0)).normalize();
            Triangle {
                positions: [a, b, apex],
                normals: [bend(a), bend(b), Vec3::new(0.1, 0.3, 1.0).normalize()],
            }
        })
        .collect()
}

/// The triangles as a non-indexed mesh, each vertex with its UV (the
/// texture is one colour: any UVs will do).
fn mesh_of(triangles: &[Triangle]) -> Mesh {
    mesh_with(triangles, true, true)
}

/// The triangles as a non-indexed mesh, with or without normals and UVs.
fn mesh_with(triangles: &[Triangle], normals: bool, uvs: bool) -> Mesh {
    let positions: Vec<[f32; 3]> = triangles
        .iter()
        .flat_map(|t| t.positions.map(|p| p.to_array()))
        .collect();
    let count = positions.len();
    let mut mesh = Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions);
    if normals {
        let normals: Vec<[f32; 3]> = triangles
            .iter()
            .flat_map(|t| t.normals.map(|n| n.to_array()))
            .collect();
        mesh.insert_attribute(Mesh::ATTRIBUTE_NORMAL, normals);
    }
    if uvs {
        let uvs: Vec<[f32; 2]> = (0..count)
            .map(|i| [(i % 3) as f32 * 0.5, (i % 2) as f32])
            .collect();
        mesh.insert_attribute(Mesh::ATTRIBUTE_UV_0, uvs);
    }
    let tangents: Vec<[f32; 4]> = triangles
        .iter()
        .flat_map(|t| [t.tangent().to_array(); 3])
        .collect();
    mesh.insert_attribute(Mesh::ATTRIBUTE_TANGENT, tangents);
    mesh
}

/// The diffuse texture's one colour, as bytes of an sRGB texture.
const TEXEL_BYTES: [u8; 4] = [153, 204, 102, 255];
/// The emissive map's.
const EMISSIVE_BYTES: [u8; 4] = [200, 100, 50, 255];
/// The specular map's.
const SPECULAR_BYTES: [u8; 4] = [80, 160, 240, 255];
/// The normal map's, linear: `2 t - 1 = (0.255, -0.137, 0.804)` tilts the
/// normal towards the tangent and away from the bitangent.
const NORMAL_BYTES: [u8; 4] = [160, 110, 230, 255];

/// A 4 × 4 texture of one colour.
pub(crate) fn texture_of(bytes: [u8; 4], format: TextureFormat) -> Image {
    Image::new_fill(
        Extent3d {
            width: 4,
            height: 4,
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        &bytes,
        format,
        RenderAssetUsages::default(),
    )
}

/// A 4 × 4 texture of [`TEXEL_BYTES`].
fn texture() -> Image {
    texture_of(TEXEL_BYTES, TextureFormat::Rgba8UnormSrgb)
}

/// The bytes over 255.
fn unit(bytes: [u8; 4]) -> Vec3 {
    Vec3::from_array([0, 1, 2].map(|c| f32::from(bytes[c]) / 255.0))
}

/// An sRGB texel as the equation sees it in `space`: the sampled (linear)
/// value, or in display space its sRGB-encoded value, the byte over 255.
fn working(bytes: [u8; 4], space: PhongColorSpace) -> Vec3 {
    match space {
        PhongColorSpace::Display => unit(bytes),
        PhongColorSpace::Linear => unit(bytes).map(Srgba::gamma_function),
    }
}

/// The diffuse texel as the equation sees it in `space`.
fn working_texel(space: PhongColorSpace) -> Vec3 {
    working(TEXEL_BYTES, space)
}

fn material() -> PhongMaterial {
    PhongMaterial {
        ambient: Color::srgb(0.6, 0.5, 0.4),
        diffuse: Color::srgb(0.7, 0.55, 0.3),
        specular: Color::srgb(0.8, 0.8, 0.9),
        shininess: 12.0,
        emissive: Color::srgb(0.05, 0.02, 0.08),
        ..default()
    }
}

const EYE: Eye = Eye {
    position: Vec3::new(0.0, 0.3, 4.0),
    target: Vec3::ZERO,
};

/// Clears what the last test spawned; spawns a bulb, the sun, a spot light
/// and the camera at `eye`, and sets the settings.
fn reset(
    r: &mut HeadlessRenderer,
    eye: &Eye,
    lighting: PhongGlobalLighting,
    shading: PhongShading,
) {
    let world = r.world_mut();
    let stale: Vec<Entity> = world
        .query_filtered::<Entity, With<PathEntity>>()
        .iter(world)
        .collect();
    for e in stale {
        world.despawn(e);
    }
    world.insert_resource(lighting);
    world.insert_resource(shading);
    world.spawn((
        PathEntity,
        PhongPointLight {
            color: Color::srgb(1.0, 0.9, 0.8),
            attenuation: Attenuation::new(1.0, 0.15, 0.08),
            ambient_color: Color::srgb(0.05, 0.05, 0.05),
            ..default()
        },
        Transform::from_xyz(-1.2, 1.5, 2.5),
    ));
    world.spawn((
        PathEntity,
        PhongDirectionalLight {
            intensity: 0.5,
            ..default()
        },
        Transform::default().looking_to(Vec3::new(0.4, -0.6, -1.0), Vec3::Y),
    ));
    world.spawn((
        PathEntity,
        PhongSpotLight {
            color: Color::srgb(0.6, 0.7, 1.0),
            exponent: 3.0,
            cutoff_angle: 35f32.to_radians(),
            ..default()
        },
        Transform::from_xyz(1.5, -1.0, 3.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    let camera =
        r.camera_bundle(Transform::from_translation(eye.position).looking_at(eye.target, Vec3::Y));
    r.world_mut().spawn((PathEntity, camera));
}

fn spawn(r: &mut HeadlessRenderer, mesh: Mesh, material: PhongMaterial) -> Entity {
    let world = r.world_mut();
    let mesh = world.resource_mut::<Assets<Mesh>>().add(mesh);
    let material = world.resource_mut::<Assets<PhongMaterial>>().add(material);
    world
        .spawn((PathEntity, Mesh3d(mesh), MeshMaterial3d(material)))
        .id()
}

/// How the shader is expected to colour the pixels of a triangle.
#[derive(Clone, Copy, Debug)]
struct Expectation {
    mode: ShadingMode,
    /// The maps' texels in the working space, for a material with a map.
    texels: Option<Texels>,
    /// The normal map's (linear) texel, for a normal-mapped material.
    normal_map: Option<Vec3>,
    /// Whether the front of the triangles faces the camera.
    front_facing: bool,
    /// What the diffuse texture (`texels.diffuse`) multiplies, and whether
    /// the material has an emissive and a specular map of its own (Gouraud
    /// shading clamps the other textured terms with the diffuse part).
    control: ColorControl,
    emissive_map: bool,
    specular_map: bool,
    /// The vertex flat shading takes the position (and per-vertex normal)
    /// from.
    provoking: ProvokingVertex,
}

impl Expectation {
    /// The untextured `mode`, seen from the front.
    fn plain(mode: ShadingMode) -> Self {
        Self {
            mode,
            texels: None,
            normal_map: None,
            front_facing: true,
            control: ColorControl::AmbientDiffuse,
            emissive_map: false,
            specular_map: false,
            provoking: ProvokingVertex::First,
        }
    }
}

/// Compares every pixel well inside one of `triangles` with the reference.
fn compare(
    frame: &Frame,
    gathered: &PhongGatheredLights,
    material: &PhongMaterial,
    eye: &Eye,
    triangles: &[Triangle],
    expect: Expectation,
) -> Errors {
    let space = gathered.color_space();
    let display = space == PhongColorSpace::Display;
    let m = material.to_reference(space, &mut Sanitizer::new());
    let (lights, lighting) = (gathered.lights(), gathered.lighting());
    let texels = expect.texels.unwrap_or(Texels::NONE);
    // The colour control's rule: the diffuse texel (here the texture's
    // alone) also multiplies the terms it names.
    let texels = expect.control.texels(texels, texels.diffuse);
    let mut errors = Errors::default();
    for tri in triangles {
        let projected = tri.positions.map(|p| project(eye, p));
        let screen = projected.map(|(s, _)| s);
        let vertices = [0, 1, 2].map(|i| TriangleVertex {
            position: tri.positions[i],
            normal: tri.normals[i],
            screen: screen[i],
        });
        let front = expect.front_facing;
        let colors =
            reference::gouraud_vertex_colors(&m, lights, lighting, &vertices, eye.position, front);
        // Gouraud, textured: the parts at each vertex, those the colour
        // control's texture multiplies without a map of their own added to
        // the ambient and diffuse part, each clamped.
        let terms = vertices.map(|v| {
            let point = reference::SurfacePoint {
                position: v.position,
                normal: v.normal,
                front_facing: front,
            };
            reference::shade_terms(&m, lights, lighting, &point, eye.position)
                .folded(expect.control, expect.emissive_map, expect.specular_map)
                .clamped()
        });
        // Flat: lit at the provoking vertex (put first, as the reference's
        // flat shading takes the first).
        let flat = reference::flat_color(
            &m,
            lights,
            lighting,
            &expect.provoking.provoking_first(vertices),
            eye.position,
            front,
            texels,
        );
        for y in 0..HEIGHT {
            for x in 0..WIDTH {
                let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                let Some(w) = reference::screen_barycentric(screen, p) else {
                    continue;
                };
                let margin = (0..3)
                    .map(|i| distance_to_segment(p, screen[i], screen[(i + 1) % 3]))
                    .fold(f32::MAX, f32::min);
                if w.min_element() < 0.0 || margin < 1.5 {
                    continue;
                }
                let expected = match expect.mode {
                    ShadingMode::Flat => flat,
                    ShadingMode::Gouraud if expect.texels.is_some() => {
                        // The three clamped parts, interpolated along the scan line.
                        let part = |f: fn(&ShadedTerms) -> Vec3| {
                            reference::scanline_interpolate(screen, terms.each_ref().map(f), p)
                                .unwrap()
                        };
                        reference::gouraud_textured_color(
                            ShadedTerms {
                                ambient_diffuse: part(|t| t.ambient_diffuse),
                                ambient: part(|t| t.ambient),
                                emissive: part(|t| t.emissive),
                                specular: part(|t| t.specular),
                            },
                            texels,
                        )
                    }
                    ShadingMode::Gouraud => {
                        reference::scanline_interpolate(screen, colors, p).unwrap()
                    }
                    ShadingMode::Phong => {
                        // The world position perspective-correctly (what the
                        // rasterizer does), the normal along the scan line.
                        let q = Vec3::new(
                            w.x / projected[0].1,
                            w.y / projected[1].1,
                            w.z / projected[2].1,
                        );
                        let q = q / (q.x + q.y + q.z);
                        let position = q.x * tri.positions[0]
                            + q.y * tri.positions[1]
                            + q.z * tri.positions[2];
                        let mut normal =
                            reference::scanline_interpolate(screen, tri.normals, p).unwrap();
                        if let Some(map) = expect.normal_map {
                            // The tangent is the same at the three vertices.
                            normal = reference::mapped_normal(normal, tri.tangent(), map);
                        }
                        let point = reference::SurfacePoint {
                            position,
                            normal,
                            front_facing: front,
                        };
                        reference::shade_mapped(&m, lights, lighting, &point, eye.position, texels)
                    }
                };
                errors.add(expected, frame.pixel(x, y), display);
            }
        }
    }
    errors
}

fn lighting(space: PhongColorSpace, two_sided: bool) -> PhongGlobalLighting {
    PhongGlobalLighting {
        ambient: Color::srgb(0.15, 0.15, 0.2),
        two_sided,
        color_space: space,
        viewer: ViewerModel::Local,
        color_control: ColorControl::AmbientDiffuse,
    }
}

#[test]
fn every_mode_untextured_and_textured_in_both_colour_spaces() {
    let Some(mut r) = renderer() else {
        return;
    };
    let texture = r.world_mut().resource_mut::<Assets<Image>>().add(texture());
    let triangles = pyramid();
    for space in [PhongColorSpace::Linear, PhongColorSpace::Display] {
        for textured in [false, true] {
            for mode in ShadingMode::ALL {
                reset(
                    &mut r,
                    &EYE,
                    lighting(space, false),
                    PhongShading {
                        override_mode: Some(mode),
                        ..default()
                    },
                );
                let material = PhongMaterial {
                    diffuse_texture: textured.then(|| texture.clone()),
                    ..material()
                };
                spawn(&mut r, mesh_of(&triangles), material.clone());
                let frame = r.render().expect("a frame");
                let gathered = r.world().resource::<PhongGatheredLights>().clone();
                let expect = Expectation {
                    texels: textured.then(|| Texels::diffuse(working_texel(space))),
                    ..Expectation::plain(mode)
                };
                let errors = compare(&frame, &gathered, &material, &EYE, &triangles, expect);
                println!(
                    "{space:?}, {}, {}: {} pixels, largest error {}/255",
                    mode.label(),
                    if textured { "textured" } else { "untextured" },
                    errors.pixels,
                    errors.max
                );
                assert!(errors.pixels > 1000, "{} pixels compared", errors.pixels);
                assert!(
                    errors.max <= 1,
                    "{space:?} {mode:?} textured {textured}: largest error {}/255",
                    errors.max
                );
            }
        }
    }
}

#[test]
fn back_faces_of_double_sided_materials_with_and_without_two_sided_lighting() {
    let Some(mut r) = renderer() else {
        return;
    };
    // The camera behind the pyramid: every face is seen from its back.
    let behind = Eye {
        position: Vec3::new(0.2, -0.3, -4.0),
        target: Vec3::ZERO,
    };
    let triangles = pyramid();
    for two_sided in [false, true] {
        for mode in ShadingMode::ALL {
            reset(
                &mut r,
                &behind,
                lighting(PhongColorSpace::Linear, two_sided),
                PhongShading {
                    override_mode: Some(mode),
                    ..default()
                },
            );
            let material = PhongMaterial {
                double_sided: true,
                ..material()
            };
            spawn(&mut r, mesh_of(&triangles), material.clone());
            let frame = r.render().expect("a frame");
            let gathered = r.world().resource::<PhongGatheredLights>().clone();
            let expect = Expectation {
                front_facing: false,
                ..Expectation::plain(mode)
            };
            let errors = compare(&frame, &gathered, &material, &behind, &triangles, expect);
            println!(
                "back faces, two-sided {two_sided}, {}: {} pixels, largest error {}/255",
                mode.label(),
                errors.pixels,
                errors.max
            );
            assert!(errors.pixels > 1000, "{} pixels compared", errors.pixels);
            assert!(
                errors.max <= 1,
                "two-sided {two_sided} {mode:?}: largest error {}/255",
                errors.max
            );
        }
    }
    // Not double-sided: the back faces are culled, nothing but the clear colour.
    reset(
        &mut r,
        &behind,
        lighting(PhongColorSpace::Linear, true),
        PhongShading::default(),
    );
    spawn(&mut r, mesh_of(&triangles), material());
    let frame = r.render().expect("a frame");
    let background = frame.pixel(0, 0);
    assert!(
        frame.pixels.iter().all(|&p| p == background),
        "back faces culled"
    );
}

#[test]
fn a_skinned_mesh_matches_the_reference() {
    let Some(mut r) = renderer() else {
        return;
    };
    // The pyramid bound to one joint with an identity bind pose; the joint
    // turns it 20 degrees about Y and lifts it, so world = joint * local.
    let local = pyramid();
    let joint_transform = Transform::from_xyz(0.2, 0.25, 0.0)
        .with_rotation(Quat::from_rotation_y(20f32.to_radians()));
    let world_triangles: Vec<Triangle> = local
        .iter()
        .map(|t| Triangle {
            positions: t.positions.map(|p| joint_transform.transform_point(p)),
            normals: t.normals.map(|n| joint_transform.rotation * n),
        })
        .collect();
    for mode in ShadingMode::ALL {
        reset(
            &mut r,
            &EYE,
            lighting(PhongColorSpace::Linear, false),
            PhongShading {
                override_mode: Some(mode),
                ..default()
            },
        );
        let vertices = 3 * local.len();
        let mesh = mesh_of(&local)
            .with_inserted_attribute(
                Mesh::ATTRIBUTE_JOINT_INDEX,
                bevy::mesh::VertexAttributeValues::Uint16x4(vec![[0, 0, 0, 0]; vertices]),
            )
            .with_inserted_attribute(
                Mesh::ATTRIBUTE_JOINT_WEIGHT,
                vec![[1.0f32, 0.0, 0.0, 0.0]; vertices],
            );
        let world = r.world_mut();
        let inverse_bindposes = world
            .resource_mut::<Assets<SkinnedMeshInverseBindposes>>()
            .add(SkinnedMeshInverseBindposes::from(vec![Mat4::IDENTITY]));
        let joint = world.spawn((PathEntity, joint_transform)).id();
        let entity = spawn(&mut r, mesh, material());
        r.world_mut().entity_mut(entity).insert((
            SkinnedMesh {
                inverse_bindposes,
                joints: vec![joint],
            },
            // The joint moves the mesh away from its own bounds.
            NoFrustumCulling,
        ));
        let frame = r.render().expect("a frame");
        let gathered = r.world().resource::<PhongGatheredLights>().clone();
        let expect = Expectation::plain(mode);
        let errors = compare(
            &frame,
            &gathered,
            &material(),
            &EYE,
            &world_triangles,
            expect,
        );
        println!(
            "skinned, {}: {} pixels, largest error {}/255",
            mode.label(),
            errors.pixels,
            errors.max
        );
        assert!(errors.pixels > 1000, "{} pixels compared", errors.pixels);
        assert!(
            errors.max <= 1,
            "skinned {mode:?}: largest error {}/255",
            errors.max
        );
    }
}

/// The pyramid with every normal replaced by `normal`.
fn with_normals(normal: Vec3) -> Vec<Triangle> {
    pyramid()
        .into_iter()
        .map(|t| Triangle {
            normals: [normal; 3],
            ..t
        })
        .collect()
}

/// The pyramid with each face's normal its geometric one.
fn with_face_normals() -> Vec<Triangle> {
    pyramid()
        .into_iter()
        .map(|t| {
            let [a, b, c] = t.positions;
            Triangle {
                normals: [(b - a).cross(c - a).normalize(); 3],
                ..t
            }
        })
        .collect()
}

#[test]
fn degenerate_geometry_draws_the_documented_fallback() {
    let Some(mut r) = renderer() else {
        return;
    };
    let texture = r.world_mut().resource_mut::<Assets<Image>>().add(texture());
    for mode in [ShadingMode::Gouraud, ShadingMode::Phong] {
        // (what, mesh, the triangles the reference sees, material, texel)
        let cases: Vec<(&str, Mesh, Vec<Triangle>, PhongMaterial)> = vec![
            // NaN and zero normals: the reference's own fallback, V.
            (
                "NaN normals",
                mesh_of(&with_normals(Vec3::NAN)),
                with_normals(Vec3::NAN),
                material(),
            ),
            (
                "zero normals",
                mesh_of(&with_normals(Vec3::ZERO)),
                with_normals(Vec3::ZERO),
                material(),
            ),
            // A texture but no UVs: drawn untextured.
            (
                "no UVs",
                mesh_with(&pyramid(), true, false),
                pyramid(),
                PhongMaterial {
                    diffuse_texture: Some(texture.clone()),
                    ..material()
                },
            ),
        ];
        for (what, mesh, triangles, material) in cases {
            reset(
                &mut r,
                &EYE,
                lighting(PhongColorSpace::Linear, false),
                PhongShading {
                    override_mode: Some(mode),
                    ..default()
                },
            );
            // A bulb at a NaN position, set from code: left out.
            r.world_mut().spawn((
                PathEntity,
                PhongPointLight::default(),
                Transform::from_xyz(f32::NAN, 1.0, 1.0),
            ));
            spawn(&mut r, mesh, material.clone());
            let frame = r.render().expect("a frame");
            let gathered = r.world().resource::<PhongGatheredLights>().clone();
            assert_eq!(gathered.lights().len(), 3, "the NaN bulb is left out");
            let expect = Expectation::plain(mode);
            let errors = compare(&frame, &gathered, &material, &EYE, &triangles, expect);
            println!(
                "{what}, {}: {} pixels, largest error {}/255",
                mode.label(),
                errors.pixels,
                errors.max
            );
            assert!(
                errors.pixels > 1000,
                "{what}: {} pixels compared",
                errors.pixels
            );
            assert!(
                errors.max <= 1,
                "{what} {mode:?}: largest error {}/255",
                errors.max
            );
        }
    }
    // No normals at all, Phong shading: the face normal.
    reset(
        &mut r,
        &EYE,
        lighting(PhongColorSpace::Linear, false),
        PhongShading::default(),
    );
    spawn(&mut r, mesh_with(&pyramid(), false, true), material());
    let frame = r.render().expect("a frame");
    let gathered = r.world().resource::<PhongGatheredLights>().clone();
    let expect = Expectation::plain(ShadingMode::Phong);
    let errors = compare(
        &frame,
        &gathered,
        &material(),
        &EYE,
        &with_face_normals(),
        expect,
    );
    println!(
        "no normals, Phong: {} pixels, largest error {}/255",
        errors.pixels, errors.max
    );
    assert!(
        errors.pixels > 1000 && errors.max <= 1,
        "largest error {}/255",
        errors.max
    );

    // Zero-area triangles, a zero scale, a NaN scale: nothing is drawn.
    reset(
        &mut r,
        &EYE,
        lighting(PhongColorSpace::Linear, false),
        PhongShading::default(),
    );
    let sliver: Vec<Triangle> = pyramid()
        .into_iter()
        .map(|t| Triangle {
            positions: [t.positions[0], t.positions[1], t.positions[0]],
            ..t
        })
        .collect();
    spawn(&mut r, mesh_of(&sliver), material());
    for scale in [Vec3::ZERO, Vec3::new(1.0, f32::NAN, 1.0)] {
        let e = spawn(&mut r, mesh_of(&pyramid()), material());
        r.world_mut()
            .entity_mut(e)
            .insert(Transform::from_scale(scale));
    }
    let frame = r.render().expect("a frame");
    let background = frame.pixel(0, 0);
    assert!(
        frame.pixels.iter().all(|&p| p == background),
        "degenerate geometry draws nothing"
    );
}

#[test]
fn normal_emissive_and_specular_maps_and_alpha_masking_in_every_mode() {
    let Some(mut r) = renderer() else {
        return;
    };
    let images = |r: &mut HeadlessRenderer, bytes, format| {
        r.world_mut()
            .resource_mut::<Assets<Image>>()
            .add(texture_of(bytes, format))
    };
    let diffuse = images(&mut r, TEXEL_BYTES, TextureFormat::Rgba8UnormSrgb);
    let emissive = images(&mut r, EMISSIVE_BYTES, TextureFormat::Rgba8UnormSrgb);
    let specular = images(&mut r, SPECULAR_BYTES, TextureFormat::Rgba8UnormSrgb);
    let normal = images(&mut r, NORMAL_BYTES, TextureFormat::Rgba8Unorm);
    let triangles = pyramid();
    for space in [PhongColorSpace::Linear, PhongColorSpace::Display] {
        for mode in ShadingMode::ALL {
            reset(
                &mut r,
                &EYE,
                lighting(space, false),
                PhongShading {
                    override_mode: Some(mode),
                    ..default()
                },
            );
            // A bright emission so the emissive map shows; alpha 0.8 over a
            // cut-off of 0.5: drawn.
            let material = PhongMaterial {
                diffuse: Color::srgba(0.7, 0.55, 0.3, 0.8),
                emissive: Color::srgb(0.3, 0.2, 0.25),
                diffuse_texture: Some(diffuse.clone()),
                emissive_texture: Some(emissive.clone()),
                specular_texture: Some(specular.clone()),
                normal_map: Some(normal.clone()),
                alpha_mode: AlphaMode::Mask(0.5),
                ..material()
            };
            spawn(&mut r, mesh_of(&triangles), material.clone());
            let frame = r.render().expect("a frame");
            let gathered = r.world().resource::<PhongGatheredLights>().clone();
            let expect = Expectation {
                texels: Some(Texels {
                    diffuse: working_texel(space),
                    emissive: working(EMISSIVE_BYTES, space),
                    specular: working(SPECULAR_BYTES, space),
                    occlusion: 1.0,
                }),
                // Phong shading only: flat and Gouraud have one normal per
                // face or vertex.
                normal_map: (mode == ShadingMode::Phong).then(|| unit(NORMAL_BYTES)),
                ..Expectation::plain(mode)
            };
            let errors = compare(&frame, &gathered, &material, &EYE, &triangles, expect);
            println!(
                "maps, {space:?}, {}: {} pixels, largest error {}/255",
                mode.label(),
                errors.pixels,
                errors.max
            );
            assert!(errors.pixels > 1000, "{} pixels compared", errors.pixels);
            assert!(
                errors.max <= 1,
                "maps {space:?} {mode:?}: largest error {}/255",
                errors.max
            );
            // The CPU renderer draws the same.
            let cpu = crate::parity::against_cpu(&mut r, &frame);
            assert!(cpu.within_one >= 0.999, "the CPU renderer: {cpu}");
        }
    }
    // Alpha 0.3 under the cut-off of 0.5: nothing is drawn.
    reset(
        &mut r,
        &EYE,
        lighting(PhongColorSpace::Linear, false),
        PhongShading::default(),
    );
    let masked = PhongMaterial {
        diffuse: Color::srgba(0.7, 0.55, 0.3, 0.3),
        diffuse_texture: Some(diffuse),
        alpha_mode: AlphaMode::Mask(0.5),
        ..material()
    };
    spawn(&mut r, mesh_of(&triangles), masked);
    let frame = r.render().expect("a frame");
    let background = frame.pixel(0, 0);
    assert!(frame.pixels.iter().all(|&p| p == background), "masked out");
}

#[test]
fn colour_control_in_every_mode_and_both_colour_spaces() {
    // GL_LIGHT_MODEL_COLOR_CONTROL: the diffuse texture multiplies the whole
    // lit colour (single colour) or all but the highlight (separate
    // specular), with and without emissive and specular maps of their own,
    // set for the scene or pinned by the material, against the reference
    // and the CPU renderer.
    let Some(mut r) = renderer() else {
        return;
    };
    let images = |r: &mut HeadlessRenderer, bytes| {
        r.world_mut()
            .resource_mut::<Assets<Image>>()
            .add(texture_of(bytes, TextureFormat::Rgba8UnormSrgb))
    };
    let diffuse = images(&mut r, TEXEL_BYTES);
    let emissive = images(&mut r, EMISSIVE_BYTES);
    let specular = images(&mut r, SPECULAR_BYTES);
    let triangles = pyramid();
    for control in [
        ColorControl::SingleColor,
        ColorControl::SeparateSpecularColor,
    ] {
        for space in [PhongColorSpace::Linear, PhongColorSpace::Display] {
            for maps in [false, true] {
                for mode in ShadingMode::ALL {
                    // Separate specular from the scene; single colour pinned
                    // by the material in a scene that says otherwise.
                    let pinned = control == ColorControl::SingleColor;
                    reset(
                        &mut r,
                        &EYE,
                        PhongGlobalLighting {
                            color_control: if pinned {
                                ColorControl::SeparateSpecularColor
                            } else {
                                control
                            },
                            ..lighting(space, false)
                        },
                        PhongShading {
                            override_mode: Some(mode),
                            ..default()
                        },
                    );
                    // A bright material: Gouraud's vertex sums pass 1, where
                    // clamping them together differs from apart.
                    let material = PhongMaterial {
                        emissive: Color::srgb(0.35, 0.3, 0.2),
                        diffuse_texture: Some(diffuse.clone()),
                        emissive_texture: maps.then(|| emissive.clone()),
                        specular_texture: maps.then(|| specular.clone()),
                        pinned: PinnedShading {
                            color_control: pinned.then_some(control),
                            ..default()
                        },
                        ..material()
                    };
                    spawn(&mut r, mesh_of(&triangles), material.clone());
                    let frame = r.render().expect("a frame");
                    let gathered = r.world().resource::<PhongGatheredLights>().clone();
                    let expect = Expectation {
                        texels: Some(Texels {
                            diffuse: working_texel(space),
                            emissive: if maps {
                                working(EMISSIVE_BYTES, space)
                            } else {
                                Vec3::ONE
                            },
                            specular: if maps {
                                working(SPECULAR_BYTES, space)
                            } else {
                                Vec3::ONE
                            },
                            occlusion: 1.0,
                        }),
                        control,
                        emissive_map: maps,
                        specular_map: maps,
                        ..Expectation::plain(mode)
                    };
                    let errors = compare(&frame, &gathered, &material, &EYE, &triangles, expect);
                    let cpu = crate::parity::against_cpu(&mut r, &frame);
                    println!(
                        "{control:?}, {space:?}, maps {maps}, {}: {} pixels, largest error {}/255; CPU: {cpu}",
                        mode.label(),
                        errors.pixels,
                        errors.max
                    );
                    assert!(errors.pixels > 1000, "{} pixels compared", errors.pixels);
                    assert!(
                        errors.max <= 1,
                        "{control:?} {space:?} maps {maps} {mode:?}: largest error {}/255",
                        errors.max
                    );
                    assert!(cpu.within_one >= 0.999, "the CPU renderer: {cpu}");
                }
            }
        }
    }
}

#[test]
fn a_uniform_texture_under_colour_control_is_the_material_times_its_colour() {
    // A second method: a texture of one colour t, linear space, draws what
    // the untextured material draws with the colours the rule multiplies
    // by t: under single colour K_A, K_D, K_S and I_E; under separate
    // specular K_A, K_D and I_E; under the default K_A and K_D. Phong and
    // flat shading (Gouraud clamps at the vertex before the texture
    // multiplies, so there the two differ where a vertex passes 1).
    let Some(mut r) = renderer() else {
        return;
    };
    let texture = r.world_mut().resource_mut::<Assets<Image>>().add(texture());
    let t = working_texel(PhongColorSpace::Linear);
    let times = |color: Color| {
        let l = color.to_linear();
        Color::LinearRgba(LinearRgba::new(
            l.red * t.x,
            l.green * t.y,
            l.blue * t.z,
            l.alpha,
        ))
    };
    let triangles = pyramid();
    let base = PhongMaterial {
        emissive: Color::srgb(0.35, 0.3, 0.2),
        ..material()
    };
    for control in [
        ColorControl::AmbientDiffuse,
        ColorControl::SingleColor,
        ColorControl::SeparateSpecularColor,
    ] {
        for mode in [ShadingMode::Flat, ShadingMode::Phong] {
            let settings = |r: &mut HeadlessRenderer| {
                reset(
                    r,
                    &EYE,
                    PhongGlobalLighting {
                        color_control: control,
                        ..lighting(PhongColorSpace::Linear, false)
                    },
                    PhongShading {
                        override_mode: Some(mode),
                        ..default()
                    },
                );
            };
            settings(&mut r);
            spawn(
                &mut r,
                mesh_of(&triangles),
                PhongMaterial {
                    diffuse_texture: Some(texture.clone()),
                    ..base.clone()
                },
            );
            let textured = r.render().expect("a frame");
            settings(&mut r);
            let scaled = PhongMaterial {
                ambient: times(base.ambient),
                diffuse: times(base.diffuse),
                specular: if control == ColorControl::SingleColor {
                    times(base.specular)
                } else {
                    base.specular
                },
                emissive: if control == ColorControl::AmbientDiffuse {
                    base.emissive
                } else {
                    times(base.emissive)
                },
                ..base.clone()
            };
            spawn(&mut r, mesh_of(&triangles), scaled);
            let by_material = r.render().expect("a frame");
            let same = textured.compare(&by_material);
            println!("{control:?}, {}: {same}", mode.label());
            assert!(same.within_one >= 0.999, "{control:?} {mode:?}: {same}");
        }
    }
}

#[test]
fn flat_shading_takes_the_first_or_the_last_vertex() {
    // glProvokingVertex: flat shading lit at each triangle's first vertex
    // (the GPU's) or its last (OpenGL's), per pixel (the pyramid's bent
    // normals) and per vertex (face normals, `flat_vertex_normals`), against
    // the reference lit at that vertex, and the CPU renderer; the two
    // conventions differ (the point and spot lights and the local viewer
    // see each vertex from its own place).
    let Some(mut r) = renderer() else {
        return;
    };
    for per_vertex in [false, true] {
        let triangles = if per_vertex {
            with_face_normals()
        } else {
            pyramid()
        };
        let mut frames = Vec::new();
        for provoking in [ProvokingVertex::First, ProvokingVertex::Last] {
            reset(
                &mut r,
                &EYE,
                lighting(PhongColorSpace::Linear, false),
                PhongShading {
                    override_mode: Some(ShadingMode::Flat),
                    provoking_vertex: provoking,
                    ..default()
                },
            );
            let material = PhongMaterial {
                flat_vertex_normals: per_vertex,
                ..material()
            };
            spawn(&mut r, mesh_of(&triangles), material.clone());
            let frame = r.render().expect("a frame");
            let gathered = r.world().resource::<PhongGatheredLights>().clone();
            let expect = Expectation {
                provoking,
                ..Expectation::plain(ShadingMode::Flat)
            };
            let errors = compare(&frame, &gathered, &material, &EYE, &triangles, expect);
            let cpu = crate::parity::against_cpu(&mut r, &frame);
            println!(
                "flat, {} vertex, per vertex {per_vertex}: {} pixels, largest error {}/255; CPU: {cpu}",
                provoking.label(),
                errors.pixels,
                errors.max
            );
            assert!(errors.pixels > 1000, "{} pixels compared", errors.pixels);
            assert!(
                errors.max <= 1,
                "{provoking:?}, per vertex {per_vertex}: largest error {}/255",
                errors.max
            );
            assert!(cpu.within_one >= 0.999, "the CPU renderer: {cpu}");
            frames.push(frame);
        }
        let same = frames[0].compare(&frames[1]);
        assert!(
            same.within_one < 0.9,
            "the first and the last vertex light the faces alike: {same}"
        );
    }
}

#[test]
fn the_last_provoking_vertex_draws_a_rotated_copy_and_gives_the_mesh_back() {
    // The workaround's bookkeeping: under Last a flat entity draws a copy
    // whose triangles are rotated (indices 0 1 2, 2 1 3 become the vertices
    // 2 0 1, 3 2 1, without indices), its own mesh kept in
    // PhongProvokedMesh; Phong shading, then the first vertex, give it its
    // own mesh back.
    let Some(mut r) = renderer() else {
        return;
    };
    reset(
        &mut r,
        &EYE,
        lighting(PhongColorSpace::Linear, false),
        PhongShading {
            override_mode: Some(ShadingMode::Flat),
            provoking_vertex: ProvokingVertex::Last,
            ..default()
        },
    );
    let quad = Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    )
    .with_inserted_attribute(
        Mesh::ATTRIBUTE_POSITION,
        vec![
            [0.0f32, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
        ],
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, vec![[0.0f32, 0.0, 1.0]; 4])
    .with_inserted_indices(bevy::mesh::Indices::U32(vec![0, 1, 2, 2, 1, 3]));
    let entity = spawn(&mut r, quad, material());
    let own = r.world().get::<Mesh3d>(entity).unwrap().0.clone();
    r.render().expect("a frame");
    let drawn = r.world().get::<Mesh3d>(entity).unwrap().0.clone();
    assert_ne!(drawn.id(), own.id(), "a copy is drawn");
    let provoked = r
        .world()
        .get::<PhongProvokedMesh>(entity)
        .expect("the own mesh kept");
    assert_eq!(provoked.original.id(), own.id());
    let meshes = r.world().resource::<Assets<Mesh>>();
    let copy = meshes.get(&drawn).unwrap();
    assert!(copy.indices().is_none());
    let positions = copy
        .attribute(Mesh::ATTRIBUTE_POSITION)
        .and_then(|p| p.as_float3())
        .unwrap();
    let corner = [
        [0.0f32, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 1.0, 0.0],
    ];
    let expected: Vec<[f32; 3]> = [2, 0, 1, 3, 2, 1].map(|i| corner[i]).to_vec();
    assert_eq!(positions, &expected[..]);
    // Phong shading: the own mesh back.
    r.world_mut().resource_mut::<PhongShading>().override_mode = Some(ShadingMode::Phong);
    r.render().expect("a frame");
    assert_eq!(r.world().get::<Mesh3d>(entity).unwrap().0.id(), own.id());
    assert!(r.world().get::<PhongProvokedMesh>(entity).is_none());
    // Flat again, then the first vertex: the copy, then the own mesh.
    r.world_mut().resource_mut::<PhongShading>().override_mode = Some(ShadingMode::Flat);
    r.render().expect("a frame");
    assert_ne!(r.world().get::<Mesh3d>(entity).unwrap().0.id(), own.id());
    r.world_mut()
        .resource_mut::<PhongShading>()
        .provoking_vertex = ProvokingVertex::First;
    r.render().expect("a frame");
    assert_eq!(r.world().get::<Mesh3d>(entity).unwrap().0.id(), own.id());
    // Morph targets follow their vertices: one triangle, two targets of
    // displacements 10 t + v (target t, vertex v), rotated to the vertices
    // 2 0 1: target 0 reads 2 0 1, target 1 reads 12 10 11.
    let mut morphed = Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, vec![[0.0f32; 3]; 3]);
    let displacement = |d: f32| bevy::mesh::morph::MorphAttributes {
        position: Vec3::splat(d),
        ..default()
    };
    morphed.set_morph_targets([0.0, 1.0, 2.0, 10.0, 11.0, 12.0].map(displacement).to_vec());
    let rotated = with_provoking_vertex_first(&morphed, ProvokingVertex::Last).unwrap();
    let read: Vec<f32> = rotated
        .get_morph_targets()
        .unwrap()
        .iter()
        .map(|m| m.position.x)
        .collect();
    assert_eq!(read, [2.0, 0.0, 1.0, 12.0, 10.0, 11.0]);
    // A line list cannot be rotated: it is left as it is.
    let lines = Mesh::new(PrimitiveTopology::LineList, RenderAssetUsages::default())
        .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, vec![[0.0f32; 3]; 2]);
    assert!(with_provoking_vertex_first(&lines, ProvokingVertex::Last).is_err());
}

/// A quad of side 0.8 centred at `centre` in the plane z = `centre.z`,
/// wound counter-clockwise seen from +z (`ccw`) or clockwise; its normals
/// along its front face.
fn quad_at(centre: Vec3, ccw: bool) -> Vec<Triangle> {
    let h = 0.4;
    let [a, b, c, d] = [
        centre + Vec3::new(-h, -h, 0.0),
        centre + Vec3::new(h, -h, 0.0),
        centre + Vec3::new(h, h, 0.0),
        centre + Vec3::new(-h, h, 0.0),
    ];
    let normal = if ccw { Vec3::Z } else { -Vec3::Z };
    let triangles = if ccw {
        [[a, b, c], [a, c, d]]
    } else {
        [[a, c, b], [a, d, c]]
    };
    triangles
        .into_iter()
        .map(|positions| Triangle {
            positions,
            normals: [normal; 3],
        })
        .collect()
}

#[test]
fn back_materials_colour_the_back_faces_of_four_quads_in_every_mode() {
    // glMaterial(GL_BACK): four double-sided quads facing the camera, wound
    // counter-clockwise (their front seen), clockwise (their back seen),
    // and the same two turned away (the camera at -z). Only emission, so
    // the colours are known by hand: the front material emits red, the back
    // blue; K_A = K_D = K_S = 0. Two-sided lighting: a quad whose front is
    // seen is (255, 0, 0), one whose back is seen (0, 0, 255); one-sided,
    // or without a back material: all (255, 0, 0). Colour-index mode, where
    // a_m = d_m = s_m makes the index a_m whatever the light: front 10,
    // back 200, the default grey palette's entries, bytes 10 and 200.
    let Some(mut r) = renderer() else {
        return;
    };
    let black = Color::BLACK;
    let front = PhongMaterial {
        ambient: black,
        diffuse: black,
        specular: black,
        emissive: Color::srgb(1.0, 0.0, 0.0),
        double_sided: true,
        color_indices: ColorIndices::new(10.0, 10.0, 10.0),
        back: Some(PhongBackMaterial {
            ambient: black,
            diffuse: black,
            specular: black,
            emissive: Color::srgb(0.0, 0.0, 1.0),
            color_indices: Some(ColorIndices::new(200.0, 200.0, 200.0)),
            ..default()
        }),
        ..default()
    };
    let centres = [-1.5f32, -0.5, 0.5, 1.5].map(|x| Vec3::new(x, 0.0, 0.0));
    // (centre, counter-clockwise from +z): seen from +z, the first shows
    // its front, the second its back.
    let quads = [
        (centres[0], true),
        (centres[1], false),
        (centres[2], true),
        (centres[3], false),
    ];
    for (eye_z, seen_front) in [
        (4.0f32, [true, false, true, false]),
        (-4.0, [false, true, false, true]),
    ] {
        let eye = Eye {
            position: Vec3::new(0.0, 0.0, eye_z),
            target: Vec3::ZERO,
        };
        for color_mode in [ColorMode::Rgba, ColorMode::Index] {
            for mode in ShadingMode::ALL {
                for (two_sided, with_back) in [(true, true), (false, true), (true, false)] {
                    reset(
                        &mut r,
                        &eye,
                        lighting(PhongColorSpace::Linear, two_sided),
                        PhongShading {
                            override_mode: Some(mode),
                            color_mode,
                            ..default()
                        },
                    );
                    let material = PhongMaterial {
                        back: front.back.filter(|_| with_back),
                        ..front.clone()
                    };
                    for &(centre, ccw) in &quads {
                        spawn(&mut r, mesh_of(&quad_at(centre, ccw)), material.clone());
                    }
                    let frame = r.render().expect("a frame");
                    for (k, &(centre, _)) in quads.iter().enumerate() {
                        let (p, _) = project(&eye, centre);
                        let back = two_sided && with_back && !seen_front[k];
                        let expected = match (color_mode, back) {
                            (ColorMode::Rgba, false) => [255, 0, 0],
                            (ColorMode::Rgba, true) => [0, 0, 255],
                            (ColorMode::Index, false) => [10, 10, 10],
                            (ColorMode::Index, true) => [200, 200, 200],
                        };
                        let seen = frame.pixel(p.x as u32, p.y as u32);
                        assert_eq!(
                            seen[..3],
                            expected,
                            "quad {k} seen from z = {eye_z}, {color_mode:?}, {mode:?}, two-sided {two_sided}, back material {with_back}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn back_materials_light_back_faces_as_the_reference_in_every_mode() {
    // The pyramid seen from behind, two-sided lighting, its back faces lit
    // with a back material of other colours and shininess (and the texture
    // multiplying both faces), in both colour spaces and every mode, against
    // the reference lit with the back material and the reversed normal, and
    // the CPU renderer.
    let Some(mut r) = renderer() else {
        return;
    };
    let texture = r.world_mut().resource_mut::<Assets<Image>>().add(texture());
    let behind = Eye {
        position: Vec3::new(0.2, -0.3, -4.0),
        target: Vec3::ZERO,
    };
    let back = PhongBackMaterial {
        ambient: Color::srgb(0.2, 0.3, 0.6),
        diffuse: Color::srgb(0.25, 0.45, 0.85),
        specular: Color::srgb(0.9, 0.7, 0.3),
        shininess: 5.0,
        emissive: Color::srgb(0.02, 0.06, 0.03),
        color_indices: None,
    };
    let triangles = pyramid();
    for space in [PhongColorSpace::Linear, PhongColorSpace::Display] {
        for textured in [false, true] {
            for mode in ShadingMode::ALL {
                reset(
                    &mut r,
                    &behind,
                    lighting(space, true),
                    PhongShading {
                        override_mode: Some(mode),
                        ..default()
                    },
                );
                let material = PhongMaterial {
                    double_sided: true,
                    diffuse_texture: textured.then(|| texture.clone()),
                    back: Some(back),
                    ..material()
                };
                spawn(&mut r, mesh_of(&triangles), material.clone());
                let frame = r.render().expect("a frame");
                let gathered = r.world().resource::<PhongGatheredLights>().clone();
                // What the reference lights the back faces with: the back
                // material's colours, the front's specular model.
                let as_lit = PhongMaterial {
                    ambient: back.ambient,
                    diffuse: back.diffuse,
                    specular: back.specular,
                    shininess: back.shininess,
                    emissive: back.emissive,
                    back: None,
                    ..material.clone()
                };
                let expect = Expectation {
                    front_facing: false,
                    texels: textured.then(|| Texels::diffuse(working_texel(space))),
                    ..Expectation::plain(mode)
                };
                let errors = compare(&frame, &gathered, &as_lit, &behind, &triangles, expect);
                let cpu = crate::parity::against_cpu(&mut r, &frame);
                println!(
                    "back material, {space:?}, textured {textured}, {}: {} pixels, largest error {}/255; CPU: {cpu}",
                    mode.label(),
                    errors.pixels,
                    errors.max
                );
                assert!(errors.pixels > 1000, "{} pixels compared", errors.pixels);
                assert!(
                    errors.max <= 1,
                    "back material {space:?} textured {textured} {mode:?}: largest error {}/255",
                    errors.max
                );
                assert!(cpu.within_one >= 0.999, "the CPU renderer: {cpu}");
            }
        }
    }
}

#[test]
fn a_non_uniformly_scaled_mesh_is_lit_with_its_normals_transformed_and_normalized() {
    // OpenGL's GL_NORMALIZE: the pyramid scaled by (1.6, 0.5, 1.2) and
    // turned, in every mode, against the reference of the same triangles in
    // world space, each normal through the inverse transpose of the model
    // matrix and made unit again (without it the scale would brighten or
    // darken every term: lengths 0.5 to 2).
    let Some(mut r) = renderer() else {
        return;
    };
    let transform = Transform::from_xyz(0.1, -0.1, 0.0)
        .with_rotation(Quat::from_rotation_z(0.4))
        .with_scale(Vec3::new(1.6, 0.5, 1.2));
    let model = transform.to_matrix();
    let normal_matrix = bevy::math::Mat3::from_mat4(model).inverse().transpose();
    let local = pyramid();
    let world: Vec<Triangle> = local
        .iter()
        .map(|t| Triangle {
            positions: t.positions.map(|p| model.transform_point3(p)),
            normals: t.normals.map(|n| (normal_matrix * n).normalize()),
        })
        .collect();
    for mode in ShadingMode::ALL {
        reset(
            &mut r,
            &EYE,
            lighting(PhongColorSpace::Linear, false),
            PhongShading {
                override_mode: Some(mode),
                ..default()
            },
        );
        let e = spawn(&mut r, mesh_of(&local), material());
        r.world_mut().entity_mut(e).insert(transform);
        let frame = r.render().expect("a frame");
        let gathered = r.world().resource::<PhongGatheredLights>().clone();
        let errors = compare(
            &frame,
            &gathered,
            &material(),
            &EYE,
            &world,
            Expectation::plain(mode),
        );
        println!(
            "scaled (1.6, 0.5, 1.2), {}: {} pixels, largest error {}/255",
            mode.label(),
            errors.pixels,
            errors.max
        );
        assert!(errors.pixels > 500, "{} pixels compared", errors.pixels);
        assert!(
            errors.max <= 1,
            "{mode:?}: largest error {}/255",
            errors.max
        );
    }
}

#[test]
fn a_hidden_light_lights_nothing_and_a_shown_one_does() {
    // glDisable(GL_LIGHTi) / glEnable: a bright bulb with Visibility::Hidden
    // leaves the picture byte for byte as without it; shown, it changes it.
    let Some(mut r) = renderer() else {
        return;
    };
    reset(
        &mut r,
        &EYE,
        lighting(PhongColorSpace::Linear, false),
        PhongShading::default(),
    );
    spawn(&mut r, mesh_of(&pyramid()), material());
    let without = r.render().expect("a frame");
    let bulb = r
        .world_mut()
        .spawn((
            PathEntity,
            PhongPointLight {
                color: Color::srgb(0.2, 1.0, 0.3),
                intensity: 2.0,
                ..default()
            },
            Transform::from_xyz(0.5, 0.5, 2.0),
            Visibility::Hidden,
        ))
        .id();
    let hidden = r.render().expect("a frame");
    let same = hidden.compare(&without);
    assert_eq!(same.max, 0, "a hidden light changes the picture: {same}");
    r.world_mut().entity_mut(bulb).insert(Visibility::Visible);
    let shown = r.render().expect("a frame");
    let changed = shown.compare(&without);
    // (The pyramid is about a quarter of the frame.)
    assert!(
        changed.max > 50 && changed.within_one < 0.9,
        "the shown light lights the pyramid: {changed}"
    );
}
