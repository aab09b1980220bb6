//! Side by side (key `C`): the window split in two viewports of one camera,
//! the room drawn twice with one thing changed between the halves:
//! Gouraud | Phong shading, Phong's `(V.R)^n` | Blinn's `(N.H)^n`, the local
//! | the infinite viewer, screen-linear | perspective-correct interpolation,
//! and bevy_phong | Bevy's own `StandardMaterial` under the same lights.
//!
//! Each half sees its own copy of every mesh drawn with a `PhongMaterial`
//! (on render layer 1 or 2), with a copy of its material changed for that
//! half; the copies follow the originals' places and material values (the
//! live parameters) every frame, and the lights are the same for both. The
//! viewer and the interpolation are scene-wide settings: each half's
//! materials pin their own ([`PinnedShading`]). For `StandardMaterial`, the
//! right half's copies get the nearest `StandardMaterial` and each Phong
//! light a Bevy light that follows it (`bevy_phong::interop::to_bevy`).
//! While Gouraud | Phong or Phong | Blinn is shown the scene-wide shading
//! override (`G`) is set aside (each copy has its own mode) and restored
//! after.

use bevy::{
    camera::{Exposure, Viewport, visibility::RenderLayers},
    core_pipeline::tonemapping::Tonemapping,
    light::{AmbientLight, DirectionalLight, PointLight, SpotLight},
    platform::collections::HashMap,
    prelude::*,
    window::PrimaryWindow,
};
use bevy_phong::{interop::to_bevy, prelude::*, reference::Toggles};

use crate::camera::FlyCamera;

/// What the two halves show.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Comparison {
    /// Gouraud | Phong shading.
    GouraudPhong,
    /// Phong's `(V.R)^n` | Blinn's `(N.H)^n`, both Phong-shaded.
    PhongBlinn,
    /// The local viewer | OpenGL's infinite viewer.
    LocalInfinite,
    /// Screen-linear | perspective-correct interpolation.
    ScreenPerspective,
    /// `PhongMaterial` | Bevy's `StandardMaterial` under Bevy lights made
    /// from the Phong lights.
    PhongStandard,
}

impl Comparison {
    /// The cycle of key `C`, after "none", with the names `--side-by-side`
    /// takes.
    pub const ALL: [(Self, &'static str); 5] = [
        (Self::GouraudPhong, "gouraud-phong"),
        (Self::PhongBlinn, "phong-blinn"),
        (Self::LocalInfinite, "local-infinite"),
        (Self::ScreenPerspective, "linear-perspective"),
        (Self::PhongStandard, "phong-standard"),
    ];

    /// The comparison `--side-by-side NAME` names.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.iter().find(|(_, n)| *n == name).map(|(c, _)| *c)
    }

    /// The next in the cycle (`None`: back to one view).
    fn next(this: Option<Self>) -> Option<Self> {
        let at = this.and_then(|c| Self::ALL.iter().position(|(a, _)| *a == c));
        match at {
            None => Some(Self::ALL[0].0),
            Some(i) => Self::ALL.get(i + 1).map(|(c, _)| *c),
        }
    }

    /// What the overlay calls it.
    pub fn short_label(self) -> &'static str {
        match self {
            Self::GouraudPhong => "Gouraud | Phong",
            Self::PhongBlinn => "Phong | Blinn",
            Self::LocalInfinite => "local | infinite viewer",
            Self::ScreenPerspective => "linear | perspective",
            Self::PhongStandard => "Phong | StandardMaterial",
        }
    }

    /// The halves' labels.
    fn labels(self) -> [&'static str; 2] {
        match self {
            Self::GouraudPhong => ["Gouraud shading", "Phong shading"],
            Self::PhongBlinn => ["Phong specular (V.R)^n", "Blinn specular (N.H)^n"],
            Self::LocalInfinite => [
                "local viewer (V = eye - P)",
                "infinite viewer (OpenGL's default)",
            ],
            Self::ScreenPerspective => ["screen-linear (the slides)", "perspective-correct"],
            Self::PhongStandard => ["bevy_phong PhongMaterial", "Bevy StandardMaterial (PBR)"],
        }
    }

    /// Whether the halves set the shading mode (then the scene-wide
    /// override is set aside).
    fn sets_modes(self) -> bool {
        matches!(self, Self::GouraudPhong | Self::PhongBlinn)
    }

    /// Whether `half` is drawn with Bevy's `StandardMaterial`.
    fn standard(self, half: usize) -> bool {
        self == Self::PhongStandard && half == 1
    }

    /// The `PhongMaterial` of one half.
    fn material(self, half: usize, original: &PhongMaterial) -> PhongMaterial {
        let mut m = original.clone();
        match self {
            Self::GouraudPhong => {
                m.shading = [ShadingMode::Gouraud, ShadingMode::Phong][half];
            }
            Self::PhongBlinn => {
                m.shading = ShadingMode::Phong;
                m.specular_model = [SpecularModel::Phong, SpecularModel::Blinn][half];
            }
            Self::LocalInfinite => {
                m.pinned.viewer = Some([ViewerModel::Local, ViewerModel::Infinite][half]);
            }
            Self::ScreenPerspective => {
                m.pinned.interpolation = Some(
                    [
                        PhongInterpolation::ScreenLinear,
                        PhongInterpolation::Perspective,
                    ][half],
                );
            }
            Self::PhongStandard => {}
        }
        m
    }
}

