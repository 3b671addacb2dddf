//! The scene file's string-valued keys as enums: [`Choice`] gives each its spelling, the list
//! of them, parsing and [`Display`](std::fmt::Display), so that the loader, the command line
//! and messages spell them one way.

use lighting_math::SpecularModel;
use mesh::Weighting;

use crate::{Cull, FlatSource, Normals, Shading, TextureFilter};

/// An enum a scene file spells as a string.
pub trait Choice: Sized + Copy + PartialEq + 'static {
    /// Every value, in the order messages list them.
    const ALL: &'static [Self];

    /// The scene file's spelling.
    fn name(self) -> &'static str;

    /// The value spelt `text`, if any.
    fn parse(text: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|c| c.name() == text)
    }

    /// `"a", "b", "c"`, for messages.
    fn spellings() -> String {
        Self::ALL.iter().map(|c| format!("\"{}\"", c.name())).collect::<Vec<_>>().join(", ")
    }
}

macro_rules! choice {
    ($type:ty { $($value:path => $name:literal),* $(,)? }) => {
        impl Choice for $type {
            const ALL: &'static [Self] = &[$($value),*];
            fn name(self) -> &'static str {
                match self {
                    $($value => $name),*
                }
            }
        }
    };
}

// Shading spells itself beside its definition (scene.rs), with the rest of what a model is.
choice!(FlatSource { FlatSource::Centroid => "centroid", FlatSource::Provoking => "provoking" });
choice!(Cull { Cull::None => "none", Cull::Back => "back" });
choice!(TextureFilter { TextureFilter::Bilinear => "bilinear", TextureFilter::Trilinear => "trilinear" });
impl Choice for Normals {
    const ALL: &'static [Self] = &[
        Normals::File,
        Normals::Flat,
        Normals::Weighted(Weighting::Uniform),
        Normals::Weighted(Weighting::Area),
        Normals::Weighted(Weighting::Angle),
    ];
    fn name(self) -> &'static str {
        match self {
            Normals::File => "file",
            Normals::Flat => "flat",
            // mesh spells the weightings the same way.
            Normals::Weighted(weighting) => weighting.name(),
        }
    }
}

impl Choice for lighting_math::Viewer {
    const ALL: &'static [Self] = &lighting_math::Viewer::EVERY;
    fn name(self) -> &'static str {
        lighting_math::Viewer::name(self)
    }
}

impl Choice for SpecularModel {
    const ALL: &'static [Self] = &SpecularModel::ALL;
    fn name(self) -> &'static str {
        SpecularModel::name(self)
    }
}

macro_rules! display {
    ($($type:ty),*) => {
        $(impl std::fmt::Display for $type {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(Choice::name(*self))
            }
        })*
    };
}

display!(Shading, FlatSource, Cull, TextureFilter, Normals);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_spelling_parses_back() {
        fn round_trip<T: Choice + std::fmt::Debug>() {
            for &c in T::ALL {
                assert_eq!(T::parse(c.name()), Some(c));
            }
            assert_eq!(T::parse("no such"), None);
        }
        round_trip::<Shading>();
        round_trip::<FlatSource>();
        round_trip::<Cull>();
        round_trip::<TextureFilter>();
        round_trip::<Normals>();
        round_trip::<SpecularModel>();
        assert_eq!(Shading::spellings(), "\"flat\", \"gouraud\", \"phong\", \"adaptive\"");
        assert_eq!(Shading::Gouraud.to_string(), "gouraud");
    }
}
