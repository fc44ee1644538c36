//! Scene descriptions: plain data loaded from JSON (built in or from a file) and validated.

mod builtin;
mod desc;
mod error;
pub mod limits;
mod load;
mod materials;
mod models;
mod play;
pub mod shapes;
mod terrain;
mod whole;

pub use builtin::BUILTIN_SCENES;
pub use desc::{
    AmbientDesc, BoxDesc, CameraDesc, CharacterDesc, ClothSheetDesc, DropperDesc, GroundDesc,
    HillDesc, JellyDesc, JellyShape, NormalMode, PointLightDesc, SceneDesc, SkyDesc, SphereDesc,
    SunDesc, TerrainDesc, WorldDesc,
};
pub use error::SceneError;
pub use load::{load_scene, parse_scene, parse_scene_bytes, parse_scene_with};
pub use materials::{ClothMaterialDesc, JellyMaterialDesc, MaterialsDesc, SurfaceDesc};
pub use models::{jelly_mesh, ModelLoader, SceneModels};
pub use play::{CameraMode, PlayerDesc, SpringDesc};
pub use terrain::{hill_height, terrain_grid, TerrainGrid};