/// The exposure of the right half's camera, which the `StandardMaterial`
/// side's lights and emission are converted for.
fn right_exposure() -> f32 {
    Exposure::default().exposure()
}

/// The comparison shown (key `C` cycles: none, then [`Comparison::ALL`]),
/// and the shading override set aside meanwhile.
#[derive(Resource, Default)]
pub struct SideBySide {
    pub comparison: Option<Comparison>,
    set_aside: Option<Option<ShadingMode>>,
}

/// A copy of `original` for one half (0 left, 1 right).
#[derive(Component)]
pub struct Copy {
    original: Entity,
    half: usize,
}

/// The halves' materials made for the comparison shown: `PhongMaterial`s,
/// and on the `StandardMaterial` side the Phong values each was made from.
#[derive(Default)]
pub struct MadeMaterials {
    phong: HashMap<(AssetId<PhongMaterial>, usize), Handle<PhongMaterial>>,
    standard: HashMap<AssetId<PhongMaterial>, Handle<StandardMaterial>>,
    for_comparison: Option<Comparison>,
}

/// An original that has its two copies.
#[derive(Component)]
pub struct Copied;

/// The visible meshes drawn with a `PhongMaterial` that have no copies yet.
type UncopiedQuery<'w, 's> = Query<
    'w,
    's,
    (
        Entity,
        &'static Mesh3d,
        &'static MeshMaterial3d<PhongMaterial>,
        &'static GlobalTransform,
        &'static InheritedVisibility,
    ),
    (Without<Copy>, Without<Copied>),
>;

/// The copies and what they copy.
type CopiesOf<'w, 's> = Query<'w, 's, (Entity, &'static Copy)>;

/// Both kinds of material asset.
type MaterialAssets<'w> = (
    ResMut<'w, Assets<PhongMaterial>>,
    ResMut<'w, Assets<StandardMaterial>>,
);

/// While comparing: two copies (one per half, on render layers 1 and 2) of
/// every visible mesh drawn with a `PhongMaterial` that has none yet (the
/// scene as it spawns, the glTF models as they load).
pub fn copy_new_meshes(
    mut commands: Commands,
    side: Res<SideBySide>,
    drawn: UncopiedQuery,
    (copies, copied): (CopiesOf, Query<(), With<Copied>>),
    (mut phong, mut standard): MaterialAssets,
    mut made: Local<MadeMaterials>,
    toggles: Res<LightingToggles>,
) {
    let made = &mut *made;
    if made.for_comparison != side.comparison {
        made.phong.clear();
        made.standard.clear();
        made.for_comparison = side.comparison;
    }
    let Some(comparison) = side.comparison else {
        return;
    };
    // Copies of what is gone (a reloaded scene file) go too.
    for (entity, copy) in &copies {
        if !copied.contains(copy.original) {
            commands.entity(entity).despawn();
        }
    }
    for (original, mesh, material, global, visibility) in &drawn {
        if !visibility.get() {
            continue;
        }
        let Some(values) = phong.get(&material.0).cloned() else {
            continue;
        };
        for half in 0..2 {
            let mut copy = commands.spawn((
                Copy { original, half },
                Mesh3d(mesh.0.clone()),
                global.compute_transform(),
                RenderLayers::layer(half + 1),
            ));
            if comparison.standard(half) {
                let handle = made
                    .standard
                    .entry(material.0.id())
                    .or_insert_with(|| standard.add(standard_with_toggles(&values, toggles.0)))
                    .clone();
                copy.insert(MeshMaterial3d(handle));
            } else {
                let handle = made
                    .phong
                    .entry((material.0.id(), half))
                    .or_insert_with(|| phong.add(comparison.material(half, &values)))
                    .clone();
                copy.insert(MeshMaterial3d(handle));
            }
        }
        commands.entity(original).insert(Copied);
    }
}

