//! Live parameters: select an object or a light of the scene file (click an
//! object, or `Tab` through the lights and objects), pick a parameter with
//! the up and down arrows and change it with left and right (`Page Up` /
//! `Page Down`: ten steps); the picture follows at once; `Escape` selects
//! nothing. `Ctrl+S` writes the
//! room as it now is to a scene file ([`PhongScene::captured`]).

use bevy::{
    ecs::system::SystemParam,
    picking::mesh_picking::ray_cast::{MeshRayCast, MeshRayCastSettings},
    prelude::*,
    window::PrimaryWindow,
};
use bevy_phong::{
    prelude::*,
    scene::{PhongSceneInstance, PhongSceneItem},
};

use crate::camera::FlyCamera;

/// Where `Ctrl+S` writes the room (next to the scene file it came from).
pub const SAVED_SCENE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/assets/scenes/room.edited.phong.ron"
);

/// What is selected and which of its parameters.
#[derive(Resource, Default)]
pub struct Editing {
    selected: Option<Entity>,
    parameter: usize,
    /// Where the left button went down (a click selects; a drag looks).
    pressed_at: Option<Vec2>,
    /// The last save's outcome.
    message: String,
}

/// One editable number.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Parameter {
    /// A channel (0 red, 1 green, 2 blue, sRGB) of `K_A`.
    Ambient(usize),
    Diffuse(usize),
    Specular(usize),
    Emissive(usize),
    Shininess,
    Intensity,
    Constant,
    Linear,
    Quadratic,
    SpotExponent,
    CutoffDegrees,
    /// A coordinate of the light's position.
    Position(usize),
}

const RGB: [&str; 3] = ["r", "g", "b"];
const XYZ: [&str; 3] = ["x", "y", "z"];

impl Parameter {
    fn label(self) -> String {
        match self {
            Self::Ambient(c) => format!("K_A {}", RGB[c]),
            Self::Diffuse(c) => format!("K_D {}", RGB[c]),
            Self::Specular(c) => format!("K_S {}", RGB[c]),
            Self::Emissive(c) => format!("I_E {}", RGB[c]),
            Self::Shininess => "n".into(),
            Self::Intensity => "I0".into(),
            Self::Constant => "kc".into(),
            Self::Linear => "kl".into(),
            Self::Quadratic => "kq".into(),
            Self::SpotExponent => "spot exponent".into(),
            Self::CutoffDegrees => "cut-off (degrees)".into(),
            Self::Position(i) => XYZ[i].into(),
        }
    }

    /// One step of the left and right keys.
    fn step(self) -> f32 {
        match self {
            Self::Shininess | Self::SpotExponent | Self::CutoffDegrees => 1.0,
            Self::Linear | Self::Quadratic => 0.01,
            Self::Position(_) => 0.1,
            _ => 0.05,
        }
    }
}

/// The parameters of a material.
fn material_parameters() -> Vec<Parameter> {
    let mut out = Vec::new();
    for make in [
        Parameter::Ambient as fn(usize) -> Parameter,
        Parameter::Diffuse,
        Parameter::Specular,
    ] {
        out.extend((0..3).map(make));
    }
    out.push(Parameter::Shininess);
    out.extend((0..3).map(Parameter::Emissive));
    out
}

