//! Copying a rendered texture into an image on the CPU.

use std::sync::mpsc;
use std::time::Duration;

use super::RenderError;

/// How long to wait for the GPU: software rasterizers take seconds on large meshes, but an endless
/// wait would hide a lost device.
const WAIT_TIMEOUT: Duration = Duration::from_secs(120);

/// A buffer the texture is copied into, read once the copy has been submitted.
#[derive(Debug)]
pub struct Readback {
    buffer: wgpu::Buffer,
    size_px: [u32; 2],
    padded_bytes_per_row: u32,
}

impl Readback {
    /// Records the copy of `texture` (RGBA8) into `encoder`.
    pub fn record(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        texture: &wgpu::Texture,
    ) -> Self {
        let size_px = [texture.width(), texture.height()];
        let padded_bytes_per_row =
            (4 * size_px[0]).next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let buffer = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("cagefree readback"),
            size: u64::from(padded_bytes_per_row) * u64::from(size_px[1]),
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded_bytes_per_row),
                    rows_per_image: None,
                },
            },
            texture.size(),
        );
        Self {
            buffer,
            size_px,
            padded_bytes_per_row,
        }
    }

    /// Waits for `submission` and returns the image, rows unpadded.
    pub fn read(
        self,
        device: &wgpu::Device,
        submission: wgpu::SubmissionIndex,
    ) -> Result<image::RgbaImage, RenderError> {
        let slice = self.buffer.slice(..);
        let (sender, receiver) = mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |result| {
            // The receiver only goes away if `read` already returned with an error.
            let _ = sender.send(result);
        });
        device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(submission),
                timeout: Some(WAIT_TIMEOUT),
            })
            .map_err(|error| RenderError::Readback(error.to_string()))?;
        receiver
            .recv()
            .map_err(|error| RenderError::Readback(error.to_string()))?
            .map_err(|error| RenderError::Readback(error.to_string()))?;
        let [width, height] = self.size_px;
        let row_bytes = 4 * width as usize;
        let mapped = slice
            .get_mapped_range()
            .map_err(|error| RenderError::Readback(error.to_string()))?;
        let pixels: Vec<u8> = mapped
            .chunks_exact(self.padded_bytes_per_row as usize)
            .flat_map(|row| &row[..row_bytes])
            .copied()
            .collect();
        image::RgbaImage::from_raw(width, height, pixels)
            .ok_or_else(|| RenderError::Readback(format!("expected {width}x{height} RGBA pixels")))
    }
}
