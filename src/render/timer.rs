//! GPU time per render pass from timestamp queries, where the adapter offers them (lavapipe and
//! desktop GPUs do). `wobble render-bench` reads them blocking; the page's HUD reads them
//! without waiting: a frame's readback is mapped asynchronously and taken a few frames later,
//! and frames in between record no timestamps (the readback buffer is busy).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Most timed passes in one frame (2 timestamps each).
const MAX_PASSES: u32 = 64;

/// Timestamp queries around every pass of one frame, resolved and read back on demand.
pub struct PassTimer {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    readback: wgpu::Buffer,
    labels: Vec<&'static str>,
    period_ns: f64,
    /// Set by the map callback of an asynchronous read.
    mapped: Arc<AtomicBool>,
    /// An asynchronous read is under way: the readback buffer must not be written.
    pending: bool,
    /// This frame records no timestamps.
    skipping: bool,
}

impl PassTimer {
    /// A timer, or `None` when the device was opened without `TIMESTAMP_QUERY`.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Option<Self> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let size = u64::from(MAX_PASSES) * 2 * wgpu::QUERY_SIZE as u64;
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(Self {
            set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("pass timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: MAX_PASSES * 2,
            }),
            resolve: buffer(
                "timestamp resolve",
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            ),
            readback: buffer(
                "timestamp readback",
                wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            ),
            labels: Vec::with_capacity(MAX_PASSES as usize),
            period_ns: f64::from(queue.get_timestamp_period()),
            mapped: Arc::new(AtomicBool::new(false)),
            pending: false,
            skipping: false,
        })
    }

    /// Starts a frame.
    pub fn begin_frame(&mut self) {
        self.labels.clear();
        self.skipping = self.pending;
    }

    /// Timestamp writes for the next pass, labelled `label`; `None` once the frame is full.
    pub fn writes(&mut self, label: &'static str) -> Option<wgpu::RenderPassTimestampWrites<'_>> {
        let index = self.labels.len() as u32;
        if index >= MAX_PASSES || self.skipping {
            return None;
        }
        self.labels.push(label);
        Some(wgpu::RenderPassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: Some(2 * index),
            end_of_pass_write_index: Some(2 * index + 1),
        })
    }

    /// Copies this frame's timestamps towards the readback buffer (call before submitting).
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        let count = 2 * self.labels.len() as u32;
        if count == 0 || self.skipping {
            return;
        }
        encoder.resolve_query_set(&self.set, 0..count, &self.resolve, 0);
        let bytes = u64::from(count) * wgpu::QUERY_SIZE as u64;
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.readback, 0, bytes);
    }

    /// After submitting a frame that recorded timestamps: maps its readback without waiting.
    pub fn request(&mut self) {
        if self.pending || self.skipping || self.labels.is_empty() {
            return;
        }
        self.pending = true;
        self.mapped.store(false, Ordering::Release);
        let mapped = Arc::clone(&self.mapped);
        self.readback
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |r| {
                mapped.store(r.is_ok(), Ordering::Release);
            });
    }

    /// The GPU milliseconds of the frame last requested, summed over its passes, once its
    /// readback has arrived (then the next frame records timestamps again).
    pub fn take_total(&mut self) -> Option<f64> {
        if !self.pending || !self.mapped.load(Ordering::Acquire) {
            return None;
        }
        let total = {
            let mapped = self.readback.slice(..).get_mapped_range().ok()?;
            let ticks: &[u64] = bytemuck::cast_slice(&mapped);
            (0..self.labels.len())
                .map(|i| ticks[2 * i + 1].saturating_sub(ticks[2 * i]) as f64)
                .sum::<f64>()
                * self.period_ns
                / 1e6
        };
        self.readback.unmap();
        self.pending = false;
        Some(total)
    }

    /// Waits for the GPU and returns each pass's label and milliseconds, in frame order.
    pub fn read(&self, device: &wgpu::Device) -> Result<Vec<(&'static str, f64)>, String> {
        if self.labels.is_empty() {
            return Ok(Vec::new());
        }
        let slice = self.readback.slice(..);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            // A failed send only means the receiver gave up.
            let _ = tx.send(r);
        });
        device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| e.to_string())?;
        rx.recv()
            .map_err(|e| e.to_string())?
            .map_err(|e| e.to_string())?;
        let times = {
            let mapped = slice.get_mapped_range().map_err(|e| e.to_string())?;
            let ticks: &[u64] = bytemuck::cast_slice(&mapped);
            self.labels
                .iter()
                .enumerate()
                .map(|(i, &label)| {
                    let span = ticks[2 * i + 1].saturating_sub(ticks[2 * i]);
                    (label, span as f64 * self.period_ns / 1e6)
                })
                .collect()
        };
        self.readback.unmap();
        Ok(times)
    }
}
