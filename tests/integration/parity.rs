//! The pixels on screen are the equation: frames rendered headless on a GPU
//! (Mesa's lavapipe in CI) against the CPU reference, pixel by pixel.
//!
//! The scenes are large planar quads: a constant normal, and world positions
//! the rasterizer interpolates exactly (perspective-correct), so the
//! reference is exact at every pixel: the world point a pixel sees is found
//! independently, by intersecting the ray through the pixel's centre with the
//! quad's plane. Every pixel must be within 1/255 per channel.
//!
//! Needs a GPU adapter; without one the test fails with what to install,
//! unless `BEVY_PHONG_SKIP_GPU_TESTS=1` is set.

use bevy::prelude::*;
use bevy_phong::{
    PhongGatheredLights,
    prelude::*,
    reference::{self, SurfacePoint, output_byte},
    tools::gpu::LightGrid,
};
use bevy_phong_scanline::headless::{Frame, HeadlessRenderer};

pub(crate) const WIDTH: u32 = 96;
pub(crate) const HEIGHT: u32 = 72;

/// The renderer, or `None` when the tests are skipped on purpose.
pub(crate) fn renderer() -> Option<HeadlessRenderer> {
    renderer_of_size(WIDTH, HEIGHT)
}

pub(crate) use crate::plugin::or_skip;

/// A renderer of `width` × `height` frames, or `None` when the GPU tests are
/// skipped on purpose.
pub(crate) fn renderer_of_size(width: u32, height: u32) -> Option<HeadlessRenderer> {
    match HeadlessRenderer::new(width, height) {
        Ok(r) => Some(r),
        Err(e) => {
            crate::common::skip_gpu_check("a GPU rendering", e);
            None
        }
    }
}

/// Marks what a case spawned, to despawn it before the next case.
#[derive(Component)]
struct CaseEntity;

/// A quad through `center` facing `normal`, 200 units wide (it covers the view).
struct Quad {
    center: Vec3,
    normal: Vec3,
}

/// A camera at `eye` looking at `target`.
pub(crate) struct Eye {
    pub(crate) position: Vec3,
    pub(crate) target: Vec3,
}

/// One comparison: a scene, what was expected, what was seen.
struct Case {
    name: String,
    quad: Quad,
    eye: Eye,
    material: PhongMaterial,
    lights: Vec<(LightSpec, Transform)>,
    lighting: PhongGlobalLighting,
    toggles: LightingToggles,
    /// Bevy's fog on the camera.
    fog: Option<bevy::pbr::DistanceFog>,
    /// Colour-index mode through this palette; `None`: RGBA mode.
    palette: Option<ColorIndexPalette>,
}

#[derive(Clone, Copy)]
enum LightSpec {
    Point(PhongPointLight),
    Directional(PhongDirectionalLight),
    Spot(PhongSpotLight),
}

/// Per-channel differences between the expected and the rendered bytes.
#[derive(Default)]
pub(crate) struct Errors {
    pub(crate) max: u8,
    within_one: usize,
    pub(crate) pixels: usize,
    /// Pixels left out: on the edge of a light's range.
    skipped: usize,
    /// Lights the light grid lists for the pixels compared, in all.
    listed: usize,
}

impl Errors {
    /// Compares one pixel: the reference's intensity against the bytes seen.
    pub(crate) fn add(&mut self, expected: Vec3, seen: [u8; 4], display: bool) {
        for c in 0..3 {
            let error = output_byte(expected[c], display).abs_diff(seen[c]);
            self.max = self.max.max(error);
            self.within_one += usize::from(error <= 1);
        }
        self.pixels += 1;
    }

    /// The mean number of lights the light grid lists per pixel.
    fn mean_listed(&self) -> f64 {
        self.listed as f64 / self.pixels.max(1) as f64
    }

    /// The share of channels within 1/255.
    pub(crate) fn within_share(&self) -> f64 {
        self.within_one as f64 / (3 * self.pixels).max(1) as f64
    }
}

struct Outcome {
    name: String,
    errors: Errors,
    /// The GPU frame against the CPU scan-line renderer's of the same world.
    cpu: bevy_phong_scanline::headless::Comparison,
}

/// The CPU scan-line renderer's picture of what the renderer's one camera
/// sees, compared with the GPU's `frame`.
pub(crate) fn against_cpu(
    r: &mut HeadlessRenderer,
    frame: &Frame,
) -> bevy_phong_scanline::headless::Comparison {
    let world = r.world_mut();
    let camera = world
        .query_filtered::<Entity, With<Camera3d>>()
        .single(world)
        .expect("one camera");
    against_cpu_from(r, camera, frame)
}

/// The CPU scan-line renderer's picture of what `camera` sees, compared
/// with the GPU's `frame`.
pub(crate) fn against_cpu_from(
    r: &mut HeadlessRenderer,
    camera: Entity,
    frame: &Frame,
) -> bevy_phong_scanline::headless::Comparison {
    let scene = bevy_phong_scanline::world_raster::scene_from_world(
        r.world_mut(),
        camera,
        frame.width,
        frame.height,
    )
    .expect("a raster scene");
    frame.compare(&Frame::from(bevy_phong_scanline::scanline::render(
        &scene, 2,
    )))
}

