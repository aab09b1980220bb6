//! Bad input is reported once per entity or asset (again only after it
//! changes), by counting the plugin's `warn!` events.

use std::sync::{
    Arc,
    atomic::{AtomicUsize, Ordering},
};

use bevy::{asset::AssetPlugin, ecs::schedule::SingleThreadedExecutor, prelude::*};
use bevy_phong::{prelude::*, tools::systems::warn_invalid_phong_materials};
use tracing::{
    Event, Level, Metadata, Subscriber,
    field::{Field, Visit},
    span::{Attributes, Id, Record},
};

/// Counts WARN events whose message mentions bevy_phong.
#[derive(Clone, Default)]
pub(crate) struct WarningCounter(Arc<AtomicUsize>, Arc<std::sync::Mutex<Vec<String>>>);

struct Message(String);

impl Visit for Message {
    fn record_debug(&mut self, field: &Field, value: &dyn core::fmt::Debug) {
        if field.name() == "message" {
            self.0 = format!("{value:?}");
        }
    }
}

impl Subscriber for WarningCounter {
    fn enabled(&self, _: &Metadata<'_>) -> bool {
        true
    }
    fn new_span(&self, _: &Attributes<'_>) -> Id {
        Id::from_u64(1)
    }
    fn record(&self, _: &Id, _: &Record<'_>) {}
    fn record_follows_from(&self, _: &Id, _: &Id) {}
    fn event(&self, event: &Event<'_>) {
        if *event.metadata().level() == Level::WARN {
            let mut message = Message(String::new());
            event.record(&mut message);
            if message.0.contains("bevy_phong") {
                self.0.fetch_add(1, Ordering::SeqCst);
                self.1.lock().expect("the messages").push(message.0);
            }
        }
    }
    fn enter(&self, _: &Id) {}
    fn exit(&self, _: &Id) {}
}

impl WarningCounter {
    pub(crate) fn count(&self) -> usize {
        self.0.load(Ordering::SeqCst)
    }

