//! glTF 2.0 bytes to a [`Model`], checking every byte range and value before it is read.

use super::{
    Channel, Clip, Interpolation, Model, ModelError, ModelMesh, ModelNode, Property, Skin,
    Skinning, Trs, MAX_JOINTS,
};
use base64::Engine as _;
use glam::{Mat4, Quat, Vec2, Vec3, Vec4};
use gltf::accessor::DataType;

/// The longest clip read, seconds (an hour, as a scene's `time`).
pub const MAX_CLIP_SECONDS: f32 = 3600.0;

/// A resolver for files without neighbouring resources (`.glb`, or `.gltf` with data URIs).
pub const NO_RESOURCES: fn(&str) -> Result<Vec<u8>, String> =
    |uri| Err(format!("no file `{uri}` was given with the model"));

/// Loads a `.glb` or `.gltf` file from disk; buffers it names are read next to it.
#[cfg(not(target_arch = "wasm32"))]
pub fn load_model_file(path: &std::path::Path) -> Result<Model, ModelError> {
    let name = path.display().to_string();
    let bytes = read_capped(path).map_err(|e| ModelError::new(&name, "the file", e))?;
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let dir = dir
        .canonicalize()
        .map_err(|e| ModelError::new(&name, "the file", e.to_string()))?;
    load_model(&name, &bytes, |uri| {
        // URIs are percent-encoded (`tri%20space.bin`); only files inside the model's folder,
        // by their real path, so neither `..` nor a symlink reads anything else.
        let file =
            percent_decode(uri).ok_or_else(|| format!("`{uri}` has a bad percent escape"))?;
        if file.starts_with('/') || file.contains(':') || file.contains('\\') {
            return Err(format!("`{uri}` is not a file name next to the model"));
        }
        let climbs = std::path::Path::new(&file)
            .components()
            .any(|c| c == std::path::Component::ParentDir);
        if climbs {
            return Err(format!("`{uri}` is outside the model's folder"));
        }
        let real = dir
            .join(&file)
            .canonicalize()
            .map_err(|e| format!("`{uri}`: {e}"))?;
        if !real.starts_with(&dir) {
            return Err(format!("`{uri}` is outside the model's folder"));
        }
        read_capped(&real).map_err(|e| format!("`{uri}`: {e}"))
    })
}

/// The most bytes a model file or one of its buffers may have.
pub const MAX_MODEL_BYTES: u64 = 64 << 20;

/// Reads at most one byte past the limit, so `/dev/zero` or a huge file is refused, not read.
#[cfg(not(target_arch = "wasm32"))]
fn read_capped(path: &std::path::Path) -> Result<Vec<u8>, String> {
    use std::io::Read;
    let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
    let mut bytes = Vec::new();
    file.take(MAX_MODEL_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| e.to_string())?;
    match bytes.len() as u64 > MAX_MODEL_BYTES {
        true => Err(format!(
            "is larger than the {MAX_MODEL_BYTES} bytes models are limited to"
        )),
        false => Ok(bytes),
    }
}