/// What the comparison spawned besides the copies: the right camera, the UI
/// camera, the labels, the Bevy lights.
#[derive(Component)]
pub struct ComparisonPart;

/// The right half's camera.
#[derive(Component)]
pub struct RightCamera;

/// `--side-by-side`: start with that comparison, once the scene is there.
pub fn start(
    options: Res<crate::cli::Options>,
    spawned: Query<(), Added<bevy_phong::scene::PhongSceneRootSpawned>>,
    mut side: ResMut<SideBySide>,
    mut started: Local<bool>,
) {
    if let Some(comparison) = options.side_by_side
        && !*started
        && !spawned.is_empty()
    {
        *started = true;
        side.comparison = Some(comparison);
    }
}

/// Key `C`: the next comparison, once per press, even for presses that
/// fall in one slow frame (software rendering), which `just_pressed` would
/// count once.
pub fn cycle(
    mut keys: MessageReader<bevy::input::keyboard::KeyboardInput>,
    mut side: ResMut<SideBySide>,
) {
    for key in keys.read() {
        if key.key_code == KeyCode::KeyC && key.state.is_pressed() && !key.repeat {
            side.comparison = Comparison::next(side.comparison);
        }
    }
}

/// Sets the comparison up, or takes it down, when it changes.
pub fn apply(world: &mut World) {
    if !world.is_resource_changed::<SideBySide>() {
        return;
    }
    let comparison = world.resource::<SideBySide>().comparison;
    // Take down what was there, and give back the shading override.
    let mut old = world.query_filtered::<Entity, Or<(With<Copy>, With<ComparisonPart>)>>();
    let old: Vec<Entity> = old.iter(world).collect();
    for e in old {
        world.despawn(e);
    }
    let mut copied = world.query_filtered::<Entity, With<Copied>>();
    let copied: Vec<Entity> = copied.iter(world).collect();
    for e in copied {
        world.entity_mut(e).remove::<Copied>();
    }
    if let Some(mode) = world.resource_mut::<SideBySide>().set_aside.take() {
        world.resource_mut::<PhongShading>().override_mode = mode;
    }
    let mut main = world.query_filtered::<Entity, With<FlyCamera>>();
    let Ok(main) = main.single(world) else {
        return;
    };
    let Some(comparison) = comparison else {
        world.entity_mut(main).remove::<RenderLayers>();
        world.entity_mut(main).insert(IsDefaultUiCamera);
        if let Some(mut camera) = world.get_mut::<Camera>(main) {
            camera.viewport = None;
        }
        return;
    };
    if comparison.sets_modes() {
        let shading = world.resource::<PhongShading>().override_mode;
        world.resource_mut::<SideBySide>().set_aside = Some(shading);
        world.resource_mut::<PhongShading>().override_mode = None;
    }

    // The left half: the room's camera; the right: a second one; the UI: a
    // camera of its own over the whole window.
    world
        .entity_mut(main)
        .insert(RenderLayers::layer(1))
        .remove::<IsDefaultUiCamera>();
    let transform = world.get::<Transform>(main).copied().unwrap_or_default();
    world.spawn((
        ComparisonPart,
        RightCamera,
        Camera3d::default(),
        Camera {
            order: 1,
            ..default()
        },
        Tonemapping::None,
        Exposure::default(),
        // Bevy's ambient light for this view only (its default global one
        // would light the StandardMaterial side); set every frame.
        AmbientLight {
            brightness: 0.0,
            ..default()
        },
        transform,
        RenderLayers::layer(2),
    ));
    world.spawn((
        ComparisonPart,
        Camera2d,
        Camera {
            order: 2,
            clear_color: ClearColorConfig::None,
            ..default()
        },
        IsDefaultUiCamera,
    ));
    for (half, label) in comparison.labels().into_iter().enumerate() {
        world.spawn((
            ComparisonPart,
            Text::new(format!("[C] {label}")),
            Node {
                position_type: PositionType::Absolute,
                bottom: Val::Px(90.0),
                left: Val::Percent(if half == 0 { 2.0 } else { 52.0 }),
                padding: UiRect::all(Val::Px(6.0)),
                ..default()
            },
            BackgroundColor(Color::srgba(0.0, 0.0, 0.0, 0.6)),
        ));
    }
}