fn spawn_case(r: &mut HeadlessRenderer, case: &Case) {
    let world = r.world_mut();
    let stale: Vec<Entity> = world
        .query_filtered::<Entity, With<CaseEntity>>()
        .iter(world)
        .collect();
    for e in stale {
        world.despawn(e);
    }
    world.insert_resource(case.lighting);
    world.insert_resource(case.toggles);
    world.insert_resource(PhongShading {
        color_mode: if case.palette.is_some() {
            ColorMode::Index
        } else {
            ColorMode::Rgba
        },
        ..default()
    });
    world.insert_resource(case.palette.clone().unwrap_or_default());
    let mesh = world
        .resource_mut::<Assets<Mesh>>()
        .add(Plane3d::default().mesh().size(200.0, 200.0));
    let material = world
        .resource_mut::<Assets<PhongMaterial>>()
        .add(case.material.clone());
    world.spawn((
        CaseEntity,
        Mesh3d(mesh),
        MeshMaterial3d(material),
        Transform::from_translation(case.quad.center).with_rotation(Quat::from_rotation_arc(
            Vec3::Y,
            case.quad.normal.normalize(),
        )),
    ));
    for (light, transform) in &case.lights {
        let mut e = world.spawn((CaseEntity, *transform));
        match *light {
            LightSpec::Point(l) => e.insert(l),
            LightSpec::Directional(l) => e.insert(l),
            LightSpec::Spot(l) => e.insert(l),
        };
    }
    let camera = r.camera_bundle(
        Transform::from_translation(case.eye.position).looking_at(case.eye.target, Vec3::Y),
    );
    let camera = r.world_mut().spawn((CaseEntity, camera)).id();
    if let Some(fog) = case.fog.clone() {
        r.world_mut().entity_mut(camera).insert(fog);
    }
}

/// The world point the centre of pixel (x, y) sees on the quad's plane, by
/// intersecting the camera ray with the plane (Bevy's default vertical field
/// of view, π/4).
fn pixel_ray_hit(eye: &Eye, quad: &Quad, x: u32, y: u32) -> Option<Vec3> {
    let camera = Transform::from_translation(eye.position).looking_at(eye.target, Vec3::Y);
    let tan_half = (core::f32::consts::FRAC_PI_4 / 2.0).tan();
    let aspect = WIDTH as f32 / HEIGHT as f32;
    let ndc_x = 2.0 * (x as f32 + 0.5) / WIDTH as f32 - 1.0;
    let ndc_y = 1.0 - 2.0 * (y as f32 + 0.5) / HEIGHT as f32;
    let dir = camera.rotation * Vec3::new(ndc_x * tan_half * aspect, ndc_y * tan_half, -1.0);
    let n = quad.normal.normalize();
    let denom = dir.dot(n);
    if denom.abs() < 1e-6 {
        return None;
    }
    let t = (quad.center - eye.position).dot(n) / denom;
    (t > 0.0).then(|| eye.position + t * dir)
}

/// The point of the floor (the plane `y = 0`) the centre of pixel (x, y)
/// sees from `eye`, by the same ray cast as the parity cases.
pub(crate) fn floor_hit(eye: &Eye, x: u32, y: u32) -> Option<Vec3> {
    pixel_ray_hit(eye, &floor_quad(), x, y)
}