/// What an entity is, for its parameters.
enum Selected<'a> {
    Object(&'a PhongMaterial),
    Point(&'a PhongPointLight, Vec3),
    Spot(&'a PhongSpotLight, Vec3),
    Directional(&'a PhongDirectionalLight),
}

fn parameters(selected: &Selected) -> Vec<Parameter> {
    let attenuated = [
        Parameter::Intensity,
        Parameter::Constant,
        Parameter::Linear,
        Parameter::Quadratic,
    ];
    let position = (0..3).map(Parameter::Position);
    match selected {
        Selected::Object(_) => material_parameters(),
        Selected::Point(..) => attenuated.into_iter().chain(position).collect(),
        Selected::Spot(..) => attenuated
            .into_iter()
            .chain([Parameter::SpotExponent, Parameter::CutoffDegrees])
            .chain(position)
            .collect(),
        Selected::Directional(_) => vec![Parameter::Intensity],
    }
}

fn channel(color: Color, c: usize) -> f32 {
    color.to_srgba().to_f32_array()[c]
}

fn with_channel(color: Color, c: usize, value: f32) -> Color {
    let mut rgb = color.to_srgba().to_f32_array();
    rgb[c] = ((value * 1.0e4).round() / 1.0e4).clamp(0.0, 1.0);
    Color::srgba(rgb[0], rgb[1], rgb[2], rgb[3])
}

fn value(selected: &Selected, p: Parameter) -> f32 {
    match (selected, p) {
        (Selected::Object(m), Parameter::Ambient(c)) => channel(m.ambient, c),
        (Selected::Object(m), Parameter::Diffuse(c)) => channel(m.diffuse, c),
        (Selected::Object(m), Parameter::Specular(c)) => channel(m.specular, c),
        (Selected::Object(m), Parameter::Emissive(c)) => channel(m.emissive, c),
        (Selected::Object(m), Parameter::Shininess) => m.shininess,
        (Selected::Point(l, _), Parameter::Intensity) => l.intensity,
        (Selected::Point(l, _), Parameter::Constant) => l.attenuation.constant,
        (Selected::Point(l, _), Parameter::Linear) => l.attenuation.linear,
        (Selected::Point(l, _), Parameter::Quadratic) => l.attenuation.quadratic,
        (Selected::Spot(l, _), Parameter::Intensity) => l.intensity,
        (Selected::Spot(l, _), Parameter::Constant) => l.attenuation.constant,
        (Selected::Spot(l, _), Parameter::Linear) => l.attenuation.linear,
        (Selected::Spot(l, _), Parameter::Quadratic) => l.attenuation.quadratic,
        (Selected::Spot(l, _), Parameter::SpotExponent) => l.exponent,
        (Selected::Spot(l, _), Parameter::CutoffDegrees) => l.cutoff_angle.to_degrees(),
        (Selected::Point(_, at) | Selected::Spot(_, at), Parameter::Position(i)) => at[i],
        (Selected::Directional(l), Parameter::Intensity) => l.intensity,
        _ => 0.0,
    }
}

/// The scene's lights, then its objects, in file order: what `Tab` visits.
fn selectable(items: &Query<(Entity, &PhongSceneItem)>) -> Vec<Entity> {
    let mut all: Vec<(u8, usize, Entity)> = items
        .iter()
        .map(|(e, item)| match *item {
            PhongSceneItem::Light(i) => (0, i, e),
            PhongSceneItem::Object(i) => (1, i, e),
        })
        .collect();
    all.sort();
    all.into_iter().map(|(_, _, e)| e).collect()
}

/// `Tab` selects the next light or object; a click (the left button
/// released where it went down) selects the object under the cursor.
pub fn select(
    keys: Res<ButtonInput<KeyCode>>,
    buttons: Res<ButtonInput<MouseButton>>,
    windows: Query<&Window, With<PrimaryWindow>>,
    cameras: Query<(&Camera, &GlobalTransform), With<FlyCamera>>,
    items: Query<(Entity, &PhongSceneItem)>,
    mut ray_cast: MeshRayCast,
    mut editing: ResMut<Editing>,
) {
    if keys.just_pressed(KeyCode::Escape) {
        editing.selected = None;
    }
    if keys.just_pressed(KeyCode::Tab) {
        let all = selectable(&items);
        let next = match editing
            .selected
            .and_then(|s| all.iter().position(|&e| e == s))
        {
            Some(at) => all.get(at + 1).copied(),
            None => all.first().copied(),
        };
        editing.selected = next;
        editing.parameter = 0;
    }
    let Ok(window) = windows.single() else {
        return;
    };
    let cursor = window.cursor_position();
    if buttons.just_pressed(MouseButton::Left) {
        editing.pressed_at = cursor;
    }
    if !buttons.just_released(MouseButton::Left) {
        return;
    }
    let (Some(down), Some(up)) = (editing.pressed_at.take(), cursor) else {
        return;
    };
    if down.distance(up) > 3.0 {
        return;
    }
    let Ok((camera, transform)) = cameras.single() else {
        return;
    };
    let Ok(ray) = camera.viewport_to_world(transform, up) else {
        return;
    };
    let hit = ray_cast
        .cast_ray(ray, &MeshRayCastSettings::default())
        .iter()
        .find(|(e, _)| items.contains(*e))
        .map(|(e, _)| *e);
    if hit.is_some() {
        editing.selected = hit;
        editing.parameter = 0;
    }
}

/// The three kinds of light (read, or changed by [`edit`]).
#[derive(SystemParam)]
pub struct SceneLights<'w, 's> {
    points: Query<'w, 's, &'static mut PhongPointLight>,
    spots: Query<'w, 's, &'static mut PhongSpotLight>,
    suns: Query<'w, 's, &'static mut PhongDirectionalLight>,
}

/// The arrows pick and change the selected entity's parameters.
pub fn edit(
    keys: Res<ButtonInput<KeyCode>>,
    mut editing: ResMut<Editing>,
    mut materials: ResMut<Assets<PhongMaterial>>,
    objects: Query<&MeshMaterial3d<PhongMaterial>>,
    mut lights: SceneLights,
    mut transforms: Query<&mut Transform>,
) {
    let Some(entity) = editing.selected else {
        return;
    };
    let position = transforms.get(entity).map_or(Vec3::ZERO, |t| t.translation);
    let material = objects.get(entity).ok().map(|m| m.0.clone());
    let list = {
        let selected = if let Some(m) = material.as_ref().and_then(|h| materials.get(h)) {
            Selected::Object(m)
        } else if let Ok(l) = lights.points.get(entity) {
            Selected::Point(l, position)
        } else if let Ok(l) = lights.spots.get(entity) {
            Selected::Spot(l, position)
        } else if let Ok(l) = lights.suns.get(entity) {
            Selected::Directional(l)
        } else {
            return;
        };
        parameters(&selected)
    };
    let count = list.len();
    if keys.just_pressed(KeyCode::ArrowDown) {
        editing.parameter = (editing.parameter + 1) % count;
    }
    if keys.just_pressed(KeyCode::ArrowUp) {
        editing.parameter = (editing.parameter + count - 1) % count;
    }
    let steps = [
        (KeyCode::ArrowRight, 1.0),
        (KeyCode::ArrowLeft, -1.0),
        (KeyCode::PageUp, 10.0),
        (KeyCode::PageDown, -10.0),
    ]
    .into_iter()
    .filter(|(key, _)| keys.just_pressed(*key))
    .map(|(_, n)| n)
    .sum::<f32>();
    if steps == 0.0 {
        return;
    }
    let p = list[editing.parameter.min(count - 1)];
    let delta = steps * p.step();
    // Kept to four decimals, so that steps do not pile up float noise
    // (0.05 six times is 0.3, not 0.29999998).
    let tidy = |v: f32| (v * 1.0e4).round() / 1.0e4;
    let non_negative = |v: f32| tidy((v + delta).max(0.0));
    if let Some(mut m) = material.and_then(|h| materials.get_mut(&h)) {
        match p {
            Parameter::Ambient(c) => {
                m.ambient = with_channel(m.ambient, c, channel(m.ambient, c) + delta)
            }
            Parameter::Diffuse(c) => {
                m.diffuse = with_channel(m.diffuse, c, channel(m.diffuse, c) + delta)
            }
            Parameter::Specular(c) => {
                m.specular = with_channel(m.specular, c, channel(m.specular, c) + delta);
            }
            Parameter::Emissive(c) => {
                m.emissive = with_channel(m.emissive, c, channel(m.emissive, c) + delta);
            }
            Parameter::Shininess => m.shininess = non_negative(m.shininess),
            _ => {}
        }
        return;
    }
    if let Parameter::Position(i) = p {
        if let Ok(mut t) = transforms.get_mut(entity) {
            t.translation[i] = tidy(t.translation[i] + delta);
        }
        return;
    }
    if let Ok(mut l) = lights.points.get_mut(entity) {
        match p {
            Parameter::Intensity => l.intensity = non_negative(l.intensity),
            Parameter::Constant => l.attenuation.constant = non_negative(l.attenuation.constant),
            Parameter::Linear => l.attenuation.linear = non_negative(l.attenuation.linear),
            Parameter::Quadratic => l.attenuation.quadratic = non_negative(l.attenuation.quadratic),
            _ => {}
        }
    } else if let Ok(mut l) = lights.spots.get_mut(entity) {
        match p {
            Parameter::Intensity => l.intensity = non_negative(l.intensity),
            Parameter::Constant => l.attenuation.constant = non_negative(l.attenuation.constant),
            Parameter::Linear => l.attenuation.linear = non_negative(l.attenuation.linear),
            Parameter::Quadratic => l.attenuation.quadratic = non_negative(l.attenuation.quadratic),
            Parameter::SpotExponent => l.exponent = non_negative(l.exponent),
            Parameter::CutoffDegrees => {
                l.cutoff_angle = (l.cutoff_angle.to_degrees() + delta)
                    .clamp(1.0, 90.0)
                    .to_radians();
            }
            _ => {}
        }
    } else if let Ok(mut l) = lights.suns.get_mut(entity) {
        l.intensity = non_negative(l.intensity);
    }
}

/// `Ctrl+S`: the room as it now is, to [`SAVED_SCENE`].
pub fn save(world: &mut World) {
    let keys = world.resource::<ButtonInput<KeyCode>>();
    if !(crate::cli::ctrl(keys) && keys.just_pressed(KeyCode::KeyS)) {
        return;
    }
    let mut roots = world.query::<(Entity, &PhongSceneInstance)>();
    let Some((root, id)) = roots.iter(world).next().map(|(e, i)| (e, i.scene())) else {
        world.resource_mut::<Editing>().message = "no scene to save yet".into();
        return;
    };
    let Some(scene) = world.resource::<Assets<PhongScene>>().get(id).cloned() else {
        return;
    };
    // Written beside the old file and renamed over it: a failure (a full
    // disk, a read-only folder, the process killed) keeps the last save.
    let message = match scene.captured(world, root).save(SAVED_SCENE) {
        Ok(()) => {
            info!("room: saved to {SAVED_SCENE}");
            format!("saved to {SAVED_SCENE}")
        }
        Err(e) => {
            warn!("room: not saved ({e}); {SAVED_SCENE} is as it was");
            format!("NOT SAVED: {e}; the last save is kept")
        }
    };
    world.resource_mut::<Editing>().message = message;
}

/// The panel with the selection and its values.
#[derive(Component)]
pub struct EditPanel;

pub fn spawn_edit_panel(mut commands: Commands) {
    commands.spawn((
        EditPanel,
        Text::new(""),
        TextFont {
            font_size: FontSize::Px(13.0),
            ..default()
        },
        Node {
            position_type: PositionType::Absolute,
            bottom: Val::Px(10.0),
            left: Val::Px(10.0),
            padding: UiRect::all(Val::Px(8.0)),
            ..default()
        },
        BackgroundColor(Color::srgba(0.0, 0.0, 0.0, 0.6)),
    ));
}

pub fn update_edit_panel(
    editing: Res<Editing>,
    materials: Res<Assets<PhongMaterial>>,
    objects: Query<&MeshMaterial3d<PhongMaterial>>,
    lights: SceneLights,
    items: Query<&PhongSceneItem>,
    transforms: Query<&Transform>,
    mut panel: Query<&mut Text, With<EditPanel>>,
) {
    let Ok(mut text) = panel.single_mut() else {
        return;
    };
    let mut out = String::from(
        "[Tab] select (or click an object)  [Up/Down] parameter  [Left/Right] change  \
         [PgUp/PgDn] x10  [Esc] none  [Ctrl+S] save\n",
    );
    if let Some(entity) = editing.selected {
        let position = transforms.get(entity).map_or(Vec3::ZERO, |t| t.translation);
        let material = objects.get(entity).ok().and_then(|m| materials.get(&m.0));
        let (what, selected) = if let Some(m) = material {
            ("object", Selected::Object(m))
        } else if let Ok(l) = lights.points.get(entity) {
            ("point light", Selected::Point(l, position))
        } else if let Ok(l) = lights.spots.get(entity) {
            ("spot light", Selected::Spot(l, position))
        } else if let Ok(l) = lights.suns.get(entity) {
            ("directional light", Selected::Directional(l))
        } else {
            text.0 = out;
            return;
        };
        let index = match items.get(entity) {
            Ok(PhongSceneItem::Object(i) | PhongSceneItem::Light(i)) => i.to_string(),
            Err(_) => "-".into(),
        };
        out.push_str(&format!("selected: {what} {index}"));
        if material.is_some() {
            out.push_str(" (its material, shared by every object that names it)");
        }
        out.push('\n');
        for (k, p) in parameters(&selected).into_iter().enumerate() {
            let mark = if k == editing.parameter { ">" } else { " " };
            out.push_str(&format!(
                "{mark} {:<18} {:.3}\n",
                p.label(),
                value(&selected, p)
            ));
        }
    }
    if !editing.message.is_empty() {
        out.push_str(&editing.message);
    }
    if text.0 != out {
        text.0 = out;
    }
}
