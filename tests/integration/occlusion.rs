//! Ambient-occlusion maps (`PhongMaterial::occlusion_texture`, glTF's
//! `occlusionTexture`): the ambient terms alone scaled by
//! `1 + strength (r - 1)`, by hand on a wall in every mode (GPU and CPU), on
//! the second UV set, and on the GPU against the CPU scan-line renderer in
//! the room.

use bevy::{
    asset::RenderAssetUsages,
    image::{ImageSampler, ImageSamplerDescriptor},
    mesh::{UvChannel, VertexAttributeValues},
    prelude::*,
    render::render_resource::{Extent3d, TextureDimension, TextureFormat},
};
use bevy_phong::{PhongColorSpace, PhongMaterial, PhongShading, ShadingMode, scene::PhongScene};
use bevy_phong_scanline::headless::Frame;

const WIDTH: u32 = 160;
const HEIGHT: u32 = 90;

/// A wall facing the camera, in display space (a byte is `round(255 I)`):
/// `K_A = 0.8`, `K_D = 0.4`, no specular or emission, under a global
/// ambient `I_AL` of 0.5 and a directional light of 0.5 along the view
/// (`N.L = 1`). Without occlusion: ambient `0.8 * 0.5 = 0.4`, diffuse
/// `0.4 * 0.5 = 0.2`.
const WALL: &str = r#"(
    camera: (position: (0.0, 0.0, 6.0), target: (0.0, 0.0, 0.0), size: (160, 90)),
    lighting: (ambient: (0.5, 0.5, 0.5), color_space: Display),
    materials: {
        "wall": (ambient: (0.8, 0.8, 0.8), diffuse: (0.4, 0.4, 0.4), specular: (0.0, 0.0, 0.0)),
    },
    objects: [
        (mesh: Cube(size: (8.0, 8.0, 0.1)), material: "wall"),
    ],
    lights: [
        Directional(direction: (0.0, 0.0, -1.0), intensity: 0.5),
    ],
)"#;

/// A linear (not sRGB) RGBA8 image of `width` × `height` texels `data`,
/// sampled by `sampler`.
fn linear_image(width: u32, height: u32, data: Vec<u8>, sampler: ImageSamplerDescriptor) -> Image {
    let mut image = Image::new(
        Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        data,
        TextureFormat::Rgba8Unorm,
        RenderAssetUsages::default(),
    );
    image.sampler = ImageSampler::Descriptor(sampler);
    image
}

/// A 2 × 1 linear occlusion map, nearest texels: red 0 on the left half of
/// the UVs, 1 on the right.
fn half_dark() -> Image {
    linear_image(
        2,
        1,
        vec![0, 0, 0, 255, 255, 255, 255, 255],
        ImageSamplerDescriptor::nearest(),
    )
}

/// Gives every material the occlusion map `map` at `strength` on `channel`.
fn occlude(world: &mut World, map: &Handle<Image>, strength: f32, channel: UvChannel) {
    for (_, m) in world.resource_mut::<Assets<PhongMaterial>>().iter_mut() {
        m.occlusion_texture = Some(map.clone());
        m.occlusion_strength = strength;
        m.occlusion_channel = channel.clone();
    }
}

