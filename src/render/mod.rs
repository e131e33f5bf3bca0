//! Off-screen rendering of the particles as shaded spheres, read back as RGBA8 images.

mod png_writer;

pub use png_writer::{PngError, PngWriter};