/// `%XX` escapes decoded (None for a bad escape or bytes that are not UTF-8).
#[cfg(not(target_arch = "wasm32"))]
fn percent_decode(uri: &str) -> Option<String> {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// The page has no files: every resource comes through [`load_model`]'s resolver.
#[cfg(target_arch = "wasm32")]
pub fn load_model_file(path: &std::path::Path) -> Result<Model, ModelError> {
    Err(ModelError::new(
        &path.display().to_string(),
        "the file",
        "the page reads models through fetch, not from disk",
    ))
}

/// The .glb container: the length its header gives and each chunk's fit, so a cut-short file
/// says so (the crate's message is only "could not completely read the object").
fn check_glb_layout(bytes: &[u8]) -> Result<(), String> {
    let word = |at: usize| {
        let b = bytes.get(at..at.checked_add(4)?)?;
        Some(u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize)
    };
    let size = bytes.len();
    let Some(declared) = word(8) else {
        return Err(format!(
            "is {size} bytes, shorter than a .glb's 12-byte header: the file is cut short"
        ));
    };
    if declared > size {
        return Err(format!(
            "is {size} bytes, and its header says {declared}: the file is cut short"
        ));
    }
    let (mut at, mut index) = (12usize, 0);
    while at < declared {
        let (Some(length), Some(_kind)) = (word(at), word(at + 4)) else {
            return Err(format!(
                "chunk {index} at byte {at}: its 8-byte header is cut short"
            ));
        };
        match at.checked_add(8).and_then(|a| a.checked_add(length)) {
            Some(end) if end <= declared => at = end,
            _ => {
                return Err(format!(
                    "chunk {index} at byte {at} says it holds {length} bytes, past the file's end at byte {declared}"
                ))
            }
        }
        index += 1;
    }
    Ok(())
}

/// Parses glTF 2.0 (`.glb`, or `.gltf` JSON) from `bytes`; `source_name` is in every error;
/// `resolve` returns the bytes of a buffer the file names by URI (data URIs are decoded here).
pub fn load_model(
    source_name: &str,
    bytes: &[u8],
    mut resolve: impl FnMut(&str) -> Result<Vec<u8>, String>,
) -> Result<Model, ModelError> {
    let err = |place: &str, problem: String| ModelError::new(source_name, place, problem);
    let binary = bytes.starts_with(b"glTF");
    if bytes.is_empty() {
        return Err(err("the file", "is empty (0 bytes)".into()));
    }
    if source_name.ends_with(".glb") && !binary {
        let head: Vec<String> = bytes.iter().take(4).map(|b| format!("{b:02x}")).collect();
        return Err(err(
            "the file",
            format!(
                "a .glb must start with the magic `glTF`, this one starts with {}",
                head.join(" ")
            ),
        ));
    }
    if binary {
        check_glb_layout(bytes).map_err(|p| err("the file", p))?;
    }
    // The references the crate's own validation would follow blindly are checked first, on
    // the JSON alone; then the crate validates the rest.
    let parsed = gltf::Gltf::from_slice_without_validation(bytes)
        .map_err(|e| err("the file", e.to_string()))?;
    check_references(parsed.document.as_json(), source_name)?;
    let gltf = gltf::Gltf {
        document: gltf::Document::from_json(parsed.document.into_json())
            .map_err(|e| err("the file", e.to_string()))?,
        blob: parsed.blob,
    };
    let doc = &gltf.document;
    let mut buffers = Vec::new();
    for buffer in doc.buffers() {
        let place = format!("buffers[{}]", buffer.index());
        let data = match buffer.source() {
            gltf::buffer::Source::Bin => gltf.blob.clone().ok_or_else(|| {
                err(
                    &place,
                    "names the binary chunk, and the file has none".into(),
                )
            })?,
            gltf::buffer::Source::Uri(uri) => match uri.strip_prefix("data:") {
                Some(data) => decode_data_uri(data).map_err(|p| err(&place, p))?,
                None => resolve(uri).map_err(|p| err(&place, p))?,
            },
        };
        if data.len() < buffer.length() {
            return Err(err(
                &place,
                format!(
                    "declares {} bytes and holds only {} (truncated?)",
                    buffer.length(),
                    data.len()
                ),
            ));
        }
        buffers.push(data);
    }
    let read = Reader {
        source_name,
        buffers: &buffers,
    };
    let nodes = read_nodes(doc, source_name)?;
    let order = parents_first(&nodes);
    let skins = doc
        .skins()
        .map(|s| read.skin(&s))
        .collect::<Result<Vec<_>, _>>()?;
    let mut meshes = Vec::new();
    for node in doc.nodes() {
        let Some(mesh) = node.mesh() else { continue };
        let skin = node.skin().map(|s| s.index());
        for primitive in mesh.primitives() {
            meshes.push(read.primitive(&mesh, &primitive, node.index(), skin, &skins)?);
        }
    }
    let clips = doc
        .animations()
        .map(|a| read.clip(&a))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Model {
        source: source_name.to_owned(),
        meshes,
        nodes,
        order,
        skins,
        clips,
    })
}

fn decode_data_uri(data: &str) -> Result<Vec<u8>, String> {
    let (kind, payload) = data.split_once(',').ok_or("a data URI without a comma")?;
    if !kind.ends_with(";base64") {
        return Err(format!("data URI `{kind}` is not base64"));
    }
    base64::engine::general_purpose::STANDARD
        .decode(payload)
        .map_err(|e| format!("bad base64 in its data URI: {e}"))
}

