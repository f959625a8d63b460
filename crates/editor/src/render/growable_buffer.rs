//! A GPU buffer rewritten with `queue.write_buffer` and reallocated only when the data outgrows it,
//! so per-frame updates cost one copy and no allocation.

#[derive(Debug)]
pub struct GrowableBuffer {
    label: &'static str,
    usage: wgpu::BufferUsages,
    buffer: wgpu::Buffer,
    len_bytes: u64,
}

impl GrowableBuffer {
    pub fn new(device: &wgpu::Device, label: &'static str, usage: wgpu::BufferUsages) -> Self {
        let usage = usage | wgpu::BufferUsages::COPY_DST;
        Self {
            label,
            usage,
            buffer: allocate(device, label, usage, 0),
            len_bytes: 0,
        }
    }

    /// Replaces the contents with `bytes`.
    pub fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        let len_bytes = bytes.len() as u64;
        if len_bytes > self.buffer.size() {
            let capacity = len_bytes.next_power_of_two();
            self.buffer = allocate(device, self.label, self.usage, capacity);
        }
        if !bytes.is_empty() {
            queue.write_buffer(&self.buffer, 0, bytes);
        }
        self.len_bytes = len_bytes;
    }

    /// The written part. wgpu panics on empty slices: callers bind only buffers they wrote to.
    pub fn slice(&self) -> wgpu::BufferSlice<'_> {
        self.buffer.slice(..self.len_bytes)
    }
}

fn allocate(
    device: &wgpu::Device,
    label: &'static str,
    usage: wgpu::BufferUsages,
    size_bytes: u64,
) -> wgpu::Buffer {
    // wgpu requires sizes in multiples of 4 (COPY_BUFFER_ALIGNMENT); 16 keeps every vertex format aligned.
    let size = size_bytes.max(16).next_multiple_of(16);
    device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage,
        mapped_at_creation: false,
    })
}