fn run_case(r: &mut HeadlessRenderer, case: &Case) -> Outcome {
    spawn_case(r, case);
    let frame: Frame = r.render().expect("a frame");
    let cpu = against_cpu(r, &frame);
    let world = r.world_mut();
    let gathered = world.resource::<PhongGatheredLights>().clone();
    let space = case.lighting.color_space;
    let mut s = bevy_phong::reference::sanitize::Sanitizer::new();
    let material = case.material.to_reference(space, &mut s);
    let display = space == PhongColorSpace::Display;
    let mut grid = LightGrid::default();
    gathered.build_grid(&mut grid, &mut Vec::new());
    // The fog as the reference takes it: its colour in the working space.
    let fog = case.fog.as_ref().map(|f| reference::fog::Fog {
        color: space.rgb(f.color),
        alpha: f.color.alpha(),
        falloff: match f.falloff.clone() {
            bevy::pbr::FogFalloff::Linear { start, end } => {
                reference::fog::FogFalloff::Linear { start, end }
            }
            bevy::pbr::FogFalloff::Exponential { density } => {
                reference::fog::FogFalloff::Exponential { density }
            }
            bevy::pbr::FogFalloff::ExponentialSquared { density } => {
                reference::fog::FogFalloff::ExponentialSquared { density }
            }
            other => panic!("no parity case uses {other:?}"),
        },
    });
    // Colour-index mode: the palette as the shader sees it.
    let palette = case.palette.as_ref().map(|p| {
        p.working_colors(
            space,
            &mut bevy_phong::reference::sanitize::Sanitizer::new(),
        )
    });
    // The viewer the case asks for: the eye, or the camera's backward axis.
    let camera =
        Transform::from_translation(case.eye.position).looking_at(case.eye.target, Vec3::Y);
    let viewer = case
        .lighting
        .viewer
        .viewer(case.eye.position, *camera.back());
    let mut errors = Errors::default();
    for y in 0..HEIGHT {
        for x in 0..WIDTH {
            let Some(hit) = pixel_ray_hit(&case.eye, &case.quad, x, y) else {
                continue;
            };
            // The side of the quad the eye sees.
            let front_facing = (case.eye.position - hit).dot(case.quad.normal) > 0.0;
            let point = SurfacePoint {
                position: hit,
                normal: case.quad.normal.normalize(),
                front_facing,
            };
            // A light's range is a hard edge: a pixel whose centre lies on it
            // (within 1/1000 of the range) can fall either side in f32.
            if on_a_range_edge(gathered.lights(), hit) {
                errors.skipped += 1;
                continue;
            }
            let mut expected = match &palette {
                Some(palette) => {
                    let index = reference::color_index::color_index(
                        &material,
                        case.material.color_indices,
                        gathered.lights(),
                        gathered.lighting(),
                        &point,
                        viewer,
                    );
                    // Half way between two entries, the GPU's float sums may
                    // round either way.
                    if ((index + 0.5) - (index + 0.5).round()).abs() < 1e-3 {
                        errors.skipped += 1;
                        continue;
                    }
                    reference::color_index::palette_color(palette, index)
                }
                None => reference::shade(
                    &material,
                    gathered.lights(),
                    gathered.lighting(),
                    &point,
                    viewer,
                    Vec3::ONE,
                ),
            };
            if let Some(fog) = &fog {
                let z = hit.distance(case.eye.position);
                // At the end of a fog that ends where it starts (a step), the
                // GPU's distance may round to either side.
                if let reference::fog::FogFalloff::Linear { start, end } = fog.falloff
                    && end <= start
                    && (z - end).abs() < 1e-3 * end.abs().max(1.0)
                {
                    errors.skipped += 1;
                    continue;
                }
                expected = reference::fog::apply_fog(expected, fog, z);
            }
            errors.add(expected, frame.pixel(x, y), display);
            errors.listed += grid.lights_at(hit).len();
        }
    }
    Outcome {
        name: case.name.clone(),
        errors,
        cpu,
    }
}

/// Whether `p` is within 1/1000 of a range of the edge of a light's hard range.
fn on_a_range_edge(lights: &[reference::Light], p: Vec3) -> bool {
    lights.iter().any(|l| {
        !l.smooth_range
            && l.range.is_finite()
            && (l.position.distance(p) - l.range).abs() < 1e-3 * l.range
    })
}

fn material() -> PhongMaterial {
    PhongMaterial {
        ambient: Color::srgb(0.6, 0.5, 0.4),
        diffuse: Color::srgb(0.7, 0.55, 0.3),
        specular: Color::srgb(0.8, 0.8, 0.9),
        shininess: 24.0,
        emissive: Color::srgb(0.05, 0.02, 0.08),
        ..default()
    }
}

fn floor_quad() -> Quad {
    Quad {
        center: Vec3::ZERO,
        normal: Vec3::Y,
    }
}

fn eye_above() -> Eye {
    Eye {
        position: Vec3::new(0.0, 3.0, 4.0),
        target: Vec3::new(0.0, 0.0, -1.0),
    }
}

fn point_light(attenuation: Attenuation, at: Vec3) -> (LightSpec, Transform) {
    (
        LightSpec::Point(PhongPointLight {
            color: Color::srgb(1.0, 0.9, 0.8),
            attenuation,
            ambient_color: Color::srgb(0.1, 0.1, 0.1),
            ..default()
        }),
        Transform::from_translation(at),
    )
}

fn sun() -> (LightSpec, Transform) {
    (
        LightSpec::Directional(PhongDirectionalLight {
            color: Color::srgb(0.9, 0.9, 1.0),
            intensity: 0.8,
            ..default()
        }),
        Transform::default().looking_to(Vec3::new(0.3, -1.0, -0.4), Vec3::Y),
    )
}

fn desk_lamp() -> (LightSpec, Transform) {
    (
        LightSpec::Spot(PhongSpotLight {
            color: Color::srgb(1.0, 0.8, 0.5),
            intensity: 1.5,
            attenuation: Attenuation::new(1.0, 0.1, 0.05),
            exponent: 2.0,
            cutoff_angle: 25f32.to_radians(),
            ..default()
        }),
        Transform::from_xyz(0.5, 2.0, -1.0).looking_to(Vec3::new(-0.2, -1.0, 0.1), Vec3::X),
    )
}

fn case(name: &str) -> Case {
    Case {
        name: name.to_string(),
        quad: floor_quad(),
        eye: eye_above(),
        material: material(),
        lights: vec![],
        lighting: PhongGlobalLighting {
            ambient: Color::srgb(0.2, 0.2, 0.2),
            ..default()
        },
        toggles: LightingToggles::default(),
        fog: None,
        palette: None,
    }
}

fn only_terms(ambient: bool, diffuse: bool, specular: bool, emissive: bool) -> LightingToggles {
    LightingToggles(reference::Toggles {
        ambient,
        diffuse,
        specular,
        emissive,
        ..reference::Toggles::ALL_ON
    })
}