type LeftCameraQuery<'w, 's> = Query<
    'w,
    's,
    (&'static mut Camera, &'static Transform),
    (With<FlyCamera>, Without<RightCamera>),
>;
type RightCameraQuery<'w, 's> = Query<
    'w,
    's,
    (
        &'static mut Camera,
        &'static mut Transform,
        &'static mut AmbientLight,
    ),
    (With<RightCamera>, Without<Copy>),
>;
type CopiesQuery<'w, 's> = Query<
    'w,
    's,
    (
        &'static Copy,
        &'static mut Transform,
        Option<&'static MeshMaterial3d<PhongMaterial>>,
        Option<&'static MeshMaterial3d<StandardMaterial>>,
    ),
    (Without<RightCamera>, Without<FlyCamera>),
>;

/// Every frame while comparing: the halves' viewports, the right camera at
/// the left one's place (with Bevy's ambient light for the scene's), the
/// copies at their originals' places and with their values.
pub fn follow(
    (side, windows): (Res<SideBySide>, Query<&Window, With<PrimaryWindow>>),
    (mut main, mut right): (LeftCameraQuery, RightCameraQuery),
    mut copies: CopiesQuery,
    originals: Query<(&GlobalTransform, &MeshMaterial3d<PhongMaterial>), Without<Copy>>,
    (mut phong, mut standard): MaterialAssets,
    (lighting, toggles): (Res<PhongGlobalLighting>, Res<LightingToggles>),
    mut converted: Local<HashMap<AssetId<StandardMaterial>, (PhongMaterial, Toggles)>>,
) {
    let Some(comparison) = side.comparison else {
        converted.clear();
        return;
    };
    let Ok(window) = windows.single() else {
        return;
    };
    let Ok((mut left_camera, left_transform)) = main.single_mut() else {
        return;
    };
    // The halves, each inside the window (wgpu refuses a viewport that
    // reaches past its target, and Bevy then quits): the left one
    // `width / 2` wide, the right one the rest. A window narrower than 2
    // pixels (or minimised to nothing) shows the left view alone, whole.
    let size = window.physical_size();
    let split = size.x >= 2 && size.y >= 1;
    let left_width = size.x / 2;
    let half = |x: u32, width: u32| {
        split.then(|| Viewport {
            physical_position: UVec2::new(x, 0),
            physical_size: UVec2::new(width, size.y),
            ..default()
        })
    };
    let (left, right_half) = (half(0, left_width), half(left_width, size.x - left_width));
    // Viewport has no PartialEq: compare where and how large.
    let same = |a: &Option<Viewport>, b: &Option<Viewport>| match (a, b) {
        (None, None) => true,
        (Some(a), Some(b)) => {
            a.physical_position == b.physical_position && a.physical_size == b.physical_size
        }
        _ => false,
    };
    if !same(&left_camera.viewport, &left) {
        left_camera.viewport = left;
    }
    if let Ok((mut camera, mut transform, mut ambient)) = right.single_mut() {
        if !same(&camera.viewport, &right_half) {
            camera.viewport = right_half;
        }
        if camera.is_active != split {
            camera.is_active = split;
        }
        if *transform != *left_transform {
            *transform = *left_transform;
        }
        let (color, brightness) = to_bevy::bevy_ambient(lighting.ambient, right_exposure());
        let brightness = if toggles.0.ambient { brightness } else { 0.0 };
        if ambient.color != color || ambient.brightness != brightness {
            ambient.color = color;
            ambient.brightness = brightness;
        }
    }
    for (copy, mut transform, phong_copy, standard_copy) in &mut copies {
        let Ok((global, original)) = originals.get(copy.original) else {
            continue;
        };
        let placed = global.compute_transform();
        if *transform != placed {
            *transform = placed;
        }
        // The half's material: the original's values, changed for the half.
        let Some(values) = phong.get(&original.0).cloned() else {
            continue;
        };
        if let Some(material) = phong_copy {
            let wanted = comparison.material(copy.half, &values);
            let differs = phong.get(&material.0).is_some_and(|m| *m != wanted);
            if differs && let Some(mut m) = phong.get_mut(&material.0) {
                *m = wanted;
            }
        }
        let made_from = (values, toggles.0);
        if let Some(material) = standard_copy
            && converted.get(&material.0.id()) != Some(&made_from)
            && let Some(mut m) = standard.get_mut(&material.0)
        {
            *m = standard_with_toggles(&made_from.0, toggles.0);
            converted.insert(material.0.id(), made_from);
        }
    }
}

