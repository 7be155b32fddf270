//! The SSSM as an image (paper Fig. 2): rows `[row0, row1)` × columns `[col0, col1)`
//! resampled to `width × height` RGBA8 pixels, for the browser's heatmap.
//!
//! Colours as in paper Fig. 2: populated cells in greyscale by distance — white at
//! distance 0, darkening linearly to [`FAR_GREY`] at the search radius — and empty cells in
//! one blue, [`EMPTY_RGBA`]. Pixels outside the matrix are transparent.
//!
//! Resampling is nearest-cell: pixel `(x, y)` shows the cell whose row is
//! `row0 + ⌊(y + ½)·(row1 − row0)/height⌋` and whose column is
//! `col0 + ⌊(x + ½)·(col1 − col0)/width⌋`, so a zoomed-in window shows each cell as a block
//! and a zoomed-out one samples the matrix (each pixel costs one cell look-up, whatever
//! the window holds).
use crate::segmentation::sssm::Sssm;

/// Colour of an empty cell (distance above the search radius), RGBA.
pub const EMPTY_RGBA: [u8; 4] = [35, 60, 150, 255];

/// Grey level of a populated cell at exactly the search radius (0 distance is 255).
pub const FAR_GREY: u8 = 60;

/// Grey level of a populated cell at `distance_mm` for search radius `radius_mm`.
pub fn grey_for_distance(distance_mm: f64, radius_mm: f64) -> u8 {
    let t = if radius_mm > 0.0 { (distance_mm / radius_mm).clamp(0.0, 1.0) } else { 0.0 };
    (255.0 - t * (255.0 - FAR_GREY as f64)).round() as u8
}

/// Row-major `height × width × 4` RGBA8 bytes of the SSSM window `[row0, row1) × [col0,
/// col1)` (frame indices), top row = `row0`, left column = `col0` (module docs). An empty
/// window or a zero size gives no bytes.
pub fn render_rgba(sssm: &Sssm, row0: usize, row1: usize, col0: usize, col1: usize, width: usize, height: usize) -> Vec<u8> {
    if row1 <= row0 || col1 <= col0 || width == 0 || height == 0 {
        return Vec::new();
    }
    let n = sssm.n_frames();
    let r = sssm.radius_mm();
    let cell = |pixel: usize, pixels: usize, lo: usize, hi: usize| lo + ((2 * pixel + 1) * (hi - lo)) / (2 * pixels);
    let cols: Vec<usize> = (0..width).map(|x| cell(x, width, col0, col1)).collect();
    let mut out = Vec::with_capacity(width * height * 4);
    for y in 0..height {
        let i = cell(y, height, row0, row1);
        for &j in &cols {
            if i >= n || j >= n {
                out.extend([0, 0, 0, 0]);
                continue;
            }
            match sssm.distance_mm(i, j) {
                Some(d) => {
                    let g = grey_for_distance(d, r);
                    out.extend([g, g, g, 255]);
                }
                None => out.extend(EMPTY_RGBA),
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_and_resampling() {
        // 1-D features 0, 1, 5 with r = 2: cells (0,1) at 1 mm, (x,2) empty except (2,2).
        let s = Sssm::banded(vec![0.0, 1.0, 5.0], 1, &[0], 2.0);
        let img = render_rgba(&s, 0, 3, 0, 3, 3, 3);
        assert_eq!(img.len(), 36);
        let px = |x: usize, y: usize| &img[(y * 3 + x) * 4..(y * 3 + x) * 4 + 4];
        assert_eq!(px(0, 0), &[255, 255, 255, 255]);
        let half = grey_for_distance(1.0, 2.0);
        assert_eq!(half, 158);
        assert_eq!(px(1, 0), &[half, half, half, 255]);
        assert_eq!(px(2, 0), &EMPTY_RGBA);
        assert_eq!(px(2, 2), &[255, 255, 255, 255]);
        // Up-sampled 2×: each cell becomes a 2×2 block.
        let big = render_rgba(&s, 0, 3, 0, 3, 6, 6);
        assert_eq!(&big[(1 * 6 + 1) * 4..(1 * 6 + 1) * 4 + 4], &[255, 255, 255, 255]);
        assert_eq!(&big[(0 * 6 + 4) * 4..(0 * 6 + 4) * 4 + 4], &EMPTY_RGBA);
        // Down-sampled and partly outside: column 3 does not exist.
        let out = render_rgba(&s, 2, 3, 2, 4, 2, 1);
        assert_eq!(out, [[255, 255, 255, 255], [0, 0, 0, 0]].concat());
        assert!(render_rgba(&s, 1, 1, 0, 3, 4, 4).is_empty());
        assert_eq!(grey_for_distance(2.0, 2.0), FAR_GREY);
    }
}