fn cases() -> Vec<Case> {
    let mut cases = Vec::new();
    let all = || {
        vec![
            sun(),
            point_light(Attenuation::new(1.0, 0.2, 0.1), Vec3::new(-1.0, 1.5, -0.5)),
            desk_lamp(),
        ]
    };

    let mut c = case("directional alone");
    c.lights = vec![sun()];
    cases.push(c);
    let mut c = case("point alone, near (kc 1, kl 0.5, kq 0.5)");
    c.lights = vec![point_light(
        Attenuation::new(1.0, 0.5, 0.5),
        Vec3::new(0.0, 0.6, -1.0),
    )];
    cases.push(c);
    let mut c = case("point alone, far (kq 0.02)");
    c.lights = vec![point_light(
        Attenuation::new(0.0, 0.0, 0.02),
        Vec3::new(0.0, 6.0, -8.0),
    )];
    cases.push(c);
    // OpenGL's spot of 180 degrees: light in every direction, its exponent
    // ignored, though it points away from the floor.
    let mut c = case("spot of 180 degrees pointing up (not a spot)");
    c.lights = vec![(
        LightSpec::Spot(PhongSpotLight {
            intensity: 1.5,
            attenuation: Attenuation::new(1.0, 0.1, 0.05),
            exponent: 10.0,
            cutoff_angle: 180f32.to_radians(),
            ..default()
        }),
        Transform::from_xyz(0.3, 1.5, -0.8).looking_to(Vec3::Y, Vec3::X),
    )];
    cases.push(c);
    let mut c = case("spot alone, across the cone edge");
    c.lights = vec![desk_lamp()];
    cases.push(c);
    for (name, t) in [
        ("ambient only", only_terms(true, false, false, false)),
        ("diffuse only", only_terms(false, true, false, false)),
        (
            "specular only (Phong)",
            only_terms(false, false, true, false),
        ),
        ("emissive only", only_terms(false, false, false, true)),
    ] {
        let mut c = case(name);
        c.lights = all();
        c.toggles = t;
        cases.push(c);
    }
    // glLight's GL_AMBIENT, GL_DIFFUSE and GL_SPECULAR each of its own
    // colour, for every kind: a red diffuse and a blue highlight from the
    // bulb, a green ambient from the sun, and the lamp's three apart.
    let mut c = case("each light's own ambient, diffuse and specular colours");
    c.lights = vec![
        (
            LightSpec::Point(PhongPointLight {
                attenuation: Attenuation::new(1.0, 0.2, 0.1),
                ambient_color: Color::srgb(0.05, 0.0, 0.0),
                diffuse_color: Some(Color::srgb(0.9, 0.1, 0.1)),
                specular_color: Some(Color::srgb(0.1, 0.2, 1.0)),
                ..default()
            }),
            Transform::from_xyz(-1.0, 1.5, -0.5),
        ),
        (
            LightSpec::Directional(PhongDirectionalLight {
                intensity: 0.5,
                ambient_color: Color::srgb(0.0, 0.15, 0.0),
                specular_color: Some(Color::srgb(1.0, 1.0, 0.0)),
                ..default()
            }),
            Transform::default().looking_to(Vec3::new(0.3, -1.0, -0.4), Vec3::Y),
        ),
        (
            LightSpec::Spot(PhongSpotLight {
                attenuation: Attenuation::new(1.0, 0.1, 0.05),
                cutoff_angle: 35f32.to_radians(),
                ambient_color: Color::srgb(0.0, 0.0, 0.2),
                diffuse_color: Some(Color::srgb(0.2, 0.8, 0.3)),
                specular_color: Some(Color::srgb(0.9, 0.0, 0.9)),
                ..default()
            }),
            Transform::from_xyz(0.5, 2.0, -1.0).looking_to(Vec3::new(-0.2, -1.0, 0.1), Vec3::X),
        ),
    ];
    cases.push(c);
    let mut c = case("specular only (Blinn)");
    c.lights = all();
    c.toggles = only_terms(false, false, true, false);
    c.material.specular_model = SpecularModel::Blinn;
    cases.push(c);
    let mut c = case("a wall at an angle, all lights");
    c.quad = Quad {
        center: Vec3::new(0.0, 0.0, -3.0),
        normal: Vec3::new(0.4, 0.2, 1.0),
    };
    c.eye = Eye {
        position: Vec3::new(0.5, 1.0, 3.0),
        target: Vec3::new(0.0, 0.5, -3.0),
    };
    c.lights = all();
    cases.push(c);
    for (name, normal, eye) in [
        (
            "a wall facing the eye, all lights",
            Vec3::Z,
            Vec3::new(0.0, 0.5, 4.0),
        ),
        (
            "a quad tilted down and left, all lights",
            Vec3::new(-0.5, -0.3, 1.0),
            Vec3::new(-1.0, -0.5, 3.0),
        ),
    ] {
        let mut c = case(name);
        c.quad = Quad {
            center: Vec3::new(0.0, 0.5, -2.0),
            normal,
        };
        c.eye = Eye {
            position: eye,
            target: Vec3::new(0.0, 0.5, -2.0),
        };
        c.lights = all();
        cases.push(c);
    }
    // 49 tiny bulbs (kq = 10 000) just above the floor. Each brings at most
    // M = 0.1 + 2 * 1.0 = 2.1 (ambient + diffuse + specular) and may leave out
    // LINEAR_CUTOFF / 49 = 3.1e-6: skipped beyond d = sqrt(2.1 / 3.1e-6 / 1e4)
    // = 8.2 units, and the floor in view reaches 16 units away. The GPU skips
    // them there, the reference does not: still within 1/255.
    let mut c = case("49 tiny bulbs, skipped past their cut-off");
    c.lights = (0..49)
        .map(|i| {
            let (x, z) = ((i % 7) as f32 - 3.0, (i / 7) as f32 - 4.0);
            point_light(
                Attenuation::new(1.0, 0.0, 10_000.0),
                Vec3::new(x * 0.8, 0.05, z * 0.8),
            )
        })
        .collect();
    cases.push(c);
    let mut c = ranged_bulbs();
    c.lights.push(sun());
    cases.push(c);
    let mut c = case("two-sided back face");
    c.material.double_sided = true;
    c.lighting.two_sided = true;
    // The eye below the floor, the light below too: only two-sided lighting lights it.
    c.eye = Eye {
        position: Vec3::new(0.0, -3.0, 4.0),
        target: Vec3::new(0.0, 0.0, -1.0),
    };
    c.lights = vec![point_light(
        Attenuation::new(1.0, 0.2, 0.1),
        Vec3::new(0.0, -1.5, 0.0),
    )];
    cases.push(c);
    let mut c = case("display colour space, all lights");
    c.lighting.color_space = PhongColorSpace::Display;
    c.lights = all();
    cases.push(c);
    // Fog, OpenGL's three kinds (the eye is 3 to 20 units from the floor
    // points in view), one in display colour space.
    use bevy::pbr::{DistanceFog, FogFalloff};
    let fogs = [
        (
            "linear fog",
            FogFalloff::Linear {
                start: 4.0,
                end: 12.0,
            },
            PhongColorSpace::Linear,
        ),
        (
            "exponential fog",
            FogFalloff::Exponential { density: 0.15 },
            PhongColorSpace::Linear,
        ),
        (
            "exponential-squared fog, display space",
            FogFalloff::ExponentialSquared { density: 0.12 },
            PhongColorSpace::Display,
        ),
        // Parameters Bevy's formulas divide by zero or grow on, read the
        // reference's way: a step at 9 (nearer points clear, farther ones
        // all fog), and no fog at all.
        (
            "linear fog that ends where it starts",
            FogFalloff::Linear {
                start: 9.0,
                end: 9.0,
            },
            PhongColorSpace::Linear,
        ),
        (
            "exponential fog of a negative density",
            FogFalloff::Exponential { density: -0.2 },
            PhongColorSpace::Linear,
        ),
    ];
    for (name, falloff, space) in fogs {
        let mut c = case(name);
        c.lights = all();
        c.lighting.color_space = space;
        c.fog = Some(DistanceFog {
            color: Color::srgba(0.5, 0.6, 0.7, 0.9),
            falloff,
            ..default()
        });
        cases.push(c);
    }
    // OpenGL's infinite viewer (V the camera's backward axis everywhere),
    // with both specular models and in both colour spaces.
    for (name, model, space) in [
        (
            "infinite viewer, Phong specular",
            SpecularModel::Phong,
            PhongColorSpace::Linear,
        ),
        (
            "infinite viewer, Blinn specular, display space",
            SpecularModel::Blinn,
            PhongColorSpace::Display,
        ),
    ] {
        let mut c = case(name);
        c.lights = all();
        c.material.specular_model = model;
        c.lighting.color_space = space;
        c.lighting.viewer = ViewerModel::Infinite;
        cases.push(c);
    }
    // Colour-index mode: the default grey ramp (one entry per output byte),
    // then a coarse ramp of the material's colours (bands a few entries
    // wide), in both colour spaces, with coloured lights (their luminance
    // counts).
    let mut c = case("colour index, grey ramp, all lights");
    c.lights = all();
    c.palette = Some(ColorIndexPalette::default());
    cases.push(c);
    for space in [PhongColorSpace::Linear, PhongColorSpace::Display] {
        for model in [SpecularModel::Phong, SpecularModel::Blinn] {
            let mut c = case(&format!("colour index, 8-step ramp, {space:?}, {model:?}"));
            c.lights = all();
            c.lighting.color_space = space;
            c.material.specular_model = model;
            let mut palette = ColorIndexPalette::empty();
            c.material.color_indices = palette
                .push_material_ramp(&c.material, c.lighting.ambient, [5, 3], space)
                .expect("room for a ramp");
            c.palette = Some(palette);
            cases.push(c);
        }
    }
    // Keys 1 to 6: every combination.
    for bits in 0..64u32 {
        let on = |i: u32| bits & (1 << i) != 0;
        let mut c = case(&format!("keys 1-6 = {:06b}", bits));
        c.lights = all();
        c.toggles = LightingToggles(reference::Toggles {
            directional: on(0),
            point: on(1),
            spot: on(2),
            ambient: on(3),
            diffuse: on(4),
            specular: on(5),
            emissive: true,
            shadows: true,
        });
        cases.push(c);
    }
    cases
}

