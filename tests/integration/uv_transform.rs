//! Materials' UV transforms (`PhongMaterial::uv_transform`, glTF's
//! `KHR_texture_transform`): on the GPU against the CPU scan-line renderer
//! in every mode, and against meshes whose UVs were transformed instead.

use bevy::{
    asset::RenderAssetUsages,
    image::{ImageAddressMode, ImageSampler, ImageSamplerDescriptor},
    math::Affine2,
    prelude::*,
    render::render_resource::{Extent3d, TextureDimension, TextureFormat},
};
use bevy_phong::{PhongColorSpace, PhongMaterial, PhongShading, ShadingMode, scene::PhongScene};
use bevy_phong_scanline::headless::Frame;

use crate::common::{assert_gpu_matches_cpu, render_both};

const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

/// An 8 × 8 texture of four coloured quadrants, repeating (so that a
/// transform taking UVs out of `[0, 1]` shows).
fn quadrants() -> Image {
    let colors: [[u8; 4]; 4] = [
        [230, 60, 40, 255],
        [40, 200, 70, 255],
        [50, 80, 220, 255],
        [240, 220, 60, 255],
    ];
    let mut data = Vec::new();
    for y in 0..8 {
        for x in 0..8 {
            data.extend(colors[(y / 4) * 2 + x / 4]);
        }
    }
    let mut image = Image::new(
        Extent3d {
            width: 8,
            height: 8,
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        data,
        TextureFormat::Rgba8UnormSrgb,
        RenderAssetUsages::default(),
    );
    image.sampler = ImageSampler::Descriptor(ImageSamplerDescriptor {
        address_mode_u: ImageAddressMode::Repeat,
        address_mode_v: ImageAddressMode::Repeat,
        ..ImageSamplerDescriptor::linear()
    });
    image
}

/// The transform the tests use: scaled, rotated and moved.
fn transform() -> Affine2 {
    Affine2::from_scale_angle_translation(Vec2::new(2.5, 1.5), 0.6, Vec2::new(0.3, -0.2))
}

/// Spawns the room (no shadows: their edges are `shadows.rs`'s) with every
/// material textured and emissive-mapped by [`quadrants`], its UVs through
/// `uv_transform`; returns the camera.
fn textured_room(
    r: &mut bevy_phong_scanline::headless::HeadlessRenderer,
    uv_transform: Affine2,
) -> Entity {
    let mut scene =
        PhongScene::from_ron(include_str!("../../assets/scenes/room.phong.ron")).unwrap();
    scene.toggles.shadows = false;
    scene.lighting.color_space = PhongColorSpace::Linear;
    let (_, camera) = crate::raster::spawn_with_camera(r, &scene, WIDTH, HEIGHT);
    let world = r.world_mut();
    let image = world.resource_mut::<Assets<Image>>().add(quadrants());
    for (_, m) in world.resource_mut::<Assets<PhongMaterial>>().iter_mut() {
        m.diffuse_texture = Some(image.clone());
        m.emissive_texture = Some(image.clone());
        m.uv_transform = uv_transform;
    }
    camera
}

fn save(frame: &Frame, name: &str) {
    let dir = std::env::temp_dir().join("bevy_phong_uv_transform");
    std::fs::create_dir_all(&dir).ok();
    frame.save_png(dir.join(format!("{name}.png"))).ok();
}

#[test]
fn uv_transforms_agree_on_the_gpu_and_the_cpu_in_every_mode() {
    let Some(mut r) = crate::parity::renderer_of_size(WIDTH, HEIGHT) else {
        return;
    };
    let camera = textured_room(&mut r, transform());
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        r.world_mut().resource_mut::<PhongShading>().override_mode = Some(mode);
        let (gpu, cpu) = render_both(&mut r, camera, WIDTH, HEIGHT);
        // (Beyond 1/255: hard edges, and the quadrants' edges, where a
        // texel's filtering weight rounds differently.)
        assert_gpu_matches_cpu(&gpu, &cpu, "uv_transform", &format!("{mode:?}"));
    }
}

#[test]
fn a_uv_transform_draws_what_transformed_uvs_draw() {
    // The room with the transform on its materials, against the room with
    // the identity and every mesh's UVs put through the transform by hand:
    // the same picture (the shader applies it at the vertices, where an
    // affine map commutes with the interpolation). And the transform shows:
    // against the identity, the picture changes.
    let Some(mut r) = crate::parity::renderer_of_size(WIDTH, HEIGHT) else {
        return;
    };
    r.world_mut().resource_mut::<PhongShading>().override_mode = Some(ShadingMode::Phong);
    textured_room(&mut r, transform());
    let by_material = r.render().expect("a frame");
    for (_, m) in r
        .world_mut()
        .resource_mut::<Assets<PhongMaterial>>()
        .iter_mut()
    {
        m.uv_transform = Affine2::IDENTITY;
    }
    let identity = r.render().expect("a frame");
    let t = transform();
    crate::raster::swap_every_mesh(r.world_mut(), |mesh| {
        let mut mesh = mesh.clone();
        if let Some(bevy::mesh::VertexAttributeValues::Float32x2(uvs)) =
            mesh.attribute(Mesh::ATTRIBUTE_UV_0)
        {
            let moved: Vec<[f32; 2]> = uvs
                .iter()
                .map(|&[u, v]| {
                    // (u, v) -> M (u, v) + t, by the matrix's columns.
                    let (x, y) = (t.matrix2.x_axis, t.matrix2.y_axis);
                    [
                        x.x * u + y.x * v + t.translation.x,
                        x.y * u + y.y * v + t.translation.y,
                    ]
                })
                .collect();
            mesh.insert_attribute(Mesh::ATTRIBUTE_UV_0, moved);
        }
        mesh
    });
    let by_mesh = r.render().expect("a frame");
    save(&by_material, "by_material");
    save(&by_mesh, "by_mesh");
    save(&identity, "identity");
    let same = by_mesh.compare(&by_material);
    println!("UV transform against transformed UVs: {same}");
    assert!(same.within_one >= 0.999, "{same}");
    let changed = identity.compare(&by_material);
    assert!(
        changed.within_one < 0.7,
        "the transform changes the picture: {changed}"
    );
}