/// The `StandardMaterial` of `m` with the equation's terms that are off
/// taken out as PBR allows: no diffuse colour, no specular reflectance, no
/// emission (the ambient toggle sets the right camera's ambient light).
fn standard_with_toggles(m: &PhongMaterial, toggles: Toggles) -> StandardMaterial {
    let mut standard = to_bevy::standard_material_like(m);
    if !toggles.diffuse {
        standard.base_color = Color::BLACK.with_alpha(standard.base_color.alpha());
    }
    if !toggles.specular {
        standard.reflectance = 0.0;
    }
    if !toggles.emissive {
        standard.emissive = LinearRgba::BLACK;
    }
    standard
}

/// A Bevy light standing in for a Phong light on the `StandardMaterial`
/// side.
#[derive(Component)]
pub struct LightCopy {
    original: Entity,
}

type PhongLights<'w, 's> = Query<
    'w,
    's,
    (
        Entity,
        &'static GlobalTransform,
        &'static InheritedVisibility,
        AnyOf<(
            Ref<'static, PhongPointLight>,
            Ref<'static, PhongSpotLight>,
            Ref<'static, PhongDirectionalLight>,
        )>,
    ),
    Without<LightCopy>,
>;

/// The stand-ins: what they stand for, their place and visibility, and
/// whether they have their Bevy light yet.
type StandIns<'w, 's> = Query<
    'w,
    's,
    (
        Entity,
        &'static LightCopy,
        &'static mut Transform,
        &'static mut Visibility,
        (Has<PointLight>, Has<SpotLight>, Has<DirectionalLight>),
    ),
>;

/// While `StandardMaterial` is compared: a Bevy light for each Phong light
/// (on the right half's layer), at its place and converted from its values
/// every frame, hidden where the light or its kind is off; removed with it.
pub fn follow_lights(
    mut commands: Commands,
    side: Res<SideBySide>,
    lights: PhongLights,
    mut copies: StandIns,
    toggles: Res<LightingToggles>,
) {
    if side.comparison != Some(Comparison::PhongStandard) {
        return;
    }
    let e = right_exposure();
    let mut have = HashMap::<Entity, Entity>::default();
    for (copy, light, mut transform, mut visibility, (p, s, d)) in &mut copies {
        let has_light = p || s || d;
        let Ok((_, global, inherited, (point, spot, sun))) = lights.get(light.original) else {
            commands.entity(copy).despawn();
            continue;
        };
        have.insert(light.original, copy);
        let placed = global.compute_transform();
        if *transform != placed {
            *transform = placed;
        }
        let kind_on = (point.is_some() && toggles.0.point)
            || (spot.is_some() && toggles.0.spot)
            || (sun.is_some() && toggles.0.directional);
        let shown = if inherited.get() && kind_on {
            Visibility::Inherited
        } else {
            Visibility::Hidden
        };
        visibility.set_if_neq(shown);
        let changed = point.as_ref().is_some_and(|l| l.is_changed())
            || spot.as_ref().is_some_and(|l| l.is_changed())
            || sun.as_ref().is_some_and(|l| l.is_changed());
        if has_light && !changed {
            continue;
        }
        // One Bevy light per stand-in: a Phong light that changed kind
        // leaves no light of its old kind behind.
        commands
            .entity(copy)
            .remove::<(PointLight, SpotLight, DirectionalLight)>();
        if let Some(point) = point {
            commands
                .entity(copy)
                .insert(to_bevy::bevy_point_light(&point, e));
        } else if let Some(spot) = spot {
            commands
                .entity(copy)
                .insert(to_bevy::bevy_spot_light(&spot, e));
        } else if let Some(sun) = sun {
            commands
                .entity(copy)
                .insert(to_bevy::bevy_directional_light(&sun, e));
        }
    }
    for (original, global, _, _) in &lights {
        if !have.contains_key(&original) {
            commands.spawn((
                ComparisonPart,
                LightCopy { original },
                global.compute_transform(),
                Visibility::Hidden,
                RenderLayers::layer(2),
            ));
        }
    }
}
