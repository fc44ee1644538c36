//! Code shared by the test targets. It lives in a folder so cargo's test discovery does not
//! take it for a test of its own.

#![allow(dead_code, reason = "each test target uses a different subset")]

pub mod reference;
pub mod world;