    /// The warnings counted, for an assertion's message.
    pub(crate) fn messages(&self) -> Vec<String> {
        self.1.lock().expect("the messages").clone()
    }
}

/// Runs `f` with warnings counted; the app's schedules must run on this
/// thread (the subscriber is thread-local).
pub(crate) fn counting<R>(f: impl FnOnce(&WarningCounter) -> R) -> R {
    let counter = WarningCounter::default();
    tracing::subscriber::with_default(counter.clone(), || f(&counter))
}

pub(crate) fn single_threaded(app: &mut App) {
    app.edit_schedule(Update, |s| {
        s.set_executor(SingleThreadedExecutor::new());
    });
    app.edit_schedule(PostUpdate, |s| {
        s.set_executor(SingleThreadedExecutor::new());
    });
}

#[test]
fn a_bad_light_warns_once_until_it_changes() {
    counting(|warnings| {
        let mut app = App::new();
        app.add_plugins((
            MinimalPlugins,
            TransformPlugin,
            PhongLightingPlugin::default(),
        ));
        single_threaded(&mut app);
        app.world_mut()
            .spawn((PhongPointLight::default(), InheritedVisibility::VISIBLE));
        let bad = app
            .world_mut()
            .spawn((
                PhongSpotLight {
                    intensity: f32::NAN,
                    ..default()
                },
                InheritedVisibility::VISIBLE,
            ))
            .id();
        for _ in 0..3 {
            app.update();
        }
        assert_eq!(
            warnings.count(),
            1,
            "one warning for the bad light, none for the good one"
        );
        // Changed, still bad: warned again, once.
        app.world_mut()
            .get_mut::<PhongSpotLight>(bad)
            .unwrap()
            .exponent = -1.0;
        app.update();
        app.update();
        assert_eq!(warnings.count(), 2);
    });
}

#[test]
fn lights_past_capacity_warn_once() {
    counting(|warnings| {
        let mut app = App::new();
        app.add_plugins((MinimalPlugins, PhongLightingPlugin { max_lights: 1 }));
        single_threaded(&mut app);
        for _ in 0..3 {
            app.world_mut().spawn((
                PhongDirectionalLight::default(),
                InheritedVisibility::VISIBLE,
            ));
        }
        for _ in 0..4 {
            app.update();
        }
        assert_eq!(warnings.count(), 1);
    });
}

#[test]
fn a_bad_material_warns_once_per_change() {
    counting(|warnings| {
        let mut app = App::new();
        app.add_plugins((MinimalPlugins, AssetPlugin::default()))
            .init_asset::<PhongMaterial>()
            .add_systems(Update, warn_invalid_phong_materials);
        single_threaded(&mut app);
        let mut materials = app.world_mut().resource_mut::<Assets<PhongMaterial>>();
        materials.add(PhongMaterial::default());
        let bad = materials.add(PhongMaterial {
            shininess: -3.0,
            ..default()
        });
        for _ in 0..3 {
            app.update();
        }
        assert_eq!(warnings.count(), 1);
        app.world_mut()
            .resource_mut::<Assets<PhongMaterial>>()
            .get_mut(&bad)
            .unwrap()
            .diffuse = Color::linear_rgb(f32::NAN, 0.0, 0.0);
        app.update();
        app.update();
        assert_eq!(warnings.count(), 2);
        // A metallic-roughness factor that is not a number: one more.
        app.world_mut()
            .resource_mut::<Assets<PhongMaterial>>()
            .get_mut(&bad)
            .unwrap()
            .metallic_roughness = Some(bevy_phong::PhongMetallicRoughness {
            roughness: f32::NAN,
            ..default()
        });
        app.update();
        app.update();
        assert_eq!(warnings.count(), 3);
        // A back material with a negative shininess: one more.
        app.world_mut()
            .resource_mut::<Assets<PhongMaterial>>()
            .get_mut(&bad)
            .unwrap()
            .back = Some(bevy_phong::PhongBackMaterial {
            shininess: -1.0,
            ..default()
        });
        app.update();
        app.update();
        assert_eq!(warnings.count(), 4);
    });
}

#[test]
fn a_scene_that_fails_to_load_is_reported_once_per_error() {
    use bevy::asset::{AssetLoadError, AssetLoadFailedEvent};
    use bevy_phong::{scene::PhongScene, tools::systems::report_failed_phong_scenes};
    counting(|warnings| {
        let mut app = App::new();
        app.add_plugins((MinimalPlugins, AssetPlugin::default()))
            .init_asset::<PhongScene>()
            .add_systems(Update, report_failed_phong_scenes);
        single_threaded(&mut app);
        let id = app
            .world_mut()
            .resource_mut::<Assets<PhongScene>>()
            .reserve_handle()
            .id();
        let failure = |message: &str| AssetLoadFailedEvent::<PhongScene> {
            id,
            path: "s.phong.ron".into(),
            // (A loader's own error cannot be made outside Bevy; any error
            // with the message in it will do.)
            error: AssetLoadError::MissingAssetLoader {
                asset_type_id: None,
                asset_path: message.into(),
            },
        };
        // Bevy's two attempts of one reload: one warning.
        app.world_mut()
            .write_message(failure("s.phong.ron:3:32: Expected float"));
        app.world_mut()
            .write_message(failure("s.phong.ron:3:32: Expected float"));
        app.update();
        app.update();
        assert_eq!(warnings.count(), 1);
        // Another error: reported.
        app.world_mut()
            .write_message(failure("s.phong.ron:1:2: Unexpected"));
        app.update();
        assert_eq!(warnings.count(), 2);
    });
}

#[test]
fn degenerate_meshes_and_transforms_warn_once() {
    use bevy::{asset::RenderAssetUsages, mesh::PrimitiveTopology};
    use bevy_phong::tools::systems::warn_degenerate_geometry;
    counting(|warnings| {
        let mut app = App::new();
        app.add_plugins((MinimalPlugins, AssetPlugin::default(), TransformPlugin))
            .init_asset::<Mesh>()
            .init_asset::<Image>()
            .init_asset::<PhongMaterial>()
            .add_systems(PostUpdate, warn_degenerate_geometry);
        single_threaded(&mut app);
        let positions = vec![[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let nan_normals = Mesh::new(
            PrimitiveTopology::TriangleList,
            RenderAssetUsages::default(),
        )
        .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions.clone())
        .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, vec![[f32::NAN, 0.0, 1.0]; 3]);
        let good = Mesh::new(
            PrimitiveTopology::TriangleList,
            RenderAssetUsages::default(),
        )
        .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
        .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, vec![[0.0f32, 0.0, 1.0]; 3]);
        let world = app.world_mut();
        let nan_normals = world.resource_mut::<Assets<Mesh>>().add(nan_normals);
        let good = world.resource_mut::<Assets<Mesh>>().add(good);
        let material = world
            .resource_mut::<Assets<PhongMaterial>>()
            .add(PhongMaterial::default());
        // Two entities share the bad mesh: one warning for the mesh.
        for _ in 0..2 {
            world.spawn((
                Mesh3d(nan_normals.clone()),
                MeshMaterial3d(material.clone()),
            ));
        }
        let squashed = world
            .spawn((
                Mesh3d(good.clone()),
                MeshMaterial3d(material.clone()),
                Transform::from_scale(Vec3::new(1.0, 0.0, 1.0)),
            ))
            .id();
        world.spawn((Mesh3d(good), MeshMaterial3d(material)));
        for _ in 0..3 {
            app.update();
        }
        assert_eq!(
            warnings.count(),
            2,
            "the NaN normals and the zero scale, once each"
        );
        // Moved, still squashed: not again. Fixed, then squashed again: again.
        app.world_mut()
            .get_mut::<Transform>(squashed)
            .unwrap()
            .translation
            .x = 2.0;
        app.update();
        assert_eq!(warnings.count(), 2);
        app.world_mut()
            .get_mut::<Transform>(squashed)
            .unwrap()
            .scale = Vec3::ONE;
        app.update();
        app.world_mut()
            .get_mut::<Transform>(squashed)
            .unwrap()
            .scale = Vec3::ZERO;
        app.update();
        assert_eq!(warnings.count(), 3);
    });
}

