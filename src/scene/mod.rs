//! Scene descriptions: plain data loaded from JSON (built in or from a file) and validated.

mod builtin;
mod desc;
mod error;
mod load;
pub mod shapes;

pub use builtin::BUILTIN_SCENES;
pub use desc::{
    AmbientDesc, BoxDesc, CameraDesc, ClothSheetDesc, GroundDesc, JellyDesc, JellyShape,
    NormalMode, PointLightDesc, SceneDesc, SphereDesc, SunDesc, WorldDesc,
};
pub use error::SceneError;
pub use load::{load_scene, parse_scene};
