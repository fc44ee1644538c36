//! Benchmark problems built the same way natively, in wasm and in criterion: the side-by-side
//! bench with Bullet (`peers`) and the game's jelly cubes heaped in a walled pen (`pile`).

pub mod peers;
pub mod pile;