#[test]
fn flat_vertex_normals_on_a_smooth_mesh_warn_once() {
    use bevy::{
        asset::RenderAssetUsages,
        mesh::{Indices, PrimitiveTopology},
    };
    use bevy_phong::{
        normals::faces_off_their_first_normal, tools::systems::warn_degenerate_geometry,
    };
    use core::f32::consts::FRAC_1_SQRT_2;
    // A quad of two triangles, (0, 1, 2) and (2, 1, 3), both of face normal
    // (b - a) x (c - a) = +z: (1, 0, 0) x (0, 1, 0) and (1, -1, 0) x
    // (1, 0, 0) = (0, 0, 1). Vertex 2, the second triangle's first, has its
    // normal tilted 45° towards +y: that face is off (cos 45° < 0.999), the
    // first is not.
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
    .with_inserted_attribute(
        Mesh::ATTRIBUTE_NORMAL,
        vec![
            [0.0f32, 0.0, 1.0],
            [0.0, 0.0, 1.0],
            [0.0, FRAC_1_SQRT_2, FRAC_1_SQRT_2],
            [0.0, 0.0, 1.0],
        ],
    )
    .with_inserted_indices(Indices::U32(vec![0, 1, 2, 2, 1, 3]));
    assert_eq!(faces_off_their_first_normal(&quad), Some(1));
    // Bevy's cuboid is indexed, but each face has its own four vertices with
    // the face's normal: flat vertex normals are right there.
    let cube = Mesh::from(Cuboid::default());
    assert_eq!(faces_off_their_first_normal(&cube), Some(0));
    // A UV sphere's vertex normals are smooth: almost every face is off.
    let sphere = Mesh::from(Sphere::default());
    let triangles = sphere.indices().unwrap().len() / 3;
    let off = faces_off_their_first_normal(&sphere).unwrap();
    assert!(off * 10 > triangles * 9, "{off} of {triangles}");

    counting(|warnings| {
        let mut app = App::new();
        app.add_plugins((MinimalPlugins, AssetPlugin::default(), TransformPlugin))
            .init_asset::<Mesh>()
            .init_asset::<Image>()
            .init_asset::<PhongMaterial>()
            .add_systems(PostUpdate, warn_degenerate_geometry);
        single_threaded(&mut app);
        let world = app.world_mut();
        let quad = world.resource_mut::<Assets<Mesh>>().add(quad);
        let cube = world.resource_mut::<Assets<Mesh>>().add(cube);
        let flat = world
            .resource_mut::<Assets<PhongMaterial>>()
            .add(PhongMaterial {
                shading: ShadingMode::Flat,
                flat_vertex_normals: true,
                ..default()
            });
        let plain = world
            .resource_mut::<Assets<PhongMaterial>>()
            .add(PhongMaterial::default());
        world.spawn((Mesh3d(quad.clone()), MeshMaterial3d(flat.clone())));
        world.spawn((Mesh3d(quad), MeshMaterial3d(plain)));
        world.spawn((Mesh3d(cube), MeshMaterial3d(flat)));
        for _ in 0..3 {
            app.update();
        }
        assert_eq!(
            warnings.count(),
            1,
            "the quad with flat vertex normals, once"
        );
    });
}