/// 144 coloured bulbs of range 0.9 on a 12 x 12 grid just above the floor,
/// half of them strong at their edge (attenuation 1 / (1 + 2 * 0.81) = 0.38),
/// half fading out towards it: a light the grid left out of a cell, or
/// listed for the wrong cell, shows.
fn ranged_bulbs() -> Case {
    let mut c = case("144 bulbs with a range, through the light grid");
    c.lights = (0..144)
        .map(|i| {
            let (x, z) = ((i % 12) as f32 - 5.5, (i / 12) as f32 - 9.0);
            let light = PhongPointLight {
                color: Color::hsl(i as f32 * 37.0 % 360.0, 0.8, 0.6),
                intensity: 0.4,
                attenuation: Attenuation::new(1.0, 0.0, 2.0),
                range: Some(0.9),
                // Every other bulb fades out towards its range.
                range_falloff: if i % 2 == 0 {
                    RangeFalloff::Hard
                } else {
                    RangeFalloff::Smooth
                },
                ..default()
            };
            (
                LightSpec::Point(light),
                Transform::from_xyz(x * 0.6, 0.3, z * 0.6),
            )
        })
        .collect();
    c
}

#[test]
fn planar_quads_match_the_reference_within_one_step() {
    let Some(mut r) = renderer() else {
        return;
    };
    let mut failures = Vec::new();
    for case in cases() {
        let outcome = run_case(&mut r, &case);
        let e = &outcome.errors;
        println!(
            "{:<48} pixels {:>5} (edge {:>3})  lights/pixel {:>5.1} of {:>3}  largest error {:>3}/255  within 1/255: {:>7.3}%  CPU renderer: {}",
            outcome.name,
            e.pixels,
            e.skipped,
            e.mean_listed(),
            case.lights.len(),
            e.max,
            100.0 * e.within_share(),
            outcome.cpu
        );
        // The CPU scan-line renderer draws the same quad: only pixels on a
        // hard range edge may differ by more than a step.
        assert!(
            outcome.cpu.within_one >= 0.999 || outcome.cpu.differing <= e.skipped,
            "{}: the CPU renderer: {}",
            outcome.name,
            outcome.cpu
        );
        assert!(
            e.pixels > (WIDTH * HEIGHT / 2) as usize,
            "{}: the quad misses the view",
            outcome.name
        );
        if outcome.name == ranged_bulbs().name {
            // Horizontally, a bulb 0.3 above the floor reaches sqrt(0.9^2 -
            // 0.3^2) = 0.85: about pi 0.85^2 / 0.6^2 = 6.3 bulbs light a
            // floor point. The grid must list far fewer than all 145 lights.
            assert!(
                e.mean_listed() < 40.0,
                "the light grid lists {:.1} lights per pixel",
                e.mean_listed()
            );
            assert!(e.skipped < e.pixels / 20, "{} edge pixels", e.skipped);
        }
        if e.max > 1 {
            failures.push(outcome.name);
        }
    }
    assert!(
        failures.is_empty(),
        "pixels off by more than 1/255 in: {failures:?}"
    );
}

