//! What a well-formed scene can still get wrong: unknown material names,
//! mesh sizes, the camera, non-finite or absurd numbers, asset paths that
//! leave the asset folder, and what would exhaust memory or the GPU (the
//! [`limits`](super::limits)). Light and material values are not rejected
//! here: they are sanitized, with warnings, where they are used (see
//! [`crate::reference::sanitize`]).

use std::path::Component;

use bevy::asset::{AssetPath, io::AssetSourceId};

use super::{
    format::{PhongScene, SceneDirectionalLight, SceneError, SceneLight, SceneMesh, v3},
    limits,
};
use crate::reference::fog::FogFalloff;

/// An upper bound of the vertices a mesh of the scene format generates
/// (`None` for a glTF file: its loader decides). Computed in `u64` from the
/// parameters, before anything is generated.
pub fn mesh_vertex_count(mesh: &SceneMesh) -> Option<u64> {
    let n = |v: u32| u64::from(v);
    Some(match mesh {
        SceneMesh::Cube { .. } => 24,
        SceneMesh::Tetrahedron => 12,
        SceneMesh::Sphere {
            sectors, stacks, ..
        } => (n(*sectors) + 1) * (n(*stacks) + 1),
        SceneMesh::Plane { subdivisions, .. } => (n(*subdivisions) + 2).pow(2),
        // Two rings of the side, two caps (Bevy's cylinder with one segment).
        SceneMesh::Cylinder { resolution, .. } => 4 * (n(*resolution) + 1),
        // The side's ring, its tip vertices, the base.
        SceneMesh::Cone { resolution, .. } => 3 * (n(*resolution) + 1),
        SceneMesh::Torus {
            minor_resolution,
            major_resolution,
            ..
        } => (n(*minor_resolution) + 1) * (n(*major_resolution) + 1),
        SceneMesh::Gltf { .. } => return None,
    })
}

/// Why `path` is not a path inside the asset folder, if it is not: it must
/// parse as Bevy's `AssetPath` of the default source, name a file, and
/// never leave the folder, by Bevy's own rule (`AssetPath::is_unapproved`:
/// absolute, or climbing above it with `..`).
pub fn asset_path_problem(path: &str) -> Option<String> {
    let parsed = match AssetPath::try_parse(path) {
        Ok(parsed) => parsed,
        Err(e) => return Some(format!("is not an asset path ({e})")),
    };
    let file = parsed.path();
    if !matches!(parsed.source(), AssetSourceId::Default) {
        Some("names an asset source (`source://`); give a path in the asset folder".into())
    } else if file.as_os_str().is_empty() {
        Some("is empty".into())
    } else if file.has_root() || matches!(file.components().next(), Some(Component::Prefix(_))) {
        Some("is absolute; give a path relative to the asset folder".into())
    } else if parsed.is_unapproved() {
        Some("climbs out of the asset folder (`..`)".into())
    } else if file.file_name().is_none() {
        Some("names no file".into())
    } else {
        None
    }
}

/// Whether every coordinate of `v` lies within [`limits::MAX_COORDINATE`].
fn sane(v: [f32; 3]) -> bool {
    v.iter().all(|c| c.abs() <= limits::MAX_COORDINATE)
}

/// Whether `mesh`'s sizes are positive, finite and within
/// [`limits::MAX_COORDINATE`], with at least 3 segments around (2 from pole
/// to pole); a glTF mesh's are its file's.
fn has_valid_sizes(mesh: &SceneMesh) -> bool {
    let positive = |v: f32| v.is_finite() && v > 0.0 && v <= limits::MAX_COORDINATE;
    match mesh {
        SceneMesh::Cube { size } => size.iter().all(|&v| positive(v)),
        SceneMesh::Sphere {
            radius,
            sectors,
            stacks,
        } => positive(*radius) && *sectors >= 3 && *stacks >= 2,
        SceneMesh::Plane { size, .. } => size.iter().all(|&v| positive(v)),
        SceneMesh::Cylinder {
            radius,
            height,
            resolution,
        } => positive(*radius) && positive(*height) && *resolution >= 3,
        SceneMesh::Torus {
            minor_radius,
            major_radius,
            minor_resolution,
            major_resolution,
        } => {
            positive(*minor_radius)
                && positive(*major_radius)
                && *minor_resolution >= 3
                && *major_resolution >= 3
        }
        SceneMesh::Cone {
            radius,
            height,
            resolution,
        } => positive(*radius) && positive(*height) && *resolution >= 3,
        SceneMesh::Tetrahedron => true,
        SceneMesh::Gltf { .. } => true,
    }
}