fn read_nodes(doc: &gltf::Document, source_name: &str) -> Result<Vec<ModelNode>, ModelError> {
    let mut nodes: Vec<ModelNode> = doc
        .nodes()
        .map(|n| {
            let (t, r, s) = n.transform().decomposed();
            ModelNode {
                name: n
                    .name()
                    .map_or_else(|| format!("node {}", n.index()), str::to_owned),
                parent: None,
                rest: Trs {
                    translation: Vec3::from(t),
                    rotation: Quat::from_array(r).normalize(),
                    scale: Vec3::from(s),
                },
            }
        })
        .collect();
    for n in doc.nodes() {
        let place = format!("nodes[{}]", n.index());
        let rest = nodes[n.index()].rest;
        let values = rest
            .translation
            .to_array()
            .into_iter()
            .chain(rest.rotation.to_array())
            .chain(rest.scale.to_array());
        if values.into_iter().any(|v| !v.is_finite()) {
            let problem = match n.transform() {
                gltf::scene::Transform::Matrix { matrix }
                    if matrix.iter().flatten().all(|v| v.is_finite()) =>
                {
                    "its matrix does not split into translation, rotation and scale (it is singular: a scale of 0 on some axis)"
                }
                _ => "its transform is not finite",
            };
            return Err(ModelError::new(source_name, place, problem));
        }
        for child in n.children() {
            let c = &mut nodes[child.index()];
            let problem = match (child.index() == n.index(), c.parent.is_some()) {
                (true, _) => "is its own child (the hierarchy must be a tree)".to_owned(),
                (false, true) => format!(
                    "node {} has two parents (the hierarchy must be a tree)",
                    child.index()
                ),
                (false, false) => {
                    c.parent = Some(n.index());
                    continue;
                }
            };
            return Err(ModelError::new(source_name, place, problem));
        }
    }
    // A cycle leaves nodes no root reaches.
    if parents_first(&nodes).len() != nodes.len() {
        return Err(ModelError::new(
            source_name,
            "nodes",
            "the hierarchy has a cycle",
        ));
    }
    Ok(nodes)
}

/// Node indices, each parent before its children (a cycle's nodes are left out); linear in
/// the node count.
fn parents_first(nodes: &[ModelNode]) -> Vec<usize> {
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); nodes.len()];
    let mut order = Vec::with_capacity(nodes.len());
    for (i, n) in nodes.iter().enumerate() {
        match n.parent {
            Some(p) => children[p].push(i),
            None => order.push(i),
        }
    }
    let mut next = 0;
    while next < order.len() {
        let parent = order[next];
        order.extend_from_slice(&children[parent]);
        next += 1;
    }
    order
}