/// The red bytes left and right of the centre, GPU and CPU.
fn left_and_right(
    r: &mut bevy_phong_scanline::headless::HeadlessRenderer,
    camera: Entity,
) -> [(&'static str, [u8; 2]); 2] {
    let (gpu, cpu) = crate::common::render_both(r, camera, WIDTH, HEIGHT);
    let bytes = |f: &Frame| {
        [
            f.pixel(WIDTH / 2 - 20, HEIGHT / 2)[0],
            f.pixel(WIDTH / 2 + 20, HEIGHT / 2)[0],
        ]
    };
    [("GPU", bytes(&gpu)), ("CPU", bytes(&cpu))]
}

#[test]
fn an_occlusion_map_scales_the_ambient_terms_alone_by_hand() {
    // The cube's front face has u = 0 on the left: the left half reads red
    // 0, factor 1 + s (0 - 1) = 1 - s; the right half red 1, factor 1.
    // - s = 0.5: left 0.4 * 0.5 + 0.2 = 0.4 -> 102, right 0.6 -> 153;
    // - s = 1: left 0 + 0.2 = 0.2 -> 51 (the direct light stays), right 153;
    // - s = 0: no occlusion, 153 on both;
    // - s = 2 (a factor below 0 is 0): left 0.2 -> 51.
    // The same in every mode: the wall is lit alike at every vertex.
    let Some(mut r) = crate::parity::renderer_of_size(WIDTH, HEIGHT) else {
        return;
    };
    let scene = PhongScene::from_ron(WALL).unwrap();
    let (_, camera) = crate::raster::spawn_with_camera(&mut r, &scene, WIDTH, HEIGHT);
    let map = r
        .world_mut()
        .resource_mut::<Assets<Image>>()
        .add(half_dark());
    let cases = [
        (0.5, [102, 153]),
        (1.0, [51, 153]),
        (0.0, [153, 153]),
        (2.0, [51, 153]),
    ];
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        r.world_mut().resource_mut::<PhongShading>().override_mode = Some(mode);
        for (strength, expected) in cases {
            occlude(r.world_mut(), &map, strength, UvChannel::Uv0);
            for (name, got) in left_and_right(&mut r, camera) {
                assert!(
                    got.iter().zip(expected).all(|(&g, e)| g.abs_diff(e) <= 1),
                    "{mode:?}, strength {strength}, {name}: {got:?}, expected {expected:?}"
                );
            }
        }
    }
}

#[test]
fn gouraud_clamps_the_ambient_part_at_the_vertex_before_the_map() {
    // A global ambient of 2: K_A I_AL = 1.6, diffuse 0.2, strength 0.6 on
    // the left half (factor 0.4).
    // - Phong and flat, per pixel: 1.6 * 0.4 + 0.2 = 0.84 -> 214.2 -> 214;
    // - Gouraud clamps each part at the vertex: min(1.6, 1) * 0.4 + 0.2 =
    //   0.6 -> 153.
    // The right half (factor 1) is 1.8 and 1.2, both clamped to 255.
    let Some(mut r) = crate::parity::renderer_of_size(WIDTH, HEIGHT) else {
        return;
    };
    let mut scene = PhongScene::from_ron(WALL).unwrap();
    scene.lighting.ambient = Color::srgb(2.0, 2.0, 2.0);
    let (_, camera) = crate::raster::spawn_with_camera(&mut r, &scene, WIDTH, HEIGHT);
    let map = r
        .world_mut()
        .resource_mut::<Assets<Image>>()
        .add(half_dark());
    occlude(r.world_mut(), &map, 0.6, UvChannel::Uv0);
    for (mode, expected) in [
        (ShadingMode::Flat, [214, 255]),
        (ShadingMode::Gouraud, [153, 255]),
        (ShadingMode::Phong, [214, 255]),
    ] {
        r.world_mut().resource_mut::<PhongShading>().override_mode = Some(mode);
        for (name, got) in left_and_right(&mut r, camera) {
            assert!(
                got.iter().zip(expected).all(|(&g, e)| g.abs_diff(e) <= 1),
                "{mode:?}, {name}: {got:?}, expected {expected:?}"
            );
        }
    }
}

