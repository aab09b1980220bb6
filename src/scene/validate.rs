//! What a well-formed scene can still get wrong: unknown material names,
//! mesh sizes, the camera, non-finite numbers. Light and material values are
//! not rejected here: they are sanitized, with warnings, where they are used
//! (see [`crate::sanitize`]).

use super::format::{PhongScene, SceneError, SceneMesh, v3};

impl PhongScene {
    /// Checks the values a file can get wrong: unknown material names, mesh
    /// sizes, the camera, non-finite numbers. (Light and material values are
    /// sanitized, with warnings, where they are used; see [`crate::sanitize`].)
    pub fn validate(&self) -> Result<(), SceneError> {
        let mut problems = Vec::new();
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
        if v3(c.position) == v3(c.target)
            || !v3(c.position).is_finite()
            || !v3(c.target).is_finite()
        {
            problems.push("camera.position and camera.target must be finite and differ".into());
        }
        for (i, object) in self.objects.iter().enumerate() {
            if !self.materials.contains_key(&object.material) {
                problems.push(format!(
                    "objects[{i}]: no material named \"{}\"",
                    object.material
                ));
            }
            let positive = |v: f32| v.is_finite() && v > 0.0;
            let ok = match &object.mesh {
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
                SceneMesh::Gltf { path } => !path.is_empty(),
            };
            if !ok {
                problems.push(format!(
                    "objects[{i}]: {:?} needs positive finite sizes (and at least 3 segments)",
                    object.mesh
                ));
            }
            let t = &object.transform;
            if !(v3(t.translation).is_finite()
                && v3(t.rotation_degrees).is_finite()
                && v3(t.scale).is_finite())
            {
                problems.push(format!("objects[{i}]: the transform is not finite"));
            }
        }
        if problems.is_empty() {
            Ok(())
        } else {
            Err(SceneError::Invalid(problems))
        }
    }

    /// The asset paths of the files the scene refers to (glTF meshes and
    /// textures), to check that they exist before loading.
    pub fn asset_paths(&self) -> Vec<&str> {
        let meshes = self.objects.iter().filter_map(|o| match &o.mesh {
            SceneMesh::Gltf { path } => Some(path.as_str()),
            _ => None,
        });
        let textures = self.materials.values().filter_map(|m| m.texture.as_deref());
        meshes.chain(textures).collect()
    }
}