/// The references the `gltf` crate follows without checking (it would panic on them): every
/// animation channel's node, sampler and property, every sampler's accessors, every
/// primitive's attributes and morph targets; and the format's major version.
fn check_references(root: &gltf::json::Root, source_name: &str) -> Result<(), ModelError> {
    use gltf::json::validation::Checked;
    let err = |place: String, problem: String| Err(ModelError::new(source_name, place, problem));
    if root.asset.version.split('.').next() != Some("2") {
        return err(
            "asset.version".into(),
            format!("is `{}`; only glTF 2.x is read", root.asset.version),
        );
    }
    let accessors = root.accessors.len();
    let accessor = |place: String, index: usize| match index < accessors {
        true => Ok(()),
        false => err(
            place,
            format!("names accessor {index}, and there are {accessors}"),
        ),
    };
    for (a, animation) in root.animations.iter().enumerate() {
        for (c, channel) in animation.channels.iter().enumerate() {
            let place = format!("animations[{a}].channels[{c}]");
            let node = channel.target.node.value();
            if node >= root.nodes.len() {
                return err(
                    place,
                    format!("targets node {node}, and there are {}", root.nodes.len()),
                );
            }
            if !matches!(channel.target.path, Checked::Valid(_)) {
                return err(
                    place,
                    "animates an unknown property (glTF has translation, rotation, scale, weights)"
                        .into(),
                );
            }
            let sampler = channel.sampler.value();
            if sampler >= animation.samplers.len() {
                return err(
                    place,
                    format!(
                        "uses sampler {sampler}, and there are {}",
                        animation.samplers.len()
                    ),
                );
            }
        }
        for (k, sampler) in animation.samplers.iter().enumerate() {
            accessor(
                format!("animations[{a}].samplers[{k}].input"),
                sampler.input.value(),
            )?;
            accessor(
                format!("animations[{a}].samplers[{k}].output"),
                sampler.output.value(),
            )?;
        }
    }
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let place = format!("meshes[{m}].primitives[{p}]");
            for (semantic, index) in &primitive.attributes {
                let Checked::Valid(semantic) = semantic else {
                    return err(place, "has an attribute glTF does not define".into());
                };
                accessor(format!("{place} {}", semantic.to_string()), index.value())?;
                if matches!(semantic, gltf::Semantic::Joints(n) | gltf::Semantic::Weights(n) if *n > 0)
                {
                    return err(
                        place,
                        format!(
                            "has {}: at most four joint weights per vertex are supported",
                            semantic.to_string()
                        ),
                    );
                }
            }
            if let Some(i) = primitive.indices {
                accessor(format!("{place} indices"), i.value())?;
            }
            for (t, target) in primitive.targets.iter().flatten().enumerate() {
                for index in [target.positions, target.normals, target.tangents]
                    .into_iter()
                    .flatten()
                {
                    accessor(format!("{place}.targets[{t}]"), index.value())?;
                }
            }
        }
    }
    Ok(())
}

struct Reader<'a> {
    source_name: &'a str,
    buffers: &'a [Vec<u8>],
}