impl PhongScene {
    /// Checks the values a file can get wrong: unknown material names, mesh
    /// sizes, the camera, non-finite numbers and numbers beyond
    /// [`limits::MAX_COORDINATE`], asset paths outside the asset folder, and
    /// the [`limits`] on tessellation, vertices, objects, lights and image
    /// size, and the palette's length. Each problem is one line of the error. (Light and material
    /// values are sanitized, with warnings, where they are used; see
    /// [`crate::reference::sanitize`].)
    pub fn validate(&self) -> Result<(), SceneError> {
        let mut problems = Vec::new();
        self.version_problems(&mut problems);
        self.camera_problems(&mut problems);
        self.count_problems(&mut problems);
        self.object_problems(&mut problems);
        self.light_problems(&mut problems);
        self.material_problems(&mut problems);
        self.fog_problems(&mut problems);
        if problems.is_empty() {
            Ok(())
        } else {
            Err(SceneError::Invalid(problems))
        }
    }

    /// A version this crate does not read.
    fn version_problems(&self, problems: &mut Vec<String>) {
        let version = self.version.0;
        if !(1..=Self::FORMAT_VERSION).contains(&version) {
            problems.push(format!(
                "version {version}: this bevy_phong reads scene files of version 1 to {} \
                 (a newer file needs a newer bevy_phong)",
                Self::FORMAT_VERSION
            ));
        }
    }

    /// The camera's field of view, image size, placement and up vector.
    fn camera_problems(&self, problems: &mut Vec<String>) {
        let c = &self.camera;
        if !(c.fov_y_degrees > 0.0 && c.fov_y_degrees < 180.0) {
            problems.push(format!(
                "camera.fov_y_degrees is {}, not in (0, 180)",
                c.fov_y_degrees
            ));
        }
        if c.size[0] == 0 || c.size[1] == 0 {
            problems.push(format!("camera.size is {:?}, not at least 1 x 1", c.size));
        }
        if c.size.iter().any(|&s| s > limits::MAX_IMAGE_SIDE) {
            problems.push(format!(
                "camera.size is {:?}, more than the limit of {} pixels a side",
                c.size,
                limits::MAX_IMAGE_SIDE
            ));
        }
        if v3(c.position) == v3(c.target)
            || !v3(c.position).is_finite()
            || !v3(c.target).is_finite()
        {
            problems.push("camera.position and camera.target must be finite and differ".into());
        } else if !sane(c.position) || !sane(c.target) {
            problems.push(format!(
                "camera.position and camera.target must lie within ±{} of the origin",
                limits::MAX_COORDINATE
            ));
        }
        if !v3(c.up).is_finite()
            || v3(c.up).cross(v3(c.target) - v3(c.position)) == bevy::math::Vec3::ZERO
        {
            problems.push("camera.up must be finite and not along the view direction".into());
        }
    }

    /// More objects, lights, materials or palette entries than the limits.
    fn count_problems(&self, problems: &mut Vec<String>) {
        for (what, count, limit) in [
            ("objects", self.objects.len(), limits::MAX_OBJECTS),
            ("lights", self.lights.len(), limits::MAX_SCENE_LIGHTS),
            ("materials", self.materials.len(), limits::MAX_MATERIALS),
        ] {
            if count > limit {
                problems.push(format!(
                    "{count} {what}, more than the limit of {limit} in one scene"
                ));
            }
        }
        if let Some(palette) = &self.palette
            && palette.len() > crate::palette::PALETTE_CAPACITY
        {
            problems.push(format!(
                "palette has {} entries, more than the limit of {}",
                palette.len(),
                crate::palette::PALETTE_CAPACITY
            ));
        }
    }

