//! Side by side (key `C`): the window split in two viewports of one camera,
//! the room drawn twice with one thing changed between the halves:
//! Gouraud | Phong shading, or Phong's `(V.R)^n` | Blinn's `(N.H)^n`.
//!
//! Each half sees its own copy of every mesh drawn with a `PhongMaterial`
//! (on render layer 1 or 2), with a copy of its material changed for that
//! half; the copies follow the originals' places and material values (the
//! live parameters) every frame, and the lights are the same for both. The
//! scene-wide shading override (`G`) is set aside while comparing (each copy
//! has its own mode) and restored after. Comparisons of a scene-wide setting
//! (local | infinite viewer, screen-linear | perspective) are not offered: one
//! light buffer and one resolved pipeline key serve every view.

use bevy::{
    camera::{Viewport, visibility::RenderLayers},
    core_pipeline::tonemapping::Tonemapping,
    platform::collections::HashMap,
    prelude::*,
    window::PrimaryWindow,
};
use bevy_phong::prelude::*;

use crate::camera::FlyCamera;

/// What the two halves show.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Comparison {
    /// Gouraud | Phong shading.
    GouraudPhong,
    /// Phong's `(V.R)^n` | Blinn's `(N.H)^n`, both Phong-shaded.
    PhongBlinn,
}

impl Comparison {
    /// The halves' labels.
    fn labels(self) -> [&'static str; 2] {
        match self {
            Self::GouraudPhong => ["Gouraud shading", "Phong shading"],
            Self::PhongBlinn => ["Phong specular (V.R)^n", "Blinn specular (N.H)^n"],
        }
    }

    /// The material of one half.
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
        }
        m
    }
}

/// The comparison shown (key `C` cycles: none, Gouraud | Phong, Phong |
/// Blinn), and the shading override set aside meanwhile.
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

/// The halves' materials made for the comparison shown.
#[derive(Default)]
pub struct MadeMaterials {
    handles: HashMap<(AssetId<PhongMaterial>, usize), Handle<PhongMaterial>>,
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

/// While comparing: two copies (one per half, on render layers 1 and 2) of
/// every visible mesh drawn with a `PhongMaterial` that has none yet (the
/// scene as it spawns, the glTF models as they load).
pub fn copy_new_meshes(
    mut commands: Commands,
    side: Res<SideBySide>,
    drawn: UncopiedQuery,
    (copies, copied): (CopiesOf, Query<(), With<Copied>>),
    mut materials: ResMut<Assets<PhongMaterial>>,
    mut made: Local<MadeMaterials>,
) {
    let made = &mut *made;
    if made.for_comparison != side.comparison {
        made.handles.clear();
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
        let Some(values) = materials.get(&material.0).cloned() else {
            continue;
        };
        for half in 0..2 {
            let handle = made
                .handles
                .entry((material.0.id(), half))
                .or_insert_with(|| materials.add(comparison.material(half, &values)))
                .clone();
            commands.spawn((
                Copy { original, half },
                Mesh3d(mesh.0.clone()),
                MeshMaterial3d(handle),
                global.compute_transform(),
                RenderLayers::layer(half + 1),
            ));
        }
        commands.entity(original).insert(Copied);
    }
}

/// What the comparison spawned besides the copies: the right camera, the UI
/// camera, the labels.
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

pub fn cycle(keys: Res<ButtonInput<KeyCode>>, mut side: ResMut<SideBySide>) {
    if keys.just_pressed(KeyCode::KeyC) {
        side.comparison = match side.comparison {
            None => Some(Comparison::GouraudPhong),
            Some(Comparison::GouraudPhong) => Some(Comparison::PhongBlinn),
            Some(Comparison::PhongBlinn) => None,
        };
    }
}

/// Sets the comparison up, or takes it down, when it changes.
pub fn apply(world: &mut World) {
    if !world.is_resource_changed::<SideBySide>() {
        return;
    }
    let comparison = world.resource::<SideBySide>().comparison;
    // Take down what was there.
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
        let aside = world.resource_mut::<SideBySide>().set_aside.take();
        if let Some(mode) = aside {
            world.resource_mut::<PhongShading>().override_mode = mode;
        }
        return;
    };
    {
        let shading = world.resource::<PhongShading>().override_mode;
        let mut side = world.resource_mut::<SideBySide>();
        if side.set_aside.is_none() {
            side.set_aside = Some(shading);
        }
    }
    world.resource_mut::<PhongShading>().override_mode = None;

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
    (&'static mut Camera, &'static mut Transform),
    (With<RightCamera>, Without<Copy>),
>;
type CopiesQuery<'w, 's> = Query<
    'w,
    's,
    (
        &'static Copy,
        &'static MeshMaterial3d<PhongMaterial>,
        &'static mut Transform,
    ),
    (Without<RightCamera>, Without<FlyCamera>),
>;

/// Every frame while comparing: the halves' viewports, the right camera at
/// the left one's place, the copies at their originals' places and with
/// their values.
pub fn follow(
    side: Res<SideBySide>,
    windows: Query<&Window, With<PrimaryWindow>>,
    mut main: LeftCameraQuery,
    mut right: RightCameraQuery,
    mut copies: CopiesQuery,
    originals: Query<(&GlobalTransform, &MeshMaterial3d<PhongMaterial>), Without<Copy>>,
    mut materials: ResMut<Assets<PhongMaterial>>,
) {
    let Some(comparison) = side.comparison else {
        return;
    };
    let Ok(window) = windows.single() else {
        return;
    };
    let size = window.physical_size();
    let half = UVec2::new((size.x / 2).max(1), size.y.max(1));
    let Ok((mut left_camera, left_transform)) = main.single_mut() else {
        return;
    };
    let viewport = |x: u32| {
        Some(Viewport {
            physical_position: UVec2::new(x, 0),
            physical_size: half,
            ..default()
        })
    };
    // Viewport has no PartialEq: compare where and how large.
    let placed = |v: &Option<Viewport>, x: u32| {
        v.as_ref()
            .is_some_and(|v| v.physical_position == UVec2::new(x, 0) && v.physical_size == half)
    };
    if !placed(&left_camera.viewport, 0) {
        left_camera.viewport = viewport(0);
    }
    if let Ok((mut camera, mut transform)) = right.single_mut() {
        if !placed(&camera.viewport, half.x) {
            camera.viewport = viewport(half.x);
        }
        if *transform != *left_transform {
            *transform = *left_transform;
        }
    }
    for (copy, material, mut transform) in &mut copies {
        let Ok((global, original)) = originals.get(copy.original) else {
            continue;
        };
        let placed = global.compute_transform();
        if *transform != placed {
            *transform = placed;
        }
        // The half's material: the original's values, changed for the half.
        let Some(values) = materials.get(&original.0).cloned() else {
            continue;
        };
        let wanted = comparison.material(copy.half, &values);
        let differs = materials
            .get(&material.0)
            .is_some_and(|m| !same_values(m, &wanted));
        if differs && let Some(mut m) = materials.get_mut(&material.0) {
            *m = PhongMaterial {
                computed: m.computed,
                ..wanted
            };
        }
    }
}

/// Whether two materials are the same but for the resolved shading.
fn same_values(a: &PhongMaterial, b: &PhongMaterial) -> bool {
    PhongMaterial {
        computed: b.computed,
        ..a.clone()
    } == *b
}