/// Where the world point `p` lands on screen, in pixels (the inverse of
/// [`pixel_ray_hit`]), and its view depth.
pub(crate) fn project(eye: &Eye, p: Vec3) -> (Vec2, f32) {
    let camera = Transform::from_translation(eye.position).looking_at(eye.target, Vec3::Y);
    let view = camera.rotation.inverse() * (p - eye.position);
    let depth = -view.z;
    let tan_half = (core::f32::consts::FRAC_PI_4 / 2.0).tan();
    let aspect = WIDTH as f32 / HEIGHT as f32;
    let ndc = Vec2::new(
        view.x / (depth * tan_half * aspect),
        view.y / (depth * tan_half),
    );
    (
        Vec2::new(
            (ndc.x + 1.0) / 2.0 * WIDTH as f32,
            (1.0 - ndc.y) / 2.0 * HEIGHT as f32,
        ),
        depth,
    )
}

/// Distance from `p` to the segment `a`-`b`.
pub(crate) fn distance_to_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let t = ((p - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
    (a + t * (b - a)).distance(p)
}

fn spawn_mesh(r: &mut HeadlessRenderer, mesh: Mesh, material: PhongMaterial) {
    let world = r.world_mut();
    let mesh = world.resource_mut::<Assets<Mesh>>().add(mesh);
    let material = world.resource_mut::<Assets<PhongMaterial>>().add(material);
    world.spawn((
        CaseEntity,
        Mesh3d(mesh),
        MeshMaterial3d(material),
        Transform::IDENTITY,
    ));
}

fn clear_and_light(r: &mut HeadlessRenderer, eye: &Eye, shading: PhongShading) {
    let mut c = case("mesh");
    c.lights = vec![
        sun(),
        point_light(Attenuation::new(1.0, 0.2, 0.1), Vec3::new(-1.0, 1.5, 1.5)),
        (
            LightSpec::Spot(PhongSpotLight {
                exponent: 4.0,
                cutoff_angle: 40f32.to_radians(),
                ..default()
            }),
            Transform::from_xyz(1.5, 2.0, 2.0).looking_at(Vec3::ZERO, Vec3::Y),
        ),
    ];
    c.eye = Eye {
        position: eye.position,
        target: eye.target,
    };
    spawn_case(r, &c);
    // Only the lights and the camera stay: move the case's quad out of view.
    let world = r.world_mut();
    let quads: Vec<Entity> = world
        .query_filtered::<Entity, (With<CaseEntity>, With<Mesh3d>)>()
        .iter(world)
        .collect();
    for e in quads {
        world.despawn(e);
    }
    world.insert_resource(shading);
}

#[test]
fn gouraud_triangle_matches_the_scanline_interpolation() {
    let Some(mut r) = renderer() else {
        return;
    };
    // A triangle across a range of depths, with bent vertex normals.
    let eye = Eye {
        position: Vec3::new(0.0, 0.4, 3.0),
        target: Vec3::new(0.0, 0.0, 0.0),
    };
    let positions = [
        Vec3::new(-1.6, -0.9, 0.8),
        Vec3::new(1.4, -0.6, -0.4),
        Vec3::new(-0.2, 1.1, -2.5),
    ];
    let normals = [
        Vec3::new(-0.5, 0.2, 1.0),
        Vec3::new(0.6, -0.3, 1.0),
        Vec3::new(0.0, 0.9, 0.6),
    ]
    .map(Vec3::normalize);
    let mesh = Mesh::new(
        bevy::mesh::PrimitiveTopology::TriangleList,
        bevy::asset::RenderAssetUsages::default(),
    )
    .with_inserted_attribute(
        Mesh::ATTRIBUTE_POSITION,
        positions.map(|p| p.to_array()).to_vec(),
    )
    .with_inserted_attribute(
        Mesh::ATTRIBUTE_NORMAL,
        normals.map(|n| n.to_array()).to_vec(),
    );
    // A broad highlight (n = 2): the vertices see the viewer's effect.
    let material = PhongMaterial {
        shininess: 2.0,
        ..material()
    };
    // The vertex stage's viewer too: OpenGL's infinite one is the camera's
    // backward axis, here (eye - target) normalized.
    let backward = (eye.position - eye.target).normalize();
    // The other interpolation and viewer, for the scene under a material
    // that pins its own.
    let other_interpolation = |i| match i {
        PhongInterpolation::ScreenLinear => PhongInterpolation::Perspective,
        PhongInterpolation::Perspective => PhongInterpolation::ScreenLinear,
    };
    let other_viewer = |v| match v {
        ViewerModel::Local => ViewerModel::Infinite,
        ViewerModel::Infinite => ViewerModel::Local,
    };
    // (interpolation, viewer, pinned): pinned, the material keeps the
    // interpolation and viewer of the case and the scene has the others.
    for (interpolation, viewer, pinned) in [
        (PhongInterpolation::ScreenLinear, ViewerModel::Local, false),
        (PhongInterpolation::Perspective, ViewerModel::Local, false),
        (
            PhongInterpolation::ScreenLinear,
            ViewerModel::Infinite,
            false,
        ),
        (PhongInterpolation::Perspective, ViewerModel::Local, true),
        (
            PhongInterpolation::ScreenLinear,
            ViewerModel::Infinite,
            true,
        ),
        (PhongInterpolation::ScreenLinear, ViewerModel::Local, true),
    ] {
        let (scene_interpolation, scene_viewer) = if pinned {
            (other_interpolation(interpolation), other_viewer(viewer))
        } else {
            (interpolation, viewer)
        };
        clear_and_light(
            &mut r,
            &eye,
            PhongShading {
                override_mode: Some(ShadingMode::Gouraud),
                interpolation: scene_interpolation,
                ..default()
            },
        );
        r.world_mut().resource_mut::<PhongGlobalLighting>().viewer = scene_viewer;
        let drawn = PhongMaterial {
            pinned: if pinned {
                PinnedShading {
                    viewer: Some(viewer),
                    interpolation: Some(interpolation),
                    color_control: None,
                }
            } else {
                PinnedShading::default()
            },
            ..material.clone()
        };
        spawn_mesh(&mut r, mesh.clone(), drawn);
        let frame = r.render().expect("a frame");
        let world = r.world_mut();
        let gathered = world.resource::<PhongGatheredLights>().clone();
        let mut s = bevy_phong::reference::sanitize::Sanitizer::new();
        let m = material.to_reference(PhongColorSpace::Linear, &mut s);
        let projected = positions.map(|p| project(&eye, p));
        let screen = projected.map(|(s, _)| s);
        let vertices = [0, 1, 2].map(|i| reference::TriangleVertex {
            position: positions[i],
            normal: normals[i],
            screen: screen[i],
        });
        let colors = reference::gouraud_vertex_colors(
            &m,
            gathered.lights(),
            gathered.lighting(),
            &vertices,
            viewer.viewer(eye.position, backward),
            true,
        );
        if viewer == ViewerModel::Infinite {
            // The case tells the viewers apart: the local viewer's vertex
            // colours are more than 4/255 away somewhere.
            let local = reference::gouraud_vertex_colors(
                &m,
                gathered.lights(),
                gathered.lighting(),
                &vertices,
                eye.position,
                true,
            );
            let apart = (0..3)
                .map(|i| (colors[i] - local[i]).abs().max_element())
                .fold(0.0, f32::max);
            assert!(apart > 4.0 / 255.0, "the viewers differ by {apart}");
        }
        let mut errors = Errors::default();
        for y in 0..HEIGHT {
            for x in 0..WIDTH {
                let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                let Some(w) = reference::screen_barycentric(screen, p) else {
                    continue;
                };
                // Inside, and more than a pixel from every edge.
                let margin = (0..3)
                    .map(|i| distance_to_segment(p, screen[i], screen[(i + 1) % 3]))
                    .fold(f32::MAX, f32::min);
                if w.min_element() < 0.0 || margin < 1.5 {
                    continue;
                }
                let expected = match interpolation {
                    PhongInterpolation::ScreenLinear => {
                        reference::scanline_interpolate(screen, colors, p).unwrap()
                    }
                    PhongInterpolation::Perspective => {
                        // Perspective-correct: barycentrics over depth, renormalized.
                        let q = Vec3::new(
                            w.x / projected[0].1,
                            w.y / projected[1].1,
                            w.z / projected[2].1,
                        );
                        let q = q / (q.x + q.y + q.z);
                        q.x * colors[0] + q.y * colors[1] + q.z * colors[2]
                    }
                };
                errors.add(expected, frame.pixel(x, y), false);
            }
        }
        let (pixels, max_error) = (errors.pixels, errors.max);
        println!(
            "Gouraud triangle, {interpolation:?}, {viewer:?} viewer (pinned: {pinned}): pixels {pixels}, largest error {max_error}/255, within 1/255: {:.3}%",
            100.0 * errors.within_share()
        );
        assert!(pixels > 500, "the triangle covers {pixels} pixels");
        assert!(
            max_error <= 1,
            "{interpolation:?}, {viewer:?} viewer (pinned: {pinned}): largest error {max_error}/255"
        );
    }
    r.world_mut().insert_resource(PhongShading::default());
    r.render().expect("a frame");
}

#[test]
fn a_fine_sphere_matches_the_reference_within_two_steps() {
    // The GPU shades the tessellated sphere, the reference the true one:
    // with 192 x 96 segments (step 2 pi / 192 = 0.0327 rad) the surface is
    // within r (1 - cos(0.0164)) = 1.3e-4 of the sphere, and the interpolated
    // normal within about step^2 / 8 = 1.3e-4 rad of the true normal. The
    // steepest term, specular with n = 24, changes by about n * 1.3e-4 = 0.003
    // (0.8/255) for that angle; the sRGB encoding's steepest slope near black
    // (12.92) can stretch a linear error of 1e-4 to 0.3/255. So at most
    // 2/255, and silhouette pixels (within 1.5 pixels of the outline, where a
    // pixel sees two different surfaces) are left out.
    const MAX_ERROR: u8 = 2;
    let Some(mut r) = renderer() else {
        return;
    };
    let eye = Eye {
        position: Vec3::new(0.0, 0.6, 3.2),
        target: Vec3::ZERO,
    };
    clear_and_light(&mut r, &eye, PhongShading::default());
    let material = material();
    spawn_mesh(
        &mut r,
        Sphere::new(1.0).mesh().uv(192, 96),
        material.clone(),
    );
    let frame = r.render().expect("a frame");
    let world = r.world_mut();
    let gathered = world.resource::<PhongGatheredLights>().clone();
    let mut s = bevy_phong::reference::sanitize::Sanitizer::new();
    let m = material.to_reference(PhongColorSpace::Linear, &mut s);
    let camera = Transform::from_translation(eye.position).looking_at(eye.target, Vec3::Y);
    let tan_half = (core::f32::consts::FRAC_PI_4 / 2.0).tan();
    let aspect = WIDTH as f32 / HEIGHT as f32;
    // The angular size of one pixel, for the silhouette margin.
    let pixel_angle = 2.0 * tan_half / HEIGHT as f32;
    let mut errors = Errors::default();
    for y in 0..HEIGHT {
        for x in 0..WIDTH {
            let ndc_x = 2.0 * (x as f32 + 0.5) / WIDTH as f32 - 1.0;
            let ndc_y = 1.0 - 2.0 * (y as f32 + 0.5) / HEIGHT as f32;
            let d = (camera.rotation
                * Vec3::new(ndc_x * tan_half * aspect, ndc_y * tan_half, -1.0))
            .normalize();
            // Ray-sphere: |o + t d| = 1.
            let o = eye.position;
            let b = o.dot(d);
            let closest = (o - b * d).length();
            let margin = (1.0 - closest) / (o.length() * pixel_angle);
            if closest >= 1.0 || margin < 1.5 {
                continue;
            }
            let t = -b - (1.0 - closest * closest).sqrt();
            let hit = o + t * d;
            let point = SurfacePoint {
                position: hit,
                normal: hit,
                front_facing: true,
            };
            let expected = reference::shade(
                &m,
                gathered.lights(),
                gathered.lighting(),
                &point,
                o,
                Vec3::ONE,
            );
            errors.add(expected, frame.pixel(x, y), false);
        }
    }
    let (pixels, max_error) = (errors.pixels, errors.max);
    println!(
        "sphere 192x96: pixels {pixels}, largest error {max_error}/255, within 1/255: {:.3}%",
        100.0 * errors.within_share()
    );
    assert!(pixels > 1000, "the sphere covers {pixels} pixels");
    assert!(max_error <= MAX_ERROR, "largest error {max_error}/255");
}
