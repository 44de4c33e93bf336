//! The plots picture: a part of a screenshot, written as an 8-bit RGBA PNG.

/// An image as sRGB bytes with straight (not premultiplied) alpha, rows from the top.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RgbaImage {
    /// Width and height [pixels].
    pub size: [usize; 2],
    /// `size[0] · size[1]` pixels, row by row.
    pub pixels: Vec<[u8; 4]>,
}

/// The part of `image` between the corners `min_px` and `max_px` [pixels, may be fractional];
/// `None` if that rectangle misses the image or is empty. Edges are rounded outwards to whole
/// pixels and clipped to the image.
pub fn crop(image: &RgbaImage, min_px: [f32; 2], max_px: [f32; 2]) -> Option<RgbaImage> {
    let [w, h] = image.size;
    let to_index = |v: f32, max: usize| -> usize {
        if v.is_finite() {
            (v.max(0.0) as usize).min(max)
        } else {
            0
        }
    };
    let x0 = to_index(min_px[0].floor(), w);
    let y0 = to_index(min_px[1].floor(), h);
    let x1 = to_index(max_px[0].ceil(), w);
    let y1 = to_index(max_px[1].ceil(), h);
    if x1 <= x0 || y1 <= y0 {
        return None;
    }
    let mut pixels = Vec::with_capacity((x1 - x0) * (y1 - y0));
    for y in y0..y1 {
        pixels.extend_from_slice(image.pixels.get(y * w + x0..y * w + x1)?);
    }
    Some(RgbaImage {
        size: [x1 - x0, y1 - y0],
        pixels,
    })
}

/// `image` as an 8-bit RGBA PNG.
pub fn encode(image: &RgbaImage) -> Result<Vec<u8>, String> {
    let [w, h] = image.size;
    let (Ok(width), Ok(height)) = (u32::try_from(w), u32::try_from(h)) else {
        return Err(format!("image of {w}×{h} pixels is too large for PNG"));
    };
    if image.pixels.len() != w * h {
        return Err(format!(
            "image of {w}×{h} pixels has {} pixels",
            image.pixels.len()
        ));
    }
    let rgba: Vec<u8> = image.pixels.iter().flatten().copied().collect();
    let failed = |e: png::EncodingError| format!("PNG encoding failed: {e}");
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(failed)?;
    writer.write_image_data(&rgba).map_err(failed)?;
    writer.finish().map_err(failed)?;
    Ok(bytes)
}