    /// Each object's material, mesh sizes, vertex counts and transform, and the vertices in all.
    fn object_problems(&self, problems: &mut Vec<String>) {
        let mut total_vertices: u64 = 0;
        for (i, object) in self.objects.iter().enumerate() {
            if !self.materials.contains_key(&object.material) {
                problems.push(format!(
                    "objects[{i}]: no material named \"{}\"",
                    object.material
                ));
            }
            if let SceneMesh::Gltf { path } = &object.mesh
                && let Some(problem) = asset_path_problem(path)
            {
                problems.push(format!("objects[{i}]: the path \"{path}\" {problem}"));
            }
            let ok = has_valid_sizes(&object.mesh);
            if !ok {
                problems.push(format!(
                    "objects[{i}]: {:?} needs positive finite sizes up to {} (and at least 3 segments)",
                    object.mesh,
                    limits::MAX_COORDINATE
                ));
            }
            if let Some(vertices) = mesh_vertex_count(&object.mesh) {
                if vertices > limits::MAX_MESH_VERTICES {
                    problems.push(format!(
                        "objects[{i}]: {:?} would have {vertices} vertices, more than the limit of {} per mesh",
                        object.mesh,
                        limits::MAX_MESH_VERTICES
                    ));
                }
                total_vertices = total_vertices.saturating_add(vertices);
            }
            let t = &object.transform;
            if !(v3(t.translation).is_finite()
                && v3(t.rotation_degrees).is_finite()
                && v3(t.scale).is_finite())
            {
                problems.push(format!("objects[{i}]: the transform is not finite"));
            } else if !sane(t.translation) || !sane(t.scale) || !sane(t.rotation_degrees) {
                problems.push(format!(
                    "objects[{i}]: the transform's numbers must lie within ±{}",
                    limits::MAX_COORDINATE
                ));
            }
        }
        if total_vertices > limits::MAX_SCENE_VERTICES {
            problems.push(format!(
                "the meshes would have {total_vertices} vertices in all, more than the limit of {} per scene",
                limits::MAX_SCENE_VERTICES
            ));
        }
    }

    /// Each light's cascades and position.
    fn light_problems(&self, problems: &mut Vec<String>) {
        for (i, light) in self.lights.iter().enumerate() {
            let position = match light {
                SceneLight::Point(l) => Some(l.position),
                SceneLight::Spot(l) => Some(l.position),
                SceneLight::Directional(_) => None,
            };
            if let SceneLight::Directional(SceneDirectionalLight {
                cascades: Some(cascades),
                ..
            }) = light
                && let Some(problem) = cascades.problem()
            {
                problems.push(format!("lights[{i}]: cascades {cascades:?}: {problem}"));
            }
            // Non-finite positions are left to the sanitizer (the light is
            // left out, with a warning); finite ones must be sane.
            if let Some(p) = position
                && v3(p).is_finite()
                && !sane(p)
            {
                problems.push(format!(
                    "lights[{i}]: the position {p:?} lies beyond ±{}",
                    limits::MAX_COORDINATE
                ));
            }
        }
    }

    /// Each material's alpha settings and map paths.
    fn material_problems(&self, problems: &mut Vec<String>) {
        for (name, material) in &self.materials {
            if material.alpha_cutoff.is_some()
                && !matches!(
                    material.alpha_mode,
                    None | Some(super::SceneAlphaMode::Mask)
                )
            {
                problems.push(format!(
                    "materials[\"{name}\"]: alpha_cutoff is a mask's, but alpha_mode is {:?}",
                    material.alpha_mode.unwrap_or(super::SceneAlphaMode::Opaque)
                ));
            }
            for (field, path) in material.map_paths() {
                if let Some(path) = path
                    && let Some(problem) = asset_path_problem(path)
                {
                    problems.push(format!(
                        "materials[\"{name}\"]: the {field} path \"{path}\" {problem}"
                    ));
                }
            }
        }
    }

    /// The fog's colour, alpha and falloff.
    fn fog_problems(&self, problems: &mut Vec<String>) {
        if let Some(fog) = &self.fog {
            let ok = |v: f32| v.is_finite() && (0.0..=limits::MAX_COORDINATE).contains(&v);
            let valid = v3(fog.color).is_finite()
                && (0.0..=1.0).contains(&fog.alpha)
                && match fog.falloff {
                    FogFalloff::Linear { start, end } => ok(start) && ok(end) && start < end,
                    FogFalloff::Exponential { density }
                    | FogFalloff::ExponentialSquared { density } => ok(density),
                    FogFalloff::Atmospheric {
                        extinction,
                        inscattering,
                    } => {
                        extinction.to_array().into_iter().all(ok)
                            && inscattering.to_array().into_iter().all(ok)
                    }
                };
            if !valid {
                problems.push(format!(
                    "fog: {fog:?} needs a finite colour, an alpha in [0, 1], and 0 <= start < end \
                     or densities >= 0 (at most {})",
                    limits::MAX_COORDINATE
                ));
            }
        }
    }

    /// The asset paths of the files the scene refers to (glTF meshes and
    /// textures), to check that they exist before loading.
    pub fn asset_paths(&self) -> Vec<&str> {
        let meshes = self.objects.iter().filter_map(|o| match &o.mesh {
            SceneMesh::Gltf { path } => Some(path.as_str()),
            _ => None,
        });
        let maps = self
            .materials
            .values()
            .flat_map(|m| m.map_paths().into_iter().filter_map(|(_, path)| path));
        meshes.chain(maps).collect()
    }
}
