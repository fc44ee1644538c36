//! Writing binary glTF: the character generator's output, and the loader tests' small files.

use serde_json::{json, Value};

/// Accessors and their bytes, gathered into one buffer (a `.glb`'s binary chunk).
#[derive(Clone, Debug, Default)]
pub struct BufferBuilder {
    /// The binary chunk so far.
    pub bin: Vec<u8>,
    /// `bufferViews` entries.
    pub views: Vec<Value>,
    /// `accessors` entries.
    pub accessors: Vec<Value>,
}

/// glTF's component type codes.
const FLOAT: u32 = 5126;
const UNSIGNED_SHORT: u32 = 5123;
const UNSIGNED_INT: u32 = 5125;

impl BufferBuilder {
    fn view(&mut self, bytes: &[u8], target: Option<u32>) -> usize {
        // Every view starts 4-byte aligned, as accessors of floats need.
        pad(&mut self.bin, 0);
        let mut view =
            json!({ "buffer": 0, "byteOffset": self.bin.len(), "byteLength": bytes.len() });
        if let Some(t) = target {
            view["target"] = json!(t);
        }
        self.bin.extend_from_slice(bytes);
        self.views.push(view);
        self.views.len() - 1
    }

    fn accessor(&mut self, view: usize, component: u32, count: usize, kind: &str) -> usize {
        self.accessors.push(json!({
            "bufferView": view, "componentType": component, "count": count, "type": kind,
        }));
        self.accessors.len() - 1
    }

    /// Floats, `kind` being `SCALAR`, `VEC2`, `VEC3`, `VEC4` or `MAT4`; POSITION accessors get
    /// the min and max glTF requires (`bounds`).
    pub fn floats(&mut self, values: &[f32], kind: &str, vertex: bool, bounds: bool) -> usize {
        let width = components(kind);
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes, vertex.then_some(34962));
        let index = self.accessor(view, FLOAT, values.len() / width, kind);
        if bounds {
            let mut min = vec![f32::INFINITY; width];
            let mut max = vec![f32::NEG_INFINITY; width];
            for element in values.chunks_exact(width) {
                for (k, v) in element.iter().enumerate() {
                    min[k] = min[k].min(*v);
                    max[k] = max[k].max(*v);
                }
            }
            self.accessors[index]["min"] = json!(min);
            self.accessors[index]["max"] = json!(max);
        }
        index
    }

    /// Four joint slots per vertex (`JOINTS_0`, unsigned shorts).
    pub fn joints(&mut self, values: &[[u16; 4]]) -> usize {
        let bytes: Vec<u8> = values
            .iter()
            .flatten()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        let view = self.view(&bytes, Some(34962));
        self.accessor(view, UNSIGNED_SHORT, values.len(), "VEC4")
    }

    /// Triangle indices (unsigned ints).
    pub fn indices(&mut self, values: &[u32]) -> usize {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes, Some(34963));
        self.accessor(view, UNSIGNED_INT, values.len(), "SCALAR")
    }

    /// Puts the buffer, views and accessors into `doc` and returns the `.glb` bytes.
    pub fn finish(mut self, mut doc: Value) -> Vec<u8> {
        pad(&mut self.bin, 0);
        doc["buffers"] = json!([{ "byteLength": self.bin.len() }]);
        doc["bufferViews"] = Value::Array(self.views);
        doc["accessors"] = Value::Array(self.accessors);
        write_glb(&doc, &self.bin)
    }
}

fn components(kind: &str) -> usize {
    match kind {
        "VEC2" => 2,
        "VEC3" => 3,
        "VEC4" => 4,
        "MAT4" => 16,
        _ => 1,
    }
}

/// A `.glb`: header, the JSON chunk (padded with spaces) and the binary chunk (padded with
/// zeros), each 4-byte aligned.
pub fn write_glb(doc: &Value, bin: &[u8]) -> Vec<u8> {
    let mut text = doc.to_string().into_bytes();
    pad(&mut text, b' ');
    let mut bin = bin.to_vec();
    pad(&mut bin, 0);
    let total = 12 + 8 + text.len() + if bin.is_empty() { 0 } else { 8 + bin.len() };
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(text.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&text);
    if !bin.is_empty() {
        out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(&bin);
    }
    out
}

/// Pads `bytes` with `byte` to a multiple of 4 bytes, as glTF aligns chunks and views.
fn pad(bytes: &mut Vec<u8>, byte: u8) {
    bytes.resize(bytes.len().next_multiple_of(4), byte);
}