#[test]
fn an_occlusion_map_reads_the_second_uv_set_where_told() {
    // The wall's mesh gets a second UV set mirrored left to right
    // (u' = 1 - u). On Uv1 the dark half (strength 1: 51) moves to the right;
    // on Uv0 it stays left. A mesh without a second set reads the first.
    let Some(mut r) = crate::parity::renderer_of_size(WIDTH, HEIGHT) else {
        return;
    };
    let scene = PhongScene::from_ron(WALL).unwrap();
    let (_, camera) = crate::raster::spawn_with_camera(&mut r, &scene, WIDTH, HEIGHT);
    let map = r
        .world_mut()
        .resource_mut::<Assets<Image>>()
        .add(half_dark());
    r.world_mut().resource_mut::<PhongShading>().override_mode = Some(ShadingMode::Phong);
    occlude(r.world_mut(), &map, 1.0, UvChannel::Uv1);
    // No second set yet: the first's.
    for (name, got) in left_and_right(&mut r, camera) {
        assert_eq!(got, [51, 153], "no UV_1, {name}");
    }
    let world = r.world_mut();
    let handles: Vec<Handle<Mesh>> = world
        .query::<&Mesh3d>()
        .iter(world)
        .map(|m| m.0.clone())
        .collect();
    for handle in handles {
        let mut meshes = world.resource_mut::<Assets<Mesh>>();
        let mut mesh = meshes.get(&handle).expect("the wall's mesh").clone();
        let Some(VertexAttributeValues::Float32x2(uvs)) = mesh.attribute(Mesh::ATTRIBUTE_UV_0)
        else {
            panic!("the wall has UVs");
        };
        let mirrored: Vec<[f32; 2]> = uvs.iter().map(|&[u, v]| [1.0 - u, v]).collect();
        mesh.insert_attribute(Mesh::ATTRIBUTE_UV_1, mirrored);
        let _ = meshes.insert(&handle, mesh);
    }
    for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
        r.world_mut().resource_mut::<PhongShading>().override_mode = Some(mode);
        occlude(r.world_mut(), &map, 1.0, UvChannel::Uv1);
        for (name, got) in left_and_right(&mut r, camera) {
            assert_eq!(got, [153, 51], "{mode:?}, UV_1, {name}");
        }
        occlude(r.world_mut(), &map, 1.0, UvChannel::Uv0);
        for (name, got) in left_and_right(&mut r, camera) {
            assert_eq!(got, [51, 153], "{mode:?}, UV_0, {name}");
        }
    }
}

/// A 16 × 16 linear occlusion map of smooth bands (red from 0.2 to 1),
/// repeating, filtered.
fn bands() -> Image {
    let mut data = Vec::new();
    for y in 0..16u32 {
        for x in 0..16u32 {
            let red = 51 + (x * 13 + y * 7) % 16 * 13;
            data.extend([red as u8, 0, 0, 255]);
        }
    }
    linear_image(
        16,
        16,
        data,
        ImageSamplerDescriptor {
            address_mode_u: bevy::image::ImageAddressMode::Repeat,
            address_mode_v: bevy::image::ImageAddressMode::Repeat,
            ..ImageSamplerDescriptor::linear()
        },
    )
}

#[test]
fn occlusion_maps_agree_on_the_gpu_and_the_cpu_in_every_mode() {
    // The room (no shadows: their edges are `shadows.rs`'s), every material
    // occluded by `bands` at strength 0.8, in linear space.
    let (width, height) = (320, 180);
    let Some(mut r) = crate::parity::renderer_of_size(width, height) else {
        return;
    };
    let mut scene =
        PhongScene::from_ron(include_str!("../../assets/scenes/room.phong.ron")).unwrap();
    scene.toggles.shadows = false;
    scene.lighting.color_space = PhongColorSpace::Linear;
    let (_, camera) = crate::raster::spawn_with_camera(&mut r, &scene, width, height);
    let map = r.world_mut().resource_mut::<Assets<Image>>().add(bands());
    occlude(r.world_mut(), &map, 0.8, UvChannel::Uv0);
    let compare = |r: &mut bevy_phong_scanline::headless::HeadlessRenderer, name: &str| {
        for mode in [ShadingMode::Flat, ShadingMode::Gouraud, ShadingMode::Phong] {
            r.world_mut().resource_mut::<PhongShading>().override_mode = Some(mode);
            let (gpu, cpu) = crate::common::render_both(r, camera, width, height);
            crate::common::assert_gpu_matches_cpu(
                &gpu,
                &cpu,
                "occlusion",
                &format!("{name}_{mode:?}"),
            );
        }
    };
    compare(&mut r, "plain");
    // With vertex colours too (Gouraud tints the ambient part it sends
    // apart, as the diffuse one): a colour from each vertex's position.
    crate::raster::swap_every_mesh(r.world_mut(), |mesh| {
        let mut mesh = mesh.clone();
        if let Some(VertexAttributeValues::Float32x3(positions)) =
            mesh.attribute(Mesh::ATTRIBUTE_POSITION)
        {
            let colors: Vec<[f32; 4]> = positions
                .iter()
                .map(|p| {
                    let c = |v: f32| 0.55 + 0.45 * (3.0 * v).sin();
                    [c(p[0]), c(p[1] + 1.0), c(p[2] + 2.0), 1.0]
                })
                .collect();
            mesh.insert_attribute(Mesh::ATTRIBUTE_COLOR, colors);
        }
        mesh
    });
    compare(&mut r, "coloured");
}