impl Reader<'_> {
    fn err(&self, place: &str, problem: impl Into<String>) -> ModelError {
        ModelError::new(self.source_name, place, problem)
    }

    /// The accessor's elements as f32 components (`width` per element; normalised integers
    /// become 0..1 or -1..1), after checking its byte range lies inside its buffer.
    fn floats(
        &self,
        place: &str,
        accessor: &gltf::Accessor,
        width: usize,
    ) -> Result<Vec<f32>, ModelError> {
        let bytes = self.elements(place, accessor, width)?;
        let size = accessor.data_type().size();
        let normalised = accessor.normalized();
        let mut out = Vec::with_capacity(accessor.count() * width);
        for element in bytes {
            for c in 0..width {
                let b = &element[c * size..(c + 1) * size];
                let v = match accessor.data_type() {
                    DataType::F32 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
                    DataType::U8 if normalised => f32::from(b[0]) / 255.0,
                    DataType::I8 if normalised => (f32::from(b[0] as i8) / 127.0).max(-1.0),
                    DataType::U16 if normalised => {
                        f32::from(u16::from_le_bytes([b[0], b[1]])) / 65535.0
                    }
                    DataType::I16 if normalised => {
                        (f32::from(i16::from_le_bytes([b[0], b[1]])) / 32767.0).max(-1.0)
                    }
                    other => {
                        return Err(self.err(
                            place,
                            format!("has component type {other:?}, expected floats"),
                        ))
                    }
                };
                if !v.is_finite() {
                    return Err(self.err(
                        place,
                        format!("element {} is not finite ({v})", out.len() / width),
                    ));
                }
                out.push(v);
            }
        }
        Ok(out)
    }

    /// The accessor's elements as unsigned integers.
    fn integers(
        &self,
        place: &str,
        accessor: &gltf::Accessor,
        width: usize,
    ) -> Result<Vec<u32>, ModelError> {
        let bytes = self.elements(place, accessor, width)?;
        let size = accessor.data_type().size();
        let mut out = Vec::with_capacity(accessor.count() * width);
        for element in bytes {
            for c in 0..width {
                let b = &element[c * size..(c + 1) * size];
                out.push(match accessor.data_type() {
                    DataType::U8 => u32::from(b[0]),
                    DataType::U16 => u32::from(u16::from_le_bytes([b[0], b[1]])),
                    DataType::U32 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]),
                    other => {
                        return Err(self.err(
                            place,
                            format!("has component type {other:?}, expected integers"),
                        ))
                    }
                });
            }
        }
        Ok(out)
    }

    /// Each element's bytes, after checking the accessor's whole range is inside its view and
    /// the view inside its buffer.
    fn elements<'b>(
        &'b self,
        place: &str,
        accessor: &gltf::Accessor,
        width: usize,
    ) -> Result<impl Iterator<Item = &'b [u8]> + 'b, ModelError> {
        if accessor.dimensions().multiplicity() != width {
            return Err(self.err(
                place,
                format!(
                    "has {:?} elements, expected {width} components",
                    accessor.dimensions()
                ),
            ));
        }
        if accessor.sparse().is_some() {
            return Err(self.err(place, "is a sparse accessor (not supported)"));
        }
        let view = accessor
            .view()
            .ok_or_else(|| self.err(place, "has no buffer view (not supported)"))?;
        let buffer = &self.buffers[view.buffer().index()];
        let element = accessor.size();
        let stride = view.stride().unwrap_or(element);
        let count = accessor.count();
        let view_end = view.offset().checked_add(view.length());
        if view_end.is_none_or(|end| end > buffer.len()) {
            return Err(self.err(
                place,
                format!(
                    "its buffer view (bytes {}..{}) runs past the end of buffer {} ({} bytes)",
                    view.offset(),
                    view.offset().saturating_add(view.length()),
                    view.buffer().index(),
                    buffer.len()
                ),
            ));
        }
        let needed = match count {
            0 => Some(0),
            n => (n - 1)
                .checked_mul(stride)
                .and_then(|s| s.checked_add(element))
                .and_then(|s| s.checked_add(accessor.offset())),
        };
        if needed.is_none_or(|n| n > view.length()) || stride < element {
            return Err(self.err(
                place,
                format!(
                    "{count} elements of {element} bytes (stride {stride}, offset {}) do not fit its \
                     buffer view of {} bytes",
                    accessor.offset(),
                    view.length()
                ),
            ));
        }
        let start = view.offset() + accessor.offset();
        Ok((0..count).map(move |i| &buffer[start + i * stride..start + i * stride + element]))
    }

    fn skin(&self, skin: &gltf::Skin) -> Result<Skin, ModelError> {
        let place = format!("skins[{}]", skin.index());
        let joints: Vec<usize> = skin.joints().map(|j| j.index()).collect();
        if joints.is_empty() || joints.len() > MAX_JOINTS {
            return Err(self.err(
                &place,
                format!(
                    "has {} joints; the skinning shaders take 1 to {MAX_JOINTS}",
                    joints.len()
                ),
            ));
        }
        let inverse_bind = match skin.inverse_bind_matrices() {
            Some(accessor) => {
                let values = self.floats(&format!("{place}.inverseBindMatrices"), &accessor, 16)?;
                if values.len() != 16 * joints.len() {
                    return Err(self.err(
                        &place,
                        format!(
                            "has {} joints and {} inverse bind matrices",
                            joints.len(),
                            values.len() / 16
                        ),
                    ));
                }
                values.chunks_exact(16).map(Mat4::from_cols_slice).collect()
            }
            None => vec![Mat4::IDENTITY; joints.len()],
        };
        Ok(Skin {
            name: skin
                .name()
                .map_or_else(|| format!("skin {}", skin.index()), str::to_owned),
            joints,
            inverse_bind,
        })
    }

    fn primitive(
        &self,
        mesh: &gltf::Mesh,
        primitive: &gltf::Primitive,
        node: usize,
        skin: Option<usize>,
        skins: &[Skin],
    ) -> Result<ModelMesh, ModelError> {
        let place = format!("meshes[{}].primitives[{}]", mesh.index(), primitive.index());
        let at = |what: &str| format!("{place} {what}");
        if primitive.mode() != gltf::mesh::Mode::Triangles {
            return Err(self.err(
                &place,
                format!(
                    "is {:?}; only triangle lists are supported",
                    primitive.mode()
                ),
            ));
        }
        let positions_accessor = primitive
            .get(&gltf::Semantic::Positions)
            .ok_or_else(|| self.err(&place, "has no POSITION"))?;
        let positions: Vec<Vec3> = self
            .floats(&at("POSITION"), &positions_accessor, 3)?
            .chunks_exact(3)
            .map(Vec3::from_slice)
            .collect();
        let n = positions.len();
        let indices = match primitive.indices() {
            Some(a) => self.integers(&at("indices"), &a, 1)?,
            None => (0..n as u32).collect(),
        };
        if indices.len() % 3 != 0 {
            return Err(self.err(
                &at("indices"),
                format!("{} indices are not whole triangles", indices.len()),
            ));
        }
        if let Some((i, v)) = indices.iter().enumerate().find(|(_, &v)| v as usize >= n) {
            return Err(self.err(
                &at("indices"),
                format!("index {i} is {v}, and there are {n} vertices"),
            ));
        }
        let per_vertex = |what: &str, len: usize| match len == n {
            true => Ok(()),
            false => Err(self.err(&at(what), format!("has {len} elements for {n} vertices"))),
        };
        let normals = match primitive.get(&gltf::Semantic::Normals) {
            Some(a) => {
                let v: Vec<Vec3> = self
                    .floats(&at("NORMAL"), &a, 3)?
                    .chunks_exact(3)
                    .map(|c| Vec3::from_slice(c).normalize_or(Vec3::Y))
                    .collect();
                per_vertex("NORMAL", v.len())?;
                v
            }
            None => face_normals(&positions, &indices),
        };
        let uvs = match primitive.get(&gltf::Semantic::TexCoords(0)) {
            Some(a) => {
                let v: Vec<Vec2> = self
                    .floats(&at("TEXCOORD_0"), &a, 2)?
                    .chunks_exact(2)
                    .map(Vec2::from_slice)
                    .collect();
                per_vertex("TEXCOORD_0", v.len())?;
                Some(v)
            }
            None => None,
        };
        let colors = match primitive.get(&gltf::Semantic::Colors(0)) {
            Some(a) => {
                let width = a.dimensions().multiplicity();
                let raw = self.floats(&at("COLOR_0"), &a, width)?;
                let v: Vec<Vec4> = raw
                    .chunks_exact(width)
                    .map(|c| match c {
                        [r, g, b] => Vec4::new(*r, *g, *b, 1.0),
                        _ => Vec4::from_slice(c),
                    })
                    .collect();
                per_vertex("COLOR_0", v.len())?;
                Some(v)
            }
            None => None,
        };
        let skinning = match (primitive.get(&gltf::Semantic::Joints(0)), skin) {
            (None, _) => None,
            (Some(_), None) => {
                return Err(self.err(
                    &place,
                    format!("has JOINTS_0, and node {node} that draws it has no skin"),
                ))
            }
            (Some(joints_accessor), Some(skin)) => {
                let weights_accessor = primitive
                    .get(&gltf::Semantic::Weights(0))
                    .ok_or_else(|| self.err(&place, "has JOINTS_0 and no WEIGHTS_0"))?;
                let joints = self.integers(&at("JOINTS_0"), &joints_accessor, 4)?;
                let weights = self.floats(&at("WEIGHTS_0"), &weights_accessor, 4)?;
                per_vertex("JOINTS_0", joints.len() / 4)?;
                per_vertex("WEIGHTS_0", weights.len() / 4)?;
                Some(self.skinning(&place, skin, &skins[skin], &joints, &weights)?)
            }
        };
        Ok(ModelMesh {
            name: format!("{} #{}", mesh.name().unwrap_or("mesh"), primitive.index()),
            positions,
            normals,
            uvs,
            colors,
            indices,
            skinning,
            node,
        })
    }

    fn skinning(
        &self,
        place: &str,
        index: usize,
        skin: &Skin,
        joints: &[u32],
        weights: &[f32],
    ) -> Result<Skinning, ModelError> {
        let mut out = Skinning {
            skin: index,
            joints: Vec::with_capacity(joints.len() / 4),
            weights: Vec::with_capacity(joints.len() / 4),
        };
        for (v, (j, w)) in joints
            .chunks_exact(4)
            .zip(weights.chunks_exact(4))
            .enumerate()
        {
            let sum: f32 = w.iter().sum();
            if w.iter().any(|&x| x < 0.0) || sum <= 1e-6 {
                return Err(self.err(
                    &format!("{place} WEIGHTS_0"),
                    format!("vertex {v}'s weights {w:?} sum to {sum}: a vertex needs a joint"),
                ));
            }
            let mut slots = [0u16; 4];
            for (k, (&joint, &weight)) in j.iter().zip(w).enumerate() {
                if weight > 0.0 && joint as usize >= skin.joints.len() {
                    return Err(self.err(
                        &format!("{place} JOINTS_0"),
                        format!(
                            "vertex {v} uses joint {joint}, and skin {index} has {}",
                            skin.joints.len()
                        ),
                    ));
                }
                slots[k] = if weight > 0.0 { joint as u16 } else { 0 };
            }
            out.joints.push(slots);
            out.weights
                .push([w[0] / sum, w[1] / sum, w[2] / sum, w[3] / sum]);
        }
        Ok(out)
    }

    fn clip(&self, animation: &gltf::Animation) -> Result<Clip, ModelError> {
        let name = animation
            .name()
            .map_or_else(|| format!("animation {}", animation.index()), str::to_owned);
        let mut channels = Vec::new();
        let mut duration = 0.0f32;
        for channel in animation.channels() {
            let place = format!(
                "animations[{}].channels[{}]",
                animation.index(),
                channel.index()
            );
            let property = match channel.target().property() {
                gltf::animation::Property::Translation => Property::Translation,
                gltf::animation::Property::Rotation => Property::Rotation,
                gltf::animation::Property::Scale => Property::Scale,
                // Morph targets are not supported: their channels are skipped.
                gltf::animation::Property::MorphTargetWeights => continue,
            };
            let sampler = channel.sampler();
            let interpolation = match sampler.interpolation() {
                gltf::animation::Interpolation::Linear => Interpolation::Linear,
                gltf::animation::Interpolation::Step => Interpolation::Step,
                gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
            };
            let times = self.floats(&format!("{place} input"), &sampler.input(), 1)?;
            if times.is_empty() || times.windows(2).any(|w| w[1] <= w[0]) || times[0] < 0.0 {
                return Err(self.err(&place, "its key times must be non-negative and increasing"));
            }
            if let Some(&last) = times.last().filter(|&&t| t > MAX_CLIP_SECONDS) {
                return Err(self.err(
                    &place,
                    format!("its last key is at {last} s; a clip is at most {MAX_CLIP_SECONDS} s"),
                ));
            }
            let width = if property == Property::Rotation { 4 } else { 3 };
            let raw = self.floats(&format!("{place} output"), &sampler.output(), width)?;
            let per_key = if interpolation == Interpolation::CubicSpline {
                3
            } else {
                1
            };
            if raw.len() != times.len() * per_key * width {
                return Err(self.err(
                    &place,
                    format!(
                        "has {} keys and {} values ({per_key} per key expected)",
                        times.len(),
                        raw.len() / width
                    ),
                ));
            }
            let values: Vec<Vec4> = raw
                .chunks_exact(width)
                .map(|c| match c {
                    [x, y, z] => Vec4::new(*x, *y, *z, 0.0),
                    _ => Vec4::from_slice(c),
                })
                .collect();
            // A rotation key must be a rotation (CUBICSPLINE tangents may be anything).
            let keys = values
                .iter()
                .skip(usize::from(per_key == 3))
                .step_by(per_key);
            if let (Property::Rotation, Some(k)) =
                (property, keys.clone().position(|q| q.length() < 1e-6))
            {
                return Err(self.err(&place, format!("rotation key {k} is a zero quaternion")));
            }
            duration = duration.max(times[times.len() - 1]);
            channels.push(Channel {
                node: channel.target().node().index(),
                property,
                interpolation,
                times,
                values,
            });
        }
        Ok(Clip {
            name,
            duration,
            channels,
        })
    }
}

/// Area-weighted vertex normals from the faces, for meshes without NORMAL.
fn face_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let mut normals = vec![Vec3::ZERO; positions.len()];
    for t in indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| i as usize);
        let n = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
        for i in [a, b, c] {
            normals[i] += n;
        }
    }
    normals.iter().map(|n| n.normalize_or(Vec3::Y)).collect()
}
