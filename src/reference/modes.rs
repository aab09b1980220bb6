//! Where the equation is evaluated (flat, Gouraud, Phong) and how vertex
//! values are interpolated: what the shader specializes on, and what the CPU
//! renderer (`bevy_phong_scanline::scanline`) does the same way.

use bevy::reflect::{Reflect, std_traits::ReflectDefault};

/// Where the illumination equation is evaluated.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect, serde::Deserialize, serde::Serialize,
)]
#[reflect(Debug, Clone, PartialEq, Hash, Default)]
pub enum ShadingMode {
    /// Once per face: the equation with the face normal (from the triangle's
    /// geometry) at the face's first (provoking) vertex, so the colour is
    /// constant across the face. (The fragment stage evaluates it for every
    /// pixel of the face, each time with the same inputs: the normal from
    /// screen-space derivatives of the world position, the position of the
    /// provoking vertex.)
    ///
    /// With shadows, each shadow-casting light's direct terms are scaled by
    /// its visibility `S` at the pixel (not at the provoking vertex): the
    /// face's colour from the face's lights, its shadows per pixel.
    Flat,
    /// At each vertex, with the vertex normal; the colour, clamped to
    /// `[0, 1]` at the vertex (as OpenGL clamps the vertex colour), is
    /// interpolated across the triangle. A textured material's vertex gives
    /// two colours, each clamped there: the ambient + diffuse part, which the
    /// texel multiplies per pixel, and the emissive + specular part (OpenGL's
    /// separate specular colour), added after; the sum is clamped again
    /// ([`reference::gouraud_textured_vertex_terms`](super::gouraud_textured_vertex_terms)).
    /// Under a [`ColorControl`](super::ColorControl) other than the
    /// default, the terms its texture multiplies (without a map of their
    /// own) join the ambient + diffuse part before the clamp
    /// ([`ShadedTerms::folded`](super::ShadedTerms::folded)).
    ///
    /// With shadows (a vertex cannot look up a shadow map: Bevy binds them
    /// for the fragment stage only), the first
    /// [`VERTEX_SHADOW_SLOTS`](super::visibility::VERTEX_SHADOW_SLOTS)
    /// shadow-casting lights each have a slot. The vertex's colour (clamped
    /// as above) leaves out their direct terms, keeping their ambient, and
    /// the vertex sends each slot's diffuse factor `(N.L) att spot` and
    /// specular factor `(V.R)^n att spot` apart; both are interpolated as the
    /// colour is. Each pixel looks up the slot lights' `S` at its own point
    /// and adds `S (K_D I_d f_d + K_S I_s f_s)` to the interpolated colour
    /// (the texels multiplying the diffuse and specular parts), clamping the
    /// sum: what OpenGL's multipass shadow mapping gives, one Gouraud pass
    /// per light modulated by the shadow map per pixel
    /// ([`visibility::slot_terms`](super::visibility::slot_terms)). Lights
    /// past the slots are in the vertex's colour, unshadowed; colour-index
    /// mode and the debug views (but the visibility view) take no shadow at
    /// the vertex.
    Gouraud,
    /// Normals are interpolated and renormalized, the equation runs per
    /// pixel, each shadow-casting light's direct terms scaled by its
    /// visibility `S` there.
    #[default]
    Phong,
}

impl ShadingMode {
    /// The three modes, in the order the cycle key visits them.
    pub const ALL: [Self; 3] = [Self::Flat, Self::Gouraud, Self::Phong];

    /// "flat", "Gouraud" or "Phong".
    pub fn label(self) -> &'static str {
        match self {
            Self::Flat => "flat",
            Self::Gouraud => "Gouraud",
            Self::Phong => "Phong",
        }
    }
}

/// Which vertex of a triangle flat shading takes its values from (the
/// position the equation is evaluated at, a per-vertex flat mesh's normal,
/// the vertex colour): OpenGL's `glProvokingVertex`.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect, serde::Deserialize, serde::Serialize,
)]
#[reflect(Debug, Clone, PartialEq, Hash, Default)]
pub enum ProvokingVertex {
    /// The first (Vulkan's, WebGPU's and Direct3D's convention, and
    /// `GL_FIRST_VERTEX_CONVENTION`): what the GPU's flat interpolation
    /// gives.
    #[default]
    First,
    /// The last: OpenGL's default (`GL_LAST_VERTEX_CONVENTION`, the only
    /// one of OpenGL 1.x), what a course program's flat shading shows.
    Last,
}

impl ProvokingVertex {
    /// The provoking vertex's index in a triangle's three (0 or 2).
    pub fn index(self) -> usize {
        match self {
            Self::First => 0,
            Self::Last => 2,
        }
    }

    /// A triangle's three vertices in the order that puts the provoking
    /// vertex first: `[a, b, c]` as it is (first), `[c, a, b]` (last). A
    /// cyclic rotation: the same triangle with the same winding.
    pub fn provoking_first<T: Copy>(self, vertices: [T; 3]) -> [T; 3] {
        match self {
            Self::First => vertices,
            Self::Last => [vertices[2], vertices[0], vertices[1]],
        }
    }

    /// "first" or "last".
    pub fn label(self) -> &'static str {
        match self {
            Self::First => "first",
            Self::Last => "last",
        }
    }
}

/// How the values of the vertices are interpolated across a triangle.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Reflect, serde::Deserialize, serde::Serialize,
)]
#[reflect(Debug, Clone, PartialEq, Hash, Default)]
pub enum PhongInterpolation {
    /// The course's scan-line interpolation: linear in screen space (WGSL's
    /// `@interpolate(linear)`), the formulas of
    /// [`reference::scanline_interpolate`](super::scanline_interpolate).
    #[default]
    ScreenLinear,
    /// Perspective-correct interpolation (WGSL's default), linear in world
    /// space. It differs from screen-linear where a triangle spans a range of
    /// depths, e.g. a large floor seen at a grazing angle.
    Perspective,
}
