//! Scenes compiled into the binary, so the page and the native tools share them.

/// Built-in scenes: name and JSON text (from `assets/scenes/`).
pub const BUILTIN_SCENES: &[(&str, &str)] = &[
    ("basic", include_str!("../../assets/scenes/basic.json")),
    (
        "shadow-box",
        include_str!("../../assets/scenes/shadow-box.json"),
    ),
    (
        "two-lights",
        include_str!("../../assets/scenes/two-lights.json"),
    ),
    (
        "inside-shadow",
        include_str!("../../assets/scenes/inside-shadow.json"),
    ),
    ("jelly", include_str!("../../assets/scenes/jelly.json")),
    ("normals", include_str!("../../assets/scenes/normals.json")),
    ("level", include_str!("../../assets/scenes/level.json")),
    ("creases", include_str!("../../assets/scenes/creases.json")),
    ("pile", include_str!("../../assets/scenes/pile.json")),
    (
        "characters",
        include_str!("../../assets/scenes/characters.json"),
    ),
    ("blob", include_str!("../../assets/scenes/blob.json")),
];

pub(super) fn builtin_scene_text(name: &str) -> Option<&'static str> {
    BUILTIN_SCENES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
}
